"""Reading a real gamepad through pygame (the optional ``gamepad`` extra, as in LeRobot's own gamepad teleop).

pygame's display module is initialised because SDL updates joysticks while it pumps events, but no pygame
window opens (the MuJoCo viewer is the window).
"""

from __future__ import annotations

import os

from lerobot_play.teleoperators.gamepad_mapping import GamepadLayout

INSTALL_HINT = "pip install 'lerobot_policy_play[gamepad]'"


class PygameGamepad:
    """The first (or ``index``-th) gamepad pygame sees, polled once per control step.

    Raises:
        ImportError: pygame is not installed (names the extra to install).
        RuntimeError: no gamepad is connected, or it has fewer axes/buttons than ``layout`` uses.
    """

    def __init__(self, layout: GamepadLayout | None = None, index: int = 0) -> None:
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        try:
            import pygame
        except ImportError as e:
            raise ImportError(f"operator=gamepad needs pygame: {INSTALL_HINT}") from e
        self._pygame = pygame
        self.layout = layout or GamepadLayout()
        pygame.display.init()  # the event pump (read()) needs it; opens no window
        pygame.joystick.init()
        count = pygame.joystick.get_count()
        if index >= count:
            pygame.quit()
            raise RuntimeError(
                f"operator=gamepad: no gamepad number {index} (pygame sees {count}); "
                "connect one, or record with --operator=keyboard"
            )
        self.joystick = pygame.joystick.Joystick(index)
        self.joystick.init()
        self.name = self.joystick.get_name()
        axes, buttons = self.joystick.get_numaxes(), self.joystick.get_numbuttons()
        if axes < self.layout.num_axes or buttons < self.layout.num_buttons:
            self.close()
            raise RuntimeError(
                f"gamepad {self.name!r} has {axes} axes and {buttons} buttons; the layout needs "
                f"{self.layout.num_axes} axes and {self.layout.num_buttons} buttons"
            )

    def read(self) -> tuple[list[float], list[bool]]:
        """Current axes (-1..1) and buttons (pressed or not)."""
        self._pygame.event.pump()
        js = self.joystick
        axes = [js.get_axis(i) for i in range(js.get_numaxes())]
        buttons = [bool(js.get_button(i)) for i in range(js.get_numbuttons())]
        return axes, buttons

    def close(self) -> None:
        """Release the device."""
        self.joystick.quit()
        self._pygame.quit()
