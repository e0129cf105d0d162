"""OMPL Dubins anchors for pose benchmarks: RRTConnect in OMPL's ``DubinsStateSpace`` (a car
that drives forward only, turning radius bounded) from a start pose to a goal pose among mrrt's
disks and, on a map, its occupancy grid's cells grown by the robot radius, then
``PathSimplifier.simplifyMax``; in Python (pip's ``ompl`` 2.0.1, :func:`run_py`) or in C++
(Debian's ``libompl-dev``, the program ``native/mrrt_ompl_dubins.cpp``, built and cached like
:mod:`.ompl_native`'s, :func:`run_native`).

Both check a state exactly (its position in the free bounds, in no disk's open interior and
in no grown cell of :mod:`.ompl_cells`, touching counts as free) and a motion by OMPL's
``DiscreteMotionValidator``: states ``motion_resolution`` metres apart along the Dubins curve,
by default a tenth of the world's smallest disk radius, as
:func:`~mrrt.bench._ompl_common.discrete_resolution` chooses for the point anchors, or of the
cell side on a grid when that is smaller.

Every record is verified here, with nothing from OMPL or the planner: the path's dense poses
(along its Dubins curves, at most ``pose_step`` apart) are checked by
:func:`mrrt.bench.posecheck.check_poses` against the disks, the grid's cells, the bounds and the
asked start and goal poses, and the closed-form shortest Dubins distance ignoring obstacles
(:func:`mrrt.bench.dubins_distance.shortest`) is recorded as ``lower_bound``.

Use::

    from mrrt.bench import ompl_dubins
    world = {"free_bounds": [0, 0, 20, 12], "disks": [[10, 6, 2.2]]}
    rec = ompl_dubins.run_py(world, [2, 6, 0], [18, 6, 0], turning_radius=1.0, seed=0)
    rec["length"], rec["verified"], rec["poses"][:3]
"""

from __future__ import annotations

import json
import math
import subprocess
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import api
from . import dubins_distance, ompl_cells, ompl_native, ompl_py, posecheck
from ._ompl_common import (
    DISCRETE_FRACTION,
    OmplUnavailableError,
    ProblemLike,
    discrete_resolution,
    rrt_default,
    world,
)

__all__ = ["OmplUnavailableError", "run_native", "run_native_batch", "run_py"]

SOURCE = "mrrt_ompl_dubins.cpp"
PLANNER = "RRTConnect"

#: The options of a run, with their defaults: ``seed`` (OMPL is given ``seed + 1``),
#: ``time_limit`` (seconds of ``solve()``), ``simplify`` (run ``simplifyMax``), ``step``
#: (RRTConnect's range, metres of Dubins length; ``None``: the step of mrrt's RRT),
#: ``motion_resolution`` (metres between the states of a motion check; ``None``: a tenth of the
#: smallest disk radius or cell side) and ``pose_step`` (metres between the output poses).
OPTIONS: dict[str, Any] = {
    "seed": 0,
    "time_limit": 1.0,
    "simplify": True,
    "step": None,
    "motion_resolution": None,
    "pose_step": 0.02,
}


def _world(problem: ProblemLike | Mapping[str, Any]) -> dict[str, Any]:
    """``free_bounds``, ``disks`` and ``grid`` (:meth:`.ompl_cells.Cells.to_json`, ``None``
    without one) of a world dict as it is (its ``grid`` a :class:`.ompl_cells.Cells`, that
    dict or absent), or of a scenario (the core's inflated world, as the point anchors are
    given it, and its grid grown by the robot radius)."""
    if isinstance(problem, Mapping) and "free_bounds" in problem and "disks" in problem:
        grid = problem.get("grid")
        return {
            "free_bounds": [float(v) for v in problem["free_bounds"]],
            "disks": [[float(v) for v in d] for d in problem["disks"]],
            "grid": grid.to_json() if isinstance(grid, ompl_cells.Cells) else grid,
        }
    scenario = problem if isinstance(problem, api.Scenario) else api.Scenario.from_dict(problem)
    w, cells = world(scenario), ompl_cells.Cells.of(scenario)
    grid = None if cells is None else cells.to_json()
    return {"free_bounds": w["free_bounds"], "disks": w["disks"], "grid": grid}


