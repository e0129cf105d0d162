"""The hostile corpus (tests/hostile): every case run through the ``mrrt`` command, checked
against the outcome the contract requires (docs/cli.md): the exit status, at most one line on
stderr (exactly one for bad input and interrupts) holding the case's words, no traceback or
panic, within its time; every path a plan returns sampled densely and checked with numpy
against the obstacles, the nodes, the grid's cells and the bounds; the input files left as
they were. The cases listed in tests/hostile/known_failures.txt must still fail (the list is
kept honest), all others must pass. The generator must reproduce the committed corpus."""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml

import mrrt
from mrrt import cli
from mrrt.cli import main

pytestmark = pytest.mark.cli

HOSTILE = Path(__file__).resolve().parents[1] / "hostile"
sys.path.insert(0, str(HOSTILE))
import pathcheck  # noqa: E402

CASES: list[dict[str, Any]] = json.loads((HOSTILE / "cases.json").read_text(encoding="utf-8"))
KNOWN: dict[str, str] = dict(
    line.split("\t", 1)
    for line in (HOSTILE / "known_failures.txt").read_text(encoding="utf-8").splitlines()
    if line.strip() and not line.startswith("#")
)
#: Seconds a case may take unless it says otherwise.
DEFAULT_SECONDS = 5.0
#: After this, a run in process is interrupted (SIGINT) and reported as a hang.
GUARD_SECONDS = 30.0
#: Memory a case run as its own process may take (bytes of address space).
MEMORY_LIMIT = 6 * 2**30
#: Options whose value names a file the command writes.
OUTPUT_FLAGS = {"--out", "--plot", "--save-scenario", "--poses-out", "--nav-path", "--gif"}
OUTPUT_FLAGS |= {"--mp4", "-o", "--output", "--report"}


@pytest.fixture(scope="session")
def workdir() -> Iterator[Path]:
    """A folder in memory (thousands of small files are made and removed) holding a copy of
    the corpus to run in, so that no case can change the committed files, and each case's
    temporary folder."""
    shm = "/dev/shm" if os.path.isdir("/dev/shm") else None
    base = Path(tempfile.mkdtemp(prefix="mrrt-hostile-", dir=shm))
    shutil.copytree(HOSTILE / "corpus", base / "corpus", symlinks=True)
    yield base
    shutil.rmtree(base, ignore_errors=True)


@pytest.fixture(scope="session")
def one_parser() -> Iterator[None]:
    """The command's argument parser built once for every case (building it is most of the
    time of a case refused at once; parsing never changes it)."""
    build = cli._parser
    parser = build()
    cli._parser = lambda: parser
    yield
    cli._parser = build


@pytest.mark.parametrize("case", CASES, ids=[c["id"] for c in CASES])
def test_case(case: dict[str, Any], workdir: Path, one_parser, capfd, monkeypatch) -> None:
    tmp = workdir / "cases" / case["id"]
    tmp.mkdir(parents=True)
    problems = run_case(case, workdir / "corpus", tmp, capfd, monkeypatch)
    if case["id"] in KNOWN:
        assert problems, f"{case['id']} now meets the contract: take it off known_failures.txt"
    else:
        assert not problems, f"{case['id']} ({case['probe']}):\n  " + "\n  ".join(problems)


def test_a_bool_seed_is_refused() -> None:
    # plan(seed=True) planned with seed 1: a bool is an int to Python.
    scenario = mrrt.Scenario.from_dict(json.loads((HOSTILE / "corpus/base/base.json").read_text()))
    for seed in (True, False):
        with pytest.raises(mrrt.ParameterError, match="seed"):
            mrrt.plan(scenario, seed=seed)


@pytest.mark.parametrize("name", ["[1,   2]", "[[1, 2],  [3,4]]", '{"a": [1,   2]}', "1e5"])
@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_a_name_that_looks_like_data_comes_back_exactly(tmp_path: Path, name: str, suffix: str):
    # The JSON writer flattened lists with a regex over the whole text, so the name "[1,   2]"
    # came back as "[1, 2]"; YAML wrote the text 1e5 bare, which reads back as a number.
    data = json.loads((HOSTILE / "corpus/base/base.json").read_text())
    scenario = mrrt.Scenario.from_dict({**data, "name": name})
    path = tmp_path / f"s{suffix}"
    scenario.save(path)
    assert mrrt.Scenario.load(path).name == name
    assert json.loads(scenario.to_json())["name"] == name


