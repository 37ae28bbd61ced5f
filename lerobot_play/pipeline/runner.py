"""Run the stage graph: skip complete stages, resume interrupted ones, run the rest (``jobs`` at a time).

One progress view across stages: a line per stage start/finish with ``[done/N]``, the elapsed time and
an ETA: the runner's own schedule of the remaining stages (:mod:`~lerobot_play.pipeline.schedule`) on the
measured-cost estimates, each rescaled by how the finished stages of its group compared with theirs.
"""

from __future__ import annotations

import os
import shlex
import subprocess
import threading
import time
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from pathlib import Path

from lerobot_play.pipeline import executors
from lerobot_play.pipeline.config import PipelineConfig
from lerobot_play.pipeline.costs import estimate_s
from lerobot_play.pipeline.schedule import critical_path_s, makespan_s
from lerobot_play.pipeline.stages import Condition, Stage
from lerobot_play.pipeline.state import Decision, clear_output, decide, mark_complete, mark_started

LOG_TAIL_CHARS = 4000
"""Characters of a failed stage's log shown in the error."""


class StageError(RuntimeError):
    """A stage failed; the message names it, its command and its log."""


def _fmt(seconds: float) -> str:
    seconds = int(round(seconds))
    return (
        f"{seconds // 3600}h{seconds // 60 % 60:02d}m{seconds % 60:02d}s"
        if seconds >= 3600
        else (f"{seconds // 60}m{seconds % 60:02d}s")
    )


def plan_decisions(stages: list[Stage], out: Path, force: list[str]) -> dict[str, Decision]:
    """Skip/resume/run for every stage; a stage whose input is redone is redone too.

    Raises:
        ValueError: for a ``force`` name that is not a stage.
    """
    names = {s.name for s in stages}
    unknown = sorted(set(force) - names)
    if unknown:
        raise ValueError(f"force: unknown stage(s) {unknown}; stages are {sorted(names)}")
    decisions: dict[str, Decision] = {}
    for stage in stages:
        decision = decide(stage.output, stage.fingerprint, force=stage.name in force)
        if decision is Decision.SKIP and any(decisions[d] is not Decision.SKIP for d in stage.deps):
            decision = Decision.RUN
        decisions[stage.name] = decision
    return decisions


def subprocess_env(cfg: PipelineConfig) -> dict[str, str]:
    """The stage processes' environment: thread counts pinned, Hub offline unless the user set it."""
    threads = str(cfg.torch_threads)
    env = {**os.environ, "OMP_NUM_THREADS": threads, "MKL_NUM_THREADS": threads}
    env.setdefault("HF_HUB_OFFLINE", "1")
    env.setdefault("MUJOCO_GL", "egl")
    return env


def log_path(stage: Stage) -> Path:
    """Where a command stage's stdout/stderr go (next to its output)."""
    return stage.output.with_name(stage.output.name + ".log")


def _run_command(stage: Stage, decision: Decision, cfg: PipelineConfig, out: Path, say) -> None:
    command = stage.command
    resume = stage.resume_command
    resumable = resume is not None and stage.output.exists()
    if stage.group.startswith("train"):
        if resume is None:  # the train stages are built with one (stages.py)
            raise ValueError(f"stage {stage.name!r}: a train stage without a resume command")
        if not Path(resume[1].split("=", 1)[1]).is_file():
            resumable = False  # lerobot-train resumes from a checkpoint; none was saved yet
    if decision is Decision.RESUME and resumable and resume is not None:
        command = resume
        say(f"  resuming {stage.name} with its own resume: {shlex.join(command)}")
    else:
        clear_output(stage.output, out)
    with open(log_path(stage), "a") as log:
        log.write(f"\n$ {shlex.join(command)}\n")
        log.flush()
        proc = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, env=subprocess_env(cfg))
    if proc.returncode != 0:
        tail = log_path(stage).read_text()[-LOG_TAIL_CHARS:]
        raise StageError(
            f"stage {stage.name!r} failed (exit {proc.returncode}): {shlex.join(command)}\n"
            f"log: {log_path(stage)}\n...{tail}"
        )


