"""``observation.block_rotation``: the block's exact rotation at every recorded frame, continuous where its
Euler angles jump; datasets written before it still load, validate and merge, and a resume onto one is
refused in one line (real MuJoCo, real LeRobotDataset files)."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import make_play_env, record_play
from lerobot_play.datasets.verify import verify_for_append
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.envs.playroom.state import (
    block_euler_to_matrix,
    block_rotation_6d,
    block_rotation_feature,
    matrix_to_block_euler,
)
from lerobot_play.rollout.columns import read_columns

EXACT = 1e-6
"""Largest gap to the simulator's rotation: the float32 rounding of the stored angles and of the feature."""


def _sim_rotation_6d(quat: np.ndarray) -> np.ndarray:
    """R[:, 0] then R[:, 1] of the simulator's block quaternion (w, x, y, z), float64."""
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(quat, dtype=np.float64))
    return mat.reshape(3, 3)[:, :2].T.reshape(6)


class _Watching:
    """A writer for :func:`record_play` that also keeps the simulator's block quaternion of every frame it
    commits (the physics state the frame's observation was read from)."""

    def __init__(self, writer: PlayDatasetWriter, env) -> None:
        self.writer, self.env = writer, env
        self.quats: list[np.ndarray] = []
        self._pending: list[np.ndarray] = []

    @property
    def camera_names(self) -> tuple[str, ...]:
        return self.writer.camera_names

    @property
    def num_episodes(self) -> int:
        return self.writer.num_episodes

    def start_episode(self, seed: int) -> None:
        self.writer.start_episode(seed)

    def add_frame(self, *args, **kwargs) -> None:
        self._pending.append(self.env.physics.block_pose()[1])
        self.writer.add_frame(*args, **kwargs)

    def save_episode(self) -> int:
        self.quats += self._pending
        self._pending = []
        return self.writer.save_episode()

    def discard_episode(self) -> None:
        self._pending = []
        self.writer.discard_episode()


@pytest.fixture(scope="module")
def recording(tmp_path_factory) -> tuple[Path, np.ndarray]:
    """10 s of scripted play (seed 5) and the simulator's block quaternion at each of its frames."""
    root = tmp_path_factory.mktemp("rot") / "play"
    env = make_play_env()
    with PlayDatasetWriter(root, producer="unit") as writer:
        watching = _Watching(writer, env)
        record_play(watching, total_frames=300, episode_frames=150, seed=5, env=env)
    env.close()
    return root, np.stack(watching.quats)


def test_the_feature_is_the_blocks_exact_rotation_at_every_frame(recording):
    root, quats = recording
    cols = read_columns(root, (F.OBS_ENV_STATE, F.OBS_BLOCK_ROTATION))
    stored = cols[F.OBS_BLOCK_ROTATION]
    assert stored.dtype == np.float32 and stored.shape == (len(quats), F.BLOCK_ROTATION_DIM)
    assert len(quats) >= 300  # whole episodes: cut at the first behaviour boundary after 150 frames
    np.testing.assert_allclose(stored, np.stack([_sim_rotation_6d(q) for q in quats]), rtol=0, atol=EXACT)
    # the column is the stored angles' exact matrix, bit for bit: recomputable from the dataset alone
    recomputed = np.stack([block_rotation_feature(e) for e in cols[F.OBS_ENV_STATE]])
    np.testing.assert_array_equal(stored, recomputed)
    info = json.loads((root / "meta" / "info.json").read_text())["features"][F.OBS_BLOCK_ROTATION]
    assert info == {"dtype": "float32", "shape": [6], "names": list(F.BLOCK_ROTATION_NAMES)}


def test_block_rotation_6d_is_the_first_two_columns_at_gimbal_lock_too():
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, q)
        euler = matrix_to_block_euler(r)
        np.testing.assert_allclose(block_rotation_6d(euler), _sim_rotation_6d(q), atol=1e-12)
        # the same floats as the matrix the predicates use
        np.testing.assert_array_equal(
            block_rotation_6d(euler), block_euler_to_matrix(euler)[:, :2].T.reshape(6)
        )
    for pitch in (np.pi / 2, -np.pi / 2):  # upright: roll reported 0, yaw carries the heading
        q = np.zeros(4)
        mujoco.mju_euler2Quat(q, np.array([0.4, pitch, -1.1]), "XYZ")  # extrinsic x, y, z
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, q)
        euler = matrix_to_block_euler(r)
        assert euler[0] == 0.0 and abs(euler[1]) == pytest.approx(np.pi / 2)
        np.testing.assert_allclose(block_rotation_6d(euler), _sim_rotation_6d(q), atol=1e-12)


