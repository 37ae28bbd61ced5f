"""Drive the stock ``lerobot-record`` pair (``playroom_sim`` robot + ``play_operator`` teleoperator) unpaced.

``lerobot-record`` runs this loop in wall-clock real time (observation, teleop action, robot action, one
frame), so 32 minutes of its play take 32 minutes. This script makes the same calls on the same objects as
fast as they go and writes each frame (the observation before the action, and the action) into a play
dataset in 60 s episodes, so ``lerobot-play play-stats`` can count what the stock path records.

An episode also ends where the robot reset its scene (a stuck scene, or unstable physics). ``lerobot-record``
keeps such a jump inside its episode, and hindsight windows across it would count task events that never
happened: about 11 per 32-minute run here, with 6-8 stuck resets each.

Usage: ``.venv/bin/python experiments/stock_path/drive_stock_path.py DIR --minutes=32 --seed=0
[--stuck_reset=false]``
"""

from __future__ import annotations

import argparse

import numpy as np
from tqdm import tqdm

from lerobot_play.datasets import features as F
from lerobot_play.datasets.writer import PlayDatasetWriter
from lerobot_play.robots.config_playroom_sim import PlayroomSimConfig
from lerobot_play.robots.playroom_sim import PlayroomSim
from lerobot_play.teleoperators.config_play_operator import PlayOperatorTeleopConfig
from lerobot_play.teleoperators.play_operator_teleop import PlayOperatorTeleop


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("output_dir")
    parser.add_argument("--minutes", type=float, default=32.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--stuck_reset", choices=("true", "false"), default="true")
    args = parser.parse_args()
    robot = PlayroomSim(PlayroomSimConfig(seed=args.seed, stuck_reset=args.stuck_reset == "true"))
    teleop = PlayOperatorTeleop(PlayOperatorTeleopConfig(seed=args.seed))
    robot.connect()
    teleop.connect()
    frames, episode = int(args.minutes * 60 * F.FPS), 60 * F.FPS
    try:
        with (
            PlayDatasetWriter(args.output_dir, producer="stock_path", source="human") as writer,
            tqdm(total=frames, unit="frame") as bar,
        ):
            done = 0
            while done < frames:
                writer.start_episode(seed=args.seed)
                resets = robot.reset_count
                while writer.pending_frames < episode and done < frames and robot.reset_count == resets:
                    obs = robot.get_observation()
                    action = robot.send_action(teleop.get_action())
                    state = np.array([obs[k] for k in F.FULL_STATE_NAMES], dtype=np.float32)
                    vec = np.array([action[k] for k in F.ACTION_NAMES], dtype=np.float32)
                    writer.add_frame(state[: F.STATE_DIM], state[F.STATE_DIM :], vec)
                    done += 1
                    bar.update()
                writer.save_episode()
    finally:
        teleop.disconnect()
        robot.disconnect()
    print(f"{args.output_dir}: {frames} frames, scene resets after connect: {robot.reset_count - 1}")


if __name__ == "__main__":
    main()
