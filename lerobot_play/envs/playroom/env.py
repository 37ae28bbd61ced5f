"""PlayroomEnv: the gymnasium env of the Playroom (MuJoCo), LeRobot conventions.

Observation (dict, float32): ``agent_pos`` (8: EE position, EE angles relative to the home "gripper down"
frame as R = Rz(yaw) Rx(roll) Ry(pitch) (``state.ee_euler_to_matrix``), two finger openings),
``environment_state`` (11: block position, block extrinsic-xyz Euler angles,
door, drawer, red/green/blue button displacements), ``goal`` (19, only when the env has task instances or
``include_goal=True``), and ``pixels`` ({camera: HxWx3 uint8}, only for the ``pixels_*`` obs types).
Action: 8-D deltas (see :mod:`lerobot_play.datasets.features`); finite out-of-bound values are clipped,
NaN/inf and wrong shapes raise ``ValueError``. 30 control steps per second.

Tasks (``task=`` one of ``tasks.TASK_NAMES``; ``None`` = free play); success (``info["is_success"]``) is the
task predicate between the start snapshot and now; see docs/playroom.md for the table:

=================== ==============================================================================
grasp_lift          block starts in the open drawer; success when it is taken out (centre above desk)
grasp_upright       block starts standing; grasp it and lift it 5 cm
grasp_flat          block starts flat; grasp it and lift it 5 cm
open_drawer         drawer starts closed; open it by > 10 cm
close_drawer        drawer starts open; close it to < 2 cm
open_sliding        door starts left; slide it right past 22 cm
close_sliding       door starts right; slide it left under 3 cm
knock               block starts standing; knock it over (> 60 deg tilt), not holding it
sweep               block starts near the right edge, drawer open; push it into the drawer
push_red/green/blue press the button past its press depth (toggles its light)
put_into_shelf      block starts on the desk; put it into the shelf cubby
pull_out_of_shelf   block starts in the shelf; take it out
rotate_left/right   flat block; turn it 60-150 deg counter-/clockwise on the desk, let go
sweep_left/right    flat block; push/roll it 10 cm sideways on the desk, not carrying it
=================== ==============================================================================
"""

from __future__ import annotations

import logging

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from lerobot_play.datasets import features as F
from lerobot_play.envs.playroom import layout, scenes
from lerobot_play.envs.playroom import overview as overview_map
from lerobot_play.envs.playroom.controller import DeltaEEController
from lerobot_play.envs.playroom.instances import TaskInstance
from lerobot_play.envs.playroom.physics import CAMERAS, PhysicsUnstableError, PlayroomPhysics
from lerobot_play.envs.playroom.state import SceneState
from lerobot_play.envs.playroom.tasks import PREDICATE_VERSION, TASK_NAMES, Task, get_task

logger = logging.getLogger(__name__)

OBS_TYPES = ("state", "pixels_agent_pos", "pixels_state")
"""``state``: agent_pos + environment_state; ``pixels_agent_pos``: pixels + agent_pos;
``pixels_state``: pixels + agent_pos + environment_state."""
RESET_MODES = ("start", "neutral")
"""``start``: the arm as sampled/saved; ``neutral``: the arm at the exact home pose (MCIL protocol)."""
MAX_START_TRIES = 20
"""Start samples tried until the task predicate is false at the start."""
EE_PERTURB_MAX_STEPS = 60
"""Control steps the arm gets to reach a perturbed end-effector target at reset (a 0.4 m move takes ~25)."""
EE_PERTURB_SETTLE_STEPS = 8
"""Control steps with a still target after the perturbation move, so the arm comes to rest."""
EE_PERTURB_TRIES = 10
"""Offsets drawn until one leaves the scene (block, fixtures, buttons, lights) untouched."""
EE_PERTURB_DIRECTION_TRIES = 20
"""Directions drawn per offset until the target lies in the workspace (the last one is clipped)."""
EE_PERTURB_MIN_Z = F.DESK_HEIGHT + 0.04
"""Lowest perturbed end-effector target (m): fingertips (1.5 cm below the EE point) clear of the desk."""
EE_PERTURB_SCENE_TOL = 0.002
"""Largest change of any environment-state entry (m or rad) a perturbation move may cause."""
FREE_PLAY_DESCRIPTION = "free play"
_RESET_OPTIONS = ("instance", "arm")
_ACTION_SHAPE = (F.ACTION_DIM,)
_FLOAT32 = np.dtype(np.float32)
_KEY_STATE, _KEY_ENV_STATE = F.ENV_KEY_STATE, F.ENV_KEY_ENV_STATE
_ENV_DOOR, _ENV_DRAWER = F.ENV_NAMES.index("door"), F.ENV_NAMES.index("drawer")