def test_the_path_check_sees_a_path_through_an_obstacle_a_cell_or_a_wall() -> None:
    args = pathcheck._plan_args(["plan", str(HOSTILE / "corpus/base/base.json")])
    world = pathcheck._world(args, HOSTILE / "corpus")

    def result(*points: list[float]) -> dict[str, Any]:
        pieces = [{"type": "line", "points": [a, b]} for a, b in zip(points, points[1:])]
        return {"status": "exact", "pieces": pieces}

    assert pathcheck.check_path(result([2, 5], [2, 11.5], [18, 11.5], [18, 6]), world) == []
    through = pathcheck.check_path(result([2, 5], [10, 3], [18, 6]), world)  # a disk centre
    assert any("inside the disk" in p for p in through), through
    wall = pathcheck.check_path(result([2, 5], [2, 11.9], [18, 11.9], [18, 6]), world)
    assert any("outside the bounds" in p for p in wall), wall
    bezier = {"type": "quad_bezier", "points": [[2, 5], [10, 1], [18, 6]]}
    assert pathcheck.check_path({"status": "exact", "pieces": [bezier]}, world)
    cells = pathcheck._cells_from_rows(["....", ".#..", "...."], 1.0, [0.0, 0.0])
    grid = {**world, "bounds": [0.0, 0.0, 4.0, 3.0], "rr": 0.2, "disks": world["disks"][:0]}
    grid.update(cells=cells, start=[0.5, 1.5], goal=[3.5, 1.5])
    assert pathcheck.check_path(result([0.5, 1.5], [3.5, 1.5]), grid)
    assert pathcheck.check_path(result([0.5, 1.5], [0.5, 2.5], [3.5, 2.5], [3.5, 1.5]), grid) == []


def test_known_failures_are_cases() -> None:
    ids = {c["id"] for c in CASES}
    assert sorted(set(KNOWN) - ids) == []
    assert all(KNOWN.values()), "each known failure says what is observed"


def test_corpus_is_small() -> None:
    files = [p for p in (HOSTILE / "corpus").rglob("*") if p.is_file()]
    total = sum(p.stat().st_size for p in files) + (HOSTILE / "cases.json").stat().st_size
    assert len(CASES) >= 600
    assert total < 4 * 2**20, f"{total:,} bytes"


def test_generator_reproduces_the_corpus(tmp_path: Path) -> None:
    spec = importlib.util.spec_from_file_location("make_corpus", HOSTILE / "make_corpus.py")
    assert spec is not None and spec.loader is not None
    generator = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generator)
    generator.build(tmp_path)
    assert (tmp_path / "cases.json").read_bytes() == (HOSTILE / "cases.json").read_bytes()
    made = _tree(tmp_path / "corpus")
    committed = _tree(HOSTILE / "corpus")
    assert sorted(made) == sorted(committed)
    assert [k for k in made if made[k] != committed[k]] == []


def _tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


# --- running a case --------------------------------------------------------------------------


def run_case(case: dict[str, Any], corpus: Path, tmp: Path, capfd, monkeypatch) -> list[str]:
    """Run one case; the ways it breaks the contract (none when it meets it)."""
    monkeypatch.chdir(corpus)
    sub = lambda text: text.replace("{tmp}", str(tmp))  # noqa: E731
    for step in case.get("setup", []):
        _setup({k: sub(v) if isinstance(v, str) else v for k, v in step.items()}, corpus)
    argv = [sub(a) for a in case["argv"]]
    watched = [Path(p) for p in _inputs(argv) + [sub(p) for p in case.get("unchanged", [])]]
    before = {p: _digest(p) for p in watched}
    if case.get("mode") == "subprocess":
        code, err, seconds = _run_process(argv, corpus, case)
    else:
        code, err, seconds = _run_in_process(argv, capfd)
    problems = _judge(case, code, err, seconds)
    changed = [p for p, digest in before.items() if _digest(p) != digest]
    problems += [f"{p} was changed (an input must never be overwritten)" for p in changed]
    if code == 0 and argv and argv[0] == "plan" and not changed:
        try:
            problems += pathcheck.check_plan(argv, corpus)
        except Exception as e:
            problems.append(f"the path could not be checked: {type(e).__name__}: {e}")
    saved = case.get("saved")
    if saved and code in (0, 1):
        problems += _check_saved_name(Path(sub(saved["path"])), saved["name"])
    return problems


def _setup(step: dict[str, Any], corpus: Path) -> None:
    if "sparse" in step:
        with open(step["sparse"], "wb") as f:
            f.truncate(step["size"])
    elif "fifo" in step:
        os.mkfifo(step["fifo"])
    elif "symlink" in step:
        os.symlink(step["symlink"], step["to"])
    elif "mkdir" in step:
        os.makedirs(step["mkdir"])
    elif "copy" in step:
        shutil.copyfile(corpus / step["copy"], step["to"])
    elif "write" in step:
        Path(step["write"]).write_text(step["text"], encoding="utf-8")
    else:
        raise AssertionError(f"unknown setup step {step}")


