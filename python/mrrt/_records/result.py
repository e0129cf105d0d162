"""A ``mrrt-result/1`` result read back (docs/result-format.md): every field, the pieces
joining from start to goal as long as ``length`` says, the tree's parents leading to roots."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import _core
from .common import extras, head, specs
from .fields import (
    COORD,
    bad,
    boolean,
    get,
    integer,
    integers,
    listing,
    mapping,
    number,
    numbers,
    params,
    point,
    rows,
    string,
    timing,
    xy,
)
from .pieces import chain_ends, chain_length, pieces

RESULT_FORMAT = "mrrt-result/1"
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
_RESULT_OPTIONAL = (
    "max_curvature",
    "min_turn_radius",
    "curvature_ok",
    "corners",
    "repair",
    "rho",
    "reason",
    "start_yaw",
    "goal_yaw",
    "min_clearance",
)
_STATS_COUNTS = ("iterations", "tree_nodes", "rounds", "collision_checks")


def validate_result(record: Any) -> dict[str, Any]:
    """Check a result record; returns the arrays a :class:`mrrt.Result` keeps (``start``,
    ``goal``, ``raw_path``, ``pruned_path``, ``tree_points``, ``tree_parents``, ``areas``)."""
    r = head(record, RESULT_FORMAT, "a result", RESULT_KEYS)
    planner = string(r["planner"], "planner")
    if not planner:
        raise bad("planner", "must name the planner, got ''")
    integer(r["seed"], "seed")
    status = string(r["status"], "status", list(_core.statuses()))
    params(r["params"], "params", specs(planner))
    out: dict[str, Any] = {"start": point(r["start"], "start"), "goal": point(r["goal"], "goal")}
    out["raw_path"] = rows(r["raw_path"], "raw_path")
    out["pruned_path"] = rows(r["pruned_path"], "pruned_path")
    c = pieces(r["pieces"], "pieces")
    if (status == "exact") != (c.count > 0):
        has = "has a path" if status == "exact" else "has no path"
        raise bad("pieces", f"a result with status {status!r} {has}, got {c.count} pieces")
    for end in ("start_yaw", "goal_yaw"):
        if end in r:
            number(r[end], end, -COORD, COORD, null=True)
    if "reason" in r and r["reason"] is not None:
        string(r["reason"], "reason")
    if "min_clearance" in r:
        number(r["min_clearance"], "min_clearance", -COORD, math.inf, null=True)
    goal_radius = r["params"].get("goal_radius", 0.0) if isinstance(r["params"], dict) else 0.0
    chain_ends(
        c, "pieces", out["start"], out["goal"], ("start", "goal"), end_within=goal_radius or 0.0
    )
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
    extras(r, ("format", *RESULT_KEYS, *_RESULT_OPTIONAL))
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
        extras(m, ("index", "point", "interior_angle", "required_cut", "max_cut", "curvature",
                    "cut", "feasible"), where)  # fmt: skip


def _repair(value: Any) -> None:
    m = mapping(value, "repair")
    boolean(get(m, "needed", "repair"), "repair.needed")
    boolean(get(m, "succeeded", "repair"), "repair.succeeded")
    integer(get(m, "attempts", "repair"), "repair.attempts")
    actions = listing(get(m, "actions", "repair"), "repair.actions", "a list of strings")
    for i, a in enumerate(actions):
        string(a, f"repair.actions[{i}]")
    extras(m, ("needed", "succeeded", "attempts", "actions"), "repair")


def _stats(value: Any) -> None:
    m = mapping(value, "stats")
    for key in _STATS_COUNTS:
        integer(get(m, key, "stats"), f"stats.{key}")
    numbers(get(m, "round_widths", "stats"), "stats.round_widths", 0.0, COORD)
    if "guided" in m:
        boolean(m["guided"], "stats.guided")
    extras(m, (*_STATS_COUNTS, "round_widths", "guided"), "stats")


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
    extras(m, ("points", "parents"), "tree")
    return pts, parents
