"""The records mrrt writes, checked when one is read back: a ``mrrt-result/1`` result
(:func:`result`, docs/result-format.md), a ``mrrt-sim/1`` log (:func:`sim_log`,
docs/simulate.md) and a ``mrrt-wsn/1`` report (:func:`wsn_report`, docs/wsn.md).

Every field a format documents is checked for its type, shape, finiteness and range (by
:mod:`mrrt._fields`), and so is what a reader relies on across fields: pieces that join end to
end, run from start to goal and are as long as the record says; a tree whose parents lead to a
root; one entry per mobile node; parameters of their declared kinds and ranges. The first bad
field raises :class:`ScenarioError` whose message starts with its path. Keys a format does not
define are accepted as long as they hold plain JSON. A record the core has just made is not
checked: only what comes back from a file or a dict.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from . import _core
from ._core import ScenarioError
from ._fields import (
    COORD,
    U64,
    at,
    bad,
    boolean,
    chain_ends,
    chain_length,
    get,
    got,
    integer,
    integers,
    listing,
    mapping,
    number,
    numbers,
    numeric,
    params,
    pieces,
    plain_json,
    point,
    rows,
    string,
    timing,
    xy,
)
from .scenario import Scenario

RESULT_FORMAT = "mrrt-result/1"
SIM_FORMAT = "mrrt-sim/1"
WSN_FORMAT = "mrrt-wsn/1"


def _head(record: Any, fmt: str, what: str, required: Sequence[str]) -> Mapping[str, Any]:
    """The record as an object of format ``fmt`` with every key of ``required``."""
    if not isinstance(record, Mapping):
        raise bad(what.split()[-1], f"must be a JSON object, got {got(record)}")
    if record.get("format") != fmt:
        raise bad("format", f"{what} must have format {fmt!r}, got {record.get('format')!r}")
    for key in required:
        if key not in record:
            raise bad(key, f"missing from {what}")
    return record


def _extras(record: Mapping[str, Any], known: Sequence[str], path: str = "") -> None:
    for key, value in record.items():
        if key not in known:
            plain_json(value, at(path, key if isinstance(key, str) else repr(key)))


def _specs(planner: Any) -> list[dict[str, Any]]:
    """The declared parameters of ``planner`` (none for a name this version does not know)."""
    return _core.param_specs(planner) if planner in _core.planner_names() else []


def _scenario(value: Any, path: str, *, endpoints: bool = True) -> Mapping[str, Any]:
    """A scenario the core accepts (its check, the start and goal free). Without ``endpoints``
    (a mission's, which never reads its start and goal, docs/wsn.md) they are left out of the
    check; a grid's map file is not read here (it is when the scenario is used)."""
    data = mapping(value, path)
    for key, v in data.items():
        if key != "failures":  # node indices and a seed, not lengths
            _magnitudes(v, at(path, key))
    probe = dict(data)
    grid = data.get("grid")
    if isinstance(grid, Mapping) and "file" in grid:
        del probe["grid"]
    if not endpoints:
        b = data.get("bounds")
        ok = isinstance(b, (list, tuple)) and len(b) == 4
        nums = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in b)
        centre = [0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])] if nums else [0.0, 0.0]
        probe["start"] = probe["goal"] = centre
        for key in ("start", "goal"):
            if key in data:
                point(data[key], f"{path}.{key}")
    try:
        Scenario.from_dict(probe)
    except ScenarioError as e:
        # The core names the field first; start and goal come last in its order of checks.
        field, _, reason = str(e).partition(": ")
        if endpoints or field not in ("start", "goal"):
            where = path if field == "scenario" else f"{path}.{field}"
            raise bad(where, reason) from None
    return data


def _magnitudes(value: Any, path: str) -> None:
    """Every number in ``value`` (through objects and lists) finite and at most COORD in
    magnitude: the core asks finiteness, a reader drawing or re-checking the scenario more."""
    if isinstance(value, Mapping):
        for key, v in value.items():
            _magnitudes(v, at(path, key))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            _magnitudes(v, f"{path}[{i}]")
    elif (
        isinstance(value, (int, float)) and not isinstance(value, bool) and not abs(value) <= COORD
    ):
        number(value, path)


