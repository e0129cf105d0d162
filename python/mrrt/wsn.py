"""Sensor-network missions: static nodes fail, the redundant mobile nodes move to restore the
coverage, all at once and without touching (docs/wsn.md).

>>> import mrrt
>>> report = mrrt.wsn_mission(mrrt.Scenario.paper_default(0, map="wsn"))
>>> report.coverage_after_repair > report.coverage_after_failure
True
>>> report.check().ok
True

:meth:`WsnReport.check` re-checks a report from its file alone, sharing no code with the core:
the coverage with a rigorous numpy bracket, the joint execution with :mod:`mrrt.timecheck`.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _convert, _core, _records, timecheck
from ._convert import PathLike, Piece, RecordFile
from .api import wsn_parts
from .scenario import Scenario

WSN_FORMAT = _records.WSN_FORMAT


class WsnReport(RecordFile):
    """The ``mrrt-wsn/1`` report of a mission (docs/wsn.md says every field). Construction
    checks every field and raises :class:`mrrt.ScenarioError` naming the first bad one."""

    _FRESH = ("trajectories",)

    def __init__(self, record: Mapping[str, Any]) -> None:
        _records.validate_report(record)
        tracks = [np.asarray(t, dtype=float).reshape(-1, 3) for t in record["trajectories"]]
        self._adopt({k: v for k, v in record.items() if k != "trajectories"}, tracks)

    @classmethod
    def _from_core(cls, record: dict[str, Any], tracks: list[np.ndarray]) -> WsnReport:
        """A report fresh from the core, its trajectories as arrays: validated, not copied."""
        _records.validate_report(record, tracks)
        obj = cls.__new__(cls)
        obj._adopt({k: v for k, v in record.items() if k != "trajectories"}, tracks)
        return obj

    def _adopt(self, record: dict[str, Any], tracks: list[np.ndarray]) -> None:
        """Keep every field but the trajectories, which live as (n, 3) arrays only."""
        self._record = record
        self._tracks = tracks

    def _full_record(self) -> dict[str, Any]:
        """Every field, the trajectories as the arrays (for the check)."""
        return {**self._record, "trajectories": self._tracks}

    def _file_record(self) -> dict[str, Any]:
        return {**self._record, "trajectories": [t.tolist() for t in self._tracks]}

    def _json_parts(self) -> list[bytes]:
        """The report's file as UTF-8 pieces, the trajectories written by the core straight
        from their arrays."""
        head = json.dumps(self._record, separators=(",", ":"), allow_nan=False)[:-1]
        parts = [head.encode(), b',"trajectories":[']
        for i, t in enumerate(self._tracks):
            if i:
                parts.append(b",")
            parts.append(_core.rows_json(np.ascontiguousarray(t, dtype=np.float64).tobytes(), 3))
        parts.append(b"]}")
        return parts

    # Plain fields.
    @property
    def scenario(self) -> dict[str, Any]:
        """The scenario the mission ran on (a scenario dict)."""
        return copy.deepcopy(self._record["scenario"])

    @property
    def coverage_before(self) -> float:
        return float(self._record["coverage_before"])

    @property
    def coverage_after_failure(self) -> float:
        return float(self._record["coverage_after_failure"])

    @property
    def coverage_after_repair(self) -> float:
        return float(self._record["coverage_after_repair"])

    @property
    def failed(self) -> list[int]:
        return list(self._record["failed"])

    @property
    def targets(self) -> np.ndarray:
        """The targets, an (m, 2) array."""
        return np.asarray(self._record["targets"], dtype=float).reshape(-1, 2)

    @property
    def assignment(self) -> list[int | None]:
        """For each mobile node, its target index (``None``: it stays)."""
        return list(self._record["assignment"])

    @property
    def nodes(self) -> list[dict[str, Any]]:
        """Per mobile node: ``status``, ``start``, ``target``, ``pieces``, ``length``,
        ``turning``, ``energy``, ``time``, ``wait``, ``priority``."""
        return copy.deepcopy(self._record["nodes"])

    @property
    def params(self) -> dict[str, Any]:
        return copy.deepcopy(self._record["params"])

    @property
    def timing(self) -> dict[str, float]:
        return dict(self._record.get("timing", {}))

    def pieces(self, i: int) -> list[Piece]:
        """The planned path of mobile node ``i``."""
        return _convert.pieces(self._record["nodes"][i]["pieces"])

    def trajectory(self, i: int) -> np.ndarray:
        """Mobile node ``i``'s timed trajectory, an (n, 3) array of ``[t, x, y]``."""
        return self._tracks[i].copy()

    @property
    def total_length(self) -> float:
        """Metres driven by all the mobile nodes together."""
        return float(self._record["total_length"])

    @property
    def total_energy(self) -> float:
        """The mission's energy, e = L + k x turning summed over the nodes."""
        return float(self._record["total_energy"])

    @property
    def makespan(self) -> float:
        """Seconds until the last node arrives."""
        return float(self._record["makespan"])

    def check(self, strips: int = 20000) -> WsnCheck:
        """Re-check the report from its own contents (see :func:`check_report`)."""
        return check_report(self._full_record(), strips=strips)

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, WsnReport)
            and self._record == other._record
            and len(self._tracks) == len(other._tracks)
            and all(np.array_equal(a, b) for a, b in zip(self._tracks, other._tracks))
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        moved = sum(1 for n in self._record["nodes"] if n["status"] == "moved")
        return (
            f"WsnReport(coverage {self.coverage_before:.4f} -> {self.coverage_after_failure:.4f}"
            f" -> {self.coverage_after_repair:.4f}, {moved} nodes moved)"
        )


