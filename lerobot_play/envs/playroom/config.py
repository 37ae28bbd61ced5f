"""LeRobot env config ``playroom``: ``--env.type=playroom --env.task=all|chains|<name>|<a,b,...>``.

``sim_settings()`` names the Playroom integration (:mod:`.integration`); LeRobot's ``make_env`` then
returns ``{task_name: {0: VectorEnv}}``, one suite per selected task (``task`` is normalised to the comma
list of selected names, which is how ``make_env`` reads suites). Held-out task instances come from
the shipped neutral-start or play-start suite (``--env.suite=neutral|play``) or a suite file
(``--env.suite_path``). Importing this module does not import
mujoco.
"""

from __future__ import annotations

import importlib
import importlib.util
import logging
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from lerobot.configs import FeatureType, PolicyFeature
from lerobot.envs.configs import EnvConfig

from lerobot_play.config_checks import config_check
from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom.integration import SIM_TYPE

logger = logging.getLogger(__name__)

ENV_TYPE = "playroom"
GYM_ID = "lerobot_play/Playroom-v0"
SUITE_MODULE = "lerobot_play.envs.playroom.suite"
SUITE_CHOICES = ("neutral", "play", "none")
DEFAULT_SUITE = "neutral"
"""``--env.suite`` when the flag is not given."""
OBS_TYPES = ("state", "pixels_agent_pos", "pixels_state")  # mirrors env.OBS_TYPES (no mujoco import here)
RESET_MODES = ("start", "neutral")
# The 18 task names in TASKS order (mirrors tasks.TASK_NAMES; a test keeps them equal).
TASK_NAMES: tuple[str, ...] = (
    "grasp_lift",
    "grasp_upright",
    "grasp_flat",
    "open_drawer",
    "close_drawer",
    "open_sliding",
    "close_sliding",
    "knock",
    "sweep",
    "push_red",
    "push_green",
    "push_blue",
    "put_into_shelf",
    "pull_out_of_shelf",
    "rotate_left",
    "rotate_right",
    "sweep_left",
    "sweep_right",
)
CHAIN_LENGTHS = (2, 3, 4, 5)  # mirrors chains.CHAIN_LENGTHS (a test keeps them equal)
CHAIN_TASK_NAMES: tuple[str, ...] = tuple(f"chain_{n}" for n in CHAIN_LENGTHS)
"""Multi-step chain tasks (docs/chains_robustness.md); ``--env.task=chains`` selects all of them."""
ALL_TASK_NAMES: tuple[str, ...] = TASK_NAMES + CHAIN_TASK_NAMES
"""Every env task; a task's ``task_id`` in lerobot-eval's output is its index here (chain_2 = 18)."""


def parse_tasks(task: str | None) -> list[str]:
    """``"all"`` (the 18 tasks), ``"chains"``, one name or a comma list -> names in ALL_TASK_NAMES order.

    Raises:
        ValueError: naming the unknown task(s) and listing the valid names.
    """
    if task is None or task.strip() in ("", "all"):
        return list(TASK_NAMES)
    names = [t.strip() for t in task.split(",") if t.strip()]
    if "chains" in names:
        names = [n for n in names if n != "chains"] + list(CHAIN_TASK_NAMES)
    unknown = [n for n in names if n not in ALL_TASK_NAMES]
    if unknown:
        raise ValueError(
            f"env.task: unknown task(s) {unknown}; expected 'all', 'chains' or names from {list(ALL_TASK_NAMES)}"
        )
    return [n for n in ALL_TASK_NAMES if n in names]


SUITE_VERSIONS = {"neutral": "v1", "play": "play_v1"}
"""The shipped suite version of each evaluation protocol (``suite/suite_<version>.npz``)."""


