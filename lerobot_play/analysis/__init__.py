"""Analyses of play data and evaluation runs: what the CLIs and the pipeline report compute and draw.

- :mod:`~lerobot_play.analysis.coverage`: the paper's state-space coverage (quantised env-state cells),
  cumulative over hours of play per source.
- :mod:`~lerobot_play.analysis.success`: per-task success of ``lerobot-eval`` runs, binomial intervals,
  task averages over tasks and seeds, and their markdown tables.
- :mod:`~lerobot_play.analysis.plots`: the figures (matplotlib).

Importing this package imports nothing heavy: matplotlib and LeRobot are imported where they are used.
"""
