"""The Playroom as a LeRobot simulator integration (``lerobot.sim.integrations.playroom``).

LeRobot 0.7 builds every env from its config's ``sim_settings()``: ``{"type": <integration>, "task": ...,
"kwargs": ...}``, where the integration is a module of ``lerobot.sim.integrations`` that defines
``env_fns(task, n_envs, **kwargs) -> {suite: {task_id: [factory, ...]}}``, ``canonical_observation`` and,
optionally, ``sim_settings(suite, **kwargs)``. Importing :mod:`lerobot_play` installs this module under that
name (:func:`install`), so ``make_env``, ``lerobot-eval``, ``lerobot-train``'s eval and ``lerobot-env-server``
(started through ``lerobot-play env-server``) find it like a built-in one.

Each Playroom task is a suite of its own with one task id (0), so ``--env.task=open_drawer,knock`` maps to
LeRobot's comma-separated suites and ``eval_info.json`` reports one ``per_group`` entry per task. A factory
builds one env in the calling process (or a forkserver worker) from plain, picklable options: the suite is
named by version or path and loaded there (once per process).

State observations (no camera) also carry ``observation.images.overview``, a top-down map drawn from the
state (:mod:`.overview`) by the env: LeRobot takes ``lerobot-eval``'s video frames from the first RGB
observation. ``--env.overview=false`` leaves it out (an eval that renders no video).
Observations with the environment state also carry ``observation.block_rotation``, computed from it as the
play datasets store it (``state.block_rotation_feature``), so a stock policy trained on play data (which
takes every ``observation.*`` feature of the dataset as an input) finds each of its inputs in the sim.
Importing this module does not import mujoco.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np
from lerobot.sim.integrations import utils as lerobot_sim_utils
from lerobot.utils.constants import ACTION, OBS_ENV_STATE, OBS_IMAGES, OBS_STATE

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.state import block_rotation_feature

__all__ = ["canonical_observation", "env_fns", "install", "sim_settings"]

SIM_TYPE = "playroom"
MODULE_NAME = f"lerobot.sim.integrations.{SIM_TYPE}"
CONTROL_MODE = "delta"
ROBOT_TYPE = "playroom"
OVERVIEW_KEY = f"{OBS_IMAGES}.overview"
"""The top-down map (:mod:`.overview`) that state observations carry for ``lerobot-eval``'s videos."""
SEMANTICS = "playroom-delta-ee-v1"
"""Observation/action conventions: the paper's 19-D state, 8-D end-effector delta actions."""


def install() -> None:
    """Make this module importable as ``lerobot.sim.integrations.playroom`` (idempotent)."""
    import lerobot.sim.integrations as integrations

    module = sys.modules[__name__]
    sys.modules.setdefault(MODULE_NAME, module)
    if not hasattr(integrations, SIM_TYPE):
        setattr(integrations, SIM_TYPE, module)


def env_fns(
    task: str,
    n_envs: int,
    env_kwargs: dict[str, Any] | None = None,
    eval_suite: str = "neutral",
    eval_suite_path: str | None = None,
    chain_version: str = "v1",
    steps_per_subtask: int = 240,
) -> dict[str, dict[int, list[Callable[[], Any]]]]:
    """``n_envs`` factories per selected task, as ``{task_name: {0: [factory, ...]}}``.

    Args:
        task: ``all``, ``chains``, one task name or a comma list (see ``config.parse_tasks``).
        n_envs: envs per task.
        env_kwargs: ``PlayroomEnv`` keyword arguments shared by every task (obs type, cameras, ...).
        eval_suite: ``neutral`` | ``play`` | ``none`` (``--env.suite``): the protocol whose held-out
            instances single tasks start from (``none``: the tasks' start distributions). (LeRobot passes
            the suite, here a task name, as ``sim_settings``' first argument: hence not ``suite``.)
        eval_suite_path: a suite file to use instead (``--env.suite_path``).
        chain_version: the shipped chains' version, for ``chain_N`` tasks.
        steps_per_subtask: the step budget of each subtask of a chain.
    """
    from lerobot_play.envs.playroom.config import CHAIN_TASK_NAMES, parse_tasks

    kwargs = dict(env_kwargs or {})
    out: dict[str, dict[int, list[Callable[[], Any]]]] = {}
    for name in parse_tasks(task):
        if name in CHAIN_TASK_NAMES:
            fn = partial(
                _make_chain_env,
                length=int(name.split("_")[1]),
                version=chain_version,
                steps_per_subtask=steps_per_subtask,
                **{k: v for k, v in kwargs.items() if k not in ("max_episode_steps", "include_goal")},
            )
        else:
            fn = partial(_make_task_env, task=name, suite=eval_suite, suite_path=eval_suite_path, **kwargs)
        out[name] = {0: [fn] * n_envs}
    return out