def _resolution(w: Mapping[str, Any]) -> float:
    """The default ``motion_resolution`` (m): a tenth of the smallest disk radius or, on a
    grid, of the cell side when that is smaller."""
    if w["grid"] is None:
        return discrete_resolution(w)
    cell = DISCRETE_FRACTION * float(w["grid"]["resolution"])
    return min(cell, discrete_resolution(w)) if w["disks"] else cell


def _grid_arrays(grid: Mapping[str, Any]) -> tuple[np.ndarray, float, tuple[float, float]]:
    """A ``grid`` field as :func:`mrrt.bench.posecheck.check_poses` takes it."""
    cells = ompl_cells.Cells.from_json(dict(grid))
    return cells.blocked, cells.resolution, cells.origin


def _pose(value: Sequence[float], name: str) -> list[float]:
    pose = [float(v) for v in value]
    if len(pose) != 3 or not all(math.isfinite(v) for v in pose):
        raise api.ParameterError(
            f"{name}: must be a pose [x, y, yaw] of finite numbers, got {value!r}"
        )
    return pose


def _job(
    problem: ProblemLike | Mapping[str, Any],
    start: Sequence[float],
    goal: Sequence[float],
    turning_radius: float,
    **options: Any,
) -> dict[str, Any]:
    """One run's arguments, checked, with the defaults of :data:`OPTIONS` resolved."""
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise api.ParameterError(
            f"{unknown[0]}: not an option; the options are {', '.join(OPTIONS)}"
        )
    opt = {**OPTIONS, **options}
    seed, time_limit, pose_step = opt["seed"], opt["time_limit"], opt["pose_step"]
    if not (isinstance(turning_radius, (int, float)) and 0.0 < turning_radius < math.inf):
        raise api.ParameterError(
            f"turning_radius: must be a positive number of metres, got {turning_radius!r}"
        )
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= 2**32 - 2:
        raise api.ParameterError(f"seed: must be an integer in [0, 2^32 - 2], got {seed!r}")
    for name, v in (("time_limit", time_limit), ("pose_step", pose_step)):
        if not (isinstance(v, (int, float)) and 0.0 < v < math.inf):
            raise api.ParameterError(f"{name}: must be a positive number, got {v!r}")
    w = _world(problem)
    res = opt["motion_resolution"]
    res = float(res) if res else _resolution(w)
    return {
        **w,
        "start": _pose(start, "start"),
        "goal": _pose(goal, "goal"),
        "turning_radius": float(turning_radius),
        "seed": int(seed),
        "time_limit": float(time_limit),
        "simplify": bool(opt["simplify"]),
        "range": float(opt["step"]) if opt["step"] else rrt_default("step"),
        "motion_resolution": res,
        "pose_step": float(pose_step),
    }


def discrete_allowance(job: Mapping[str, Any]) -> float:
    """How deep (metres) a path checked only at states ``h = motion_resolution`` apart may cut
    into a disk of radius ``r`` to first order: the sagitta ``h^2 / (8 r)`` of a chord of the
    smallest disk, plus the path's own bulge ``h^2 / (8 rho)`` with turning radius ``rho``. A
    cell grown by ``g`` is a rounded square whose corners are arcs of radius ``g`` and whose
    sides are flat: a chord cuts it by at most ``h^2 / (8 g)`` when ``h <= 2 g``, and by at
    most ``h / 2`` (the depth of a right angle) otherwise."""
    h = job["motion_resolution"]
    radii = [d[2] for d in job["disks"] if d[2] > 0]
    cut = h * h / (8.0 * min(radii)) if radii else 0.0
    if job.get("grid") is not None:
        g = float(job["grid"]["radius"])
        cut = max(cut, h * h / (8.0 * g) if h <= 2.0 * g else h / 2.0)
    return cut + h * h / (8.0 * job["turning_radius"])


