"""What the two OMPL runners (:mod:`.ompl_native`, :mod:`.ompl_py`) share: the planner names,
the checks on their arguments, the world as OMPL is given it, and the result record.

The world comes from the core (:meth:`mrrt.Scenario.world_info`): the disks already inflated by
the robot radius and the bounds already shrunk by it, so OMPL plans a point in exactly the
world mrrt's own planners see.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Union

from .. import api

#: The OMPL planners both runners offer, by OMPL's class names.
PLANNERS = ("RRT", "RRTConnect", "RRTstar", "InformedRRTstar")

#: The largest seed: OMPL is given ``seed + 1`` (it ignores 0) as a 32-bit unsigned number.
MAX_SEED = 2**32 - 2

ProblemLike = Union[api.Scenario, Mapping[str, Any]]

#: How OMPL checks a straight motion: ``exact`` (ours: the segment against every disk of the
#: cells it crosses) or ``discrete`` (OMPL's own ``DiscreteMotionValidator``: states a fixed
#: distance apart along the motion, each checked exactly).
MOTIONS = ("exact", "discrete")

#: ``discrete``'s default resolution, as a fraction of the world's smallest disk radius.
DISCRETE_FRACTION = 0.1


class OmplUnavailableError(RuntimeError):
    """OMPL (native or Python) is not installed here; the message says what is missing and how
    to install it."""


def rrt_default(name: str) -> float:
    """The default of mrrt's own RRT parameter ``name`` (``step``, ``goal_bias``), read from its
    declaration in the core. OMPL's ``range`` defaults to our ``step`` and its goal bias to our
    ``goal_bias``, so both sides of the benchmark grow the same edges."""
    for spec in api.param_specs("rrt"):
        if spec["name"] == name:
            return float(spec["default"])
    raise KeyError(name)


def check_args(
    planner: str, seeds: Sequence[int], time_limit: float, step: float | None
) -> tuple[str, list[int], float]:
    """Validate the arguments of ``run_batch`` and return ``(planner, seeds, step)`` with the
    step resolved; raise :class:`mrrt.ParameterError` naming the bad argument."""
    if planner not in PLANNERS:
        raise api.ParameterError(f"planner: must be one of {', '.join(PLANNERS)}, got {planner!r}")
    out = []
    for s in seeds:
        if isinstance(s, bool) or not isinstance(s, int) or not 0 <= s <= MAX_SEED:
            raise api.ParameterError(
                f"seeds: each seed must be an integer in [0, {MAX_SEED}], got {s!r}"
            )
        out.append(int(s))
    if not (isinstance(time_limit, (int, float)) and math.isfinite(time_limit) and time_limit > 0):
        raise api.ParameterError(
            f"time_limit: must be a positive number of seconds, got {time_limit!r}"
        )
    if step is None:
        step = rrt_default("step")
    if not (isinstance(step, (int, float)) and math.isfinite(step) and step > 0):
        raise api.ParameterError(f"step: must be a positive number of metres, got {step!r}")
    return planner, out, float(step)


def check_motion(motion: str, motion_resolution: float | None) -> None:
    """Raise :class:`mrrt.ParameterError` naming ``motion`` or ``motion_resolution`` when bad."""
    if motion not in MOTIONS:
        raise api.ParameterError(f"motion: must be one of {', '.join(MOTIONS)}, got {motion!r}")
    if motion_resolution is None:
        return
    ok = isinstance(motion_resolution, (int, float)) and not isinstance(motion_resolution, bool)
    if not (ok and math.isfinite(motion_resolution) and motion_resolution > 0):
        raise api.ParameterError(
            "motion_resolution: must be a positive number of metres (or None for the "
            f"world's default), got {motion_resolution!r}"
        )
    if motion == "exact":
        raise api.ParameterError(
            "motion_resolution: only for motion='discrete' (exact checks have no resolution)"
        )


def discrete_resolution(w: Mapping[str, Any]) -> float:
    """The spacing (metres) of ``discrete`` motion checks in world ``w`` (as :func:`world`
    gives it): a tenth of its smallest disk radius, so a motion can cut into a disk of radius
    r by at most about (r/10)^2 / (8 r) = r/800 unseen (0.4 mm for the paper maps' 0.3 m
    static nodes). With no disks, 1 % of the bounds' diagonal (OMPL's own default)."""
    radii = [d[2] for d in w["disks"] if d[2] > 0]
    if radii:
        return DISCRETE_FRACTION * min(radii)
    x0, y0, x1, y1 = w["free_bounds"]
    return max(0.01 * math.hypot(x1 - x0, y1 - y0), 1e-9)


def resolution(motion: str, motion_resolution: float | None, w: Mapping[str, Any]) -> float:
    """The metres between the states of a discrete motion check in world ``w``; 0 for
    ``exact`` checks (arguments checked by :func:`check_motion`)."""
    if motion == "exact":
        return 0.0
    return float(motion_resolution) if motion_resolution else discrete_resolution(w)


def world(problem: ProblemLike) -> dict[str, Any]:
    """The world of a scenario as OMPL is given it: ``free_bounds`` ``[x0, y0, x1, y1]``,
    ``disks`` ``[[cx, cy, r], ...]`` (inflated), ``start``, ``goal`` and ``grid`` (the
    occupancy grid grown by the robot radius, :meth:`.ompl_cells.Cells.to_json`; ``None``
    without one). The scenario is validated by the core."""
    scenario = problem if isinstance(problem, api.Scenario) else api.Scenario.from_dict(problem)
    info = scenario.world_info()
    disks = [
        [float(d["center"][0]), float(d["center"][1]), float(d["radius"])] for d in info["disks"]
    ]
    from .ompl_cells import Cells

    cells = Cells.of(scenario)
    return {
        "free_bounds": [float(v) for v in info["free_bounds"]],
        "disks": disks,
        "start": [float(v) for v in scenario.start],
        "goal": [float(v) for v in scenario.goal],
        "grid": cells.to_json() if cells is not None else None,
    }


def record(backend: str, problem: int, raw: Mapping[str, Any]) -> dict[str, Any]:
    """One result record from a runner's raw result: the keys of the benchmark (``planner``
    like ``"ompl_native_RRTConnect"``, ``seed``, ``problem``, ``success``, ``time_solve``,
    ``time_simplify``, ``time_total`` in seconds, ``length`` in metres (``inf`` without a
    path), ``path`` as ``[[x, y], ...]``, ``n_vertices``) and what OMPL said besides
    (``status``, ``exact``, ``tree_states``, ``simplified_valid``, ``ompl_seed``,
    ``ompl_version``, ``motion_resolution``: the metres between the states of a discrete
    motion check, 0 for exact checks), with ``cpu_solve`` and ``cpu_simplify``: the same spans
    in the thread's CPU seconds, which a busy machine does not inflate."""
    length = raw.get("length")
    path = [[float(x), float(y)] for x, y in raw.get("path") or []]
    return {
        "planner": f"ompl_{backend}_{raw['planner']}",
        "seed": int(raw["seed"]),
        "problem": problem,
        "success": bool(raw["success"]),
        "exact": bool(raw["exact"]),
        "status": str(raw["status"]),
        "time_solve": float(raw["time_solve"]),
        "time_simplify": float(raw["time_simplify"]),
        "time_total": float(raw["time_total"]),
        "cpu_solve": float(raw["cpu_solve"]),
        "cpu_simplify": float(raw["cpu_simplify"]),
        "length": math.inf if length is None else float(length),
        "path": path,
        "n_vertices": len(path),
        "tree_states": int(raw["tree_states"]),
        "simplified_valid": raw.get("simplified_valid"),
        "ompl_seed": int(raw["ompl_seed"]),
        "ompl_version": str(raw["ompl_version"]),
        "motion_resolution": float(raw.get("motion_resolution") or 0.0),
    }
