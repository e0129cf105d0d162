"""The pose benchmark (``mrrt bench --poses``): start and goal headings drawn at random on the
paper maps, the hard families and the real maps, M-RRT against Dubins baselines, every path of
ours judged by the independent check of :mod:`.posecheck`; and, on the paper maps, what the
soft ``preferred_clearance`` buys and costs.

A world is a built-in map drawn with the seed (:meth:`mrrt.Scenario.paper_default`) or a real
map with the seed-th far-apart query of :func:`mrrt.bench.grids.draw_queries`. Its start and
goal headings are drawn uniformly in [-π, π) by a generator seeded with the seed and the
world's name, so a run is the same on every machine.

Per world and seed the planners run one after the other:

* ``mrrt``: M-RRT with its defaults and the headings;
* ``rrt_connect_dubins``: our RRT-Connect with ``steering="dubins"``, when the core declares
  that parameter;
* ``ompl_native_dubins`` and ``ompl_py_dubins``: OMPL's RRTConnect in its Dubins space and
  ``simplifyMax`` (:mod:`.ompl_dubins`), with the world's turning radius R_min, on the inflated
  disks every point anchor is given and, on a real map, its cells grown by the robot radius.
  Their dense poses are verified by the anchor itself and, on a real map, once more against
  the cells read from the map file by :func:`mrrt.timecheck.static_grid`.

>>> rows = run_poses(["series1"], seeds=[0], time_limit=2.0, ompl=())
>>> [(r["planner"], r["passed"]) for r in rows if r["ours"]][:1]
[('mrrt', True)]
"""

from __future__ import annotations

import math
import os
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import api, timecheck
from . import grids, posecheck, runner

#: The headings' tolerance at both ends (rad), and the curvature's above 1/R_min (1/m).
HEADING_TOL = 1e-9
CURVATURE_TOL = 1e-9
#: Rounding allowed below the required clearance (m).
CLEARANCE_TOL = 1e-9

#: The built-in maps run by default: the paper's five and the first hard families.
BUILT_IN = runner.PAPER_MAPS + runner.HARD_MAPS

#: The preferred clearance (m) of the second part, on the paper maps.
PREFERRED = 1.0

OURS = ("mrrt", "rrt_connect_dubins")
OMPL = {"native": "ompl_native_dubins", "python": "ompl_py_dubins"}


@dataclass(frozen=True)
class World:
    """One world of the benchmark: ``name`` (the map, or the map file's name), ``family``
    (``paper``, a hard family's name, ``movingai`` or ``nav2``), the ``seed``, the scenario
    without headings and, on a real map, its grid ``(cells, resolution, origin)``."""

    name: str
    family: str
    seed: int
    scenario: api.Scenario
    grid: tuple[np.ndarray, float, tuple[float, float]] | None = None


def dubins_baseline_available() -> bool:
    """Whether this build's RRT-Connect declares ``steering`` (its Dubins mode)."""
    return "steering" in {p["name"] for p in api.param_specs("rrt_connect")}


def real_maps(names: Sequence[str] | None = None) -> list[str]:
    """The real map files: those of :func:`mrrt.bench.grids.default_maps` whose file name is
    in ``names`` (all when ``None``)."""
    files = grids.default_maps()
    if names is None:
        return files
    return [f for f in files if os.path.basename(f) in names]


def worlds(built_in: Sequence[str], maps: Sequence[str], seeds: Sequence[int]) -> list[World]:
    """Every world: each built-in map drawn with each seed, then each real map file with its
    seed-th query (:func:`mrrt.bench.grids.draw_queries`, drawn with the map's index)."""
    out = [
        World(m, runner.family(m), s, api.Scenario.paper_default(s, map=m))
        for m in built_in
        for s in seeds
    ]
    n = max(seeds, default=-1) + 1
    for i, path in enumerate(maps):
        queries = grids.draw_queries(path, n, i)
        family = "movingai" if path.lower().endswith(".map") else "nav2"
        grid = timecheck.static_grid({"grid": {"file": path}})
        for s in seeds:
            if s < len(queries):
                q = queries[s]
                scenario = api.Scenario.from_map(
                    path, start=q.start, goal=q.goal, robot_radius=q.radius
                )
                out.append(World(os.path.basename(path), family, s, scenario, grid))
    return out


def headings(name: str, seed: int) -> tuple[float, float]:
    """The start and goal yaw (rad) of world ``name`` and ``seed``, uniform in [-π, π)."""
    rng = np.random.default_rng([seed, zlib.crc32(name.encode())])
    a, b = rng.uniform(-math.pi, math.pi, 2)
    return float(a), float(b)


