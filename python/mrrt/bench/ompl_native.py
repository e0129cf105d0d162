"""OMPL in C++ (Debian's ``libompl-dev``): the native anchor of the benchmark.

The planners run in a small program of ours, ``mrrt_ompl_bench.cpp``, shipped with the package
(``mrrt/bench/native/``, with its two headers), which this module compiles on first use with
``g++`` and ``pkg-config`` and caches under ``~/.cache/mrrt/`` (``$MRRT_CACHE_DIR`` or
``$XDG_CACHE_HOME/mrrt`` when set). Nothing is compiled or imported at import time; OMPL is
never needed by mrrt itself. Install it with::

    apt-get install -y --no-install-recommends libompl-dev libboost-serialization-dev \\
        libboost-filesystem-dev libboost-system-dev

The program's source is the package's own copy, or ``$MRRT_OMPL_BENCH_SRC`` (the ``.cpp``
file or its folder) when set, to try a modified program.

Use::

    from mrrt.bench import ompl_native
    ok, why = ompl_native.available()  # the first call compiles the program (about 20 s)
    records = ompl_native.run_batch([scenario], "RRTConnect", seeds=[0, 1], time_limit=1.0,
                                    simplify=True)

One process runs the whole batch; each run re-seeds OMPL before it builds anything, so a run
depends on its own seed only (the program's header says how).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ._ompl_common import (
    PLANNERS,
    OmplUnavailableError,
    ProblemLike,
    check_args,
    check_motion,
    record,
    resolution,
    rrt_default,
    world,
)

__all__ = ["PLANNERS", "OmplUnavailableError", "available", "binary", "run_batch"]

BACKEND = "native"
SOURCE = "mrrt_ompl_bench.cpp"
HEADERS = ("cell_grid.h", "disk_grid.h", "json_lines.h", "ompl_glue.h")
INSTALL_HINT = (
    "apt-get install -y --no-install-recommends libompl-dev libboost-serialization-dev "
    "libboost-filesystem-dev libboost-system-dev"
)


def cache_dir() -> Path:
    """Where the compiled program is kept."""
    if os.environ.get("MRRT_CACHE_DIR"):
        return Path(os.environ["MRRT_CACHE_DIR"])
    if os.environ.get("XDG_CACHE_HOME"):
        return Path(os.environ["XDG_CACHE_HOME"]) / "mrrt"
    return Path.home() / ".cache" / "mrrt"


def source_path(source: str = SOURCE) -> Path | None:
    """The source file of program ``source`` (this module's, or :mod:`.ompl_dubins`'s
    ``mrrt_ompl_dubins.cpp``), or ``None`` when it cannot be found. ``$MRRT_OMPL_BENCH_SRC``
    names a file for this module's program; a folder, for either."""
    given = os.environ.get("MRRT_OMPL_BENCH_SRC")
    if given:
        p = Path(given)
        if p.is_dir():
            p = p / source
        elif source != SOURCE:
            p = p.parent / source
        return p if p.is_file() else None
    p = Path(__file__).resolve().parent / "native" / source
    return p if p.is_file() else None


def _command(args: Sequence[str]) -> tuple[int, str, str]:
    try:
        done = subprocess.run(list(args), capture_output=True, text=True, check=False, timeout=300)
    except OSError as e:
        return 127, "", str(e)
    return done.returncode, done.stdout, done.stderr


def compile_flags() -> list[str]:
    """``pkg-config --cflags --libs ompl`` without the bogus ``-L_link_dirs-NOTFOUND`` that
    Debian's ompl.pc (1.5.2) emits."""
    code, out, err = _command(["pkg-config", "--cflags", "--libs", "ompl"])
    if code != 0:
        raise OmplUnavailableError(
            f"pkg-config finds no OMPL ({err.strip() or 'no ompl.pc'}); install it: {INSTALL_HINT}"
        )
    return [f for f in out.split() if "NOTFOUND" not in f]


def _missing(source: str) -> str | None:
    """Why the program cannot be built here, or ``None``."""
    for tool in ("g++", "pkg-config"):
        if shutil.which(tool) is None:
            return f"{tool} is not installed"
    if _command(["pkg-config", "--exists", "ompl"])[0] != 0:
        return f"OMPL's development files are not installed; install them: {INSTALL_HINT}"
    if source_path(source) is None:
        if os.environ.get("MRRT_OMPL_BENCH_SRC"):
            return f"MRRT_OMPL_BENCH_SRC={os.environ['MRRT_OMPL_BENCH_SRC']} holds no {source}"
        return f"{source} is missing from the installed package; reinstall mrrt"
    return None