# --- mrrt-result/1 -------------------------------------------------------------------------

RESULT_KEYS = (
    "planner",
    "seed",
    "status",
    "params",
    "start",
    "goal",
    "raw_path",
    "pruned_path",
    "pieces",
    "length",
    "timing",
    "stats",
    "tree",
    "areas",
)
_RESULT_OPTIONAL = ("max_curvature", "min_turn_radius", "curvature_ok", "corners", "repair", "rho")
_STATS_COUNTS = ("iterations", "tree_nodes", "rounds", "collision_checks")


def result(record: Any) -> dict[str, Any]:
    """Check a result record; returns the arrays a :class:`mrrt.Result` keeps (``start``,
    ``goal``, ``raw_path``, ``pruned_path``, ``tree_points``, ``tree_parents``, ``areas``)."""
    r = _head(record, RESULT_FORMAT, "a result", RESULT_KEYS)
    planner = string(r["planner"], "planner")
    if not planner:
        raise bad("planner", "must name the planner, got ''")
    integer(r["seed"], "seed")
    status = string(r["status"], "status", list(_core.statuses()))
    params(r["params"], "params", _specs(planner))
    out: dict[str, Any] = {"start": point(r["start"], "start"), "goal": point(r["goal"], "goal")}
    out["raw_path"] = rows(r["raw_path"], "raw_path")
    out["pruned_path"] = rows(r["pruned_path"], "pruned_path")
    c = pieces(r["pieces"], "pieces")
    if (status == "exact") != (c.count > 0):
        has = "has a path" if status == "exact" else "has no path"
        raise bad("pieces", f"a result with status {status!r} {has}, got {c.count} pieces")
    chain_ends(c, "pieces", out["start"], out["goal"], "start, goal")
    if r["length"] is not None or c.count:
        chain_length(r["length"], "length", c, "the pieces")
    if "max_curvature" in r:
        number(r["max_curvature"], "max_curvature", 0.0, math.inf, null=True)
    if "min_turn_radius" in r:
        number(r["min_turn_radius"], "min_turn_radius", 0.0, COORD)
    if "curvature_ok" in r:
        boolean(r["curvature_ok"], "curvature_ok")
    if "corners" in r:
        _corners(r["corners"], len(out["pruned_path"]))
    if "repair" in r:
        _repair(r["repair"])
    timing(r["timing"], "timing", ("search", "prune", "smooth", "total"))
    _stats(r["stats"])
    out["tree_points"], out["tree_parents"] = _tree(r["tree"])
    areas = listing(r["areas"], "areas", "a list of polygons")
    out["areas"] = [rows(a, f"areas[{k}]") for k, a in enumerate(areas)]
    if "rho" in r:
        number(r["rho"], "rho", 0.0, COORD)
    _extras(r, ("format", *RESULT_KEYS, *_RESULT_OPTIONAL))
    return out


def _corners(value: Any, vertices: int) -> None:
    for i, c in enumerate(listing(value, "corners", "a list of corner reports")):
        where = f"corners[{i}]"
        m = mapping(c, where)
        index = integer(get(m, "index", where), f"{where}.index")
        assert index is not None
        if index >= vertices:
            raise bad(f"{where}.index", f"vertex {index} out of range (pruned_path has {vertices})")
        xy(get(m, "point", where), f"{where}.point")
        number(get(m, "interior_angle", where), f"{where}.interior_angle", 0.0, math.pi + 1e-9)
        for key in ("required_cut", "max_cut", "curvature"):
            number(get(m, key, where), f"{where}.{key}", 0.0, math.inf, null=True)
        number(get(m, "cut", where), f"{where}.cut", 0.0, COORD)
        boolean(get(m, "feasible", where), f"{where}.feasible")
        _extras(m, ("index", "point", "interior_angle", "required_cut", "max_cut", "curvature",
                    "cut", "feasible"), where)  # fmt: skip


