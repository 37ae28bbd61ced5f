"""The pipeline's wall time as the runner would spend it: its scheduling rule simulated on stage durations.

:class:`~lerobot_play.pipeline.runner.Runner` starts, whenever a job slot is free, the ready stage (all its
deps finished) with the longest estimated chain ahead of it. :func:`makespan_s` replays that rule on given
durations, so the plan (``--dry_run=true``) and the running ETA are the time of that schedule, not the sum of
the stage times divided by the jobs (which ignores the chain Play-BC -> clone -> merge -> LMP -> eval that
waits however many jobs are free).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from lerobot_play.pipeline.stages import Stage


def critical_path_s(stages: Sequence[Stage], durations: Mapping[str, float]) -> dict[str, float]:
    """Seconds from each stage's start to the end of its longest chain of dependents (stages in graph
    order: every stage after its deps)."""
    longest: dict[str, float] = {}
    for stage in reversed(stages):
        after = [longest[s.name] for s in stages if stage.name in s.deps]
        longest[stage.name] = durations[stage.name] + max(after, default=0.0)
    return longest


def makespan_s(
    stages: Sequence[Stage],
    durations: Mapping[str, float],
    jobs: int,
    priority: Mapping[str, float],
    done: Iterable[str] = (),
    running: Mapping[str, float] | None = None,
) -> float:
    """Seconds until every stage not in ``done`` has finished, scheduled as the runner does.

    Args:
        stages: the stage graph.
        durations: seconds each stage takes.
        jobs: stages at once.
        priority: the order among ready stages (higher first): the runner's critical-path estimates.
        done: stages already finished (or skipped).
        running: stages already running -> the seconds they have left; they hold their job slots.

    Raises:
        ValueError: ``jobs`` < 1, or a stage whose deps can never finish (a dep outside ``stages``).
    """
    if jobs < 1:
        raise ValueError(f"jobs: expected >= 1, got {jobs}")
    finished = set(done)
    ends = dict(running or {})  # stage -> its end time (from now)
    pending = [s for s in stages if s.name not in finished and s.name not in ends]
    now = 0.0
    while pending or ends:
        ready = sorted(
            (s for s in pending if all(d in finished for d in s.deps)), key=lambda s: -priority[s.name]
        )
        for stage in ready[: max(0, jobs - len(ends))]:
            pending.remove(stage)
            ends[stage.name] = now + durations[stage.name]
        if not ends:
            raise ValueError(f"stages {[s.name for s in pending]} wait on deps that never finish")
        now = min(ends.values())
        for name in [n for n, end in ends.items() if end == now]:  # as the runner takes all done at once
            del ends[name]
            finished.add(name)
    return now
