"""Success statistics of stock ``lerobot-eval`` runs: per-task counts, intervals, averages, tables, charts.

``lerobot-eval`` writes ``eval_info.json`` as ``{"per_task": [{"task_group", "task_id", "metrics":
{"successes": [bool per episode], ...}}], "per_group": {...}, "overall": {...}}``. This module turns it
into one row per task (name, episodes, successes, success %, binomial 95% interval) plus the average
over the evaluated tasks (18 for the full Playroom suite), and draws the rates with their intervals as
error bars.

Task names: LeRobot 0.7 runs each Playroom task as a suite of its own, so an entry's ``task_group`` is the
task's name; in files written by LeRobot 0.6 (one ``playroom`` group) the ``task_id`` indexes the Playroom
task order (:data:`lerobot_play.envs.playroom.config.ALL_TASK_NAMES`: the 18 tasks, then ``chain_2`` ..
``chain_5``) unless another list of names is given. Chain tasks get their own table: chains completed, and the share
of subtasks done (the chain env's reward is 1 per completed subtask, so ``sum_rewards / N``).
:func:`write_sweep_report` turns several runs (e.g. ``--env.ee_perturbation_m`` = 0, 0.1, ..., 0.4)
into success vs. the swept value.

Intervals: ``"wilson"`` (Wilson score; default) or ``"clopper_pearson"`` (exact, conservative), both
computed here from the standard library (no SciPy).

A model's score is :func:`task_average` (the mean of its per-task success rates); over several seeds,
:func:`seed_summary` gives the mean and the sample standard deviation of the scores. The pipeline's
analyses (:mod:`lerobot_play.pipeline.results`) and ``lerobot-play eval-report`` both use these.
"""

from __future__ import annotations

import json
import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from statistics import NormalDist

from lerobot_play.analysis.plots import interval_bar_chart

INTERVALS = ("wilson", "clopper_pearson")
"""Binomial confidence intervals the report can use."""

_METHOD_LABELS = {"wilson": "Wilson", "clopper_pearson": "Clopper-Pearson"}
"""How the tables and charts name each interval."""
_BISECTION_STEPS = 60
"""Bisection steps for a Clopper-Pearson bound (2^-60: far below float resolution of a percentage)."""


@dataclass(frozen=True)
class TaskResult:
    """Success counts of one evaluated task."""

    task_group: str
    task_id: int
    name: str
    episodes: int
    successes: int
    chain_length: int = 0
    """Subtasks per episode for a ``chain_N`` task (0 for a single task)."""
    subtasks_done: float = 0.0
    """Subtasks completed over all episodes (sum of the episodes' summed rewards; chains only)."""

    @property
    def rate(self) -> float:
        """Success fraction in [0, 1]."""
        return self.successes / self.episodes

    @property
    def subtask_rate(self) -> float:
        """Share of the chain's subtasks completed, in [0, 1] (chains only)."""
        return self.subtasks_done / (self.episodes * self.chain_length) if self.chain_length else 0.0


def task_average(results: Sequence[TaskResult]) -> float:
    """Mean of the per-task success rates, in [0, 1] (every task weighs the same).

    Raises:
        ValueError: for no results.
    """
    if not results:
        raise ValueError("task_average: expected at least one task result")
    return sum(r.rate for r in results) / len(results)


def pooled_counts(results: Sequence[TaskResult]) -> tuple[int, int]:
    """(successes, episodes) summed over ``results``."""
    return sum(r.successes for r in results), sum(r.episodes for r in results)