def _repair(value: Any) -> None:
    m = mapping(value, "repair")
    boolean(get(m, "needed", "repair"), "repair.needed")
    boolean(get(m, "succeeded", "repair"), "repair.succeeded")
    integer(get(m, "attempts", "repair"), "repair.attempts")
    actions = listing(get(m, "actions", "repair"), "repair.actions", "a list of strings")
    for i, a in enumerate(actions):
        string(a, f"repair.actions[{i}]")
    _extras(m, ("needed", "succeeded", "attempts", "actions"), "repair")


def _stats(value: Any) -> None:
    m = mapping(value, "stats")
    for key in _STATS_COUNTS:
        integer(get(m, key, "stats"), f"stats.{key}")
    numbers(get(m, "round_widths", "stats"), "stats.round_widths", 0.0, COORD)
    _extras(m, (*_STATS_COUNTS, "round_widths"), "stats")


def _tree(value: Any) -> tuple[np.ndarray, np.ndarray]:
    """The tree's points and parents: one parent per point, each -1 (a root) or the index of
    another point, and every point's line of parents ending at a root."""
    m = mapping(value, "tree")
    pts = rows(get(m, "points", "tree"), "tree.points")
    parents = integers(get(m, "parents", "tree"), "tree.parents", -(2**63), 2**63 - 1)
    n = len(pts)
    if len(parents) != n:
        raise bad("tree.parents", f"must hold one parent per point ({n}), got {len(parents)}")
    out = (parents < -1) | (parents >= n)
    if out.any():
        i = int(np.flatnonzero(out)[0])
        raise bad(
            f"tree.parents[{i}]", f"index {parents[i]} out of range (the tree has {n} points)"
        )
    # Pointer doubling: after k rounds `up` is each node's ancestor 2^k steps up (or its root).
    up = np.where(parents >= 0, parents, np.arange(n))
    for _ in range(max(n, 1).bit_length() + 1):
        up = up[up]
    cyclic = parents[up] >= 0
    if cyclic.any():
        i = int(np.flatnonzero(cyclic)[0])
        raise bad(
            f"tree.parents[{i}]", f"node {i}'s parents never reach a root (they form a cycle)"
        )
    _extras(m, ("points", "parents"), "tree")
    return pts, parents


# --- mrrt-sim/1 ----------------------------------------------------------------------------

SIM_REQUIRED = ("samples", "obstacle_positions", "replans", "outcome", "min_clearance")
OUTCOMES = ("reached", "collision", "timeout", "stuck")
SAMPLE_KEYS = ("t", "x", "y", "theta", "u")
_SIM_NUMBERS = (
    "driven_length",
    "speed",
    "max_angular_speed",
    "min_turn_radius",
    "plan_turn_radius",
    "robot_radius",
    "dt",
    "initial_plan_latency_s",
    "max_cross_track",
    "time_to_goal",
)
_SIM_KEYS = (
    "format",
    *SIM_REQUIRED,
    *_SIM_NUMBERS,
    "plans",
    "contacts",
    "stops",
    "config",
    "planner_params",
    "planner",
    "seed",
    "scenario",
)
_REPLAN_RESULTS = ("detour", "full", "none")


