"""A ``mrrt-wsn/1`` report read back (docs/wsn.md): every field, one entry per mobile node,
indices into the scenario's nodes and the report's targets, moved nodes' paths to their
targets."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _core
from .common import extras, head, scenario
from .fields import (
    COORD,
    U64,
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
)
from .pieces import chain_ends, chain_length, pieces

WSN_FORMAT = "mrrt-wsn/1"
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


def validate_report(record: Any, tracks: Sequence[np.ndarray] | None = None) -> None:
    """Check a mission report, its scenario first (the counts of static and mobile nodes
    every other field is measured against). ``tracks``, when given, are the trajectories as
    (n, 3) arrays (the core's), checked in place of the record's ``trajectories``."""
    r = head(record, WSN_FORMAT, "a mission report", _WSN_REQUIRED)
    s = scenario(r["scenario"], "scenario", endpoints=False)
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
    if tracks is None:
        listed = listing(r["trajectories"], "trajectories", size=n_mobile)
        tables = (rows(tr, f"trajectories[{i}]", 3, lo=(0.0, -COORD, -COORD))
                  for i, tr in enumerate(listed))  # fmt: skip
    else:
        if len(tracks) != n_mobile:
            raise bad("trajectories", f"must hold {n_mobile} entries, got {len(tracks)}")
        tables = (_track_array(tr, f"trajectories[{i}]") for i, tr in enumerate(tracks))
    for i, samples in enumerate(tables):
        where = f"trajectories[{i}]"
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
    extras(r, ("format", *_WSN_REQUIRED, "timing"))


def _track_array(track: np.ndarray, where: str) -> np.ndarray:
    if track.ndim != 2 or track.shape[1] != 3:
        raise bad(where, f"must be rows of [t, x, y], got an array of shape {track.shape}")
    ok = (np.abs(track) <= COORD) & np.concatenate(
        [track[:, :1] >= 0, np.ones((len(track), 2), bool)], axis=1
    )
    if not ok.all():
        i, j = (int(v) for v in np.argwhere(~ok)[0])
        raise bad(f"{where}[{i}][{j}]", f"must be a finite number in range, got {track[i, j]}")
    return track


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
        chain_ends(c, f"{where}.pieces", start, targets[j], ("its start", "its target"))
    if c.count:
        chain_length(get(node, "length", where), f"{where}.length", c, "its pieces")
    for key in _NODE_NUMBERS:
        number(get(node, key, where), f"{where}.{key}", 0.0, COORD)
    boolean(get(node, "curvature_ok", where), f"{where}.curvature_ok")
    integer(get(node, "plan_seed", where), f"{where}.plan_seed", 0, U64)
    integer(get(node, "priority", where), f"{where}.priority", null=True)
    extras(node, ("index", "status", "start", "target", "pieces", "curvature_ok", "plan_seed",
                   "priority", *_NODE_NUMBERS), where)  # fmt: skip
