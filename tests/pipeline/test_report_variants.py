"""The report's sweep table puts each variant next to the shipped condition it varies."""

from lerobot_play.pipeline.report import _variant_lines

PAPER = {"capacity": {"2x2048": 74.6}}


def _cond(name, variant, generator, successes, added="cloned", hours=2.0):
    seeds = {
        str(i): {"success": 100 * k / 20, "tasks": {"knock": {"episodes": 20, "successes": k}}}
        for i, k in enumerate(successes)
    }
    scores = [m["success"] for m in seeds.values()]
    mean = sum(scores) / len(scores)
    std = (sum((x - mean) ** 2 for x in scores) / (len(scores) - 1)) ** 0.5
    return {"name": name, "added": added, "hours": hours, "variant": variant, "generator": generator,
            "seeds": seeds, "mean": mean, "std": std}  # fmt: skip


def _rows(lines):
    return [line.split(" | ") for line in lines if line.startswith("| ") and not line.startswith("| variant")]


def test_variants_come_after_their_shipped_condition_with_their_own_coverage():
    human = _cond("human", "", None, [1, 2, 3], added=None, hours=0.0)
    shipped = _cond("human+cloned 2h", "", "cloned_2h_60s", [2, 4, 6])
    small = _cond("human+cloned 2h [pbc 1x256]", "pbc 1x256", "cloned_2h_60s_pbc1x256", [1, 1, 4])
    other_hours = _cond("human+cloned 0.5h", "", "cloned_0.5h_60s", [0, 0, 0], hours=0.5)
    coverage = [  # the shipped generator's name is a prefix of the variant's: each must get its own rate
        {"source": "cloned (cloned_2h_60s_pbc1x256)", "new_cells_per_hour": 111.0},
        {"source": "cloned (cloned_2h_60s)", "new_cells_per_hour": 999.0},
    ]
    lines = _variant_lines({"conditions": [human, other_hours, shipped, small], "paper": PAPER}, coverage)
    rows = _rows(lines)
    assert [r[0] for r in rows] == ["| shipped", "| pbc 1x256"]
    assert rows[0][1:] == ["human+cloned 2h", "3", "20.0 +- 10.0", "10.0, 20.0, 30.0", "12 / 60", "999 |"]
    assert rows[1][1:] == [
        "human+cloned 2h [pbc 1x256]",
        "3",
        "10.0 +- 8.7",
        "5.0, 5.0, 20.0",
        "6 / 60",
        "111 |",
    ]
    assert not any("not in this run" in line for line in lines)


def test_a_variant_without_its_shipped_condition_says_so():
    small = _cond("human+cloned 2h [episode 20s]", "episode 20s", "cloned_2h_20s", [3, 5])
    lines = _variant_lines(
        {"conditions": [small], "paper": PAPER}, [{"source": "cloned", "new_cells_per_hour": 5.0}]
    )
    (row,) = _rows(lines)
    assert row[-1] == "n/a |"  # one cloned source is labelled "cloned": no rate is claimed for the variant
    assert any("not in this run (`--only`)" in line for line in lines)