def sim_log(record: Any) -> tuple[np.ndarray, np.ndarray]:
    """Check a simulation log; returns its samples as an (n, 5) array of ``t, x, y, theta,
    u`` and the moving obstacles' centres as an (n, k, 2) array."""
    r = _head(record, SIM_FORMAT, "a log", SIM_REQUIRED)
    moving = None
    if "scenario" in r:
        s = _scenario(r["scenario"], "scenario")
        moving = len(s.get("moving_obstacles") or [])
    samples = _samples(r["samples"])
    obstacles = _obstacle_positions(r["obstacle_positions"], len(samples))
    if moving is not None and obstacles.shape[1] != moving:
        raise bad(
            "obstacle_positions",
            f"{obstacles.shape[1]} obstacles per sample, but the scenario has {moving} moving",
        )
    _replans(r["replans"])
    string(r["outcome"], "outcome", OUTCOMES)
    number(r["min_clearance"], "min_clearance", null=True)
    if r.get("plans") is not None:
        _plans(r["plans"])
    if r.get("contacts") is not None:
        _contacts(r["contacts"], obstacles.shape[1])
    if r.get("stops") is not None:
        stops = rows(r["stops"], "stops", lo=0.0)
        backwards = stops[:, 1] < stops[:, 0]
        if backwards.any():
            i = int(np.flatnonzero(backwards)[0])
            raise bad(f"stops[{i}]", f"ends before it starts: {stops[i].tolist()}")
    if r.get("config") is not None:
        params(r["config"], "config", _core.sim_param_specs())
    if "planner" in r:
        string(r["planner"], "planner")
    if r.get("planner_params") is not None:
        params(r["planner_params"], "planner_params", _specs(r.get("planner")))
    if "seed" in r:
        integer(r["seed"], "seed")
    for key in _SIM_NUMBERS:
        if key in r:
            number(r[key], key, 0.0, COORD, null=True)
    _extras(r, _SIM_KEYS)
    return samples, obstacles


def _samples(value: Any) -> np.ndarray:
    seq = listing(value, "samples", "a non-empty list of {t, x, y, theta, u}")
    if not seq:
        raise bad("samples", "must be a non-empty list of {t, x, y, theta, u}")
    try:
        table = rows([[s[k] for k in SAMPLE_KEYS] for s in seq], "samples", 5, lo=-COORD)
    except (TypeError, KeyError, IndexError, ScenarioError):
        table = _samples_slowly(seq)
    early = table[:, 0] < 0
    if early.any():
        i = int(np.flatnonzero(early)[0])
        number(seq[i]["t"], f"samples[{i}].t", 0.0, COORD)
    back = np.diff(table[:, 0]) <= 0
    if back.any():
        raise bad(f"samples[{int(np.flatnonzero(back)[0]) + 1}].t", "times must increase strictly")
    return table


def _samples_slowly(seq: Sequence[Any]) -> np.ndarray:
    """The samples entry by entry, to name the first bad one."""
    table = np.empty((len(seq), 5))
    for i, s in enumerate(seq):
        where = f"samples[{i}]"
        if not isinstance(s, Mapping):
            raise bad(where, f"must be an object with t, x, y, theta, u, got {got(s)}")
        for k, key in enumerate(SAMPLE_KEYS):
            table[i, k] = number(get(s, key, where), f"{where}.{key}")
    return table


def _obstacle_positions(value: Any, n: int) -> np.ndarray:
    seq = listing(value, "obstacle_positions", "a list with one list of [x, y] per sample")
    if len(seq) != n:
        raise bad("obstacle_positions", f"must hold one list per sample ({n}), got {len(seq)}")
    k = len(rows(seq[0], "obstacle_positions[0]"))
    arr = numeric(seq) if k else None
    if arr is not None and arr.shape == (n, k, 2) and bool(np.all(np.abs(arr) <= COORD)):
        return arr
    out = np.zeros((n, k, 2))
    for i, p in enumerate(seq):
        where = f"obstacle_positions[{i}]"
        arr = rows(p, where)
        if len(arr) != k:
            raise bad(where, f"every sample must list the same {k} [x, y] points, got {len(arr)}")
        out[i] = arr
    return out


