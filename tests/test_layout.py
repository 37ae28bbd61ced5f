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


EXPERIMENTS = Path(__file__).resolve().parents[1] / "experiments"


def _is_private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _root_name(node: ast.expr) -> str | None:
    """The name an attribute chain starts from (``torch`` for ``torch.ops.mkldnn._x``), else None."""
    while isinstance(node, ast.Attribute | ast.Call | ast.Subscript):
        node = node.func if isinstance(node, ast.Call) else node.value
    return node.id if isinstance(node, ast.Name) else None


def private_uses(path: Path, allowed_roots: tuple[str, ...] = ()) -> list[str]:
    """Private names (``_x``) of other objects that ``path`` imports or reads (``self._x`` is its own;
    attribute chains that start from a name in ``allowed_roots`` are not looked at)."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("lerobot_play"):
            names = node.module.split(".") + [alias.name for alias in node.names]
            found += [f"line {node.lineno}: {name}" for name in names if _is_private(name)]
        if not (isinstance(node, ast.Attribute) and _is_private(node.attr)):
            continue
        root = _root_name(node.value)
        own = isinstance(node.value, ast.Name) and node.value.id == "self"
        if not own and root not in allowed_roots:
            found.append(f"line {node.lineno}: .{node.attr}")
    return found


@pytest.mark.parametrize(
    "path", sorted(EXPERIMENTS.rglob("*.py")), ids=lambda p: str(p.relative_to(EXPERIMENTS))
)
def test_experiments_use_only_public_names(path):
    assert not private_uses(path), (
        f"{path.relative_to(EXPERIMENTS.parent)} uses private names: {private_uses(path)}"
    )


BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.mark.parametrize("path", sorted(BENCHMARKS.glob("*.py")), ids=lambda p: p.name)
def test_benchmarks_use_only_public_names_of_the_package(path):
    """As the experiments; torch's own private helpers (``torch.ops.mkldnn._x``) are not the package's."""
    uses = private_uses(path, allowed_roots=("torch",))
    assert not uses, f"{path.relative_to(BENCHMARKS.parent)} uses private names: {uses}"
