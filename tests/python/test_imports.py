"""The package's import graph, read from the source with ``ast``: it has no cycle (imports
inside functions count: they must not hide one; imports under ``if TYPE_CHECKING:`` do not,
as they never run), the library outside ``mrrt.bench`` imports nothing from the benchmark
when it is imported, and the OMPL runners load on first use."""

from __future__ import annotations

import ast
from pathlib import Path

import mrrt

PACKAGE = Path(mrrt.__file__).parent


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = ["mrrt", *path.relative_to(PACKAGE).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()
# Compiled modules (the core's binding), known by their stubs: imported, never importing.
COMPILED = {f"mrrt.{p.stem}" for p in PACKAGE.glob("*.pyi")}


def _is_type_checking(test: ast.expr) -> bool:
    """Whether an ``if`` tests ``TYPE_CHECKING`` (or ``typing.TYPE_CHECKING``)."""
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(name: str, path: Path, *, top_level_only: bool) -> set[str]:
    """The package's modules that module ``name`` imports (all of them, or only those its
    body imports when the module itself is imported)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    type_only = {
        id(n)
        for block in ast.walk(tree)
        if isinstance(block, ast.If) and _is_type_checking(block.test)
        for stmt in block.body
        for n in ast.walk(stmt)
    }
    nodes = [n for n in ast.walk(tree) if id(n) not in type_only]
    if top_level_only:  # statements run at import time: the body and its if/try blocks
        stack, nodes = list(tree.body), []
        while stack:
            node = stack.pop()
            if id(node) in type_only:
                continue
            nodes.append(node)
            if isinstance(node, (ast.If, ast.Try)):
                stack += [*node.body, *node.orelse, *getattr(node, "finalbody", [])]
                stack += [s for h in getattr(node, "handlers", []) for s in h.body]
    found: set[str] = set()
    for node in nodes:
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")
            if node.level:
                base = base[: len(base) - node.level + 1]
                target = ".".join([*base, *([node.module] if node.module else [])])
            else:
                target = node.module or ""
            for a in node.names:
                sub = f"{target}.{a.name}"
                found.add(sub if sub in MODULES or sub in COMPILED else target)
    return {m for m in found if m in MODULES and m != name}


def test_the_import_graph_has_no_cycle():
    graph = {m: _imports(m, p, top_level_only=False) for m, p in MODULES.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for n in sorted(graph[m]):
            assert state.get(n) != 1, "import cycle: " + " -> ".join([*path, m, n])
            if n not in state:
                visit(n, [*path, m])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [])


def test_the_library_imports_nothing_from_the_benchmark():
    for m, p in MODULES.items():
        if m == "mrrt.bench" or m.startswith("mrrt.bench."):
            continue
        bench = {n for n in _imports(m, p, top_level_only=True) if n.startswith("mrrt.bench")}
        assert not bench, f"{m} imports {sorted(bench)} when it is imported"


def test_the_ompl_runners_load_on_first_use():
    runners = {"mrrt.bench.ompl_native", "mrrt.bench.ompl_py", "mrrt.bench.ompl_dubins"}
    for m, p in MODULES.items():
        if m not in runners and not m.startswith("mrrt.bench._ompl"):
            loaded = runners & _imports(m, p, top_level_only=True)
            assert not loaded, f"{m} imports {sorted(loaded)} when it is imported"


def test_the_graph_is_read_right():
    # The checks above are only as good as the edges they see.
    def imports(m: str, top_level_only: bool) -> set[str]:
        return _imports(m, MODULES[m], top_level_only=top_level_only)

    assert {"mrrt._convert", "mrrt.scenario"} <= imports("mrrt.sim", True)
    assert "mrrt.bench.runner" in imports("mrrt.cli", False)
    assert "mrrt.bench.runner" not in imports("mrrt.cli", True)
    assert "mrrt" in imports("mrrt.bench.runner", True)  # from .. import __version__
    # Results and scenarios draw themselves by importing the plots on first use; the plots
    # name them only for type checking.
    assert "mrrt.plot" in imports("mrrt.api", False)
    assert "mrrt.plot" not in imports("mrrt.api", True)
    assert not {"mrrt.api", "mrrt.scenario"} & imports("mrrt.plot", False)