def with_headings(scenario: api.Scenario, start_yaw: float, goal_yaw: float) -> api.Scenario:
    """``scenario`` with start ``[x, y, start_yaw]`` and goal ``[x, y, goal_yaw]``."""
    d = scenario.to_dict()
    d["start"] = [*d["start"][:2], start_yaw]
    d["goal"] = [*d["goal"][:2], goal_yaw]
    return api.Scenario.from_dict(d)


# --- the judge ------------------------------------------------------------------------------


def judge(
    record: Mapping[str, Any], scenario: Mapping[str, Any], grid: Any, r_min: float
) -> dict[str, Any]:
    """The independent check of one of our records (:func:`posecheck.check_record`) and its
    verdict: the headings within :data:`HEADING_TOL`, the curvature at most 1/R_min +
    :data:`CURVATURE_TOL`, the clearance to the grown disks, to the grid's cells (less the
    robot's radius) and to the free bounds at least the hard ``clearance`` asked
    (:data:`CLEARANCE_TOL` for rounding), every joint G1, the ends on the asked positions."""
    c = posecheck.check_record(
        record, scenario, grid=grid, heading_tol=HEADING_TOL,
        curvature_limit=1.0 / r_min + CURVATURE_TOL,
    )  # fmt: skip
    hard = float((record.get("params") or {}).get("clearance", 0.0) or 0.0)
    radius = float((scenario.get("robot") or {}).get("radius", 0.2))
    gaps = [c["min_clearance"], c["bounds_clearance"]]
    if c["grid_clearance"] is not None:
        gaps.append(c["grid_clearance"] - radius)
    clearance = min(g for g in gaps if g is not None)
    # The check's own clearance verdict has no rounding allowance; the one here has.
    failures = [f for f in c["failures"] if "clearance" not in f]
    if clearance < hard - CLEARANCE_TOL:
        failures.append(f"clearance {clearance:.6g} m below the hard clearance {hard:g} m")
    return {
        "start_heading_error": c["start_heading_error"],
        "goal_heading_error": c["goal_heading_error"],
        "max_curvature": c["max_curvature"],
        "curvature_r_min": c["max_curvature"] * r_min,
        "min_clearance": clearance,
        "hard_clearance": hard,
        "checked_length": c["length"],
        "passed": not failures,
        "failures": failures,
    }


# --- the runs -------------------------------------------------------------------------------


def _base(w: World, planner: str, start: list[float], goal: list[float], r_min: float) -> dict:
    return {
        "world": w.name, "family": w.family, "seed": w.seed, "planner": planner,
        "ours": planner in OURS, "start": start, "goal": goal, "turning_radius": r_min,
    }  # fmt: skip


def _ours(w: World, planner: str, scenario: api.Scenario, r_min: float, **params: Any) -> dict:
    algorithm = "mrrt" if planner == "mrrt" else "rrt_connect"
    r = api.plan(scenario, planner=algorithm, seed=w.seed, **params)
    d = r.to_dict()
    rec = _base(w, planner, list(scenario.to_dict()["start"]), list(scenario.goal), r_min)
    rec["goal"] = [*rec["goal"], scenario.goal_yaw]
    rec.update(
        status=r.status,
        reason=d.get("reason"),
        success=r.ok,
        length=r.length if r.ok else math.inf,
        time=float(r.timing["total"]),
        curvature_ok=bool(r.curvature_ok) if r.ok else None,
    )
    if r.ok:
        rec.update(judge(d, scenario.to_dict(), w.grid, r_min))
    else:
        rec.update(passed=None, failures=[])
    return rec


def _map_check(w: World, record: Mapping[str, Any], radius: float) -> list[str]:
    """What is wrong with an OMPL record's poses against the cells of ``w``'s map file, grown
    by ``radius``, within the record's ``clearance_allowance`` (nothing without a grid or a
    path)."""
    if w.grid is None or not record["success"] or not record["poses"]:
        return []
    c = posecheck.check_poses(
        record["poses"], grid=w.grid, grid_radius=radius,
        clearance_tol=record["clearance_allowance"],
    )  # fmt: skip
    return [f"against the map file: {f}" for f in c["failures"]]


