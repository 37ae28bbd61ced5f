"""The Playroom MuJoCo sim wrapped as a LeRobot ``Robot`` (``--robot.type=playroom_sim``).

Stock recording flattens every scalar feature into one ``observation.state`` vector, so a
``lerobot-record`` dataset of this robot has ``observation.state`` = the full 19-D state in the order of
``features.FULL_STATE_NAMES`` (8 robot dims then the 11 environment dims) followed by the 6 dims of the
block rotation (``features.BLOCK_ROTATION_NAMES``, the play layout's ``observation.block_rotation``,
computed as the play writer does), and no ``observation.environment_state``; ``action`` is the same 8-D
delta action. ``docs/play_data.md`` gives the mapping to the play-dataset layout.

A connected sim publishes itself under ``config.sim_id`` so that the ``play_operator`` teleoperator (which
the Teleoperator API gives no observation) can read the scene it acts on.

Connected by ``lerobot-record``, it stamps the dataset's provenance and refuses to resume one of other
versions (:mod:`lerobot_play.robots.record_provenance`).
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Any

import numpy as np
from lerobot.robots.robot import Robot

from lerobot_play.datasets import features as F
from lerobot_play.datasets.stuck_scene import StuckWatch
from lerobot_play.envs.playroom.state import block_rotation_feature
from lerobot_play.robots.config_playroom_sim import PlayroomSimConfig

if TYPE_CHECKING:
    from lerobot_play.envs.playroom.env import PlayroomEnv
    from lerobot_play.robots.record_provenance import RecordProvenance

logger = logging.getLogger(__name__)

_LIVE_SIMS: dict[str, PlayroomSim] = {}
OBSERVATION_NAMES: tuple[str, ...] = F.FULL_STATE_NAMES + F.BLOCK_ROTATION_NAMES
"""The scalar observations, in the order stock recording stores them in ``observation.state``."""


def live_sim(sim_id: str) -> PlayroomSim:
    """The connected :class:`PlayroomSim` published as ``sim_id``.

    Raises:
        RuntimeError: if none is connected under that id.
    """
    sim = _LIVE_SIMS.get(sim_id)
    if sim is None:
        raise RuntimeError(
            f"no connected playroom_sim robot with sim_id={sim_id!r} (connected: {sorted(_LIVE_SIMS)}); "
            "the play_operator teleoperator only works with --robot.type=playroom_sim"
        )
    return sim


class PlayroomSim(Robot):
    """Simulated Playroom arm + scene. Observation: the 19 state scalars and the 6 of the block rotation
    (+ images); action: 8 deltas."""

    config_class = PlayroomSimConfig
    name = "playroom_sim"

    def __init__(self, config: PlayroomSimConfig):
        from lerobot_play.robots import record_provenance

        record_provenance.refuse_other_observations(OBSERVATION_NAMES)  # before lerobot-record's own check
        super().__init__(config)
        self.config = config
        self.cameras: dict = {}  # lerobot-record reads len(robot.cameras); rendered images need no camera objects
        self._env: PlayroomEnv | None = None
        self._obs: dict | None = None
        self._rng = np.random.default_rng(config.seed)
        self._steps_since_reset = 0
        self._watch: StuckWatch | None = None
        self._provenance: RecordProvenance | None = None
        self.reset_count = 0

    # ------------------------------------------------------------------ features
    @property
    def observation_features(self) -> dict[str, Any]:
        feats: dict[str, Any] = dict.fromkeys(OBSERVATION_NAMES, float)
        size = (self.config.image_size, self.config.image_size, 3)
        feats.update(dict.fromkeys(self.config.render_cameras, size))
        return feats

    @property
    def action_features(self) -> dict[str, type]:
        return dict.fromkeys(F.ACTION_NAMES, float)

    @property
    def is_connected(self) -> bool:
        return self._env is not None

    @property
    def is_calibrated(self) -> bool:
        return True

    # ------------------------------------------------------------------ lifecycle
    def connect(self, calibrate: bool = True) -> None:
        from lerobot_play.datasets.human_play import make_play_env
        from lerobot_play.robots import record_provenance

        if self.is_connected:
            raise RuntimeError(f"{self} is already connected")
        self._provenance = record_provenance.attach(self.config)  # refuses first: nothing started yet
        size = (self.config.image_size, self.config.image_size)
        self._env = make_play_env(tuple(self.config.render_cameras), size)
        self.reset_scene()
        _LIVE_SIMS[self.config.sim_id] = self

    def calibrate(self) -> None:
        """Nothing to calibrate in simulation."""

    def configure(self) -> None:
        """Nothing to configure in simulation."""

    def disconnect(self) -> None:
        if self._provenance is not None:
            self._provenance.close()
            self._provenance = None
        if self._env is not None:
            self._env.close()
            self._env = None
        if _LIVE_SIMS.get(self.config.sim_id) is self:
            del _LIVE_SIMS[self.config.sim_id]

    # ------------------------------------------------------------------ I/O
    def reset_scene(self) -> None:
        """Start a new free-play scene (seeded from ``config.seed``, in sequence)."""
        self._obs, _ = self._connected_env().reset(seed=int(self._rng.integers(2**31)))
        self._steps_since_reset = 0
        self._watch = StuckWatch(self._obs[F.ENV_KEY_ENV_STATE])
        self.reset_count += 1

    @property
    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """The latest (agent_pos (8,), environment_state (11,)) of the scene."""
        obs = self._latest_obs()
        return obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE]

    def get_observation(self) -> dict[str, Any]:
        agent_pos, env_state = self.state
        values = np.concatenate([agent_pos, env_state, block_rotation_feature(env_state)]).tolist()
        obs: dict[str, Any] = dict(zip(OBSERVATION_NAMES, values, strict=True))
        for cam in self.config.render_cameras:
            obs[cam] = self._latest_obs()[F.ENV_KEY_PIXELS][cam]
        return obs

    def send_action(self, action: dict[str, Any]) -> dict[str, Any]:
        env = self._connected_env()
        missing = [k for k in F.ACTION_NAMES if k not in action]
        if missing:
            raise ValueError(f"action is missing {missing}; expected keys {list(F.ACTION_NAMES)}")
        vec = np.array([float(action[k]) for k in F.ACTION_NAMES], dtype=np.float32)
        vec = np.clip(vec, F.ACTION_LOW, F.ACTION_HIGH)
        self._obs, _, terminated, _, _ = env.step(vec)
        self._steps_since_reset += 1
        stuck = ""
        if self.config.stuck_reset:
            if self._watch is None:  # reset_scene() sets it
                raise RuntimeError(f"{self}: no scene yet; call connect() first")
            self._watch.update(self._obs[F.ENV_KEY_ENV_STATE])
            stuck = self._watch.stuck()
        auto = self.config.auto_reset_steps
        if stuck:
            logger.info("%s: resetting the scene: %s", self, stuck)
        if terminated or stuck or (auto and self._steps_since_reset >= auto):
            self.reset_scene()
        return dict(zip(F.ACTION_NAMES, vec.tolist(), strict=True))

    def _require_connected(self) -> None:
        if not self.is_connected:
            raise RuntimeError(f"{self} is not connected; call connect() first")

    def _connected_env(self) -> PlayroomEnv:
        if self._env is None:
            raise RuntimeError(f"{self} is not connected; call connect() first")
        return self._env

    def _latest_obs(self) -> dict:
        """The latest env observation (``connect()`` resets the scene, so there is one once connected)."""
        self._require_connected()
        if self._obs is None:
            raise RuntimeError(f"{self}: no observation yet; call connect() first")
        return self._obs
