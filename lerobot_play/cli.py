"""``lerobot-play <command> [--key=value ...]``: thin dispatch to :mod:`lerobot_play.scripts`.

Each command lives in its own module with a ``main(argv: list[str]) -> None`` that parses LeRobot-style
``--key=value`` flags (draccus) and calls library code. Modules are imported only when their command runs;
importing the package itself registers its configs with LeRobot, which imports LeRobot and torch (about 4 s
on a 2-core Zen 3 box, also for ``--help``, and twice with ``--numerics=portable``, which re-executes).

``--numerics=portable`` (anywhere on the command line, for any command) runs the command with AVX2-level
numpy and OpenBLAS kernels, so that seeded play data is the same on AVX2 and AVX-512 CPUs
(:mod:`lerobot_play.numerics`); ``--numerics=native`` (the default) uses what the CPU offers.
"""

from __future__ import annotations

import importlib
import os
import sys

from lerobot_play.numerics import reexec_argv, split_numerics_flag

# command -> (module, one-line help). Keep sorted.
COMMANDS: dict[str, tuple[str, str]] = {
    "clone": (
        "lerobot_play.scripts.clone",
        "unroll a trained Play-BC for hours of cloned play (batched, sharded)",
    ),
    "coverage": (
        "lerobot_play.scripts.coverage",
        "quantised-cell state coverage of play datasets (PNG + JSON)",
    ),
    "demo": (
        "lerobot_play.scripts.pipeline",
        "the small end-to-end CPU demo: `pipeline` with its demo config",
    ),
    "env-server": (
        "lerobot_play.scripts.env_server",
        "serve the Playroom with LeRobot's lerobot-env-server (remote lerobot-eval clients)",
    ),
    "episodes": (
        "lerobot_play.scripts.episodes",
        "the episodes of a play dataset with given sources, for lerobot-train --dataset.episodes=",
    ),
    "eval": (
        "lerobot_play.scripts.eval",
        "stock lerobot-eval with the tasks split over N processes (--shards), one eval_info.json",
    ),
    "eval-report": (
        "lerobot_play.scripts.eval_report",
        "per-task success table + bar chart of a lerobot-eval run",
    ),
    "hub": (
        "lerobot_play.scripts.hub",
        "push/pull datasets and policy checkpoints to the Hub or a Hub mirror",
    ),
    "make-suite": ("lerobot_play.scripts.make_suite", "generate the held-out evaluation suite (solver runs)"),
    "numerics": (
        "lerobot_play.scripts.numerics",
        "which float kernels this machine uses, and the portable environment (--numerics=portable)",
    ),
    "pipeline": (
        "lerobot_play.scripts.pipeline",
        "Algorithm 1 end to end: play -> Play-BC -> cloned -> LMP -> eval",
    ),
    "play-stats": ("lerobot_play.scripts.play_stats", "task events per minute and coverage per play source"),
    "random": (
        "lerobot_play.scripts.random_play",
        "random-exploration baseline play (Gaussian human-stat actions)",
    ),
    "record": (
        "lerobot_play.scripts.record",
        "record play (scripted operator or keyboard) as a crash-safe LeRobotDataset",
    ),
    "tour": ("lerobot_play.scripts.tour", "render every task's scripted solver (MP4s + a contact sheet)"),
    "viz": (
        "lerobot_play.scripts.viz",
        "one episode of play in the Rerun viewer: named robot/scene/action series and the overview map",
    ),
}


def _usage() -> str:
    width = max(len(name) for name in COMMANDS)
    lines = ["usage: lerobot-play <command> [--key=value ...] [--numerics=native|portable]", "", "commands:"]
    lines += [f"  {name:<{width}}  {help_}" for name, (_, help_) in sorted(COMMANDS.items())]
    lines += ["", "`lerobot-play <command> --help` lists a command's flags."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        mode, argv = split_numerics_flag(argv)
    except ValueError as err:
        sys.exit(f"lerobot-play: {err}")
    again = reexec_argv(mode, argv)
    if again is not None:
        sys.stdout.flush()
        os.execve(again[0][0], again[0], again[1])
    if not argv or argv[0] in ("-h", "--help"):
        print(_usage())
        return
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        sys.exit(f"lerobot-play: unknown command {name!r}; expected one of {sorted(COMMANDS)}\n\n{_usage()}")
    module = importlib.import_module(COMMANDS[name][0])
    module.main(rest)


if __name__ == "__main__":
    main()