def record(backend: str, job: Mapping[str, Any], raw: Mapping[str, Any]) -> dict[str, Any]:
    """One result record: what the runner said (``planner`` like ``"ompl_py_dubins_RRTConnect"``,
    ``seed``, ``ompl_seed``, ``status``, ``success``, ``time_solve``, ``time_simplify``,
    ``time_total``, ``cpu_solve``, ``cpu_simplify`` in seconds, ``length`` in metres of Dubins
    length, ``inf`` without a path, ``poses`` as ``[[x, y, yaw], ...]``, ``n_vertices``,
    ``simplified_valid``, ``ompl_version``), the run's ``turning_radius``,
    ``motion_resolution``, ``pose_step`` and ``clearance_allowance`` (its
    :func:`discrete_allowance`), ``lower_bound`` (the obstacle-free shortest Dubins
    distance, m), ``check`` (:func:`~mrrt.bench.posecheck.check_poses` of the poses, ``None``
    without a path) and ``verified``: found, the poses collision-free (within
    :func:`discrete_allowance`), no more than ``pose_step`` apart (plus rounding), on the asked
    start and goal poses, and ``length`` not below ``lower_bound``."""
    success = bool(raw["success"])
    length = raw.get("length")
    poses = [[float(v) for v in p] for p in raw.get("poses") or []]
    lower = dubins_distance.shortest(job["start"], job["goal"], job["turning_radius"]).length
    check, allowance = None, discrete_allowance(job)
    if success and poses:
        check = posecheck.check_poses(
            poses,
            job["disks"],
            start=job["start"],
            goal=job["goal"],
            bounds=job["free_bounds"],
            grid=None if job.get("grid") is None else _grid_arrays(job["grid"]),
            grid_radius=0.0 if job.get("grid") is None else float(job["grid"]["radius"]),
            heading_tol=1e-6,
            position_tol=1e-6,
            max_spacing=job["pose_step"] * (1.0 + 1e-6),
            clearance_tol=allowance,
        )
    length = math.inf if length is None else float(length)
    return {
        "planner": f"ompl_{backend}_dubins_{PLANNER}",
        "seed": int(raw["seed"]),
        "ompl_seed": int(raw["ompl_seed"]),
        "status": str(raw["status"]),
        "success": success,
        "time_solve": float(raw["time_solve"]),
        "time_simplify": float(raw["time_simplify"]),
        "time_total": float(raw["time_total"]),
        "cpu_solve": float(raw["cpu_solve"]),
        "cpu_simplify": float(raw["cpu_simplify"]),
        "length": length,
        "poses": poses,
        "n_vertices": int(raw["n_vertices"]),
        "simplified_valid": raw.get("simplified_valid"),
        "ompl_version": str(raw["ompl_version"]),
        "turning_radius": job["turning_radius"],
        "motion_resolution": job["motion_resolution"],
        "pose_step": job["pose_step"],
        "clearance_allowance": allowance,
        "lower_bound": lower,
        "check": check,
        "verified": bool(check and check["ok"] and length >= lower * (1.0 - 1e-9)),
    }


# --- Python OMPL ----------------------------------------------------------------------------


def _dense_poses(space: Any, vertices: Sequence[Any], step: float, work: Any) -> list[list[float]]:
    """The poses along the Dubins curves between consecutive ``vertices``, each curve cut into
    equal parts no longer than ``step`` (metres of Dubins length), the vertices included."""
    poses = [[vertices[0].getX(), vertices[0].getY(), vertices[0].getYaw()]]
    for a, b in zip(vertices, vertices[1:]):
        n = max(1, math.ceil(space.distance(a, b) / step))
        for k in range(1, n):
            space.interpolate(a, b, k / n, work)
            poses.append([work.getX(), work.getY(), work.getYaw()])
        poses.append([b.getX(), b.getY(), b.getYaw()])
    return poses