def _replans(value: Any) -> None:
    for i, r in enumerate(listing(value, "replans", "a list of {t, latency_s, reason}")):
        where = f"replans[{i}]"
        m = mapping(r, where)
        number(get(m, "t", where), f"{where}.t", 0.0, COORD)
        number(get(m, "latency_s", where), f"{where}.latency_s", 0.0, COORD)
        string(get(m, "reason", where), f"{where}.reason")
        if "result" in m:
            string(m["result"], f"{where}.result", _REPLAN_RESULTS)
        for key in ("planner_calls", "rounds"):
            if key in m:
                integer(m[key], f"{where}.{key}")
        if "planner_s" in m:
            number(m["planner_s"], f"{where}.planner_s", 0.0, COORD)
        _extras(m, ("t", "latency_s", "reason", "result", "planner_calls", "rounds",
                    "planner_s"), where)  # fmt: skip


def _plans(value: Any) -> None:
    last = -math.inf
    for i, p in enumerate(listing(value, "plans", "a list of {t, pieces}")):
        where = f"plans[{i}]"
        m = mapping(p, where)
        t = number(get(m, "t", where), f"{where}.t", 0.0, COORD)
        assert t is not None
        if t < last:
            raise bad(f"{where}.t", f"{t} is before the previous plan's {last}")
        last = t
        pieces(get(m, "pieces", where), f"{where}.pieces")
        _extras(m, ("t", "pieces"), where)


def _contacts(value: Any, k: int) -> None:
    for i, c in enumerate(listing(value, "contacts", "a list of {t, kind, obstacle, unavoidable}")):
        where = f"contacts[{i}]"
        m = mapping(c, where)
        number(get(m, "t", where), f"{where}.t", 0.0, COORD)
        string(get(m, "kind", where), f"{where}.kind", ("moving", "static"))
        integer(get(m, "obstacle", where), f"{where}.obstacle", 0, k - 1, null=True)
        boolean(get(m, "unavoidable", where), f"{where}.unavoidable")
        _extras(m, ("t", "kind", "obstacle", "unavoidable"), where)


# --- mrrt-wsn/1 ----------------------------------------------------------------------------

WSN_KEYS = (
    "params",
    "failed",
    "coverage_before",
    "coverage_after_failure",
    "coverage_after_repair",
    "targets",
    "assignment",
    "nodes",
    "trajectories",
    "scenario",
)
_WSN_REQUIRED = (
    *WSN_KEYS,
    "static_sensing_radius",
    "mobile_sensing_radius",
    "free_coverage",
    "target_gains",
    "candidates",
    "cost_matrix",
    "priority_order",
    "node_radius",
    "speed",
    "time_step",
    "gap",
    "total_length",
    "total_energy",
    "makespan",
)
_COVERAGES = ("coverage_before", "coverage_after_failure", "coverage_after_repair")
_NODE_STATUSES = ("moved", "idle", "unscheduled")
_NODE_NUMBERS = ("length", "turning", "energy", "time", "wait")
_FULL = 1.0 + 1e-9  # a covered fraction, with round-off