def wsn_mission(scenario: Scenario | Mapping[str, Any] | PathLike, **params: Any) -> WsnReport:
    """Run a sensor-network mission. ``scenario`` needs static nodes with a
    ``sensing_radius`` and mobile nodes; its ``failures`` say which static nodes fail.
    ``params`` are the mission's parameters and any M-RRT parameter (``mrrt params wsn``
    lists the mission's). The same scenario and parameters give the same report (timing
    aside). The GIL is released while the core works."""
    record, tracks = wsn_parts(scenario, **params)
    return WsnReport._from_core(record, tracks)


# --- the independent re-check --------------------------------------------------------------------


@dataclass
class WsnCheck:
    """What :func:`check_report` found: ``problems`` is empty when everything holds.

    ``coverage`` maps each reported coverage name to ``(reported, lower, upper)``, the rigorous
    bracket the check computed; ``contacts`` are :class:`mrrt.timecheck.Contact` records."""

    problems: list[str] = field(default_factory=list)
    coverage: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    contacts: list[timecheck.Contact] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.problems


def coverage_bracket(
    discs: np.ndarray, bounds: Any, strips: int = 20000, boxes: np.ndarray | None = None
) -> tuple[float, float]:
    """A rigorous bracket ``(lower, upper)`` of the fraction of ``bounds`` covered by the union
    of ``discs`` ((n, 3) ``[x, y, r]``) and ``boxes`` ((m, 4) ``[x0, y0, x1, y1]``, a grid's
    blocked cells), by horizontal strips: a strip's covered area is at least its height times
    the union of the chords every point of the strip's height is in, and at most its height
    times the union of the chords that meet the strip anywhere. The bracket narrows about
    linearly with the strip height (numpy, no core code)."""
    x0, y0, x1, y1 = (float(b) for b in bounds)
    d = np.asarray(discs, dtype=float).reshape(-1, 3)
    q = np.zeros((0, 4)) if boxes is None else np.asarray(boxes, dtype=float).reshape(-1, 4)
    if len(d) == 0 and len(q) == 0:
        return 0.0, 0.0
    edges = np.linspace(y0, y1, strips + 1)
    totals = [0.0, 0.0]
    for start in range(0, strips, 500):  # chunks of strips, each with the shapes that reach it
        e = edges[start : min(strips, start + 500) + 1]
        near = d[(d[:, 1] + d[:, 2] > e[0]) & (d[:, 1] - d[:, 2] < e[-1])]
        near_boxes = q[(q[:, 3] > e[0]) & (q[:, 1] < e[-1])]
        if len(near) == 0 and len(near_boxes) == 0:
            continue
        for k, area in enumerate(_strip_areas(near, e, x0, x1, near_boxes)):
            totals[k] += area
    whole = (x1 - x0) * (y1 - y0)
    return totals[0] / whole, totals[1] / whole