def _solve_py(job: Mapping[str, Any]) -> dict[str, Any]:
    modules = ompl_py._ompl()
    ob, og, _ = modules
    ompl_seed = job["seed"] + 1
    space, si = ompl_py.seeded_space(
        modules, lambda: ob.DubinsStateSpace(job["turning_radius"]), job["free_bounds"], ompl_seed
    )
    point_free = ompl_py.DiskGrid(job["free_bounds"], job["disks"]).point_free
    if job["grid"] is None:
        si.setStateValidityChecker(lambda s: point_free(s.getX(), s.getY()))
    else:
        hits = ompl_cells.Cells.from_json(job["grid"]).hits
        si.setStateValidityChecker(
            lambda s: point_free(s.getX(), s.getY()) and not hits(s.getX(), s.getY())
        )
    # OMPL's DiscreteMotionValidator spaces its states by a fraction of the largest extent.
    extent = space.getMaximumExtent()
    si.setStateValidityCheckingResolution(
        min(1.0, job["motion_resolution"] / extent) if extent > 0 else 1.0
    )
    si.setup()

    start, goal = si.allocState(), si.allocState()
    start.setXY(*job["start"][:2])
    start.setYaw(job["start"][2])
    goal.setXY(*job["goal"][:2])
    goal.setYaw(job["goal"][2])
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = og.RRTConnect(si)
    planner.setRange(job["range"])
    planner.setProblemDefinition(pdef)
    planner.setup()
    ptc = ob.timedPlannerTerminationCondition(job["time_limit"])

    c0, t0 = time.thread_time(), time.perf_counter()
    status = planner.solve(ptc)
    t1, c1 = time.perf_counter(), time.thread_time()
    exact = status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION

    time_simplify, cpu_simplify, length, poses, valid, vertices = 0.0, 0.0, None, [], None, 0
    if exact:
        solution = og.PathGeometric(pdef.getSolutionPath())
        if job["simplify"]:
            simplifier = og.PathSimplifier(si)  # no goal region: the goal is one state
            c2, t2 = time.thread_time(), time.perf_counter()
            valid = bool(simplifier.simplifyMax(solution))
            t3, c3 = time.perf_counter(), time.thread_time()
            time_simplify, cpu_simplify = t3 - t2, c3 - c2
        length = solution.length()
        vertices = solution.getStateCount()
        poses = _dense_poses(space, solution.getStates(), job["pose_step"], si.allocState())
    return {
        "seed": job["seed"],
        "ompl_seed": ompl_seed,
        "status": status.asString(),
        "success": exact,
        "time_solve": t1 - t0,
        "time_simplify": time_simplify,
        "time_total": (t1 - t0) + time_simplify,
        "cpu_solve": c1 - c0,
        "cpu_simplify": cpu_simplify,
        "length": length,
        "poses": poses,
        "n_vertices": vertices,
        "simplified_valid": valid,
        "ompl_version": ompl_py._version(),
    }


def run_py(
    problem: ProblemLike | Mapping[str, Any],
    start: Sequence[float],
    goal: Sequence[float],
    turning_radius: float,
    **options: Any,
) -> dict[str, Any]:
    """Plan with pip's OMPL from pose ``start`` to pose ``goal`` (``[x, y, yaw]``) with
    ``turning_radius`` (m) in ``problem``: a world dict (``free_bounds``, ``disks`` as
    ``[x, y, r]`` rows already grown by the robot, optionally ``grid``: a
    :class:`.ompl_cells.Cells`) or a scenario (its inflated world from the core, its grid grown
    by the robot radius); ``options`` as :data:`OPTIONS`. Returns :func:`record`'s dict."""
    job = _job(problem, start, goal, turning_radius, **options)
    ou = ompl_py._ompl()[2]
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_WARN)  # OMPL prints its progress notes to stdout otherwise
    try:
        return record(ompl_py.BACKEND, job, _solve_py(job))
    finally:
        ou.setLogLevel(level)