def _inputs(argv: list[str]) -> list[str]:
    """The regular files the command line names other than as an output's value."""
    out = []
    for i, a in enumerate(argv):
        if i > 0 and argv[i - 1] in OUTPUT_FLAGS:
            continue
        try:
            if a and not a.startswith("-") and Path(a).is_file() and not Path(a).is_symlink():
                out.append(a)
        except OSError:  # a name too long to be a file
            continue
    return out


def _digest(p: Path) -> str | None:
    try:
        if not p.is_file() or p.stat().st_size > 2**26:
            return "not a regular file" if p.exists() else None
        return hashlib.sha256(p.read_bytes()).hexdigest()
    except OSError:
        return None


def _run_in_process(argv: list[str], capfd) -> tuple[Any, str, float]:
    """``mrrt.cli.main(argv)`` with stdout and stderr captured at the file descriptors (a
    panic's message is written there), warnings shown as the command shows them, and a
    watchdog that interrupts a run still going after GUARD_SECONDS."""
    capfd.readouterr()
    running = threading.Event()
    running.set()

    def interrupt() -> None:
        if running.is_set():
            os.kill(os.getpid(), signal.SIGINT)

    watchdog = threading.Timer(GUARD_SECONDS, interrupt)
    start = time.perf_counter()
    with warnings.catch_warnings():
        # As the command shows a warning: on stderr (under pytest they would be collected).
        warnings.simplefilter("always")
        warnings.showwarning = _show_warning
        watchdog.start()
        try:
            code: Any = main(argv)
        except SystemExit as e:
            code = e.code
        except BaseException:
            # What Python prints when an exception escapes the command (its exit status is 1).
            traceback.print_exc()
            code = 1
        finally:
            running.clear()
            watchdog.cancel()
    seconds = time.perf_counter() - start
    sys.stdout.flush()
    sys.stderr.flush()
    return code, capfd.readouterr().err, seconds


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def _run_process(argv: list[str], corpus: Path, case: dict[str, Any]) -> tuple[Any, str, float]:
    """``python -m mrrt ARGV`` as its own process, its memory limited, interrupted after
    ``signal_after`` seconds when the case says so."""
    env = dict(os.environ)
    package = str(Path(mrrt.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join([package, env.get("PYTHONPATH", "")])
    limit = case.get("max_seconds", DEFAULT_SECONDS) + 20
    start = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "mrrt", *argv],
        cwd=corpus,
        env=env,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_limit_memory,
    )
    signalled = None
    try:
        if "signal_after" in case:
            try:
                proc.wait(timeout=case["signal_after"])
            except subprocess.TimeoutExpired:
                proc.send_signal(signal.SIGINT)
                signalled = time.perf_counter()
        _, err = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        return None, err + f"\n(killed after {limit} s)", time.perf_counter() - start
    end = time.perf_counter()
    # An interrupted run is timed from the signal: it must stop at once.
    seconds = end - signalled if signalled is not None else end - start
    return proc.returncode, err, seconds


def _judge(case: dict[str, Any], code: Any, err: str, seconds: float) -> list[str]:
    problems = []
    allowed = case["exit"] if isinstance(case["exit"], list) else [case["exit"]]
    if code not in allowed:
        problems.append(f"exit status {code}, the contract requires {allowed}")
    lines = err.splitlines()
    if code in (2, 130) and len(lines) != 1:
        problems.append(f"{len(lines)} lines on stderr, the contract requires exactly one")
    elif len(lines) > 1:
        problems.append(f"{len(lines)} lines on stderr, at most one is allowed")
    for bad in ("Traceback", "panicked", "RUST_BACKTRACE"):
        if bad in err:
            problems.append(f"stderr holds {bad!r}")
    for needle in case["stderr"]:
        if needle not in err:
            problems.append(f"stderr does not say {needle!r}")
    limit = case.get("max_seconds", DEFAULT_SECONDS)
    if seconds > limit:
        problems.append(f"took {seconds:.2f} s, more than {limit} s")
    if problems:
        shown = err if len(err) < 600 else f"{err[:300]} ... {err[-300:]}"
        problems.append(f"stderr: {shown!r}")
    return problems


def _check_saved_name(path: Path, name: str) -> list[str]:
    try:
        data = pathcheck.parse(path)
    except (OSError, ValueError, yaml.YAMLError) as e:
        return [f"{path} cannot be read back ({e})"]
    if not isinstance(data, dict) or data.get("name") != name:
        got = data.get("name") if isinstance(data, dict) else data
        return [f"{path.name} holds the name {str(got)[:80]!r}, not {name[:80]!r}"]
    return []
