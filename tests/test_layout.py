"""Import rules of the layout, checked on the source: the library does not import its command-line modules."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "lerobot_play"
CLI_MODULES = ("lerobot_play.scripts", "lerobot_play.cli")
"""The command-line layer: it imports the library, never the other way round."""


def imported_modules(path: Path) -> set[str]:
    """Every module ``path`` imports (``import x`` and ``from x import y``, at any depth)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    return names


LIBRARY = sorted(
    p for p in PACKAGE.rglob("*.py") if "scripts" not in p.relative_to(PACKAGE).parts and p.name != "cli.py"
)


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_library_modules_do_not_import_the_cli(path):
    bad = sorted(m for m in imported_modules(path) if m.startswith(CLI_MODULES))
    assert not bad, f"{path.relative_to(PACKAGE.parent)} imports the command-line layer: {bad}"