# --- native OMPL ----------------------------------------------------------------------------


def binary(rebuild: bool = False) -> Any:
    """The compiled ``mrrt_ompl_dubins`` program (built on first use, cached; see
    :func:`mrrt.bench.ompl_native.binary`)."""
    return ompl_native.binary(rebuild, source=SOURCE)


def _options(spec: Mapping[str, Any]) -> dict[str, Any]:
    return {
        k: v for k, v in spec.items() if k not in ("problem", "start", "goal", "turning_radius")
    }


def run_native_batch(jobs: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Run several problems in one native process: each job a dict of :func:`run_native`'s
    arguments (``problem``, ``start``, ``goal``, ``turning_radius`` and any of
    :data:`OPTIONS`). Returns one :func:`record` per job, in order."""
    checked = [
        _job(j["problem"], j["start"], j["goal"], j["turning_radius"], **_options(j)) for j in jobs
    ]
    if not checked:
        return []
    exe = binary()
    lines = [
        json.dumps({"id": k, "planner": PLANNER, **j}, allow_nan=False)
        for k, j in enumerate(checked)
    ]
    raws: list[dict[str, Any]] = []
    # OMPL can abort inside its own code (an assertion in its Dubins curves fails on some
    # poses): the run it was on is recorded as crashed and the rest go to a new process.
    while len(raws) < len(lines):
        rest = lines[len(raws) :]
        timeout = 60.0 + sum(j["time_limit"] + 5.0 for j in checked[len(raws) :])
        done = subprocess.run(
            [str(exe)],
            input="\n".join(rest) + "\n",
            capture_output=True,
            text=True,
            check=False,
            timeout=timeout,
        )
        out = [json.loads(line) for line in done.stdout.splitlines() if line.strip()]
        for raw in out:
            k = len(raws)
            if "error" in raw or raw.get("id") != k:
                raise RuntimeError(f"{exe} rejected run {k}: {raw.get('error', raw)}")
            raws.append(raw)
        if done.returncode == 0:
            if len(raws) != len(lines):
                raise RuntimeError(
                    f"{exe} answered {len(raws)} of {len(lines)} runs: {done.stderr.strip()}"
                )
        elif done.returncode < 0 and len(raws) < len(lines):
            raws.append(_crashed(checked[len(raws)], len(raws), done))
        else:
            raise RuntimeError(f"{exe} failed (exit {done.returncode}): {done.stderr.strip()}")
    return [record(ompl_native.BACKEND, checked[k], raw) for k, raw in enumerate(raws)]


def _crashed(job: Mapping[str, Any], k: int, done: subprocess.CompletedProcess) -> dict[str, Any]:
    """The answer of a run the native process died on (killed by signal ``-returncode``):
    no path, times unknown, the status naming the signal and OMPL's last words."""
    said = done.stderr.strip().splitlines()
    last = said[-1] if said else ""
    nan = math.nan
    return {
        "id": k,
        "seed": job["seed"],
        "ompl_seed": -1,
        "status": f"crashed (signal {-done.returncode}): {last}",
        "success": False,
        "time_solve": nan,
        "time_simplify": nan,
        "time_total": nan,
        "cpu_solve": nan,
        "cpu_simplify": nan,
        "length": None,
        "poses": [],
        "n_vertices": 0,
        "simplified_valid": None,
        "ompl_version": "",
    }


def run_native(
    problem: ProblemLike | Mapping[str, Any],
    start: Sequence[float],
    goal: Sequence[float],
    turning_radius: float,
    **options: Any,
) -> dict[str, Any]:
    """:func:`run_py`'s run in Debian's OMPL (C++), the same arguments and record."""
    job = {"problem": problem, "start": start, "goal": goal, "turning_radius": turning_radius}
    return run_native_batch([{**job, **options}])[0]
