"""The hostile corpus (tests/hostile): every case run through the ``mrrt`` command, checked
against the outcome the contract requires (docs/cli.md): the exit status, at most one line on
stderr (exactly one for bad input and interrupts) holding the case's words, no traceback or
panic, within its time; every path a plan returns sampled densely and checked with numpy
against the obstacles, the nodes, the grid's cells and the bounds; the input files left as
they were. The cases listed in tests/hostile/known_failures.txt must still fail (the list is
kept honest), all others must pass. The generator must reproduce the committed corpus."""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import json
import math
import os
import re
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

import numpy as np
import pytest
import yaml

import mrrt
from mrrt import cli
from mrrt.cli import main

pytestmark = pytest.mark.cli

HOSTILE = Path(__file__).resolve().parents[1] / "hostile"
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
            problems += _check_plan(argv, corpus)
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
        data = _parse(path)
    except (OSError, ValueError, yaml.YAMLError) as e:
        return [f"{path} cannot be read back ({e})"]
    if not isinstance(data, dict) or data.get("name") != name:
        got = data.get("name") if isinstance(data, dict) else data
        return [f"{path.name} holds the name {str(got)[:80]!r}, not {name[:80]!r}"]
    return []


# --- the independent check of a returned path ------------------------------------------------


class _Yaml12(yaml.CSafeLoader):
    """YAML with YAML 1.2's exponents (``1e-3``) read as numbers."""


_Yaml12.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _parse(path: Path) -> Any:
    text = path.read_text(encoding="utf-8").removeprefix("\ufeff")
    if path.suffix.lower() in (".yaml", ".yml"):
        return yaml.load(text, Loader=_Yaml12)
    return json.loads(text)


def _plan_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("command")
    p.add_argument("scenario", nargs="?")
    for flag in ("--start", "--goal"):
        p.add_argument(flag, nargs=2, type=float)
    for flag in ("--robot-radius",):
        p.add_argument(flag, type=float)
    for flag in ("--unknown", "--map", "--world-seed", "--out"):
        p.add_argument(flag)
    args, _ = p.parse_known_args(argv)
    return args


def _check_plan(argv: list[str], corpus: Path) -> list[str]:
    """A plan that found a path: the result file it wrote, checked against the world read
    here from the command line and its files."""
    args = _plan_args(argv)
    if args.out is None or not Path(args.out).is_file():
        return []
    if args.out.startswith("/dev/"):
        return []
    result = json.loads(Path(args.out).read_text(encoding="utf-8"))
    world = _world(args, corpus)
    return check_path(result, world)


def _world(args: argparse.Namespace, corpus: Path) -> dict[str, Any]:
    """Bounds, robot radius, inflated disks and blocked cells of what was planned on."""
    if args.scenario is None:
        seed = int(args.world_seed or 0)
        data = mrrt.Scenario.paper_default(seed=seed, map=args.map or "low_density").to_dict()
        folder = corpus
        cells = None
    else:
        path = Path(args.scenario)
        folder = path.parent
        if path.suffix.lower() == ".map" or _is_nav2(path):
            cells = _read_map(path, args.unknown == "free")
            data = {"bounds": cells["bounds"], "robot": {}}
        else:
            data = _parse(path)
            cells = None
    rr = (data.get("robot") or {}).get("radius", 0.2)
    if args.robot_radius is not None:
        rr = args.robot_radius
    disks = []
    obstacles = data.get("obstacles") or []
    for o in obstacles:
        if isinstance(o, dict):
            disks.append((*o["center"], o["radius"] + rr))
        else:
            disks.append((o[0], o[1], o[2] + rr))
    for key, default in (("static_nodes", 0.1), ("mobile_nodes", 0.2)):
        nodes = data.get(key) or {}
        r = nodes.get("radius")
        for p in nodes.get("positions") or []:
            disks.append((p[0], p[1], (default if r is None else r) + rr))
    grid = data.get("grid")
    if grid:
        if grid.get("rows") is not None:
            cells = _cells_from_rows(
                grid["rows"], grid.get("resolution") or 1.0, grid.get("origin") or [0.0, 0.0]
            )
        else:
            cells = _read_map(folder / grid["file"], grid.get("unknown") == "free")
    return {
        "bounds": [float(b) for b in data["bounds"]],
        "rr": float(rr),
        "disks": np.array(disks, dtype=float).reshape(-1, 3),
        "cells": cells,
        "start": args.start or data.get("start"),
        "goal": args.goal or data.get("goal"),
    }