def polygon_coverage_bracket(
    discs: np.ndarray, bounds: Any, polygons: Any, segments: int = 64
) -> tuple[float, float]:
    """A rigorous bracket ``(lower, upper)`` of the fraction of ``bounds`` covered by the union
    of ``discs`` ((n, 3) ``[x, y, r]``) and ``polygons`` (a shapely geometry), by shapely's exact
    polygon areas: each disc is replaced by a regular polygon of ``4 * segments`` sides
    inscribed in it (lower) and one drawn round it (upper), so the bracket's width is about
    (pi / (4 segments))^2 of the discs' area (no core code)."""
    import shapely

    x0, y0, x1, y1 = (float(b) for b in bounds)
    rect = shapely.box(x0, y0, x1, y1)
    d = np.asarray(discs, dtype=float).reshape(-1, 3)
    d = d[d[:, 2] > 0]
    grow = 1.0 / math.cos(math.pi / (4 * segments))
    out = []
    for scale in (1.0 - 1e-12, grow * (1.0 + 1e-12)):
        # shapely's buffer of a point puts its vertices on the circle.
        rounds = shapely.buffer(shapely.points(d[:, :2]), d[:, 2] * scale, quad_segs=segments)
        union = shapely.union_all([*rounds, polygons])
        out.append(float(shapely.area(shapely.intersection(union, rect))) / rect.area)
    return out[0], out[1]


def grid_boxes(scenario: Mapping[str, Any]) -> np.ndarray:
    """The blocked cells of the scenario's grid as (m, 4) ``[x0, y0, x1, y1]`` boxes, one per
    run of blocked cells along a row, read by :func:`mrrt.timecheck.static_grid` (no core
    code); none without a grid."""
    return _boxes(timecheck.static_grid(scenario))


def _boxes(grid: tuple[np.ndarray, float, tuple[float, float]] | None) -> np.ndarray:
    """:func:`grid_boxes` of a grid already read (``None``: no grid)."""
    if grid is None:
        return np.zeros((0, 4))
    cells, res, (ox, oy) = grid
    h = cells.shape[0]
    out = []
    for i, row in enumerate(cells):
        padded = np.concatenate([[False], row, [False]])
        flips = np.flatnonzero(padded[1:] != padded[:-1])
        y = oy + (h - 1 - i) * res
        for a, b in zip(flips[::2], flips[1::2]):
            out.append([ox + a * res, y, ox + b * res, y + res])
    return np.asarray(out, dtype=float).reshape(-1, 4)


