"""docs/architecture.md stays true: every path and type it names exists, and the engine's
modules import one another only in the order its table lists them."""

from __future__ import annotations

import builtins
import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "architecture.md"
CORE = REPO / "crates" / "mrrt-core" / "src"

# Where a relative path in the doc may be rooted.
ROOTS = [REPO, CORE, REPO / "crates" / "mrrt-py" / "src", REPO / "python" / "mrrt"]


def spans() -> list[str]:
    return re.findall(r"`([^`]+)`", DOC.read_text())


def source_text() -> str:
    files = [*REPO.glob("crates/*/src/**/*.rs"), *REPO.glob("python/mrrt/**/*.py")]
    return "\n".join(p.read_text() for p in files)


def test_every_path_named_exists() -> None:
    paths = [s for s in spans() if re.fullmatch(r"[\w./-]+", s) and ("/" in s or "." in s)]
    # Not paths: file format names (`mrrt-result/1`) and dotted Python names.
    paths = [p for p in paths if not re.fullmatch(r"mrrt-[a-z]+/\d+", p)]
    paths = [p for p in paths if not re.fullmatch(r"[\w]+\.[\w]+", p) or p.endswith(".rs")]
    assert len(paths) > 30
    missing = [p for p in paths if not any((r / p.rstrip("/")).exists() for r in ROOTS)]
    assert missing == []


def test_every_type_and_trait_named_exists() -> None:
    names = {s for s in spans() if re.fullmatch(r"[A-Z][A-Za-z]+", s)}
    names -= set(dir(builtins))
    assert {"CollisionChecker", "CoverageQueries", "CornerQueries", "Layer"} <= names
    text = source_text()
    missing = sorted(
        n for n in names if not re.search(rf"\b(struct|trait|enum|class|type) {n}\b", text)
    )
    assert missing == []


def engine_order() -> list[str]:
    """The engine's modules in the order of the doc's table (the first cell of each row)."""
    section = DOC.read_text().split("## The engine", 1)[1].split("\n## ", 1)[0]
    order = []
    for row in re.findall(r"^\| (`[^|]+) \|", section, flags=re.M):
        order += [m.rstrip("/").removesuffix(".rs") for m in re.findall(r"`([^`]+)`", row)]
    return order


def imports_of(module: str) -> set[str]:
    """The crate's top-level modules that `module` names in code (not in comments, not in
    its test modules)."""
    path = CORE / module
    files = sorted(path.rglob("*.rs")) if path.is_dir() else [CORE / f"{module}.rs"]
    # Files that are test modules of their own (`#[cfg(test)] mod name;` in the module
    # above them) hold no code of the module.
    declared = re.compile(r"#\[cfg\(test\)\]\s*(?:pub(?:\([a-z]+\))?\s+)?mod\s+(\w+)\s*;")
    tests = {
        (f.parent if f.name == "mod.rs" else f.parent / f.stem) / f"{name}.rs"
        for f in files
        for name in declared.findall(f.read_text())
    }
    used = set()
    for f in files:
        if f in tests:
            continue
        code = f.read_text().split("#[cfg(test)]", 1)[0]
        for line in code.splitlines():
            if not line.strip().startswith("//"):
                used |= set(re.findall(r"crate::([a-z_]+)", line))
    return used - {module}


def test_engine_modules_import_only_modules_listed_above_them() -> None:
    order = engine_order()
    on_disk = {p.stem for p in CORE.iterdir() if p.name != "lib.rs"}
    assert set(order) == on_disk, "the table lists every module of the crate"
    wrong = []
    for i, module in enumerate(order):
        below = set(order[i:]) - {module}
        wrong += [f"{module} imports {m}" for m in sorted(imports_of(module) & below)]
    assert wrong == []