def _is_nav2(path: Path) -> bool:
    if path.suffix.lower() not in (".yaml", ".yml"):
        return False
    data = _parse(path)
    return isinstance(data, dict) and "image" in data and "format" not in data


def _cells_from_rows(rows: list[str], res: float, origin: list[float]) -> dict[str, Any]:
    blocked = np.array([[ch == "#" for ch in row] for row in rows], dtype=bool)
    return _cells(blocked, float(res), (float(origin[0]), float(origin[1])))


def _cells(blocked: np.ndarray, res: float, origin: tuple[float, float]) -> dict[str, Any]:
    h, w = blocked.shape
    ox, oy = origin
    return {
        "blocked": blocked,
        "res": res,
        "origin": origin,
        "bounds": [ox, oy, ox + w * res, oy + h * res],
    }


def _read_map(path: Path, unknown_free: bool) -> dict[str, Any]:
    """A MovingAI ``.map`` (``@ O T W`` blocked) or a Nav2 map with a PGM or PNG image, read
    by map_server's rule: occupancy ``1 - shade`` (``shade`` with ``negate``), occupied above
    ``occupied_thresh``, free below ``free_thresh``, unknown between."""
    if path.suffix.lower() == ".map":
        lines = path.read_text(encoding="utf-8").splitlines()
        h = int(lines[1].split()[1])
        rows = [line.rstrip("\r") for line in lines[4 : 4 + h]]
        blocked = np.array([[ch in "@OTW" for ch in row] for row in rows], dtype=bool)
        return _cells(blocked, 1.0, (0.0, 0.0))
    meta = _parse(path)
    from PIL import Image

    with Image.open(path.parent / meta["image"]) as image:
        mode = image.mode
        grey = np.asarray(image.convert("I") if mode in ("I", "I;16") else image.convert("L"))
        maxval = 65535.0 if mode.startswith("I") else 255.0
    shade = grey.astype(float) / maxval
    occ = shade if int(meta["negate"]) else 1.0 - shade
    kind = meta.get("mode", "trinary")
    if kind == "raw":
        value = np.round(shade * 255.0)
        occupied, unknown = value == 100, value > 100
    else:
        occupied = occ > float(meta["occupied_thresh"])
        unknown = (
            np.zeros_like(occupied)
            if kind == "scale"
            else ~occupied & ~(occ < float(meta["free_thresh"]))
        )
    blocked = occupied | (unknown & (not unknown_free))
    return _cells(
        blocked, float(meta["resolution"]), (float(meta["origin"][0]), float(meta["origin"][1]))
    )


def _samples(piece: dict[str, Any]) -> np.ndarray:
    """Points along one piece (a line, a quadratic Bezier, an arc), a centimetre apart or
    20,000 in all."""
    if piece["type"] == "arc":
        cx, cy = piece["center"]
        r, a0, a1 = piece["radius"], piece["start_angle"], piece["end_angle"]
        n = int(min(max(math.ceil(abs(a1 - a0) * r / 0.01), 32), 20_000))
        a = np.linspace(a0, a1, n + 1)
        return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])
    p = np.asarray(piece["points"], dtype=float)
    span = float(np.sum(np.hypot(*np.diff(p, axis=0).T)))
    n = int(min(max(math.ceil(span / 0.01), 32), 20_000)) if math.isfinite(span) else 20_000
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    if piece["type"] == "line":
        assert len(p) == 2, piece
        return (1.0 - t) * p[0] + t * p[1]
    assert piece["type"] == "quad_bezier" and len(p) == 3, piece
    return (1.0 - t) ** 2 * p[0] + 2.0 * (1.0 - t) * t * p[1] + t**2 * p[2]