def _strip_areas(
    d: np.ndarray, edges: np.ndarray, x0: float, x1: float, boxes: np.ndarray
) -> tuple[float, float]:
    """The (lower, upper) covered area of the strips between consecutive ``edges``."""
    lo_y, hi_y = edges[:-1, None], edges[1:, None]
    cy, r = d[None, :, 1], d[None, :, 2]
    # Farthest and nearest |y - cy| within each strip.
    far = np.maximum(np.abs(lo_y - cy), np.abs(hi_y - cy))
    inside = (lo_y <= cy) & (cy <= hi_y)
    near = np.where(inside, 0.0, np.minimum(np.abs(lo_y - cy), np.abs(hi_y - cy)))
    # A box's chord is its whole width: in every point of a strip it spans (lower), in some
    # point of a strip it meets (upper).
    spans = (boxes[None, :, 1] <= lo_y) & (boxes[None, :, 3] >= hi_y)
    meets = (boxes[None, :, 1] < hi_y) & (boxes[None, :, 3] > lo_y)
    out = []
    for dy, box_in in ((far, spans), (near, meets)):
        h2 = r**2 - dy**2
        w = np.sqrt(np.maximum(h2, 0.0))
        a = np.clip(d[None, :, 0] - w, x0, x1)
        b = np.clip(d[None, :, 0] + w, x0, x1)
        b = np.where(h2 > 0, b, a)  # empty chords
        ba = np.broadcast_to(np.clip(boxes[None, :, 0], x0, x1), box_in.shape)
        bb = np.where(box_in, np.clip(boxes[None, :, 2], x0, x1), ba)
        a = np.concatenate([a, ba], axis=1)
        b = np.concatenate([b, bb], axis=1)
        order = np.argsort(a, axis=1)
        a = np.take_along_axis(a, order, axis=1)
        b = np.take_along_axis(b, order, axis=1)
        reach = np.maximum.accumulate(b, axis=1)
        prev = np.concatenate([np.full((len(a), 1), -np.inf), reach[:, :-1]], axis=1)
        length = np.sum(np.maximum(0.0, b - np.maximum(a, prev)), axis=1)
        out.append(float(np.sum(length * np.diff(edges))))
    return out[0], out[1]


def _discs(points: Any, radius: float) -> np.ndarray:
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return np.column_stack([p, np.full(len(p), float(radius))])


def _on_path(xy: np.ndarray, pieces: list[Piece], tol: float = 1e-3) -> bool:
    """Whether every point of ``xy``, in order along the path, is within ``tol`` of it (the path
    sampled 0.5 mm apart, searched forward from the last match)."""
    step = 5e-4
    dense = _convert.dense(pieces, step)
    if len(dense) == 0:
        return False
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    j = 0
    for k, p in enumerate(xy):
        hop = np.linalg.norm(p - xy[k - 1]) if k else 0.0
        # The next sample is at most `hop` (plus the chord error) further along the path.
        end = int(np.searchsorted(along, along[j] + 1.01 * hop + 10 * step, side="right"))
        window = dense[j : max(end, j + 1)]
        d2 = np.sum((window - p) ** 2, axis=1)
        best = int(np.argmin(d2))
        if d2[best] > tol * tol:
            return False
        j += best
    return True


def check_report(record: Mapping[str, Any], strips: int = 20000) -> WsnCheck:
    """Re-check a mission report from its contents alone, with no core code:

    - the failed nodes are the scenario's (the listed ones, or as many distinct ones as drawn);
    - each coverage value lies in the rigorous bracket of :func:`coverage_bracket` computed from
      the scenario's nodes, the failures and the reached targets;
    - the same for the coverage of the free area (``free_coverage``: the workspace minus the
      obstacles, a grid's blocked cells and polygons included);
    - every trajectory starts at its node, steps at most ``speed * time_step`` per
      ``time_step`` (<= 0.1 s), stays on its planned path (within 1 mm), and a moved node ends
      at its assigned target (distinct targets);
    - the joint execution passes :func:`mrrt.timecheck.check_tracks`: no two nodes, no node and
      an obstacle, static node, blocked cell or polygon, no node and the walls may touch at any time
      (conservative between samples).
    """
    out = WsnCheck()
    s = record["scenario"]
    statics = np.asarray((s.get("static_nodes") or {}).get("positions", []), float).reshape(-1, 2)
    r_static = float((s.get("static_nodes") or {}).get("sensing_radius", math.nan))
    mobile = s.get("mobile_nodes") or {}
    r_mobile = float(mobile.get("sensing_radius", r_static))
    failed = _check_failed(record, s.get("failures") or {}, len(statics), out.problems)
    working = np.array([i not in failed for i in range(len(statics))], dtype=bool)
    targets = np.asarray(record["targets"], float).reshape(-1, 2)
    reached = _check_assignment(record, out.problems)
    layouts = {
        "coverage_before": _discs(statics, r_static),
        "coverage_after_failure": _discs(statics[working], r_static),
        "coverage_after_repair": np.concatenate(
            [_discs(statics[working], r_static), _discs(targets[reached], r_mobile)]
        ),
    }
    # The map, read once for the coverage brackets and the contacts.
    grid, polygons = timecheck.static_grid(s), timecheck.static_polygons(s)
    _check_coverage(record, layouts, strips, out, _boxes(grid), polygons)
    tracks = _check_trajectories(record, mobile, targets, out.problems)
    _check_contacts(s, tracks, out, grid, polygons)
    return out


