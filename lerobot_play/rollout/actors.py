"""What picks the actions of a batch of envs: a trained policy checkpoint, or random exploration.

An actor has ``reset(batch_size, seed)`` (new wave: fresh recurrent state, reseeded sampling) and
``act(state (n, 8), env_state (n, 11)) -> (n, 8) float32`` (one batched call per control step).
Actors are built inside the worker process from a picklable :class:`ActorSpec`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lerobot_play.datasets import features as F


@dataclass(frozen=True)
class ActorSpec:
    """How to build an actor in a worker.

    Attributes:
        kind: ``"policy"`` (a LeRobot checkpoint) or ``"random"`` (Gaussian exploration).
        policy_path: checkpoint dir (``.../pretrained_model``) for ``"policy"``.
        temperature: sampling temperature override for ``"policy"`` (None = the checkpoint's).
        action_stats: ``mean``/``std``/``min``/``max`` (8,) lists for ``"random"``.
    """

    kind: str
    policy_path: str | None = None
    temperature: float | None = None
    action_stats: dict[str, list[float]] | None = None

    def build(self):
        """The actor this spec describes."""
        if self.kind == "policy":
            return PolicyActor(self.policy_path, self.temperature)
        if self.kind == "random":
            s = {k: np.asarray(v, dtype=np.float64) for k, v in self.action_stats.items()}
            return RandomActor(mean=s["mean"], std=s["std"], low=s["min"], high=s["max"])
        raise ValueError(f"actor kind: expected 'policy' or 'random', got {self.kind!r}")


class PolicyActor:
    """A LeRobot policy checkpoint (e.g. Play-BC) with its saved pre/post-processors, on CPU.

    Args:
        path: the ``pretrained_model`` directory written by ``lerobot-train`` or ``save_pretrained``
            (``config.json``, ``model.safetensors``, ``policy_{pre,post}processor.json``).
        temperature: overrides the config's sampling ``temperature`` when given.

    Raises:
        FileNotFoundError: if ``path`` has no ``config.json``.
        ValueError: if ``temperature`` is given for a policy without one, or is not > 0.
    """

    def __init__(self, path: str | Path, temperature: float | None = None):
        import torch
        from lerobot.configs.policies import PreTrainedConfig
        from lerobot.policies.factory import get_policy_class, make_pre_post_processors

        import lerobot_play  # noqa: F401  (registers the plugin's policy types)

        path = Path(path)
        if not (path / "config.json").is_file():
            raise FileNotFoundError(f"policy.path={path}: no config.json (expected a pretrained_model dir)")
        config = PreTrainedConfig.from_pretrained(path)
        config.device = "cpu"
        if temperature is not None:
            if not hasattr(config, "temperature"):
                raise ValueError(f"temperature={temperature}: policy type {config.type!r} has no temperature")
            if not temperature > 0:
                raise ValueError(f"temperature: expected > 0, got {temperature!r}")
            config.temperature = float(temperature)
        self.policy = get_policy_class(config.type).from_pretrained(path, config=config)
        self.policy.eval()
        self.pre, self.post = make_pre_post_processors(
            config, pretrained_path=str(path), preprocessor_overrides={"device_processor": {"device": "cpu"}}
        )
        self._torch = torch

    def reset(self, batch_size: int, seed: int) -> None:
        """New wave: forget the recurrent state, reseed torch's sampling."""
        self.policy.reset()
        self._torch.manual_seed(seed)

    def act(self, state: np.ndarray, env_state: np.ndarray) -> np.ndarray:
        """One batched policy call: (n, 8), (n, 11) -> (n, 8) float32 actions in env units."""
        torch = self._torch
        batch = {F.OBS_STATE: torch.from_numpy(state), F.OBS_ENV_STATE: torch.from_numpy(env_state)}
        with torch.inference_mode():
            action = self.post(self.policy.select_action(self.pre(batch)))
        return action.numpy().astype(np.float32, copy=False)


class RandomActor:
    """Random exploration: per step, a ~ Normal(mean, std) per dimension, clipped to [min, max].

    Args:
        mean, std: (8,) per-dimension mean and standard deviation of the reference (human) actions.
        low, high: (8,) per-dimension min and max of the reference actions (the clip range).
    """

    def __init__(self, mean: np.ndarray, std: np.ndarray, low: np.ndarray, high: np.ndarray):
        for name, value in (("mean", mean), ("std", std), ("min", low), ("max", high)):
            arr = np.asarray(value, dtype=np.float64)
            if arr.shape != (F.ACTION_DIM,) or not np.isfinite(arr).all():
                raise ValueError(f"action {name}: expected {F.ACTION_DIM} finite values, got {value!r}")
        if (np.asarray(std) < 0).any() or (np.asarray(high) < np.asarray(low)).any():
            raise ValueError(
                f"action stats: expected std >= 0 and max >= min, got std={std}, min={low}, max={high}"
            )
        self.mean, self.std = np.asarray(mean, np.float64), np.asarray(std, np.float64)
        self.low, self.high = np.asarray(low, np.float64), np.asarray(high, np.float64)
        self._rng = np.random.default_rng(0)

    def reset(self, batch_size: int, seed: int) -> None:
        """New wave: reseed the sampler."""
        self._rng = np.random.default_rng(seed)

    def act(self, state: np.ndarray, env_state: np.ndarray) -> np.ndarray:
        """(n, 8) actions; ignores the observations."""
        a = self._rng.normal(self.mean, self.std, size=(len(state), F.ACTION_DIM))
        return np.clip(a, self.low, self.high).astype(np.float32)