def check_path(result: dict[str, Any], world: dict[str, Any]) -> list[str]:
    """Every sample of the result's pieces inside the bounds shrunk by the robot radius and
    outside every inflated disk and grown cell (minus 1e-9, scaled by the world's size); the
    pieces joined, from the start to the goal."""
    pieces = result.get("pieces") or []
    if result.get("status") != "exact" or not pieces:
        return ["exit 0 but the result has no path"]
    x0, y0, x1, y1 = world["bounds"]
    rr = world["rr"]
    scale = max(1.0, *(abs(v) for v in world["bounds"]))
    tol = 1e-9 * scale
    problems = []
    chunks = [_samples(p) for p in pieces]
    for k in range(1, len(chunks)):
        if np.hypot(*(chunks[k][0] - chunks[k - 1][-1])) > tol:
            problems.append(f"pieces[{k}] does not start where pieces[{k - 1}] ends")
    for name, end, at in (
        ("start", world["start"], chunks[0][0]),
        ("goal", world["goal"], chunks[-1][-1]),
    ):
        if end is not None and np.hypot(*(np.asarray(end, dtype=float) - at)) > tol:
            problems.append(f"the path does not reach the {name} {end}: {at.tolist()}")
    pts = np.concatenate(chunks)
    if not np.isfinite(pts).all():
        return [*problems, "the path holds a non-finite point"]
    out = (pts[:, 0] < x0 + rr - tol) | (pts[:, 0] > x1 - rr + tol)
    out |= (pts[:, 1] < y0 + rr - tol) | (pts[:, 1] > y1 - rr + tol)
    if out.any():
        problems.append(f"{int(out.sum())} samples outside the bounds, e.g. {pts[out][0].tolist()}")
    disks = world["disks"]
    if len(disks):
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        near = disks[
            (disks[:, 0] + disks[:, 2] >= lo[0])
            & (disks[:, 0] - disks[:, 2] <= hi[0])
            & (disks[:, 1] + disks[:, 2] >= lo[1])
            & (disks[:, 1] - disks[:, 2] <= hi[1])
        ]
        for chunk in np.array_split(pts, max(1, len(pts) // 2000)):
            if not len(near):
                break
            gap = (
                np.hypot(chunk[:, None, 0] - near[None, :, 0], chunk[:, None, 1] - near[None, :, 1])
                - near[None, :, 2]
            )
            bad = gap < -tol
            if bad.any():
                i, j = np.argwhere(bad)[0]
                problems.append(
                    f"a sample {chunk[i].tolist()} is {-gap[i, j]:.3g} m inside the disk "
                    f"{near[j].tolist()} (centre, radius grown by the robot's)"
                )
                break
    if world["cells"] is not None:
        problems += _check_cells(pts, world["cells"], rr, tol)
    return problems


def _check_cells(pts: np.ndarray, cells: dict[str, Any], rr: float, tol: float) -> list[str]:
    """Signed distance from each sample to each blocked cell near it (a cell's square; negative
    inside) at least the robot radius."""
    blocked, res = cells["blocked"], cells["res"]
    ox, oy = cells["origin"]
    h, w = blocked.shape
    # Cell indices, clipped first: a sample far from the grid would overflow an int64.
    col = np.clip(np.floor((pts[:, 0] - ox) / res), -1, w).astype(np.int64)
    row_up = np.clip(np.floor((pts[:, 1] - oy) / res), -1, h).astype(np.int64)
    reach = math.ceil(rr / res) + 1
    worst = math.inf
    where = None
    for dc in range(-reach, reach + 1):
        for dr in range(-reach, reach + 1):
            c, ru = col + dc, row_up + dr
            inside = (c >= 0) & (c < w) & (ru >= 0) & (ru < h)
            hit = np.zeros(len(pts), dtype=bool)
            hit[inside] = blocked[h - 1 - ru[inside], c[inside]]
            if not hit.any():
                continue
            cx = ox + (c[hit] + 0.5) * res
            cy = oy + (ru[hit] + 0.5) * res
            dx = np.abs(pts[hit, 0] - cx) - res / 2
            dy = np.abs(pts[hit, 1] - cy) - res / 2
            outside = np.hypot(np.maximum(dx, 0), np.maximum(dy, 0))
            signed = np.where((dx <= 0) & (dy <= 0), np.maximum(dx, dy), outside)
            k = int(np.argmin(signed))
            if signed[k] < worst:
                worst, where = float(signed[k]), pts[hit][k]
    if worst < rr - tol:
        assert where is not None
        return [
            f"a sample {where.tolist()} is {worst:.3g} m from a blocked cell, nearer than "
            f"the robot radius {rr}"
        ]
    return []