class Runner:
    """Runs ``stages`` of ``cfg`` into ``out``; ``say`` prints progress lines."""

    def __init__(
        self, cfg: PipelineConfig, out: Path, stages: list[Stage], conditions: list[Condition], say=print
    ):
        self.cfg, self.out, self.stages, self.conditions = cfg, out, stages, conditions
        self.by_name = {s.name: s for s in stages}
        self.estimates = {s.name: estimate_s(s.group, cfg, s.command) for s in stages}
        self.say = say
        self.lock = threading.Lock()
        self.finished: list[str] = []
        self.actual: dict[str, float] = {}
        self.started: dict[str, float] = {}  # running or finished stage -> its start (monotonic)
        self.start = time.monotonic()
        self.decisions: dict[str, Decision] = {}
        self.priority = self._critical_path()

    def _critical_path(self) -> dict[str, float]:
        """Estimated seconds from each stage's start to the end of its longest chain of dependents."""
        return critical_path_s(self.stages, self.estimates)

    def rescaled_estimates(self) -> dict[str, float]:
        """Each stage's estimate times the measured/estimated ratio of the finished stages of its group
        (all finished stages where none of its group has run yet; 1 before any has). Resumed stages do not
        count. Call under ``self.lock`` while the runner runs."""
        # a resumed stage's time is only what was left of it: it says nothing of its group's speed
        resumed = [n for n, d in self.decisions.items() if d is Decision.RESUME]
        ran = [n for n in self.actual if self.estimates[n] > 0 and n not in resumed]
        overall = sum(self.actual[n] for n in ran) / sum(self.estimates[n] for n in ran) if ran else 1.0
        ratios: dict[str, float] = {}
        for group in {self.by_name[n].group for n in ran}:
            names = [n for n in ran if self.by_name[n].group == group]
            ratios[group] = sum(self.actual[n] for n in names) / sum(self.estimates[n] for n in names)
        return {s.name: self.estimates[s.name] * ratios.get(s.group, overall) for s in self.stages}

    def eta_s(self) -> float:
        """Seconds left: the runner's schedule of the unfinished stages on the rescaled estimates, the
        running ones holding their slots for what is left of theirs. Call under ``self.lock`` while the
        runner runs."""
        durations = self.rescaled_estimates()
        now = time.monotonic()
        running = {
            n: max(0.0, durations[n] - (now - t0)) for n, t0 in self.started.items() if n not in self.finished
        }
        return makespan_s(self.stages, durations, self.cfg.jobs, self.priority, self.finished, running)

    def _progress(self, text: str) -> None:
        with self.lock:
            done, total = len(self.finished), len(self.stages)
            elapsed = time.monotonic() - self.start
            self.say(f"[{done}/{total} | elapsed {_fmt(elapsed)} | ETA {_fmt(self.eta_s())}] {text}")

    def _execute(self, stage: Stage, decision: Decision) -> float:
        t0 = time.monotonic()
        with self.lock:
            self.started[stage.name] = t0
        self._progress(
            f"{stage.name}: start ({decision.value}, ~{_fmt(self.estimates[stage.name])})\n  $ "
            + shlex.join(stage.command)
        )
        if decision is Decision.RUN and stage.kind != "command":
            clear_output(stage.output, self.out)
        mark_started(stage.output, stage.fingerprint, {"command": stage.command, "deps": stage.deps})
        if stage.kind == "command":
            _run_command(stage, decision, self.cfg, self.out, self.say)
        else:
            executors.run_in_process(stage, self)
        seconds = time.monotonic() - t0
        mark_complete(stage.output, stage.fingerprint, seconds)
        return seconds

    def run(self) -> dict[str, Decision]:
        """Run every stage not complete; return the decisions taken.

        Raises:
            StageError: when a stage fails (stages already running finish first; nothing else starts).
        """
        decisions = self.decisions = plan_decisions(self.stages, self.out, self.cfg.force)
        for stage in self.stages:
            if decisions[stage.name] is Decision.SKIP:
                self.finished.append(stage.name)
                self._progress(f"{stage.name}: skip (complete, fingerprint {stage.fingerprint})")
        pending = [s for s in self.stages if decisions[s.name] is not Decision.SKIP]
        running: dict[Future, Stage] = {}
        error: BaseException | None = None
        with ThreadPoolExecutor(max_workers=self.cfg.jobs) as pool:
            while pending or running:
                ready = (
                    [s for s in pending if all(d in self.finished for d in s.deps)] if error is None else []
                )
                ready.sort(key=lambda s: -self.priority[s.name])  # longest remaining chain first
                for stage in ready[: self.cfg.jobs - len(running)]:
                    pending.remove(stage)
                    running[pool.submit(self._execute, stage, decisions[stage.name])] = stage
                if not running:
                    break
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    stage = running.pop(future)
                    try:
                        seconds = future.result()
                    except BaseException as err:  # noqa: BLE001 - re-raised after the running stages end
                        error = error or err
                        self._progress(f"{stage.name}: FAILED")
                        continue
                    with self.lock:
                        self.finished.append(stage.name)
                        self.actual[stage.name] = seconds
                    self._progress(f"{stage.name}: done in {_fmt(seconds)}")
        if error is not None:
            raise error
        return decisions
