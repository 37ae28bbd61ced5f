"""The operator trace the scripts of this folder share: the play operator driving one Playroom scene.

The scene is ``make_play_env()`` reset with ``ENV_SEED`` (the recorder's env), run for ``steps`` control
steps with no recorder, no episode cuts and no stuck resets: only a physics instability resets it.
"""

from __future__ import annotations

from collections.abc import Callable

from lerobot_play.datasets import features as F
from lerobot_play.datasets.human_play import make_play_env
from lerobot_play.operators.play_operator import PlayOperator

ENV_SEED = 1
"""Seed of the first scene."""


def drive(
    op: PlayOperator,
    steps: int,
    before_act: Callable[[int], None] | None = None,
    after_act: Callable[[int], None] | None = None,
    on_unstable: Callable[[int, dict], None] | None = None,
) -> None:
    """Run ``op`` for ``steps`` control steps; the callbacks get the step index (and the env's info)."""
    env = make_play_env()
    obs, _ = env.reset(seed=ENV_SEED)
    op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
    for i in range(steps):
        if before_act is not None:
            before_act(i)
        action = op.act(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
        if after_act is not None:
            after_act(i)
        obs, _, terminated, _, info = env.step(action)
        if terminated:
            if on_unstable is not None:
                on_unstable(i, info)
            obs, _ = env.reset()
            op.reset(obs[F.ENV_KEY_STATE], obs[F.ENV_KEY_ENV_STATE])
