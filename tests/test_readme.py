"""The README's generated tables stay true to the code they describe."""

from pathlib import Path

from lerobot_play.datasets import features as F

README = Path(__file__).resolve().parents[1] / "README.md"


def task_table() -> str:
    """The README's 18-task table, as generated from ``tasks.TASKS``."""
    from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION, TASKS

    rows = [f"Predicates `{PREDICATE_VERSION}`:", "", "| task | success (what counts as done) |", "|---|---|"]
    rows += [f"| `{t.name}` | {t.description} |" for t in TASKS]
    return "\n".join(rows)


def test_readme_task_table_matches_tasks_py():
    assert task_table() in README.read_text()


def test_playroom_doc_spaces_table_matches_features_py():
    assert F.markdown_table() in (README.parent / "docs" / "playroom.md").read_text()


def test_readme_starts_with_the_two_commands():
    text = README.read_text()
    block = text.split("```bash\n", 1)[1].split("```", 1)[0].strip().splitlines()
    assert [line.split("#")[0].strip() for line in block] == ["make demo", "make test"]