def wsn_report(record: Any) -> None:
    """Check a mission report, its scenario first (the counts of static and mobile nodes
    every other field is measured against)."""
    r = _head(record, WSN_FORMAT, "a mission report", _WSN_REQUIRED)
    s = _scenario(r["scenario"], "scenario", endpoints=False)
    n_static = len((s.get("static_nodes") or {}).get("positions") or [])
    n_mobile = len((s.get("mobile_nodes") or {}).get("positions") or [])
    p = mapping(r["params"], "params")
    params({k: v for k, v in p.items() if k != "planner"}, "params", _core.wsn_param_specs())
    if "planner" in p:
        params(p["planner"], "params.planner", _core.param_specs("mrrt"))
    failed = integers(r["failed"], "failed", 0, max(n_static - 1, 0))
    if len(failed) and n_static == 0:
        raise bad("failed[0]", "the scenario has no static node")
    rising = np.diff(failed) <= 0
    if rising.any():
        raise bad(f"failed[{int(np.flatnonzero(rising)[0]) + 1}]", "must be distinct, ascending")
    for key in ("static_sensing_radius", "mobile_sensing_radius"):
        number(r[key], key, 0.0, COORD, above=True)
    for key in _COVERAGES:
        number(r[key], key, 0.0, _FULL)
    for k, f in enumerate(listing(r["free_coverage"], "free_coverage", size=3)):
        number(f, f"free_coverage[{k}]", 0.0, _FULL, null=True)
    targets = rows(r["targets"], "targets")
    m = len(targets)
    gains = numbers(r["target_gains"], "target_gains", 0.0, COORD)
    if len(gains) != m:
        raise bad("target_gains", f"must hold one gain per target ({m}), got {len(gains)}")
    integer(r["candidates"], "candidates")
    _cost_matrix(r["cost_matrix"], n_mobile, m)
    assignment = listing(r["assignment"], "assignment", size=n_mobile)
    for i, j in enumerate(assignment):
        integer(j, f"assignment[{i}]", 0, m - 1, null=True)
    integers(r["priority_order"], "priority_order", 0, max(n_mobile - 1, 0))
    number(r["node_radius"], "node_radius", 0.0, COORD, above=True)
    number(r["speed"], "speed", 0.0, COORD, above=True)
    number(r["time_step"], "time_step", 0.0, COORD, above=True)
    number(r["gap"], "gap", 0.0, COORD)
    nodes = listing(r["nodes"], "nodes", size=n_mobile)
    for i, node in enumerate(nodes):
        _node(node, i, targets)
    for i, tr in enumerate(listing(r["trajectories"], "trajectories", size=n_mobile)):
        where = f"trajectories[{i}]"
        samples = rows(tr, where, 3, lo=(0.0, -COORD, -COORD))
        if not samples.size:
            raise bad(where, "must hold at least one sample [t, x, y]")
        back = np.diff(samples[:, 0]) <= 0
        if back.any():
            raise bad(
                f"{where}[{int(np.flatnonzero(back)[0]) + 1}][0]", "times must increase strictly"
            )
    for key in ("total_length", "total_energy", "makespan"):
        number(r[key], key, 0.0, COORD)
    if "timing" in r:
        timing(r["timing"], "timing", ("targets", "plans", "schedule", "total"))
    _extras(r, ("format", *_WSN_REQUIRED, "timing"))


def _cost_matrix(value: Any, n: int, m: int) -> None:
    for i, row in enumerate(listing(value, "cost_matrix", size=n)):
        for j, c in enumerate(listing(row, f"cost_matrix[{i}]", size=m)):
            number(c, f"cost_matrix[{i}][{j}]", 0.0, COORD, null=True)


def _node(value: Any, i: int, targets: np.ndarray) -> None:
    where = f"nodes[{i}]"
    node = mapping(value, where)
    index = integer(get(node, "index", where), f"{where}.index")
    if index != i:
        raise bad(f"{where}.index", f"must be {i} (the nodes are in order), got {index}")
    status = string(get(node, "status", where), f"{where}.status", _NODE_STATUSES)
    start = point(get(node, "start", where), f"{where}.start")
    j = integer(get(node, "target", where), f"{where}.target", 0, len(targets) - 1, null=True)
    c = pieces(get(node, "pieces", where), f"{where}.pieces")
    if status == "moved":
        if j is None:
            raise bad(f"{where}.target", "a moved node has a target, got null")
        if not c.count:
            raise bad(f"{where}.pieces", "a moved node has a path, got no pieces")
        chain_ends(c, f"{where}.pieces", start, targets[j], "its start, its target")
    if c.count:
        chain_length(get(node, "length", where), f"{where}.length", c, "its pieces")
    for key in _NODE_NUMBERS:
        number(get(node, key, where), f"{where}.{key}", 0.0, COORD)
    boolean(get(node, "curvature_ok", where), f"{where}.curvature_ok")
    integer(get(node, "plan_seed", where), f"{where}.plan_seed", 0, U64)
    integer(get(node, "priority", where), f"{where}.priority", null=True)
    _extras(node, ("index", "status", "start", "target", "pieces", "curvature_ok", "plan_seed",
                   "priority", *_NODE_NUMBERS), where)  # fmt: skip