class PlayroomEnv(gym.Env):
    """The Playroom: a Panda-like arm, a block, buttons + lights, a drawer, a sliding door and a shelf.

    Args:
        task: a task name (``tasks.TASK_NAMES``) or None for free play.
        obs_type: one of :data:`OBS_TYPES`.
        render_mode: only ``"rgb_array"``.
        max_episode_steps: episode length (control steps at 30 Hz) before truncation.
        instances: task instances to start from at each reset instead of the task's start distribution
            (``reset(seed=s)`` takes instance ``s mod N``, an unseeded reset draws one); enables ``goal``.
        reset_mode: :data:`RESET_MODES`; can be overridden per reset with ``options={"arm": ...}``.
        include_goal: add the 19-D ``goal`` observation (default: True iff ``instances`` are given).
        cameras: cameras rendered into ``pixels`` (``physics.CAMERAS``).
        image_size: (height, width) of the ``pixels`` images.
        render_size: (height, width) of :meth:`render` frames (camera "side").
        terminate_on_success: end the episode at the first successful step.
        raise_on_unstable: raise :class:`PhysicsUnstableError` instead of terminating with
            ``info["physics_unstable"] = True``.
        ee_perturbation_m: robustness protocol: after each reset, drive the end-effector by a random
            offset of norm uniform in [0, ee_perturbation_m] (m) through the controller and let it settle
            (``info["ee_offset"]``); 0 = no perturbation. The goal is unchanged.
        overview: add ``overview``, the top-down map of the state and goal (:mod:`.overview`, a
            (96, 128, 3) uint8 image), to every observation: the frames of ``lerobot-eval``'s videos of a
            state-only env. It costs about 0.1 ms a step and changes nothing else.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": F.FPS}

    def __init__(
        self,
        task: str | None = None,
        obs_type: str = "state",
        render_mode: str | None = "rgb_array",
        max_episode_steps: int = 240,
        instances: list[TaskInstance] | tuple[TaskInstance, ...] | None = None,
        reset_mode: str = "start",
        include_goal: bool | None = None,
        cameras: tuple[str, ...] = ("side",),
        image_size: tuple[int, int] = (128, 128),
        render_size: tuple[int, int] = (240, 320),
        terminate_on_success: bool = True,
        raise_on_unstable: bool = False,
        ee_perturbation_m: float = 0.0,
        overview: bool = False,
    ):
        self._task: Task | None = get_task(task) if task is not None else None
        _check_choice("obs_type", obs_type, OBS_TYPES)
        _check_choice("reset_mode", reset_mode, RESET_MODES)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: expected 'rgb_array' or None, got {render_mode!r}")
        if not isinstance(max_episode_steps, int) or max_episode_steps < 1:
            raise ValueError(f"max_episode_steps: expected a positive int, got {max_episode_steps!r}")
        for cam in cameras:
            _check_choice("cameras", cam, CAMERAS)
        for name, size in (("image_size", image_size), ("render_size", render_size)):
            if len(size) != 2 or not all(isinstance(v, int) and 1 <= v <= 480 for v in size) or size[1] > 640:
                raise ValueError(f"{name}: expected (height<=480, width<=640) positive ints, got {size!r}")
        if overview and obs_type == "pixels_agent_pos":
            raise ValueError(
                "overview: the map is drawn from the environment state, which obs_type "
                "'pixels_agent_pos' does not observe; use overview=False or another obs_type"
            )
        if not (isinstance(ee_perturbation_m, int | float) and 0.0 <= ee_perturbation_m <= 1.0):
            raise ValueError(f"ee_perturbation_m: expected a float in [0, 1] (m), got {ee_perturbation_m!r}")
        self.ee_perturbation_m = float(ee_perturbation_m)
        self.ee_offset = np.zeros(3)
        self.task = task
        self.task_description = self._task.description if self._task else FREE_PLAY_DESCRIPTION
        self.obs_type = obs_type
        self.render_mode = render_mode
        self._max_episode_steps = max_episode_steps
        self.reset_mode = reset_mode
        self.include_goal = bool(instances) if include_goal is None else include_goal
        self.cameras = tuple(cameras)
        self.image_size = (image_size[0], image_size[1])  # checked above: two ints
        self.render_size = (render_size[0], render_size[1])
        self.terminate_on_success = terminate_on_success
        self.raise_on_unstable = raise_on_unstable
        self.overview = bool(overview)

        self.physics = PlayroomPhysics()
        self.controller = DeltaEEController(self.physics)
        self._instances = tuple(instances or ())
        for inst in self._instances:
            self._check_instance(inst)
        self.action_space = spaces.Box(F.ACTION_LOW, F.ACTION_HIGH, dtype=np.float32)
        self.observation_space = self._make_observation_space()
        self._vec = np.zeros(F.FULL_STATE_DIM)
        self._vec_views = SceneState._vector_views(self._vec)
        self._start: SceneState | None = None
        self._episode_task: Task | None = self._task
        self.goal: np.ndarray | None = None
        self.instance: TaskInstance | None = None
        self._elapsed = 0
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}

    # ------------------------------------------------------------------ spaces
    def _make_observation_space(self) -> spaces.Dict:
        obs: dict[str, spaces.Space] = {
            F.ENV_KEY_STATE: spaces.Box(F.STATE_LOW, F.STATE_HIGH, dtype=np.float32)
        }
        if self.obs_type != "pixels_agent_pos":
            obs[F.ENV_KEY_ENV_STATE] = spaces.Box(F.ENV_LOW, F.ENV_HIGH, dtype=np.float32)
        if self.include_goal:
            low = np.concatenate([F.STATE_LOW, F.ENV_LOW])
            high = np.concatenate([F.STATE_HIGH, F.ENV_HIGH])
            obs[F.ENV_KEY_GOAL] = spaces.Box(low, high, dtype=np.float32)
        if self.obs_type.startswith("pixels"):
            h, w = self.image_size
            obs[F.ENV_KEY_PIXELS] = spaces.Dict(
                {cam: spaces.Box(0, 255, (h, w, 3), dtype=np.uint8) for cam in self.cameras}
            )
        if self.overview:
            obs[F.ENV_KEY_OVERVIEW] = spaces.Box(
                0, 255, (overview_map.HEIGHT, overview_map.WIDTH, 3), dtype=np.uint8
            )
        return spaces.Dict(obs)

    # ------------------------------------------------------------------ reset / step
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode: a saved instance, a task start sample, or a free-play scene.

        Options:
            instance: a :class:`TaskInstance` to restore exactly (its goal becomes ``goal``).
            arm: ``"start"`` or ``"neutral"`` (overrides ``reset_mode`` for this reset).
        """
        super().reset(seed=seed)
        options = dict(options or {})
        # keys of the host framework (e.g. LeRobot's "lerobot_new_rollout" marker) are ignored
        unknown = sorted(k for k in options if k not in _RESET_OPTIONS and not str(k).startswith("lerobot_"))
        if unknown:
            raise ValueError(f"options: unknown keys {unknown}; expected a subset of {list(_RESET_OPTIONS)}")
        arm = options.get("arm", self.reset_mode)
        _check_choice("options['arm']", arm, RESET_MODES)
        instance = options.get("instance")
        if instance is None and self._instances:
            # a seeded reset picks instance `seed mod N` (consecutive eval seeds cover the suite exactly once
            # per N episodes); an unseeded one draws with np_random
            n = len(self._instances)
            index = seed % n if seed is not None else int(self.np_random.integers(n))
            instance = self._instances[index]
        self.instance = instance
        if instance is not None:
            self._check_instance(instance)
            self.physics.set_state(instance.physics_state)
            self._episode_task = get_task(instance.task)
            self.goal = instance.goal.copy()
        else:
            if self.include_goal:
                raise ValueError(
                    "options['instance']: include_goal=True needs a TaskInstance (its goal); "
                    "pass one or construct the env with instances=..."
                )
            self._episode_task = self._task
            self._sample_start()
            self.goal = None
        if arm == "neutral":
            scenes.arm_neutral(self.physics)
            scenes.finish(self.physics)
        self.ee_offset = np.zeros(3)
        if self.ee_perturbation_m > 0:
            self._perturb_end_effector()
        self.controller.reset()
        self._start = self.physics.snapshot()
        self._elapsed = 0
        return self._observe(), self._info(success=False, reason="")

    def _sample_start(self) -> None:
        task = self._task
        for _ in range(MAX_START_TRIES):
            if task is None:
                scenes.sample_play_scene(self.np_random, self.physics)
            else:
                task.sample_start(self.np_random, self.physics)
            scenes.finish(self.physics)
            if self.physics.instability():
                continue
            start = SceneState.from_vector(self.physics.observation_vector())
            if task is None or not task.predicate(start, start):
                return
        raise RuntimeError(f"task {self.task!r}: no valid start state in {MAX_START_TRIES} samples")

    def _perturb_end_effector(self) -> None:
        """Drive the hand by a random offset (norm ~ U[0, ee_perturbation_m], direction uniform among those
        that keep the target in the workspace and above the desk, else clipped) with the controller, then
        let it settle.

        A draw whose move changes the environment state (it bumped the block or a fixture) is undone and
        redrawn, up to :data:`EE_PERTURB_TRIES` times; then the hand stays where the reset put it.
        """
        saved, scene0 = self.physics.get_state(), self._scene_signature()
        low = np.maximum(layout.WORKSPACE_LOW, [-np.inf, -np.inf, EE_PERTURB_MIN_Z])
        for _ in range(EE_PERTURB_TRIES):
            radius = self.np_random.uniform(0.0, self.ee_perturbation_m)
            ee0 = self.physics.ee_pos().copy()
            for _ in range(EE_PERTURB_DIRECTION_TRIES):  # rejection sampling of the direction
                direction = self.np_random.normal(size=3)
                target = ee0 + radius * direction / np.linalg.norm(direction)
                if (target >= low).all() and (target <= layout.WORKSPACE_HIGH).all():
                    break
            target = np.clip(target, low, layout.WORKSPACE_HIGH)
            self.controller.reset()
            action = np.zeros(F.ACTION_DIM)
            for step in range(EE_PERTURB_MAX_STEPS + EE_PERTURB_SETTLE_STEPS):
                lead = target - self.controller.target_pos if step < EE_PERTURB_MAX_STEPS else 0.0
                action[:3] = np.clip(lead, F.ACTION_LOW[:3], F.ACTION_HIGH[:3])
                self.controller.apply(action)
                self.physics.step()
            moved = np.abs(self._scene_signature() - scene0).max() > EE_PERTURB_SCENE_TOL
            if not (moved or self.physics.instability()):
                self.ee_offset = self.physics.ee_pos() - ee0
                return
            self.physics.set_state(saved)
        logger.warning("ee_perturbation_m: no offset in %d draws left the scene untouched", EE_PERTURB_TRIES)

    def _scene_signature(self) -> np.ndarray:
        """Block position and quaternion (sign-fixed), door, drawer, buttons, lights: what a perturbation
        move must not change (quaternions, not Euler angles, which jump near an upright block's gimbal lock)."""
        pos, quat = self.physics.block_pose()
        quat = quat if quat[0] >= 0 else -quat
        fixtures = self.physics.observation_vector()[F.STATE_DIM + 6 :]
        return np.concatenate([pos, quat, fixtures, self.physics.lights_array()])

    def _begin_subtask(self, task: str, goal: np.ndarray) -> np.ndarray:
        """Switch the episode to ``task`` with ``goal``, re-snapshotting its start now (chain mode); returns
        the new ``self.goal``."""
        self._episode_task = get_task(task)
        self.goal = np.asarray(goal, dtype=np.float64).copy()
        self._start = self.physics.snapshot()
        return self.goal

    def step(self, action):
        if type(action) is np.ndarray and action.shape == _ACTION_SHAPE and action.dtype.char in "fd":
            a = action  # float32/float64 as given: the controller reads them as the same Python floats
        else:
            a = np.asarray(action, dtype=np.float64)
            if a.shape != _ACTION_SHAPE:
                raise ValueError(f"action: expected shape ({F.ACTION_DIM},), got {a.shape}")
        self.controller.apply(a)  # raises ValueError on NaN/inf
        agent, env, reason = self.physics.step_and_observe()
        self._elapsed += 1
        obs = self._observation(agent, env)
        task = self._episode_task
        success = False
        if task is not None and not reason:
            if self._start is None:  # reset() snapshots it
                raise RuntimeError("PlayroomEnv.step: call reset() first")
            now = SceneState._of_views(self._vec_views, env[_ENV_DOOR], env[_ENV_DRAWER])  # _vec: this step
            success = task.predicate(self._start, now)
        if reason:
            if self.raise_on_unstable:
                raise PhysicsUnstableError(reason)
            logger.warning("Playroom physics unstable, ending the episode: %s", reason)
        terminated = bool(reason) or (success and self.terminate_on_success)
        truncated = self._elapsed >= self._max_episode_steps
        return obs, float(success), terminated, truncated, self._info(success, reason)

    def _observe(self) -> dict:
        return self._observation(*self.physics.observation_lists())

    def _observation(self, agent: list[float], env: list[float]) -> dict:
        """The observation dict of the 19-D state read as ``agent`` (8) and ``env`` (11) floats."""
        if self._episode_task is not None:
            self._vec[:] = agent + env  # float64, read by the task predicate in step()
        obs: dict[str, np.ndarray | dict[str, np.ndarray]] = {
            _KEY_STATE: np.array(agent, _FLOAT32)  # the same rounding as astype
        }
        obs_type = self.obs_type
        if obs_type != "pixels_agent_pos":
            obs[_KEY_ENV_STATE] = np.array(env, _FLOAT32)
        if self.include_goal:
            if self.goal is None:
                raise RuntimeError(
                    "PlayroomEnv: include_goal=True but no goal yet; reset(...) with a TaskInstance"
                )
            obs[F.ENV_KEY_GOAL] = self.goal.astype(np.float32)
        if obs_type.startswith("pixels"):
            obs[F.ENV_KEY_PIXELS] = {cam: self._render(cam, self.image_size) for cam in self.cameras}
        if self.overview:
            self._draw_overview(obs)
        return obs

    def _draw_overview(self, obs: dict) -> None:
        """Set ``obs["overview"]``: the map of the observation's state and goal (as LeRobot receives them)."""
        state = np.concatenate([obs[_KEY_STATE], obs[_KEY_ENV_STATE]])
        obs[F.ENV_KEY_OVERVIEW] = overview_map.draw(state, obs.get(F.ENV_KEY_GOAL))

    def _info(self, success: bool, reason: str) -> dict:
        return {
            "is_success": bool(success),
            "physics_unstable": bool(reason),
            "unstable_reason": reason,
            "lights": self.physics.lights_array(),
            "ee_offset": self.ee_offset.copy(),
        }

    # ------------------------------------------------------------------ helpers
    def _check_instance(self, inst: TaskInstance) -> None:
        if not isinstance(inst, TaskInstance):
            raise ValueError(f"instance: expected a TaskInstance, got {type(inst).__name__}")
        get_task(inst.task)
        if self._task is not None and inst.task != self._task.name:
            raise ValueError(
                f"instance.task: expected {self._task.name!r} (the env's task), got {inst.task!r}"
            )
        size = PlayroomPhysics.state_size(self.physics.model)
        if inst.physics_state.shape != (size,):
            raise ValueError(
                f"instance.physics_state: expected shape ({size},), got {inst.physics_state.shape}"
            )
        if inst.predicate_version != PREDICATE_VERSION:
            logger.warning(
                "instance.predicate_version %r differs from the current %r",
                inst.predicate_version,
                PREDICATE_VERSION,
            )

    @property
    def start_state(self) -> SceneState | None:
        """Snapshot taken at the last reset (what the predicate compares against)."""
        return self._start

    def snapshot(self) -> SceneState:
        """Snapshot of now (with the light states)."""
        return self.physics.snapshot()

    def make_instance(self, goal: np.ndarray | None = None, meta: dict | None = None) -> TaskInstance:
        """A :class:`TaskInstance` of the *current* physics state for this episode's task.

        Call it right after :meth:`reset` to save a start state; ``goal`` defaults to the current 19-D state.
        """
        if self._episode_task is None:
            raise ValueError("task: make_instance needs a task, the env is in free play (task=None)")
        return TaskInstance(
            task=self._episode_task.name,
            physics_state=self.physics.get_state(),
            goal=self.physics.observation_vector() if goal is None else np.asarray(goal, dtype=np.float64),
            predicate_version=PREDICATE_VERSION,
            meta=dict(meta or {}),
        )

    def _render(self, camera: str, size: tuple[int, int]) -> np.ndarray:
        renderer = self._renderers.get(size)
        if renderer is None:
            renderer = mujoco.Renderer(self.physics.model, height=size[0], width=size[1])
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
            self._renderers[size] = renderer
        renderer.update_scene(self.physics.data, camera=camera)
        return renderer.render()

    def render(self) -> np.ndarray:
        """An HxWx3 uint8 frame of the "side" camera (``render_size``)."""
        return self._render("side", self.render_size)

    def close(self) -> None:
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()


def _check_choice(field: str, value, choices) -> None:
    if value not in choices:
        raise ValueError(f"{field}: expected one of {list(choices)}, got {value!r}")


__all__ = ["PlayroomEnv", "OBS_TYPES", "RESET_MODES", "TASK_NAMES", "PhysicsUnstableError"]