def seed_summary(scores: Sequence[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (0 for one seed) of per-seed scores.

    Raises:
        ValueError: for no scores.
    """
    if not scores:
        raise ValueError("seed_summary: expected at least one score")
    return statistics.fmean(scores), statistics.stdev(scores) if len(scores) > 1 else 0.0


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion, as fractions in [0, 1]."""
    _check_counts(successes, n, confidence)
    z = NormalDist().inv_cdf(0.5 + confidence / 2)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    lower = 0.0 if successes == 0 else max(0.0, centre - half)  # exact 0 / 1 at the edges (no round-off)
    upper = 1.0 if successes == n else min(1.0, centre + half)
    return lower, upper


def _binomial_cdf(k: int, n: int, p: float) -> float:
    """P(X <= k) for X ~ Binomial(n, p), summed in log space."""
    if p <= 0.0:
        return 1.0
    if p >= 1.0:
        return 1.0 if k >= n else 0.0
    log_p, log_q = math.log(p), math.log1p(-p)
    terms = [
        math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1) + i * log_p + (n - i) * log_q
        for i in range(k + 1)
    ]
    top = max(terms)
    return min(1.0, math.exp(top) * sum(math.exp(t - top) for t in terms))


def _bisect(fn, target: float, increasing: bool) -> float:
    """p in [0, 1] with fn(p) = target for a monotone fn."""
    lo, hi = 0.0, 1.0
    for _ in range(_BISECTION_STEPS):
        mid = (lo + hi) / 2
        if (fn(mid) < target) == increasing:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def clopper_pearson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Exact (Clopper-Pearson) interval of a binomial proportion, as fractions in [0, 1]."""
    _check_counts(successes, n, confidence)
    alpha = 1 - confidence
    # lower: P(X >= k | p) = alpha / 2, i.e. CDF(k - 1; p) = 1 - alpha / 2 (CDF decreases in p).
    lower = (
        0.0 if successes == 0 else _bisect(lambda p: _binomial_cdf(successes - 1, n, p), 1 - alpha / 2, False)
    )
    upper = 1.0 if successes == n else _bisect(lambda p: _binomial_cdf(successes, n, p), alpha / 2, False)
    return lower, upper


def binomial_interval(
    successes: int, n: int, method: str = "wilson", confidence: float = 0.95
) -> tuple[float, float]:
    """The ``method`` interval (one of :data:`INTERVALS`) of ``successes`` out of ``n``."""
    if method == "wilson":
        return wilson_interval(successes, n, confidence)
    if method == "clopper_pearson":
        return clopper_pearson_interval(successes, n, confidence)
    raise ValueError(f"interval must be one of {INTERVALS}, got {method!r}")


def _check_counts(successes: int, n: int, confidence: float) -> None:
    if n < 1 or not 0 <= successes <= n:
        raise ValueError(f"need 0 <= successes <= n and n >= 1, got successes={successes}, n={n}")
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")


def default_task_names() -> tuple[str, ...]:
    """The Playroom task order that ``task_id`` indexes (18 tasks, then the chains)."""
    from lerobot_play.envs.playroom.config import ALL_TASK_NAMES

    return ALL_TASK_NAMES


def _chain_length(name: str) -> int:
    prefix, _, n = name.partition("chain_")
    return int(n) if not prefix and n.isdigit() else 0


def load_eval_info(path: Path, task_names: Sequence[str] | None = None) -> list[TaskResult]:
    """Per-task results of a ``lerobot-eval`` ``eval_info.json``.

    Args:
        path: the ``eval_info.json`` file.
        task_names: names indexed by ``task_id`` (default: the Playroom tasks).

    Raises:
        ValueError: naming the entry and field when the file does not have lerobot-eval's format.
    """
    info = json.loads(Path(path).read_text())
    per_task = info.get("per_task") if isinstance(info, dict) else None
    if not isinstance(per_task, list) or not per_task:
        raise ValueError(f"{path}: expected lerobot-eval's eval_info.json with a non-empty 'per_task' list")
    names = tuple(default_task_names() if task_names is None else task_names)
    results = []
    for i, entry in enumerate(per_task):
        successes = entry.get("metrics", {}).get("successes") if isinstance(entry, dict) else None
        if not isinstance(successes, list) or not successes:
            raise ValueError(f"{path}: per_task[{i}].metrics.successes must be a non-empty list of booleans")
        group, task_id = str(entry.get("task_group", "")), entry.get("task_id")
        if group in names:  # LeRobot >= 0.7: one suite per Playroom task, named by the task
            task_id = names.index(group)
        elif not isinstance(task_id, int) or not 0 <= task_id < len(names):
            raise ValueError(
                f"{path}: per_task[{i}] is task_group {group!r}, task_id {task_id!r}; expected a task name as "
                f"the group, or an index into the {len(names)} task names as the id"
            )
        length = _chain_length(names[task_id])
        rewards = entry["metrics"].get("sum_rewards") or [0.0] * len(successes) if length else []
        results.append(
            TaskResult(
                task_group=group,
                task_id=task_id,
                name=names[task_id],
                episodes=len(successes),
                successes=sum(bool(s) for s in successes),
                chain_length=length,
                subtasks_done=float(sum(min(float(r), length) for r in rewards)),
            )
        )
    return sorted(results, key=lambda r: r.task_id)


def markdown_report(results: Sequence[TaskResult], method: str = "wilson", confidence: float = 0.95) -> str:
    """A markdown table, one row per task, then the average over the tasks; chains in a second table."""
    singles = [r for r in results if not r.chain_length]
    chains = [r for r in results if r.chain_length]
    text = _single_table(singles, method, confidence) if singles else ""
    return text + (_chain_table(chains, method, confidence) if chains else "")


def _task_row(r: TaskResult, method: str, confidence: float) -> str:
    """``| name | id | episodes | successes | success % | [interval] |`` of one task."""
    lo, hi = binomial_interval(r.successes, r.episodes, method, confidence)
    return (
        f"| {r.name} | {r.task_id} | {r.episodes} | {r.successes} | {100 * r.rate:.1f} | "
        f"[{100 * lo:.1f}, {100 * hi:.1f}] |"
    )


def _chain_table(results: Sequence[TaskResult], method: str, confidence: float) -> str:
    rows = [
        "",
        f"| chain | id | episodes | chains completed | success % | {round(100 * confidence)}% interval | "
        "subtasks done % |",
        "|---|---:|---:|---:|---:|---|---:|",
    ]
    rows += [f"{_task_row(r, method, confidence)} {100 * r.subtask_rate:.1f} |" for r in results]
    rows += [
        "",
        "Chains: success = every subtask done in order; subtasks done % = completed subtasks / (episodes x N) "
        "(the chain env's summed reward per episode is its number of completed subtasks).",
    ]
    return "\n".join(rows) + "\n"


def _single_table(results: Sequence[TaskResult], method: str, confidence: float) -> str:
    pct = round(100 * confidence)
    label = _METHOD_LABELS.get(method, method)
    rows = [
        f"| task | id | episodes | successes | success % | {pct}% interval ({label}) |",
        "|---|---:|---:|---:|---:|---|",
    ]
    rows += [_task_row(r, method, confidence) for r in results]
    successes, episodes = pooled_counts(results)
    lo, hi = binomial_interval(successes, episodes, method, confidence)
    mean = 100 * task_average(results)
    rows.append(
        f"| **{len(results)}-task average** | | {episodes} | {successes} | **{mean:.1f}** | "
        f"[{100 * lo:.1f}, {100 * hi:.1f}] (pooled) |"
    )
    notes = [
        "",
        f"Average: mean of the per-task success rates over {len(results)} tasks. Its interval is the "
        f"{label} interval of the pooled successes / episodes, which is the interval of the mean when every "
        "task ran the same number of episodes.",
    ]
    return "\n".join(rows + notes) + "\n"


def write_report(
    eval_info: Path,
    output_dir: Path | None = None,
    method: str = "wilson",
    confidence: float = 0.95,
    task_names: Sequence[str] | None = None,
) -> tuple[Path, Path]:
    """Write ``eval_report.md`` and ``eval_report.png`` next to ``eval_info`` (or into ``output_dir``).

    Returns:
        The paths of the markdown file and the PNG.
    """
    binomial_interval(1, 1, method, confidence)  # validate the method and confidence up front
    results = load_eval_info(eval_info, task_names)
    out = Path(output_dir) if output_dir is not None else Path(eval_info).parent
    out.mkdir(parents=True, exist_ok=True)
    md_path, png_path = out / "eval_report.md", out / "eval_report.png"
    title = f"# Evaluation report\n\nSource: `{eval_info}`\n\n![per-task success]({png_path.name})\n\n"
    md_path.write_text(title + markdown_report(results, method, confidence))
    bars = [
        (r.name, r.rate, *binomial_interval(r.successes, r.episodes, method, confidence)) for r in results
    ]
    averaged = [r for r in results if not r.chain_length] or list(results)
    title = f"Success per task, {_interval_words(method, confidence)}"
    average, average_label = task_average(averaged), f"{len(averaged)}-task average"
    interval_bar_chart(bars, png_path, title, average=average, average_label=average_label)
    return md_path, png_path


def _interval_words(method: str, confidence: float) -> str:
    return f"{round(100 * confidence)} % {_METHOD_LABELS.get(method, method)} intervals"


def write_sweep_report(
    values: Sequence[float],
    eval_infos: Sequence[Path],
    output_dir: Path,
    method: str = "wilson",
    confidence: float = 0.95,
    label: str = "ee_perturbation_m",
) -> tuple[Path, Path]:
    """Success vs. a swept env setting: ``sweep_report.md`` + ``sweep_report.png`` in ``output_dir``.

    One ``lerobot-eval`` run per value (e.g. ``--env.ee_perturbation_m=0.2``); per value the single-task
    average (mean of the per-task rates) with the interval of the pooled counts.

    Raises:
        ValueError: if the two lists differ in length or are empty.
    """
    if not values or len(values) != len(eval_infos):
        raise ValueError(
            f"sweep: expected as many values as eval_info files (>= 1), got {len(values)} and {len(eval_infos)}"
        )
    pct, rows, bars = round(100 * confidence), [], []
    for value, path in zip(values, eval_infos, strict=True):
        results = [r for r in load_eval_info(path) if not r.chain_length]
        if not results:
            raise ValueError(f"{path}: no single-task results to sweep over")
        mean = task_average(results)
        k, n = pooled_counts(results)
        lo, hi = binomial_interval(k, n, method, confidence)
        rows.append(
            f"| {value:g} | {len(results)} | {n} | {k} | {100 * mean:.1f} | [{100 * lo:.1f}, {100 * hi:.1f}] |"
        )
        bars.append((f"{value:g}", mean, lo, hi))
    out = Path(output_dir)
    out.mkdir(parents=True, exist_ok=True)
    md_path, png_path = out / "sweep_report.md", out / "sweep_report.png"
    header = [
        f"# Success vs. {label}\n",
        f"![success vs {label}]({png_path.name})\n",
        f"| {label} | tasks | episodes | successes | task-average success % | {pct}% interval (pooled) |",
        "|---:|---:|---:|---:|---:|---|",
    ]
    sources = ["", *(f"- {v:g}: `{p}`" for v, p in zip(values, eval_infos, strict=True))]
    md_path.write_text("\n".join(header + rows + sources) + "\n")
    title = f"Task-average success vs {label}, {_interval_words(method, confidence)}"
    interval_bar_chart(bars, png_path, title, ylabel="task-average success (%)", xlabel=label)
    return md_path, png_path
