# `pre-commit install` once, then every commit runs ruff's lint and format checks on the staged files.
# The rev matches the ruff pin of the dev extra (pyproject.toml; .ci/run checks it); `make lint` runs the
# same checks offline. The type check (`make typecheck`, mypy) is not a hook: .ci/run runs it.
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      - id: ruff-check
      - id: ruff-format
        args: [--check]
