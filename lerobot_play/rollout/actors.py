"""What picks the actions of a batch of envs: a trained policy checkpoint, or random exploration.

An actor has ``reset(batch_size, seed)`` (new wave: fresh recurrent state, reseeded sampling) and
``act(state (n, 8), env_state (n, 11)) -> (n, 8) float32`` (one batched call per control step).
Rollout workers build them from a picklable :class:`ActorSpec`; :class:`PolicyActor` is also the
project's Python API for acting with any checkpoint (Play-BC, LMP, GCBC) on numpy observations.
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
            if self.policy_path is None:
                raise ValueError("actor kind 'policy': expected a policy_path")
            if self.temperature is None:
                return PolicyActor(self.policy_path)
            return PolicyActor(self.policy_path, temperature=self.temperature)
        if self.kind == "random":
            if self.action_stats is None:
                raise ValueError("actor kind 'random': expected action_stats")
            s = {k: np.asarray(v, dtype=np.float64) for k, v in self.action_stats.items()}
            return RandomActor(mean=s["mean"], std=s["std"], low=s["min"], high=s["max"])
        raise ValueError(f"actor kind: expected 'policy' or 'random', got {self.kind!r}")


class PolicyActor:
    """A LeRobot policy checkpoint with its saved pre/post-processors, acting on numpy batches.

    The one way to act with a checkpoint outside ``lerobot-eval``: cloned play builds it from an
    :class:`ActorSpec`, and scripts and experiments construct it directly. Each :meth:`act` runs what
    ``lerobot-eval`` runs for one step (preprocessor -> ``select_action`` -> postprocessor) on a batch of
    ``n`` envs; the policy keeps its recurrent state (and plan) between calls.

    Args:
        path: the ``pretrained_model`` directory written by ``lerobot-train`` or ``save_pretrained``
            (``config.json``, ``model.safetensors``, ``policy_{pre,post}processor.json``).
        device: the torch device to act on.
        types: the policy types accepted (e.g. ``("lmp", "gcbc")``); None accepts any registered type.
        **overrides: config fields to set before the model is built, e.g. ``temperature=0.5``,
            ``action_selection="mode"`` (Play-BC, LMP, GCBC) or ``plan_selection="mean"`` (LMP); the
            config re-validates itself with them.

    Raises:
        FileNotFoundError: if ``path`` has no ``config.json``.
        ValueError: if the checkpoint's type is not in ``types``, an override names a field the policy's
            config does not have, or ``temperature`` is not > 0.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        device: str = "cpu",
        types: tuple[str, ...] | None = None,
        **overrides: object,
    ):
        import torch
        from lerobot.configs.policies import PreTrainedConfig
        from lerobot.policies.factory import get_policy_class, make_pre_post_processors

        import lerobot_play  # noqa: F401  (registers the plugin's policy types)

        path = Path(path)
        if not (path / "config.json").is_file():
            raise FileNotFoundError(f"policy.path={path}: no config.json (expected a pretrained_model dir)")
        config = PreTrainedConfig.from_pretrained(path)
        if types is not None and config.type not in types:
            raise ValueError(f"{path} holds a {config.type!r} policy; expected one of {list(types)}")
        config.device = device
        temperature = overrides.get("temperature")
        if temperature is not None and not (isinstance(temperature, int | float) and temperature > 0):
            raise ValueError(f"temperature: expected > 0, got {temperature!r}")
        for name, value in overrides.items():
            if not hasattr(config, name):
                raise ValueError(f"{name}={value!r}: policy type {config.type!r} has no {name}")
            if name == "temperature":
                if not isinstance(value, int | float):  # only None gets past the check above
                    raise TypeError(f"temperature: expected a number, got {value!r}")
                value = float(value)
            setattr(config, name, value)
        if overrides:
            config.__post_init__()  # re-validate the config with the overrides
        self.policy = get_policy_class(config.type).from_pretrained(path, config=config)
        self.policy.eval()
        self.pre, self.post = make_pre_post_processors(
            config, pretrained_path=str(path), preprocessor_overrides={"device_processor": {"device": device}}
        )
        self._torch = torch

    def reset(self, batch_size: int | None = None, seed: int | None = None) -> None:
        """New episodes in every env: forget the recurrent state; reseed torch's sampling if ``seed`` is given.

        ``batch_size`` is part of the actor interface (the random actor's); the policy sizes its state on
        the first :meth:`act`.
        """
        self.policy.reset()
        if seed is not None:
            self._torch.manual_seed(seed)

    def reset_envs(self, done: np.ndarray) -> None:
        """New episodes in the envs where ``done`` (n,) is True; the others keep their recurrent state.

        Raises:
            ValueError: for a policy type without per-env resets (only ``reset`` all of them).
        """
        if not hasattr(self.policy, "reset_envs"):
            raise ValueError(f"policy type {self.policy.name!r} resets all envs at once; call reset()")
        self.policy.reset_envs(self._torch.as_tensor(np.asarray(done, dtype=bool)))

    def act_observation(self, obs: dict, goal: np.ndarray | None = None) -> np.ndarray:
        """The action of one env observation (``agent_pos`` (8,), ``environment_state`` (11,) and, in a
        goal-conditioned env, ``goal`` (11,)) as (8,) float32; ``goal`` replaces the observation's goal."""
        if goal is None:
            goal = obs.get(F.ENV_KEY_GOAL)
        goals = None if goal is None else np.asarray(goal)[None]
        return self.act(obs[F.ENV_KEY_STATE][None], obs[F.ENV_KEY_ENV_STATE][None], goals)[0]

    def act(self, state: np.ndarray, env_state: np.ndarray, goal: np.ndarray | None = None) -> np.ndarray:
        """One batched policy call: (n, 8), (n, 11) [, goal (n, 11)] -> (n, 8) float32 actions in env units.

        Raises:
            ValueError: for an input that is not an (n, D) batch, naming its key.
        """
        torch = self._torch
        inputs = {F.OBS_STATE: state, F.OBS_ENV_STATE: env_state}
        if goal is not None:
            inputs[F.OBS_GOAL] = goal
        batch = {key: torch.as_tensor(np.asarray(x, dtype=np.float32)) for key, x in inputs.items()}
        for key, value in batch.items():
            if value.dim() != 2:
                raise ValueError(f"{key!r} must be a (N, D) batch, got shape {tuple(value.shape)}")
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