def load_suite_instances(suite: str, path: str | None = None) -> dict[str, list] | None:
    """Instances by task of the ``neutral`` or ``play`` suite, or of the suite file ``path``; None for
    ``suite="none"`` (sample the tasks' start distributions).

    Raises:
        ValueError: naming ``env.suite`` / ``env.suite_path`` when the suite cannot be loaded.
    """
    if path:
        from lerobot_play.envs.playroom.suite import load_suite_file

        try:
            return load_suite_file(path)
        except (FileNotFoundError, ValueError) as e:
            raise ValueError(f"env.suite_path: {e}") from e
    if suite == "none":
        return None
    module = importlib.import_module(SUITE_MODULE)
    try:
        loaded = module.load_suite() if suite == "neutral" else module.load_suite(SUITE_VERSIONS[suite])
    except FileNotFoundError as e:
        raise ValueError(f"env.suite: the {suite!r} suite's files are missing: {e}") from e
    if isinstance(loaded, Mapping):
        return {name: list(insts) for name, insts in loaded.items()}
    by_task: dict[str, list] = {}
    for inst in loaded:
        by_task.setdefault(inst.task, []).append(inst)
    return by_task


@EnvConfig.register_subclass(ENV_TYPE)
@dataclass
class PlayroomEnvConfig(EnvConfig):
    """The Playroom as a LeRobot env.

    Args:
        task: ``all``, one task name, or a comma-separated list (evaluated in TASKS order).
        fps: control rate (fixed at 30 Hz).
        episode_length: max control steps per episode (MCIL: 240 = 8 s).
        obs_type: ``state`` | ``pixels_agent_pos`` | ``pixels_state``.
        render_mode: ``rgb_array`` (videos of lerobot-eval).
        reset_mode: ``start`` (arm as saved) or ``neutral`` (arm at home, MCIL protocol).
        suite: the evaluation protocol's held-out instances: ``neutral`` (MCIL's: the arm at home in a
            sampled scene, suite ``v1``), ``play`` (LfP's: starts captured in held-out play at task-attempt
            starts, suite ``play_v1``), or ``none`` (sample the tasks' start distributions, no goals).
        suite_path: a suite file (``.npz`` with its ``.json`` manifest, from ``lerobot-play make-suite``) to
            use instead of a shipped one.
        include_goal: emit the 19-D ``goal`` observation (-> ``observation.goal``); needs instances.
            None = iff suite instances were loaded.
        cameras: camera names for the pixels obs types.
        observation_height: image height for pixels obs.
        observation_width: image width for pixels obs.
        ee_perturbation_m: robustness protocol: at each reset the end-effector is driven by a random
            offset of norm uniform in [0, ee_perturbation_m] (m); 0 = off. The goal is unchanged.
        chain_version: version of the shipped chains (``suite/chains_<version>``) used by ``chain_N`` tasks.
        overview: state observations carry ``observation.images.overview``, a top-down map drawn from the
            state, from which ``lerobot-eval`` renders its videos (the ``pixels_*`` obs types have their
            cameras instead). ``false`` leaves it out for an eval that renders no video (``lerobot-play
            eval`` does so by default): about 0.1 ms less per env step, and no 96 x 128 image for LeRobot
            to convert to float every step. No policy reads it. A stock ``lerobot-eval`` renders 10 episodes
            per task unless ``--eval.recording=true``, so with ``false`` it stops at its first rendered
            step ("This environment exposes no RGB observation").
    """

    task: str | None = "all"
    fps: int = F.FPS
    episode_length: int = 240
    obs_type: str = "state"
    render_mode: str = "rgb_array"
    reset_mode: str = "start"
    suite: str = DEFAULT_SUITE
    suite_path: str | None = None
    include_goal: bool | None = None
    cameras: tuple[str, ...] = ("side",)
    observation_height: int = 128
    observation_width: int = 128
    ee_perturbation_m: float = 0.0
    chain_version: str = "v1"
    overview: bool = True
    features: dict[str, PolicyFeature] = field(default_factory=dict)
    features_map: dict[str, str] = field(default_factory=dict)

    @config_check
    def __post_init__(self) -> None:
        self.task = ",".join(parse_tasks(self.task))
        for name, value, choices in (
            ("env.obs_type", self.obs_type, OBS_TYPES),
            ("env.reset_mode", self.reset_mode, RESET_MODES),
            ("env.suite", self.suite, SUITE_CHOICES),
        ):
            if value not in choices:
                raise ValueError(f"{name}: expected one of {list(choices)}, got {value!r}")
        if self.fps != F.FPS:
            raise ValueError(f"env.fps: the Playroom runs at {F.FPS} Hz, got {self.fps}")
        if self.episode_length < 1:
            raise ValueError(f"env.episode_length: expected a positive int, got {self.episode_length}")
        if not 0.0 <= self.ee_perturbation_m <= 1.0:
            raise ValueError(
                f"env.ee_perturbation_m: expected metres in [0, 1], got {self.ee_perturbation_m}"
            )
        single = [n for n in self.task_names if n in TASK_NAMES]
        chains = len(single) < len(self.task_names)
        self._suite_instances = self._load_suite() if single else None
        if self.include_goal is None:
            self.include_goal = self._suite_instances is not None or chains
        if chains and not self.include_goal:
            raise ValueError("env.include_goal: chain tasks need the goal observation; set include_goal=true")
        if self.include_goal and single and self._suite_instances is None:
            raise ValueError(
                "env.include_goal: the goal observation needs suite instances, but none were loaded "
                f"(env.suite={self.suite!r}); set include_goal=false or provide {SUITE_MODULE}"
            )
        self.features = {F.ACTION: PolicyFeature(type=FeatureType.ACTION, shape=(F.ACTION_DIM,))}
        self.features_map = {F.ACTION: F.ACTION}
        self.features[F.ENV_KEY_STATE] = PolicyFeature(type=FeatureType.STATE, shape=(F.STATE_DIM,))
        self.features_map[F.ENV_KEY_STATE] = F.OBS_STATE
        if self.obs_type != "pixels_agent_pos":
            self.features[F.ENV_KEY_ENV_STATE] = PolicyFeature(type=FeatureType.ENV, shape=(F.ENV_DIM,))
            self.features_map[F.ENV_KEY_ENV_STATE] = F.OBS_ENV_STATE
        if self.include_goal:
            self.features[F.ENV_KEY_GOAL] = PolicyFeature(type=FeatureType.STATE, shape=(F.FULL_STATE_DIM,))
            self.features_map[F.ENV_KEY_GOAL] = F.OBS_GOAL
        if self.obs_type.startswith("pixels"):
            for cam in self.cameras:
                key = f"{F.ENV_KEY_PIXELS}/{cam}"
                shape = (self.observation_height, self.observation_width, 3)
                self.features[key] = PolicyFeature(type=FeatureType.VISUAL, shape=shape)
                self.features_map[key] = F.OBS_IMAGES_PREFIX + cam

    @staticmethod
    def suite_available() -> bool:
        """Whether the held-out suite module (owned by the evaluation side) is installed."""
        try:
            return importlib.util.find_spec(SUITE_MODULE) is not None
        except ModuleNotFoundError:
            return False

    @property
    def package_name(self) -> str:
        return "lerobot_play.envs"

    @property
    def gym_id(self) -> str:
        return GYM_ID

    @property
    def task_names(self) -> list[str]:
        """Selected task names in TASKS order."""
        return parse_tasks(self.task)

    @property
    def gym_kwargs(self) -> dict:
        return {
            "obs_type": self.obs_type,
            "render_mode": self.render_mode,
            "max_episode_steps": self.episode_length,
            "reset_mode": self.reset_mode,
            "include_goal": bool(self.include_goal),
            "cameras": tuple(self.cameras),
            "image_size": (self.observation_height, self.observation_width),
            "ee_perturbation_m": float(self.ee_perturbation_m),
            "overview": bool(self.overview) and not self.obs_type.startswith("pixels"),
        }

    def _load_suite(self) -> dict[str, list] | None:
        return load_suite_instances(self.suite, self.suite_path)

    def sim_settings(self) -> dict[str, Any]:
        """The Playroom integration (:mod:`.integration`), one suite per selected task, delta EE actions."""
        return {
            "type": SIM_TYPE,
            "task": self.task,
            "fps": self.fps,
            "control_mode": "delta",
            "kwargs": {
                "env_kwargs": self.gym_kwargs,
                "eval_suite": self.suite,
                "eval_suite_path": self.suite_path,
                "chain_version": self.chain_version,
                "steps_per_subtask": self.episode_length,
            },
        }
