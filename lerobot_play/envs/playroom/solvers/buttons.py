"""Button solvers: press the red, green or blue button with the closed fingers, then let it spring back."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np

from lerobot_play.envs.playroom import layout
from lerobot_play.envs.playroom.solvers.base import ScriptedSolver, SolverParams
from lerobot_play.envs.playroom.solvers.common import CLOSED, travel, xyz
from lerobot_play.envs.playroom.solvers.motion import Action

PRESS_MARGIN = 0.002
"""Keep pressing until the button is this far past its press depth (m)."""
MAX_PRESS_TRIES = 3
"""Press strokes tried, each ``DEEPER_STEP`` deeper than the last, before giving up."""
DEEPER_STEP = 0.004
"""Extra depth of each further press stroke (m)."""


@dataclasses.dataclass(frozen=True)
class PushButtonParams(SolverParams):
    """Parameters of a button press.

    Attributes:
        offset_x: press point offset from the cap centre along x (m).
        offset_y: press point offset from the cap centre along y (m).
        depth: how far the fingertips aim below the cap's rest height (m; the press counts at 0.008).
        hover: height of the fingertips above the cap before the press (m).
        press_speed: speed of the press stroke (m/s).
    """

    offset_x: float = 0.0
    offset_y: float = 0.0
    depth: float = 0.014
    hover: float = 0.04
    press_speed: float = 0.12

    @classmethod
    def _sample_fields(cls, rng: np.random.Generator) -> dict:
        return super()._sample_fields(rng) | {
            "offset_x": float(rng.uniform(-0.006, 0.006)),
            "offset_y": float(rng.uniform(-0.006, 0.006)),
            "depth": float(rng.uniform(0.011, 0.015)),
            "hover": float(rng.uniform(0.02, 0.07)),
            "press_speed": float(rng.uniform(0.08, 0.18)),
        }

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (layout.BUTTON_PRESS_DEPTH < self.depth <= layout.BUTTON_TRAVEL + 0.005):
            raise ValueError(
                f"depth: expected {layout.BUTTON_PRESS_DEPTH}..{layout.BUTTON_TRAVEL + 0.005} m, got {self.depth!r}"
            )


class PushButtonSolver(ScriptedSolver):
    """Hover over the cap, press down until the button is past its press depth, lift off."""

    Params = PushButtonParams
    params: PushButtonParams
    index: int = 0

    def script(self) -> Iterator[Action]:
        p: PushButtonParams = self.params
        m = self.mover
        bx, by = layout.BUTTON_XY[self.index]
        x, y = bx + p.offset_x, by + p.offset_y
        top = layout.BUTTON_TOP_Z + layout.FINGERTIP_BELOW_EE  # end-effector height with the tips on the cap
        yield from travel(self, xyz(x, y, top + p.hover), p.speed, clear_z=0.14, fingers=CLOSED, yaw=0.0)
        pressed = lambda: float(self.scene.buttons[self.index]) > layout.BUTTON_PRESS_DEPTH + PRESS_MARGIN  # noqa: E731
        depth = p.depth
        for _ in range(MAX_PRESS_TRIES):  # closed loop: press deeper until the button counts as pressed
            if (
                yield from m.move_to(
                    xyz(x, y, top - depth), p.press_speed, until=pressed, tol=0.001, max_steps=45
                )
            ):
                break
            depth += DEEPER_STEP
        yield from m.hold(2, press=xyz(x, y, top - depth))
        yield from m.move_to(xyz(x, y, top + p.hover + 0.04), p.speed, tol=0.015)


def _button_solver(name: str, index: int) -> type[PushButtonSolver]:
    cls = type(
        f"Push{name.capitalize()}Solver", (PushButtonSolver,), {"task": f"push_{name}", "index": index}
    )
    cls.__doc__ = f"Press the {name} button (index {index})."
    return cls


PushRedSolver = _button_solver("red", 0)
PushGreenSolver = _button_solver("green", 1)
PushBlueSolver = _button_solver("blue", 2)
