"""Subprocess body for the kill -9 tests: writes deterministic episodes forever, reporting each commit.

Usage: ``python writer_child.py ROOT FRAMES_PER_EPISODE MAX_COMMITS``. After ``MAX_COMMITS`` commits it
keeps adding frames to an episode that is never saved (so a kill lands mid-episode).
"""

import sys

import numpy as np

from lerobot_play.datasets.writer import PlayDatasetWriter


def frame_values(episode: int, frame: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The deterministic content of one frame, so the parent can check what survived."""
    base = episode * 1000.0 + frame
    return np.full(8, base), np.full(11, base + 0.5), np.full(8, 0.01)


def main() -> None:
    root, frames, max_commits = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    with PlayDatasetWriter(root, producer="kill_test", resume=True) as writer:
        episode = writer.num_episodes
        while True:
            writer.start_episode(seed=episode)
            for i in range(frames):
                writer.add_frame(*frame_values(episode, i))
            if episode >= max_commits:
                print("IN_EPISODE", flush=True)
                while True:
                    writer.add_frame(*frame_values(episode, 0))
            writer.save_episode()
            episode += 1
            print(f"COMMITTED {episode}", flush=True)


if __name__ == "__main__":
    main()