def test_the_feature_is_continuous_where_the_euler_angles_jump(tmp_path):
    """A block thrown spinning through the air (real physics): it passes pitch = +-90 deg, where roll and
    yaw flip by pi in one frame; the rotation's columns move no more than the block turns."""
    env = make_play_env()
    env.reset(seed=0)
    physics = env.physics
    physics.set_block_pose((0.45, -0.25, 0.45), (1.0, 0.0, 0.0, 0.0))
    dof = physics.block_dofadr
    physics.data.qvel[dof + 3 : dof + 6] = (1.5, 9.0, 0.5)  # rad/s about the block's axes
    mujoco.mj_forward(physics.model, physics.data)
    quats = [physics.block_pose()[1]]
    zeros = np.zeros(F.ACTION_DIM, np.float32)
    root = tmp_path / "tumble"
    with PlayDatasetWriter(root, producer="unit") as writer:
        writer.start_episode(seed=0)
        obs = {F.ENV_KEY_STATE: None}
        for _ in range(8):  # 0.27 s in the air: the block turns 2.4 rad about its y axis
            obs, _, terminated, _, _ = env.step(zeros)
            assert not terminated
            writer.add_frame(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE], zeros)
            quats.append(physics.block_pose()[1])
        writer.save_episode()
    env.close()
    cols = read_columns(root, (F.OBS_ENV_STATE, F.OBS_BLOCK_ROTATION))
    euler, rot = (
        cols[F.OBS_ENV_STATE][:, 3:6].astype(np.float64),
        cols[F.OBS_BLOCK_ROTATION].astype(np.float64),
    )
    truth = np.stack([_sim_rotation_6d(q) for q in quats[1:]])
    np.testing.assert_allclose(rot, truth, rtol=0, atol=EXACT)
    # the angle the block turned between frames, from the simulator
    turned = np.array(
        [
            2 * np.arccos(min(1.0, abs(float(np.dot(a, b)))))
            for a, b in zip(quats[1:-1], quats[2:], strict=True)
        ]
    )
    euler_step = np.abs(np.diff(euler, axis=0)).max(1)
    column_step = np.maximum(
        np.linalg.norm(np.diff(rot[:, :3], axis=0), axis=1),
        np.linalg.norm(np.diff(rot[:, 3:], axis=0), axis=1),
    )
    assert euler_step.max() > 2.5  # the Euler angles jump (a flip by ~pi) ...
    assert euler_step.max() > 5 * turned[euler_step.argmax()]  # ... far more than the block turned
    # ... while a column moves by at most 2 sin(angle / 2) of the frame's turn: continuous, Lipschitz 1
    assert (column_step <= 2 * np.sin(turned / 2) + 4 * EXACT).all(), (column_step, turned)
    assert column_step.max() < 0.31  # 9 rad/s at 30 Hz


def _digest(root: Path) -> dict[str, str]:
    return {
        p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(root.rglob("*"))
        if p.is_file()
    }


@pytest.fixture(scope="module")
def old_schema(recording, tmp_path_factory) -> Path:
    """The recording as a dataset written before the feature existed: the same columns without it."""
    from lerobot.datasets import LeRobotDataset
    from lerobot.datasets.dataset_tools import remove_feature

    out = tmp_path_factory.mktemp("old") / "play"
    remove_feature(LeRobotDataset("local/play", root=recording[0]), F.OBS_BLOCK_ROTATION, output_dir=out)
    return out


def test_a_dataset_written_without_it_loads_validates_and_merges(old_schema, recording, tmp_path):
    from lerobot.datasets import LeRobotDataset
    from lerobot.datasets.aggregate import aggregate_datasets

    ds = LeRobotDataset("local/play", root=old_schema)
    assert F.OBS_BLOCK_ROTATION not in ds.features and len(ds) == len(recording[1])
    assert set(ds[0]) >= {F.OBS_STATE, F.OBS_ENV_STATE, F.ACTION}
    verify_for_append(old_schema)  # the resume checks find nothing wrong with it
    merged = tmp_path / "merged"
    aggregate_datasets(
        ["local/a", "local/b"], "local/merged", roots=[old_schema, old_schema], aggr_root=merged
    )
    assert LeRobotDataset("local/merged", root=merged).num_episodes == 2 * ds.num_episodes
    new = read_columns(recording[0], (F.OBS_ENV_STATE,))[F.OBS_ENV_STATE]
    old = read_columns(old_schema, (F.OBS_ENV_STATE,))[F.OBS_ENV_STATE]
    np.testing.assert_array_equal(old, new)


def test_a_resume_onto_a_dataset_written_without_it_is_refused_in_one_line(old_schema, tmp_path):
    import shutil

    root = tmp_path / "play"
    shutil.copytree(old_schema, root)
    before = _digest(root)
    with pytest.raises(ValueError) as err:
        PlayDatasetWriter(root, producer="unit", resume=True)
    assert str(err.value) == (
        f"cannot resume {root}: it has no observation.block_rotation feature (written before lerobot-play "
        "wrote it), so appended episodes could not carry it; nothing was changed. Record into a new directory"
    )
    assert _digest(root) == before
    assert sorted(p.name for p in root.parent.iterdir()) == [root.name]  # no live copy, no lock left
