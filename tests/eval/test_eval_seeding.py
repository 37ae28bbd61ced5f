"""``eval_cli`` seeds each task on its own: a task's random draws do not depend on the tasks before it."""

import torch

from lerobot_play.pipeline.eval_cli import TASK_DONE, seeded_per_task


def _run_one(task_group, task_id, env, **kwargs):
    """LeRobot's ``run_one`` signature; draws what a sampling policy draws in the task's rollouts."""
    draws = torch.rand(3).tolist()
    return task_group, task_id, {"successes": [d > 0.5 for d in draws], "draws": draws}


def _draws(names: list[str], seed: int | None = 1000, run=None) -> dict[str, list[float]]:
    """The torch draws of each task when ``names`` run in one process, as ``eval_policy_all`` runs them."""
    run = run or seeded_per_task(_run_one)
    torch.manual_seed(0)
    torch.rand(17)  # whatever the process drew before its first task (model init, env set-up)
    return {name: run(name, 0, None, start_seed=seed)[2]["draws"] for name in names}


def test_a_task_draws_the_same_alone_or_after_others(capsys):
    together = _draws(["knock", "sweep", "push_red"])
    assert _draws(["sweep"])["sweep"] == together["sweep"]
    assert _draws(["push_red", "knock"]) == {"push_red": together["push_red"], "knock": together["knock"]}
    stock = _draws(["knock", "sweep"], run=_run_one)  # one stream across tasks: sweep depends on knock
    assert stock["sweep"] != _draws(["sweep"], run=_run_one)["sweep"]
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f"{TASK_DONE} knock ") and lines[0].endswith("/3")


def test_without_a_seed_tasks_are_not_reseeded():
    together = _draws(["knock", "sweep"], seed=None)
    assert together["knock"] != together["sweep"]
