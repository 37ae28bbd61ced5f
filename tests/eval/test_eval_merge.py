"""The sharded eval's merge gives what stock ``eval_policy_all`` gives for all the tasks in one process.

Stock ``eval_policy_all`` runs here on placeholder envs with ``run_one`` replaced by canned per-task
metrics, once for all tasks and once per shard, so the comparison is against LeRobot's own aggregation.
"""

import json

import pytest

from lerobot_play.pipeline.eval_merge import merge_eval_infos
from lerobot_play.pipeline.eval_shards import Shard, split_tasks

SUCCESSES = {
    "open_drawer": [True, True, False],
    "knock": [False, True],
    "push_red": [False, False, False, False],
    "sweep": [True],
    "push_blue": [True, False, True, True, False],
}
"""Per-task episode outcomes; the counts differ, so a merge that averaged the tasks' rates would differ."""


class _Env:
    def close(self) -> None:
        pass


class _Policy:
    training = False

    def eval(self) -> None:
        pass

    def train(self, mode: bool) -> None:
        pass


def _metrics(successes: list[bool]) -> dict:
    rewards = [float(s) * 0.5 for s in successes]
    episodes = [
        {"episode_ix": i, "sum_reward": r, "max_reward": r, "success": s, "seed": 1000 + i}
        for i, (r, s) in enumerate(zip(rewards, successes, strict=True))
    ]
    return {
        "sum_rewards": rewards,
        "max_rewards": rewards,
        "successes": successes,
        "video_paths": [f"videos/{len(successes)}.mp4"],
        "predicted_video_paths": [],
        "per_episode": episodes,
    }


def _stock_eval_info(names: list[str], monkeypatch) -> dict:
    """What stock ``eval_policy_all`` returns for ``names``, as read back from ``eval_info.json``."""
    from lerobot.scripts import lerobot_eval

    def run_one(task_group, task_id, env, **kwargs):
        return task_group, task_id, _metrics(SUCCESSES[task_group])

    monkeypatch.setattr(lerobot_eval, "run_one", run_one)
    envs = {name: {0: _Env()} for name in names}
    info = lerobot_eval.eval_policy_all(envs, _Policy(), None, None, None, None, n_episodes=1)
    return json.loads(json.dumps(info))


@pytest.mark.parametrize("shards", [1, 2, 3, 5])
def test_merged_shards_equal_one_process(shards, monkeypatch):
    names = list(SUCCESSES)
    whole = _stock_eval_info(names, monkeypatch)
    parts = [_stock_eval_info(group, monkeypatch) for group in split_tasks(names, shards)]
    merged = json.loads(json.dumps(merge_eval_infos(parts[::-1], names, wall_s=12.0)))
    assert merged["per_task"] == whole["per_task"]
    assert merged["per_group"] == whole["per_group"] and list(merged["per_group"]) == names
    timings = {"eval_s": 12.0, "eval_ep_s": 12.0 / 15}
    assert merged["overall"] == {**whole["overall"], **timings}
    assert list(merged["overall"]) == list(whole["overall"])  # the stock key order
    assert merged["overall"]["n_success"] == 7 and merged["overall"]["pc_success"] == pytest.approx(700 / 15)


def test_merge_refuses_missing_or_doubled_tasks(monkeypatch):
    names = ["open_drawer", "knock"]
    part = _stock_eval_info(["open_drawer"], monkeypatch)
    with pytest.raises(ValueError, match="expected each of"):
        merge_eval_infos([part], names, wall_s=1.0)
    with pytest.raises(ValueError, match="expected each of"):
        merge_eval_infos([part, part, _stock_eval_info(["knock"], monkeypatch)], names, wall_s=1.0)


def test_split_tasks_is_balanced_by_count():
    names = [f"t{i}" for i in range(18)]
    assert [len(g) for g in split_tasks(names, 4)] == [5, 5, 4, 4]
    assert sorted(sum(split_tasks(names, 4), [])) == sorted(names)
    assert split_tasks(names[:3], 8) == [["t0"], ["t1"], ["t2"]]  # at most one shard per task
    assert split_tasks(names[:3], 1) == [names[:3]]


def test_shard_command_replaces_tasks_and_output_dir(tmp_path):
    shard = Shard(1, ["knock", "sweep"], tmp_path / "shards" / "1")
    flags = ["--env.type=playroom", "--env.task=all", "--output_dir=x", "--seed=7", "--render_episodes=2"]
    cmd = shard.command(flags)
    assert cmd[1:3] == ["-m", "lerobot_play.pipeline.eval_cli"]
    assert cmd[3:] == [
        "--env.type=playroom",
        "--seed=7",
        "--render_episodes=2",
        "--env.task=knock,sweep",
        f"--output_dir={tmp_path / 'shards' / '1'}",
    ]