def binary(rebuild: bool = False, source: str = SOURCE) -> Path:
    """The compiled program ``source`` (a ``.cpp`` file of ``native/`` including
    :data:`HEADERS`), built first if the cache has none for this source, compiler and OMPL (or
    when ``rebuild``). Raises :class:`OmplUnavailableError` when it cannot be built."""
    why = _missing(source)
    if why is not None:
        raise OmplUnavailableError(f"native OMPL benchmark unavailable: {why}")
    src = source_path(source)
    assert src is not None
    flags = compile_flags()
    key = hashlib.sha256()
    for name in (source, *HEADERS):
        p = src.parent / name
        key.update(name.encode() + b"\0" + (p.read_bytes() if p.is_file() else b""))
    key.update(" ".join(flags).encode())
    key.update(_command(["g++", "--version"])[1].encode())
    key.update(_command(["pkg-config", "--modversion", "ompl"])[1].encode())
    out = cache_dir() / f"{Path(source).stem}-{key.hexdigest()[:16]}"
    if out.is_file() and not rebuild:
        return out
    out.parent.mkdir(parents=True, exist_ok=True)
    # Build beside the target and rename: a concurrent build never sees half a binary.
    fd, tmp = tempfile.mkstemp(prefix=out.name + ".", dir=out.parent)
    os.close(fd)
    try:
        cmd = ["g++", "-O2", "-std=c++17", "-DNDEBUG", str(src), "-o", tmp, *flags]
        code, _, err = _command(cmd)
        if code != 0:
            raise OmplUnavailableError(f"building {src} failed:\n{' '.join(cmd)}\n{err.strip()}")
        os.chmod(tmp, 0o755)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return out


def available() -> tuple[bool, str]:
    """``(True, "OMPL 1.5.2 (native, <binary>)")`` when the native runner works here, else
    ``(False, why)``. Compiles the program on the first call (cached afterwards)."""
    try:
        exe = binary()
        code, out, err = _command([str(exe), "--version"])
        if code != 0:
            return False, f"{exe} does not run: {err.strip()}"
        return True, f"OMPL {json.loads(out)['ompl_version']} (native, {exe})"
    except OmplUnavailableError as e:
        return False, str(e)


def run_batch(
    problems: Sequence[ProblemLike],
    planner: str,
    seeds: Sequence[int],
    time_limit: float,
    simplify: bool,
    step: float | None = None,
    *,
    first_solution: bool = False,
    paired: bool = False,
    motion: str = "exact",
    motion_resolution: float | None = None,
) -> list[dict[str, Any]]:
    """Run ``planner`` (one of :data:`PLANNERS`) on every problem (scenario dicts or
    :class:`mrrt.Scenario`) with every seed, in that order: problem-major, seed-minor; with
    ``paired``, the i-th problem with the i-th seed only (as many of each). One process runs
    the whole batch, one run after the other.

    ``time_limit`` is seconds per run; ``simplify`` runs ``PathSimplifier::simplifyMax`` on a
    found path; ``step`` (metres) is the planners' ``range``, by default the ``step`` of mrrt's
    RRT; RRT, RRTstar and InformedRRTstar use the goal bias of mrrt's RRT. RRTstar and
    InformedRRTstar refine until ``time_limit`` unless ``first_solution``. ``motion`` is how
    OMPL checks a straight motion: ``exact`` (the segment against the disks) or ``discrete``
    (OMPL's ``DiscreteMotionValidator``, states ``motion_resolution`` metres apart, by default
    :func:`~mrrt.bench._ompl_common.discrete_resolution` of each world). Returns one record
    per run (see :func:`mrrt.bench._ompl_common.record` for the keys), ``planner`` named like
    ``"ompl_native_RRTConnect"``.
    """
    planner, seed_list, step = check_args(planner, seeds, time_limit, step)
    check_motion(motion, motion_resolution)
    worlds = [world(p) for p in problems]
    goal_bias = rrt_default("goal_bias")
    exe = binary()
    lines, keys = [], []
    if paired and len(seed_list) != len(worlds):
        raise ValueError(f"paired: {len(worlds)} problems but {len(seed_list)} seeds")
    runs = (
        [(i, w, seed) for i, (w, seed) in enumerate(zip(worlds, seed_list))]
        if paired
        else [(i, w, seed) for i, w in enumerate(worlds) for seed in seed_list]
    )
    for i, w, seed in runs:
        job = {
            "id": len(keys),
            **w,
            "planner": planner,
            "seed": seed,
            "time_limit": float(time_limit),
            "simplify": bool(simplify),
            "range": float(step),
            "goal_bias": goal_bias,
            "first_solution": bool(first_solution),
            "motion_resolution": resolution(motion, motion_resolution, w),
        }
        lines.append(json.dumps(job, allow_nan=False))
        keys.append(i)
    if not lines:
        return []
    # Generous wall-clock guard: every run may use its whole time limit, simplification after.
    timeout = 60.0 + len(lines) * (float(time_limit) + 5.0)
    done = subprocess.run(
        [str(exe)],
        input="\n".join(lines) + "\n",
        capture_output=True,
        text=True,
        check=False,
        timeout=timeout,
    )
    if done.returncode != 0:
        raise RuntimeError(f"{exe} failed (exit {done.returncode}): {done.stderr.strip()}")
    out = [json.loads(line) for line in done.stdout.splitlines() if line.strip()]
    if len(out) != len(lines):
        raise RuntimeError(f"{exe} answered {len(out)} of {len(lines)} runs: {done.stderr.strip()}")
    records = []
    for k, raw in enumerate(out):
        if "error" in raw or raw.get("id") != k:
            raise RuntimeError(f"{exe} rejected run {k}: {raw.get('error', raw)}")
        records.append(record(BACKEND, keys[k], raw))
    return records