def _ompl_row(w: World, planner: str, raw: Mapping[str, Any], r_min: float) -> dict:
    rec = _base(w, planner, list(raw["start"]), list(raw["goal"]), r_min)
    check = raw["record"]["check"] or {}
    radius = float(w.scenario.world_info()["robot_radius"])
    failures = list(check.get("failures") or []) + _map_check(w, raw["record"], radius)
    gaps = [check.get("min_clearance"), check.get("grid_clearance")]
    rec.update(
        status=raw["record"]["status"],
        reason=None,
        success=raw["record"]["success"],
        length=raw["record"]["length"],
        time=raw["record"]["time_total"],
        start_heading_error=check.get("start_heading_error"),
        goal_heading_error=check.get("goal_heading_error"),
        min_clearance=min((g for g in gaps if g is not None), default=None),
        passed=(raw["record"]["verified"] and not failures) if raw["record"]["success"] else None,
        failures=failures,
    )
    return rec


def ompl_available(backends: Sequence[str]) -> tuple[list[str], list[str]]:
    """The OMPL backends (``native``, ``python``) whose Dubins anchor runs here, and a note for
    each one that does not."""
    from . import ompl_dubins, ompl_py

    ok, notes = [], []
    for b in backends:
        try:
            if b == "native":
                ompl_dubins.binary()
            else:
                good, why = ompl_py.available()
                if not good:
                    raise ompl_dubins.OmplUnavailableError(why)
            ok.append(b)
        except ompl_dubins.OmplUnavailableError as e:
            notes.append(f"OMPL {b} Dubins skipped: {e}")
    return ok, notes


def run_poses(
    built_in: Sequence[str],
    seeds: Sequence[int],
    time_limit: float,
    ompl: Sequence[str],
    maps: Sequence[str] = (),
) -> list[dict[str, Any]]:
    """One row per planner, world and seed (see the module doc); ``ompl`` the backends to run
    (as :func:`ompl_available` returns them)."""
    baseline = dubins_baseline_available()
    rows, jobs = [], []
    for w in worlds(built_in, maps, seeds):
        yaws = headings(w.name, w.seed)
        s = with_headings(w.scenario, *yaws)
        r_min = float(s.world_info()["min_turn_radius"])
        rows.append(_ours(w, "mrrt", s, r_min, time_limit=time_limit))
        if baseline:
            rows.append(
                _ours(w, "rrt_connect_dubins", s, r_min, steering="dubins", time_limit=time_limit)
            )
        if ompl:
            start = [*map(float, s.start), yaws[0]]
            goal = [*map(float, s.goal), yaws[1]]
            jobs.append((w, start, goal, r_min, s))
    rows += _run_ompl(jobs, time_limit, ompl)
    return rows


def _run_ompl(jobs: Sequence[tuple], time_limit: float, backends: Sequence[str]) -> list[dict]:
    from . import ompl_dubins

    specs = [
        {"problem": s, "start": a, "goal": b, "turning_radius": r, "seed": w.seed,
         "time_limit": time_limit}
        for w, a, b, r, s in jobs
    ]  # fmt: skip
    rows = []
    for backend in backends:
        if backend == "native":
            recs = ompl_dubins.run_native_batch(specs)
        else:
            recs = [ompl_dubins.run_py(**spec) for spec in specs]
        for (w, a, b, r, _), rec in zip(jobs, recs):
            raw = {"start": a, "goal": b, "record": rec}
            rows.append(_ompl_row(w, OMPL[backend], raw, r))
    return rows


def run_clearance(paper: Sequence[str], seeds: Sequence[int], time_limit: float) -> list[dict]:
    """The preferred-clearance pairs: on each paper map and seed, M-RRT without headings once
    plain and once with ``preferred_clearance`` = :data:`PREFERRED`, each path's clearance
    measured by :func:`posecheck.check_record`."""
    out = []
    for m in paper:
        for seed in seeds:
            s = api.Scenario.paper_default(seed, map=m)
            d = s.to_dict()
            row: dict[str, Any] = {"world": m, "seed": seed, "preferred_clearance": PREFERRED}
            for key, extra in (("plain", {}), ("preferred", {"preferred_clearance": PREFERRED})):
                r = api.plan(s, planner="mrrt", seed=seed, time_limit=time_limit, **extra)
                row[f"{key}_success"] = r.ok
                row[f"{key}_length"] = r.length if r.ok else math.inf
                row[f"{key}_clearance"] = (
                    posecheck.check_record(r.to_dict(), d)["min_clearance"] if r.ok else math.nan
                )
            both = row["plain_success"] and row["preferred_success"]
            row["length_cost"] = (
                row["preferred_length"] / row["plain_length"] - 1.0 if both else math.nan
            )
            out.append(row)
    return out
