"""eval-report on chain tasks (chains completed, share of subtasks done) and the perturbation sweep report."""

import json

import pytest

from lerobot_play.analysis.success import load_eval_info, markdown_report, write_sweep_report


def _eval_info(path, per_task):
    """An eval_info.json in the layout of lerobot-eval's eval_policy_all: (task_id, successes, sum_rewards)."""
    entries = [
        {
            "task_group": "playroom",
            "task_id": tid,
            "metrics": {"sum_rewards": r, "max_rewards": [min(x, 1.0) for x in r], "successes": s},
        }
        for tid, s, r in per_task
    ]
    path.write_text(json.dumps({"per_task": entries, "per_group": {}, "overall": {}}))
    return path


def test_chain_rows_report_chains_completed_and_subtasks_done(tmp_path):
    path = _eval_info(
        tmp_path / "eval_info.json",
        [(3, [True, False], [1.0, 0.0]), (18, [True, False, False, False], [2.0, 1.0, 0.0, 1.0])],
    )
    results = load_eval_info(path)
    chain = next(r for r in results if r.name == "chain_2")
    assert chain.chain_length == 2 and chain.successes == 1 and chain.subtask_rate == pytest.approx(0.5)
    text = markdown_report(results)
    assert "| chain_2 | 18 | 4 | 1 | 25.0 |" in text and text.rstrip().splitlines()[-3].endswith("| 50.0 |")
    assert "**1-task average**" in text  # the single-task average leaves the chains out


def test_sweep_report_is_one_row_per_value(tmp_path):
    runs = [
        _eval_info(tmp_path / f"e{i}.json", [(0, s, [0.0] * 4), (5, s[::-1], [0.0] * 4)])
        for i, s in enumerate([[True, True, True, False], [True, False, False, False]])
    ]
    md, png = write_sweep_report([0.0, 0.4], runs, tmp_path / "out")
    text = md.read_text()
    assert "| 0 | 2 | 8 | 6 | 75.0 |" in text and "| 0.4 | 2 | 8 | 2 | 25.0 |" in text
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="as many values as eval_info files"):
        write_sweep_report([0.0], runs, tmp_path / "out")


def test_sweep_via_the_cli(tmp_path, capsys):
    from lerobot_play.scripts.eval_report import main

    run = _eval_info(tmp_path / "e.json", [(0, [True, False], [0.0, 0.0])])
    main(["--sweep_values=[0,0.2]", f"--sweep_eval_infos=[{run},{run}]", f"--output_dir={tmp_path / 'o'}"])
    assert "| 0.2 | 1 | 2 | 1 | 50.0 |" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="same length"):
        main(["--sweep_values=[0]", f"--sweep_eval_infos=[{run},{run}]", f"--output_dir={tmp_path}"])