def _check_failed(
    record: Mapping[str, Any], spec: Mapping[str, Any], n_static: int, problems: list[str]
) -> set[int]:
    """The failed nodes, checked against the scenario's ``failures`` entry ``spec``: the listed
    nodes, or ``count`` distinct ones, each one of the ``n_static`` static nodes."""
    failed = set(record["failed"])
    if "nodes" in spec and sorted(spec["nodes"]) != list(record["failed"]):
        problems.append(f"failed: {record['failed']} are not the listed {spec['nodes']}")
    if "count" in spec and (len(failed) != spec["count"] or len(record["failed"]) != len(failed)):
        problems.append(f"failed: {record['failed']} are not {spec['count']} distinct nodes")
    if any(not 0 <= i < n_static for i in failed):
        problems.append(f"failed: {record['failed']} holds a node that does not exist")
    return failed


def _check_assignment(record: Mapping[str, Any], problems: list[str]) -> list[int]:
    """The reached targets, in the order of the nodes assigned to them, checked distinct."""
    reached = [j for j in record["assignment"] if j is not None]
    if len(set(reached)) != len(reached):
        problems.append(f"assignment: a target is used twice: {record['assignment']}")
    return reached


def _check_coverage(
    record: Mapping[str, Any],
    layouts: Mapping[str, np.ndarray],
    strips: int,
    out: WsnCheck,
    cells: np.ndarray,
    polygons: Any,
) -> None:
    """Each coverage value of the report (keyed as ``layouts``, whose values are the sensing
    discs of that moment) and of ``free_coverage`` lies in its bracket, the map's blocked
    ``cells`` (:func:`grid_boxes`) and ``polygons`` (shapely, or ``None``) counted as obstacles;
    the brackets go to ``out.coverage``."""
    s = record["scenario"]
    obstacles = np.asarray(
        [[*o["center"], o["radius"]] for o in s.get("obstacles", []) if o["type"] == "circle"],
        dtype=float,
    ).reshape(-1, 3)

    def with_obstacles(discs: np.ndarray) -> tuple[float, float]:
        if polygons is None:
            return coverage_bracket(discs, s["bounds"], strips, cells)
        return polygon_coverage_bracket(discs, s["bounds"], polygons)

    b_lo, b_hi = with_obstacles(obstacles)
    free = record.get("free_coverage", [None] * 3)
    for k, (name, discs) in enumerate(layouts.items()):
        lo, hi = coverage_bracket(discs, s["bounds"], strips)
        got = float(record[name])
        out.coverage[name] = (got, lo, hi)
        if not (lo - 1e-12 <= got <= hi + 1e-12):
            out.problems.append(f"{name}: {got} is outside the bracket [{lo}, {hi}]")
        # Of the free area: (|U + O| - |O|) / (1 - |O|), increasing in |U + O|, decreasing in |O|.
        a_lo, a_hi = with_obstacles(np.concatenate([discs, obstacles]))
        f_lo = (a_lo - b_hi) / (1.0 - b_hi) if b_hi < 1 else 0.0
        f_hi = (a_hi - b_lo) / (1.0 - b_lo) if b_lo < 1 else 1.0
        label = f"free_coverage[{k}]"
        if free[k] is None or not (f_lo - 1e-12 <= float(free[k]) <= f_hi + 1e-12):
            out.problems.append(f"{label}: {free[k]} is outside the bracket [{f_lo}, {f_hi}]")
        else:
            out.coverage[label] = (float(free[k]), f_lo, f_hi)


