"""Print the before/after tables of docs/experiments/2026-12-22-operator-rests.md from the raw files here.

``python experiments/operator/rests_table.py [RECORD_DIR]`` reads ``playstats_<setting>_s<S>.json``
(``lerobot-play play-stats --json``) and ``home_<setting>_s<S>.json`` (``home_share.py``) for every setting
and seed present in RECORD_DIR (default: the record, ``results/cpu/extra/operator_v7/``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

RECORD = Path(__file__).resolve().parents[2] / "results" / "cpu" / "extra" / "operator_v7"
"""The raw files of the record these tables come from."""
SETTINGS = {
    "v6": "v6",
    "v7": "**v7**",
    "v7_rest0.12": "rest 0.12, tidy 0.04",
    "v7_rest0.4": "rest 0.4",
    "v7_notidy": "tidy 0",
    "v7_pause1.5": "pause 0.3-1.5 s",
}
"""The settings: v7 as shipped is REST_PROB 0.25, TIDY_PROB 0.08, a 0.5-3 s pause; the others change that."""


def rows(record: Path):
    for key, label in SETTINGS.items():
        for path in sorted(record.glob(f"home_{key}_s*.json")):
            seed = path.stem.rsplit("_s", 1)[1]
            home = json.loads(path.read_text())
            (src,) = json.loads((record / f"playstats_{key}_s{seed}.json").read_text())["sources"]
            yield key, label, int(seed), home, src


def main(record: Path = RECORD) -> None:
    print(
        "| operator | seed | task events / min | tasks (of 18) | rarest task | coverage cells | frames near home "
        "| frames at home | task attempts | attempts starting at home | frames: rest / tidy |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    means: dict[str, list] = {}
    for _key, label, seed, home, src in rows(record):
        share = home["frame_share"]
        row = (
            src["events_per_minute"],
            len(src["tasks_seen"]),
            min(src["events"].values()) if len(src["tasks_seen"]) == 18 else 0,  # a missing task: 0
            src["cells"],
            100 * home["frames_near_home"],
            100 * home["frames_at_home"],
            home["task_attempts"],
            100 * home["attempts_at_home"],
            100 * share.get("rest", 0.0),
            100 * share.get("tidy", 0.0),
        )
        means.setdefault(label, []).append((seed, row))
        print(
            f"| {label} | {seed} | {row[0]:.2f} | {row[1]} | {row[2]} | {row[3]:,} | {row[4]:.2f} % | {row[5]:.2f} % "
            f"| {row[6]} | {row[7]:.1f} % | {row[8]:.1f} % / {row[9]:.1f} % |"
        )
    print()
    print(
        "| operator | seeds | task events / min | coverage cells | frames at home | attempts starting at home |"
    )
    print("|---|---:|---:|---:|---:|---:|")
    for seeds in ((0, 1), (0, 1, 2, 3)):
        for label, rs in means.items():
            picked = [r for seed, r in rs if seed in seeds]
            if len(picked) != len(seeds):
                continue
            mean = [sum(r[i] for r in picked) / len(picked) for i in range(len(picked[0]))]
            print(
                f"| {label} | {seeds[0]}-{seeds[-1]} | {mean[0]:.2f} | {mean[3]:,.0f} | {mean[5]:.2f} % "
                f"| {mean[7]:.1f} % |"
            )


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else RECORD)
