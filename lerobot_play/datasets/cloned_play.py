"""Cloned play: unroll a trained Play-BC in the Playroom for hours and record it (the paper's Algorithm 1, step 3).

For each one-minute episode the env is reset to a start state drawn from human play (or the env's own
reset distribution), the policy's recurrent state is reset, and actions are sampled from the policy for
the whole episode. Many envs are stepped together with one batched policy call per control step, in
several worker processes (shards), merged at the end into one LeRobotDataset (see :mod:`lerobot_play.rollout`).
Every frame carries ``source="cloned"``, ``producer=<portable checkpoint id>`` (:func:`checkpoint_producer`:
its name, policy type and weights hash, no local path) and its ``episode_seed``.

Usage (Python)::

    cfg = CloneConfig(policy=PolicyRef(path="outputs/pbc/checkpoints/last/pretrained_model"),
                      output_dir="data/cloned", hours=10, initial_states="data/human_play")
    summary = generate_cloned_play(cfg)
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

from lerobot_play.rollout.actors import ActorSpec
from lerobot_play.rollout.config import RolloutConfig
from lerobot_play.rollout.runner import run

SOURCE = "cloned"
CLONE_POLICY_TYPES = ("play_bc",)
"""Policy types ``clone`` unrolls: those that play from the state alone (see :func:`check_clone_policy`)."""


@dataclass
class PolicyRef:
    """``--policy.path``: the checkpoint to unroll.

    Args:
        path: a ``pretrained_model`` directory (``lerobot-train``'s ``checkpoints/<step>/pretrained_model``).
    """

    # A pretrained_model dir (lerobot-train: checkpoints/<step>/pretrained_model).
    path: str = ""


@dataclass
class CloneConfig(RolloutConfig):
    """Flags of ``lerobot-play clone`` (plus every :class:`~lerobot_play.rollout.config.RolloutConfig` flag).

    Args:
        policy: the checkpoint (``--policy.path=...``).
        temperature: sampling temperature of the policy (default: the checkpoint's, 1.0 for Play-BC).
    """

    policy: PolicyRef = field(default_factory=PolicyRef)
    # Policy sampling temperature (> 0; default: the checkpoint's).
    temperature: float | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.policy.path:
            raise ValueError(
                "--policy.path is required: a pretrained_model directory of a Play-BC checkpoint"
            )
        if not (Path(self.policy.path) / "config.json").is_file():
            raise ValueError(
                f"--policy.path={self.policy.path}: no config.json there (expected a pretrained_model dir)"
            )
        check_clone_policy(self.policy.path)
        if self.temperature is not None and not self.temperature > 0:
            raise ValueError(f"--temperature: expected > 0, got {self.temperature}")

    def actor(self) -> ActorSpec:
        """The policy actor of these flags."""
        return ActorSpec(
            kind="policy", policy_path=str(Path(self.policy.path).resolve()), temperature=self.temperature
        )


def check_clone_policy(path: str | Path) -> None:
    """Refuse a checkpoint that cannot play in the Playroom on its own, before anything is written.

    Cloned play is the paper's Play-BC (``play_bc``) unrolled without a goal. The goal-conditioned ``lmp``
    and ``gcbc`` act only towards a goal state, which cloned play has none of; a stock LeRobot policy
    (``act``, ``diffusion``, ...) is not a play policy, and its data would be labelled cloned play.

    Raises:
        ValueError: naming the checkpoint's type and the accepted ones.
    """
    config = Path(path) / "config.json"
    try:
        policy_type = json.loads(config.read_text()).get("type")
    except (OSError, ValueError, AttributeError) as err:
        raise ValueError(f"--policy.path={path}: config.json is not a policy config ({err})") from err
    if policy_type not in CLONE_POLICY_TYPES:
        raise ValueError(
            f"--policy.path={path}: a {policy_type!r} checkpoint; expected one of {list(CLONE_POLICY_TYPES)} "
            "(cloned play unrolls the goal-free play policy Play-BC; lmp and gcbc need a goal)"
        )


def generate_cloned_play(cfg: CloneConfig, make_env=None) -> dict:
    """Generate (or resume, or merge) a cloned-play run; returns the run summary.

    Args:
        cfg: the flags.
        make_env: optional env factory taking the episode length (a test hook; default: ``PlayroomEnv``).
    """
    actor = cfg.actor()
    if actor.policy_path is None:  # CloneConfig.actor() sets it
        raise ValueError("cloned play needs a policy checkpoint (--policy.path)")
    return run(
        cfg.run_spec(actor, SOURCE, producer=checkpoint_producer(actor.policy_path), make_env=make_env)
    )


def checkpoint_producer(path: str | Path) -> str:
    """A producer id for a checkpoint that is the same on every machine: ``<type>:<name>@sha256:<12 hex>``.

    ``<type>`` is the ``type`` of its ``config.json``, ``<name>`` the training run's ``job_name`` from
    ``train_config.json`` (else the checkpoint folder's name, ``pretrained_model`` skipped), and the hash is
    that of ``model.safetensors``, so two copies of one checkpoint give the same id and a retrained one
    does not.
    """
    import hashlib
    import json

    folder = Path(path)
    policy_type = json.loads((folder / "config.json").read_text()).get("type", "policy")
    train_config = folder / "train_config.json"
    name = json.loads(train_config.read_text()).get("job_name") if train_config.is_file() else None
    if not name:
        parts = [p for p in folder.resolve().parts if p != "pretrained_model"]
        name = parts[-1] if parts else "checkpoint"
    digest = hashlib.sha256()
    with open(folder / "model.safetensors", "rb") as weights:
        for block in iter(lambda: weights.read(1 << 20), b""):
            digest.update(block)
    return f"{policy_type}:{name}@sha256:{digest.hexdigest()[:12]}"