def _check_trajectories(
    record: Mapping[str, Any],
    mobile: Mapping[str, Any],
    targets: np.ndarray,
    problems: list[str],
) -> list[tuple[np.ndarray, np.ndarray, float, float]]:
    """Each trajectory starts at its node of the ``mobile`` set at t = 0, is sampled at most
    ``time_step`` apart, moves no faster than ``speed``, and, for a moved node, ends at its
    target and stays on its planned path. The tracks for :func:`mrrt.timecheck.check_tracks`:
    ``(times, positions, radius, speed)`` of each trajectory that starts right."""
    dt = float(record["time_step"])
    speed = float(record["speed"])
    radius = float(record["node_radius"])
    if not 0 < dt <= 0.1:
        problems.append(f"time_step: {dt} s is not in (0, 0.1]")
    tracks = []
    starts = np.asarray(mobile.get("positions", []), float).reshape(-1, 2)
    for i, (node, traj) in enumerate(zip(record["nodes"], record["trajectories"])):
        tr = np.asarray(traj, float).reshape(-1, 3)
        if len(tr) == 0 or np.linalg.norm(tr[0, 1:] - starts[i]) > 1e-9 or tr[0, 0] != 0.0:
            problems.append(f"trajectories[{i}]: does not start at mobile node {i} at t = 0")
            continue
        if len(tr) > 1:
            steps = np.diff(tr[:, 0])
            if np.any(steps > dt * (1 + 1e-9)) or np.any(steps <= 0):
                problems.append(f"trajectories[{i}]: samples are not {dt} s apart")
            far = np.linalg.norm(np.diff(tr[:, 1:], axis=0), axis=1) > speed * steps * (1 + 1e-9)
            if np.any(far):
                problems.append(f"trajectories[{i}]: moves faster than {speed} m/s")
        j = record["assignment"][i]
        if node["status"] == "moved" and (
            j is None or np.linalg.norm(tr[-1, 1:] - targets[j]) > 1e-9
        ):
            problems.append(f"trajectories[{i}]: does not end at its target {j}")
        if node["status"] == "moved" and not _on_path(tr[:, 1:], _convert.pieces(node["pieces"])):
            problems.append(f"trajectories[{i}]: leaves its planned path (by more than 1 mm)")
        tracks.append((tr[:, 0], tr[:, 1:], radius, speed))
    return tracks


def _check_contacts(
    scenario: Mapping[str, Any],
    tracks: list[tuple[np.ndarray, np.ndarray, float, float]],
    out: WsnCheck,
    grid: tuple[np.ndarray, float, tuple[float, float]] | None,
    polygons: Any,
) -> None:
    """No two tracks, no track and an obstacle, static node, blocked cell of ``grid`` or
    ``polygons``, no track and the walls touch (:func:`mrrt.timecheck.check_tracks`); the
    contacts go to ``out.contacts``."""
    obstacles_only = {k: v for k, v in scenario.items() if k != "mobile_nodes"}
    out.contacts = timecheck.check_tracks(
        tracks,
        static_disks=timecheck.static_disks(obstacles_only),
        bounds=tuple(scenario["bounds"]),
        pairs="all",
        grid=grid,
        polygons=polygons,
    )
    for c in out.contacts:
        out.problems.append(
            f"contact: {c.kind} {c.i}-{c.j} in [{c.t0:.2f}, {c.t1:.2f}] s "
            f"(clearance bound {c.lower_bound_clearance:.4f} m)"
        )
