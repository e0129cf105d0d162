"""OMPL from Python (``pip install ompl==2.0.1``, the nanobind bindings ``ompl.base``,
``ompl.geometric``, ``ompl.util``): the same four planners as :mod:`.ompl_native`, with the
collision checks written in Python.

The checks are the native program's, in Python: a state is free when it lies in the shrunk
bounds and in no inflated disk's open interior (touching counts as free), tested exactly
against the disks of its grid cell; a motion is free when the segment's exact distance to every
disk listed in the cells it crosses is at least that disk's radius. So the two runners differ
only in the language of the checks and in OMPL's version, never in the world.

``ompl`` is imported on first use, never at import time; mrrt does not need it.

Seeding: as in the native program, each run calls ``ompl.util.RNG.setSeed(seed + 1)`` before
it builds anything (OMPL ignores 0; re-seeding after the first run makes OMPL log a misleading
error, silenced around the call), so a run depends on its own seed only.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from importlib import metadata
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

__all__ = ["PLANNERS", "OmplUnavailableError", "available", "run_batch"]

BACKEND = "py"
INSTALL_HINT = "pip install ompl==2.0.1"


def _ompl() -> tuple[Any, Any, Any]:
    """``(ompl.base, ompl.geometric, ompl.util)``, or :class:`OmplUnavailableError`."""
    try:
        from ompl import base, geometric, util
    except ImportError as e:
        raise OmplUnavailableError(f"Python OMPL is not installed ({e}); {INSTALL_HINT}") from None
    return base, geometric, util


def _version() -> str:
    try:
        return metadata.version("ompl")
    except metadata.PackageNotFoundError:
        return "unknown"


def available() -> tuple[bool, str]:
    """``(True, "OMPL 2.0.1 (Python bindings)")`` when ``ompl`` imports, else ``(False, why)``."""
    try:
        _ompl()
    except OmplUnavailableError as e:
        return False, str(e)
    return True, f"OMPL {_version()} (Python bindings)"


class DiskGrid:
    """Inflated disks in a uniform grid over the free bounds, with exact point and segment
    tests (the native program's ``DiskGrid``, in Python).

    Each cell lists ``(cx, cy, r²)`` of the disks overlapping its rectangle. A point is tested
    against its cell's disks; a segment is cut into pieces no longer than a cell and tested
    against the disks of the cells each piece's box covers. Any disk holding a point of the
    segment overlaps that point's cell, so the tests are exact. The arithmetic is the native
    program's, operation for operation, so both answer alike to the last bit.
    """

    def __init__(self, free_bounds: Sequence[float], disks: Sequence[Sequence[float]]) -> None:
        x0, y0, x1, y1 = (float(v) for v in free_bounds)
        self.bounds = (x0, y0, x1, y1)
        w, h = max(x1 - x0, 1e-9), max(y1 - y0, 1e-9)
        radii = sorted(float(d[2]) for d in disks)
        typical = 2.0 * radii[len(radii) // 2] if radii else max(w, h)
        side = max(typical, math.sqrt(w * h / max(64.0, 4.0 * len(radii))), 1e-6)
        self.nx = int(min(4096, max(1, math.ceil(w / side))))
        self.ny = int(min(4096, max(1, math.ceil(h / side))))
        self.cell = max(w / self.nx, h / self.ny)
        self.slack = 1e-7 * self.cell
        cells: list[list[tuple[float, float, float]]] = [[] for _ in range(self.nx * self.ny)]
        for cx, cy, r in ((float(d[0]), float(d[1]), float(d[2])) for d in disks):
            rs = r + self.slack
            for iy in range(self._iy(cy - rs), self._iy(cy + rs) + 1):
                for ix in range(self._ix(cx - rs), self._ix(cx + rs) + 1):
                    qx0, qy0 = x0 + ix * self.cell, y0 + iy * self.cell
                    qx = min(max(cx, qx0), qx0 + self.cell)
                    qy = min(max(cy, qy0), qy0 + self.cell)
                    if (qx - cx) * (qx - cx) + (qy - cy) * (qy - cy) <= rs * rs:
                        cells[iy * self.nx + ix].append((cx, cy, r * r))
        self.cells = [tuple(c) for c in cells]

    def _ix(self, x: float) -> int:
        f = math.floor((x - self.bounds[0]) / self.cell)
        return 0 if f < 0 else min(f, self.nx - 1)

    def _iy(self, y: float) -> int:
        f = math.floor((y - self.bounds[1]) / self.cell)
        return 0 if f < 0 else min(f, self.ny - 1)

    def point_free(self, x: float, y: float) -> bool:
        """Inside the bounds and in no disk's open interior."""
        x0, y0, x1, y1 = self.bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            return False
        for cx, cy, r2 in self.cells[self._iy(y) * self.nx + self._ix(x)]:
            if (x - cx) * (x - cx) + (y - cy) * (y - cy) < r2:
                return False
        return True

    def segment_free(self, ax: float, ay: float, bx: float, by: float) -> bool:
        """Whether the segment misses every disk's open interior."""
        dx, dy = bx - ax, by - ay
        len2 = dx * dx + dy * dy
        pieces = max(1, math.ceil(math.sqrt(len2) / self.cell))
        seen = set()
        px, py, s = ax, ay, self.slack
        for k in range(1, pieces + 1):
            if k == pieces:
                qx, qy = bx, by
            else:
                qx, qy = ax + k / pieces * dx, ay + k / pieces * dy
            for iy in range(self._iy(min(py, qy) - s), self._iy(max(py, qy) + s) + 1):
                for ix in range(self._ix(min(px, qx) - s), self._ix(max(px, qx) + s) + 1):
                    c = iy * self.nx + ix
                    if c in seen:
                        continue
                    seen.add(c)
                    for cx, cy, r2 in self.cells[c]:
                        t = ((cx - ax) * dx + (cy - ay) * dy) / len2 if len2 > 0.0 else 0.0
                        t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
                        ex, ey = ax + t * dx - cx, ay + t * dy - cy
                        if ex * ex + ey * ey < r2:
                            return False
            px, py = qx, qy
        return True


def _motion_validator(ob: Any, si: Any, grid: DiskGrid) -> Any:
    """An ``ompl.base.MotionValidator`` with exact straight-line checks: valid when the end
    state is free and the segment misses every disk (the first state is assumed valid, as OMPL
    does). Only the two-state ``checkMotion`` can be overridden from Python; the RRT family
    and ``PathSimplifier`` use no other."""

    class DiskMotionValidator(ob.MotionValidator):
        def checkMotion(self, s1: Any, s2: Any) -> bool:
            bx, by = s2[0], s2[1]
            return grid.point_free(bx, by) and grid.segment_free(s1[0], s1[1], bx, by)

    return DiskMotionValidator(si)


def _planner(og: Any, si: Any, name: str, step: float, goal_bias: float) -> Any:
    planner = getattr(og, name)(si)
    planner.setRange(step)
    if name != "RRTConnect":
        planner.setGoalBias(goal_bias)
    return planner


def seeded_space(
    modules: tuple[Any, Any, Any], make_space: Any, free_bounds: Sequence[float], ompl_seed: int
) -> tuple[Any, Any]:
    """OMPL's generator seeded with ``ompl_seed``, then the state space ``make_space()``
    bounded in x and y by ``free_bounds`` ``[x0, y0, x1, y1]``, and its SpaceInformation.
    The seed comes first: every RNG built afterwards (sampler, nearest neighbours,
    simplifier) takes its seed from it."""
    ob, _, ou = modules
    ou.noOutputHandler()
    ou.RNG.setSeed(ompl_seed)
    ou.restorePreviousOutputHandler()
    space = make_space()
    bounds = ob.RealVectorBounds(2)
    x0, y0, x1, y1 = free_bounds
    bounds.setLow(0, x0)
    bounds.setLow(1, y0)
    bounds.setHigh(0, x1)
    bounds.setHigh(1, y1)
    space.setBounds(bounds)
    return space, ob.SpaceInformation(space)


def _run(
    modules: tuple[Any, Any, Any],
    w: dict[str, Any],
    planner_name: str,
    seed: int,
    time_limit: float,
    simplify: bool,
    step: float,
    goal_bias: float,
    first_solution: bool,
    motion_resolution: float,
) -> dict[str, Any]:
    ob, og, _ = modules
    ompl_seed = seed + 1
    space, si = seeded_space(
        modules, lambda: ob.RealVectorStateSpace(2), w["free_bounds"], ompl_seed
    )
    grid = DiskGrid(w["free_bounds"], w["disks"])
    point_free = grid.point_free
    si.setStateValidityChecker(lambda s: point_free(s[0], s[1]))
    if motion_resolution > 0.0:
        # OMPL's DiscreteMotionValidator (setup() installs it): states motion_resolution metres
        # apart, each through the Python checker; OMPL takes a fraction of the largest extent.
        extent = space.getMaximumExtent()
        si.setStateValidityCheckingResolution(
            min(1.0, motion_resolution / extent) if extent > 0 else 1.0
        )
    else:
        si.setMotionValidator(_motion_validator(ob, si, grid))
    si.setup()

    start, goal = si.allocState(), si.allocState()
    start[0], start[1] = w["start"]
    goal[0], goal[1] = w["goal"]
    pdef = ob.ProblemDefinition(si)
    pdef.setStartAndGoalStates(start, goal)
    objective = ob.PathLengthOptimizationObjective(si)
    if first_solution:  # any path satisfies an infinite threshold: RRTstar stops at its first
        objective.setCostThreshold(ob.Cost(math.inf))
    pdef.setOptimizationObjective(objective)

    planner = _planner(og, si, planner_name, step, goal_bias)
    planner.setProblemDefinition(pdef)
    planner.setup()
    ptc = ob.timedPlannerTerminationCondition(time_limit)

    c0, t0 = time.thread_time(), time.perf_counter()
    status = planner.solve(ptc)
    t1, c1 = time.perf_counter(), time.thread_time()
    exact = status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION

    time_simplify, cpu_simplify, length, path, valid = 0.0, 0.0, None, [], None
    if exact:
        solution = og.PathGeometric(pdef.getSolutionPath())
        if simplify:
            simplifier = og.PathSimplifier(si)  # no goal region: the goal is one state
            c2, t2 = time.thread_time(), time.perf_counter()
            valid = bool(simplifier.simplifyMax(solution))
            t3, c3 = time.perf_counter(), time.thread_time()
            time_simplify, cpu_simplify = t3 - t2, c3 - c2
        length = solution.length()
        path = [[s[0], s[1]] for s in solution.getStates()]
    data = ob.PlannerData(si)
    planner.getPlannerData(data)
    return {
        "planner": planner_name,
        "seed": seed,
        "ompl_seed": ompl_seed,
        "status": status.asString(),
        "success": exact,
        "exact": exact,
        "time_solve": t1 - t0,
        "time_simplify": time_simplify,
        "time_total": (t1 - t0) + time_simplify,
        "cpu_solve": c1 - c0,
        "cpu_simplify": cpu_simplify,
        "length": length,
        "path": path,
        "tree_states": data.numVertices(),
        "simplified_valid": valid,
        "ompl_version": _version(),
        "motion_resolution": motion_resolution,
    }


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
    """Run ``planner`` (one of :data:`PLANNERS`) on every problem with every seed, problem-major,
    seed-minor (``paired``: the i-th problem with the i-th seed only); arguments and records as
    :func:`mrrt.bench.ompl_native.run_batch`, with
    ``planner`` named like ``"ompl_py_RRTConnect"``. Times are ``time.perf_counter`` around
    ``solve()`` and ``simplifyMax()`` (``cpu_*``: ``time.thread_time``)."""
    planner, seed_list, step = check_args(planner, seeds, time_limit, step)
    check_motion(motion, motion_resolution)
    first, goal_bias = bool(first_solution), rrt_default("goal_bias")
    modules = _ompl()
    worlds = [world(p) for p in problems]
    if paired and len(seed_list) != len(worlds):
        raise ValueError(f"paired: {len(worlds)} problems but {len(seed_list)} seeds")
    runs = (
        list(zip(range(len(worlds)), worlds, seed_list))
        if paired
        else [(i, w, s) for i, w in enumerate(worlds) for s in seed_list]
    )
    ou = modules[2]
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_WARN)  # OMPL prints its progress notes to stdout otherwise
    try:
        return [
            record(
                BACKEND,
                i,
                _run(
                    modules,
                    w,
                    planner,
                    s,
                    time_limit,
                    simplify,
                    step,
                    goal_bias,
                    first,
                    resolution(motion, motion_resolution, w),
                ),
            )
            for i, w, s in runs
        ]
    finally:
        ou.setLogLevel(level)