def canonical_observation(obs: dict[str, Any]) -> dict[str, np.ndarray]:
    """LeRobot's keys for a Playroom observation; one with the environment state gets the block rotation, the
    env's ``overview`` map (``PlayroomEnv(overview=True)``) becomes ``observation.images.overview``."""
    overview = obs.get(F.ENV_KEY_OVERVIEW)
    if overview is not None:
        obs = {k: v for k, v in obs.items() if k != F.ENV_KEY_OVERVIEW}
    out = lerobot_sim_utils.canonical_observation(obs)
    if OBS_ENV_STATE in out:
        out[F.OBS_BLOCK_ROTATION] = block_rotation_feature(out[OBS_ENV_STATE])
    if overview is not None:
        out[OVERVIEW_KEY] = overview
    return out


def sim_settings(suite: str, env_kwargs: dict[str, Any] | None = None, **_: Any) -> dict[str, Any]:
    """One task's settings and declared shapes, so LeRobot describes the env without building it."""
    kwargs = dict(env_kwargs or {})
    obs_type = kwargs.get("obs_type", "state")
    features: dict[str, tuple[int, ...]] = {ACTION: (F.ACTION_DIM,), OBS_STATE: (F.STATE_DIM,)}
    if obs_type != "pixels_agent_pos":
        features[OBS_ENV_STATE] = (F.ENV_DIM,)
        features[F.OBS_BLOCK_ROTATION] = (F.BLOCK_ROTATION_DIM,)
    if kwargs.get("include_goal") or suite.startswith("chain_"):
        features[F.OBS_GOAL] = (F.FULL_STATE_DIM,)
    if obs_type.startswith("pixels"):
        height, width = kwargs.get("image_size", (128, 128))
        for cam in kwargs.get("cameras", ("side",)):
            features[f"{OBS_IMAGES}.{cam}"] = (int(height), int(width), 3)
    if kwargs.get("overview"):
        from lerobot_play.envs.playroom import overview

        features[OVERVIEW_KEY] = (overview.HEIGHT, overview.WIDTH, 3)
    return {
        "fps": F.FPS,  # an int: it becomes the videos' frame rate, which PyAV wants exact
        "control_mode": CONTROL_MODE,
        "semantics": SEMANTICS,
        "state_names": list(F.STATE_NAMES),
        "action_names": list(F.ACTION_NAMES),
        "robot_type": ROBOT_TYPE,
        "features": features,
    }


def _make_task_env(task: str, suite: str, suite_path: str | None, **kwargs: Any):
    from lerobot_play.envs.playroom.env import PlayroomEnv

    instances = _suite_instances(task, suite, suite_path, bool(kwargs.get("include_goal")))
    return PlayroomEnv(task=task, instances=instances, **_as_tuples(kwargs))


def _make_chain_env(length: int, version: str, **kwargs: Any):
    from lerobot_play.envs.playroom.chains import PlayroomChainEnv, load_chains

    return PlayroomChainEnv(chains=load_chains(length, version), **_as_tuples(kwargs))


def _suite_instances(task: str, suite: str, path: str | None, include_goal: bool) -> list | None:
    """The task's held-out instances (None: sample the task's start distribution)."""
    from lerobot_play.envs.playroom.config import load_suite_instances

    instances = (load_suite_instances(suite, path) or {}).get(task) or None
    if instances is None and include_goal:
        raise ValueError(f"env.suite: the suite has no instances for task {task!r}")
    return instances


def _as_tuples(kwargs: dict[str, Any]) -> dict[str, Any]:
    """YAML and the env server's wire format turn tuples into lists; the env takes tuples."""
    return {k: tuple(v) if isinstance(v, list) else v for k, v in kwargs.items()}
