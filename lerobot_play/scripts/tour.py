"""``lerobot-play tour [--output_dir=outputs/tour] [--tasks=all] [--fps=30] [--size=256]``: the rendered tour.

Runs every selected task's scripted solver once from an instance of the shipped evaluation suite, headless
(MuJoCo EGL, shadows off), and writes one MP4 per task (GIF when no video encoder is available) plus
``contact_sheet.png`` with the final frame of each task. Prints where the files went and one success line
per task. (The full pipeline demo is ``lerobot-play pipeline``.)
"""

from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import draccus
import numpy as np

SHEET_COLUMNS = 6
"""Tiles per row of the contact sheet."""
LABEL_HEIGHT = 18
"""Height of the caption strip under each contact-sheet tile (px)."""


@dataclass
class DemoConfig:
    """Flags of ``lerobot-play tour``.

    Args:
        output_dir: where the videos and the contact sheet go.
        tasks: ``all`` or a comma-separated list of task names.
        fps: frame rate of the videos (the env runs at 30 Hz; other values play faster/slower).
        size: height and width of the rendered frames (px).
        instance: index of the suite instance to start each task from.
        max_steps: control steps per task (the solver usually finishes earlier).
        suite_version: the suite to draw the start states from.
    """

    output_dir: Path = Path("outputs/tour")
    tasks: str = "all"
    fps: int = 30
    size: int = 256
    instance: int = 0
    max_steps: int = 240
    suite_version: str = "v1"

    def __post_init__(self) -> None:
        if not (1 <= self.fps <= 120):
            raise ValueError(f"fps: expected 1..120, got {self.fps}")
        if not (32 <= self.size <= 480):
            raise ValueError(f"size: expected 32..480 px, got {self.size}")
        if self.instance < 0:
            raise ValueError(f"instance: expected >= 0, got {self.instance}")
        if self.max_steps < 1:
            raise ValueError(f"max_steps: expected >= 1, got {self.max_steps}")


def run_task(task: str, instance, cfg: DemoConfig) -> tuple[list[np.ndarray], bool, int | None]:
    """Roll the solver of ``task`` out from ``instance``: (frames, success, first success step)."""
    from lerobot_play.envs.playroom.env import PlayroomEnv
    from lerobot_play.envs.playroom.solvers import make_solver

    env = PlayroomEnv(
        task=task,
        max_episode_steps=cfg.max_steps,
        render_size=(cfg.size, cfg.size),
        terminate_on_success=False,
    )
    obs, _ = env.reset(options={"instance": instance})
    solver = make_solver(task, rng=np.random.default_rng(int(instance.meta.get("seed", 0))))
    solver.reset(obs)
    frames, first = [env.render()], None
    for step in range(1, cfg.max_steps + 1):
        obs, _, terminated, truncated, info = env.step(solver.act(obs))
        frames.append(env.render())
        if info["is_success"] and first is None:
            first = step
        if solver.done or terminated or truncated:
            break
    env.close()
    return frames, first is not None, first


def write_video(frames: list[np.ndarray], path: Path, fps: int) -> Path:
    """Write ``frames`` as an H.264/MPEG-4 MP4 with PyAV, or as a GIF (Pillow) if encoding fails."""
    try:
        import av

        with av.open(str(path), mode="w") as container:
            codec: Literal["libx264", "mpeg4"] = "libx264" if "libx264" in av.codecs_available else "mpeg4"
            stream = container.add_stream(codec, rate=fps)
            stream.height, stream.width = frames[0].shape[:2]
            stream.pix_fmt = "yuv420p"
            for frame in frames:
                for packet in stream.encode(av.VideoFrame.from_ndarray(frame, format="rgb24")):
                    container.mux(packet)
            for packet in stream.encode():
                container.mux(packet)
        return path
    except Exception as exc:  # noqa: BLE001 - any encoder problem falls back to GIF
        from PIL import Image

        gif = path.with_suffix(".gif")
        print(f"  (video encoding failed: {exc}; writing {gif.name})")
        images = [Image.fromarray(f) for f in frames]
        images[0].save(gif, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
        return gif


def contact_sheet(tiles: list[tuple[str, bool, np.ndarray]], path: Path) -> Path:
    """A grid of final frames, each captioned with its task name and outcome."""
    from PIL import Image, ImageDraw

    h, w = tiles[0][2].shape[:2]
    cols = min(SHEET_COLUMNS, len(tiles))
    rows = math.ceil(len(tiles) / cols)
    sheet = Image.new("RGB", (cols * w, rows * (h + LABEL_HEIGHT)), "white")
    draw = ImageDraw.Draw(sheet)
    for k, (task, ok, frame) in enumerate(tiles):
        x, y = (k % cols) * w, (k // cols) * (h + LABEL_HEIGHT)
        sheet.paste(Image.fromarray(frame), (x, y))
        draw.text(
            (x + 4, y + h + 3), f"{task}: {'ok' if ok else 'FAILED'}", fill=(0, 110, 0) if ok else (200, 0, 0)
        )
    sheet.save(path)
    return path


def main(argv: list[str] | None = None) -> None:
    cfg = draccus.parse(config_class=DemoConfig, args=sys.argv[1:] if argv is None else argv)
    os.environ.setdefault("MUJOCO_GL", "egl")
    from lerobot_play.envs.playroom.config import parse_tasks
    from lerobot_play.envs.playroom.suite import load_suite

    tasks = parse_tasks(cfg.tasks)
    suite = load_suite(cfg.suite_version)
    out = Path(cfg.output_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0, tiles, n_ok = time.perf_counter(), [], 0
    for task in tasks:
        instances = suite[task]
        if cfg.instance >= len(instances):
            raise ValueError(
                f"instance: task {task!r} has {len(instances)} suite instances, got index {cfg.instance}"
            )
        frames, ok, first = run_task(task, instances[cfg.instance], cfg)
        video = write_video(frames, out / f"{task}.mp4", cfg.fps)
        tiles.append((task, ok, frames[-1]))
        n_ok += ok
        when = f"success at step {first}" if ok else "FAILED"
        print(f"{task:<18} {when:<22} {len(frames):>4} frames -> {video}")
    sheet = contact_sheet(tiles, out / "contact_sheet.png")
    print(f"{n_ok}/{len(tasks)} tasks solved in {time.perf_counter() - t0:.0f} s; contact sheet: {sheet}")


if __name__ == "__main__":
    main()
