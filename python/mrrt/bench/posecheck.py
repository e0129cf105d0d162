"""An independent check of a path's poses, curvature and clearance, from the pieces of a result
record alone (numpy only; nothing here is shared with the planner).

A record's ``path.pieces`` are ``{"type": "line", "points": [a, b]}``, ``{"type":
"quad_bezier", "points": [p0, p1, p2]}`` and ``{"type": "arc", "center": [cx, cy], "radius": r,
"start_angle": a0, "end_angle": a1}`` (counter-clockwise when ``a1 > a0``). Every quantity is
recomputed here from those closed forms:

* headings: the tangent at the first piece's start and the last piece's end against the asked
  start and goal yaw, wrapped to [0, π];
* curvature: 0 on a line, ``1 / r`` on an arc, and on a quadratic Bézier ``B(t)`` the exact
  maximum of ``|B' x B''| / |B'|^3``: with ``A = p1 - p0`` and ``D = p2 - 2 p1 + p0``,
  ``B' = 2 (A + t D)`` and ``B' x B'' = 4 A x D`` is constant, so the curvature is largest
  where ``|A + t D|`` is smallest, at ``t = clamp(-A.D / |D|^2, 0, 1)``;
* continuity: the position gap and the tangent-direction jump between consecutive pieces;
* clearance: for lines and arcs the exact distance from each disk's centre to the piece minus
  the disk's radius; for Béziers the same from points along the curve at most ``step``
  (1 cm) apart; optionally against blocked grid cells (exact distance to each square, from the
  same points) and the free bounds;
* length: exact for lines and arcs, composite Gauss-Legendre for Béziers (to about 1e-12 m).

:func:`grown_disks` reads the disks a point robot must avoid straight from a scenario dict.
:func:`check_poses` checks a dense sequence of ``(x, y, yaw)`` poses (the OMPL Dubins anchors'
output) the same way.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["check", "check_poses", "check_record", "grown_disks", "wrap_angle"]

#: Spacing (metres) of the points whose clearance is measured on curves without a closed form.
STEP = 0.01

_GX, _GW = np.polynomial.legendre.leggauss(16)


def wrap_angle(a: float) -> float:
    """``|a|`` wrapped to [0, π]: how far apart two directions ``a`` radians apart are."""
    return abs(math.remainder(a, 2.0 * math.pi))


def grown_disks(scenario: Mapping[str, Any]) -> np.ndarray:
    """The disks of a scenario dict grown by its robot radius, as an (n, 3) array of ``[x, y,
    r]``: circular obstacles, static nodes (default radius 0.1 m) and mobile nodes (0.2 m),
    read from the dict's fields, the robot's radius 0.2 m when the dict gives none."""
    grow = float((scenario.get("robot") or {}).get("radius", 0.2))
    rows = [
        [float(o["center"][0]), float(o["center"][1]), float(o["radius"]) + grow]
        for o in scenario.get("obstacles") or []
        if o.get("type", "circle") == "circle"
    ]
    for key, default in (("static_nodes", 0.1), ("mobile_nodes", 0.2)):
        nodes = scenario.get(key) or {}
        r = float(nodes.get("radius", default)) + grow
        rows += [[float(x), float(y), r] for x, y in nodes.get("positions", [])]
    return np.asarray(rows, dtype=float).reshape(-1, 3)


# --- one piece ------------------------------------------------------------------------------


class _Piece:
    """One piece's closed forms: ``kind``, control points ``p`` (lines and Béziers) or the arc's
    ``(cx, cy, r, a0, a1)``."""

    def __init__(self, record: Mapping[str, Any]) -> None:
        self.kind = str(record["type"])
        if self.kind == "arc":
            cx, cy = (float(v) for v in record["center"])
            a0, a1 = float(record["start_angle"]), float(record["end_angle"])
            self.arc = (cx, cy, float(record["radius"]), a0, a1)
            self.p = self.at(np.array([0.0, 1.0]))
        elif self.kind in ("line", "quad_bezier"):
            self.p = np.asarray(record["points"], dtype=float)
            if self.p.shape != ((2, 2) if self.kind == "line" else (3, 2)):
                raise ValueError(f"{self.kind}: points must have shape {self.p.shape}")
        else:
            raise ValueError(f"unknown piece type {self.kind!r}")

    def at(self, t: np.ndarray) -> np.ndarray:
        """Points at parameters ``t`` in [0, 1], an (n, 2) array."""
        t = t[:, None]
        if self.kind == "arc":
            cx, cy, r, a0, a1 = self.arc
            a = a0 + (a1 - a0) * t[:, 0]
            return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])
        p = self.p
        if self.kind == "line":
            return p[0] + t * (p[1] - p[0])
        return (1 - t) ** 2 * p[0] + 2 * (1 - t) * t * p[1] + t**2 * p[2]

    def heading(self, end: int) -> float | None:
        """Tangent direction (rad) at the start (``end=0``) or the end (``end=1``); ``None`` on a
        piece of no length."""
        if self.kind == "arc":
            _, _, r, a0, a1 = self.arc
            if r <= 0.0 or a1 == a0:
                return None
            a = a1 if end else a0
            return a + math.copysign(math.pi / 2, a1 - a0)
        p = self.p
        if self.kind == "line":
            d = p[1] - p[0]
        else:
            # B' at the end, or where it vanishes (a doubled control point) its limit direction.
            d = (p[2] - p[1]) if end else (p[1] - p[0])
            if not np.any(d):
                d = p[2] - p[0]
        if not np.any(d):
            return None
        return math.atan2(d[1], d[0])

    def max_curvature(self) -> float:
        if self.kind == "line":
            return 0.0
        if self.kind == "arc":
            r = self.arc[2]
            return math.inf if r <= 0.0 else 1.0 / r
        a = self.p[1] - self.p[0]
        d = self.p[2] - 2 * self.p[1] + self.p[0]
        cross = abs(a[0] * d[1] - a[1] * d[0])
        if cross == 0.0:
            return 0.0  # the control points are collinear: a straight curve
        dd = float(d @ d)
        t = min(max(-float(a @ d) / dd, 0.0), 1.0) if dd > 0.0 else 0.0
        speed = math.hypot(*(a + t * d))
        return math.inf if speed == 0.0 else cross / (2.0 * speed**3)

    def length(self) -> float:
        if self.kind == "arc":
            _, _, r, a0, a1 = self.arc
            return abs(r * (a1 - a0))
        if self.kind == "line":
            return float(np.linalg.norm(self.p[1] - self.p[0]))
        a = self.p[1] - self.p[0]
        d = self.p[2] - 2 * self.p[1] + self.p[0]
        panels = 32
        lo = np.arange(panels)[:, None] / panels
        t = (lo + (_GX[None, :] + 1.0) / (2.0 * panels)).ravel()
        speed = 2.0 * np.linalg.norm(a[None, :] + t[:, None] * d[None, :], axis=1)
        return float(np.sum(np.tile(_GW, panels) * speed) / (2.0 * panels))

    def span(self) -> float:
        """An upper bound of the length: the control polygon (an arc's own length)."""
        if self.kind == "arc":
            return self.length()
        return float(np.sum(np.linalg.norm(np.diff(self.p, axis=0), axis=1)))

    def samples(self, step: float) -> np.ndarray:
        """Points along the piece, both ends included, at most ``step`` apart."""
        n = max(1, math.ceil(self.span() / step))
        return self.at(np.linspace(0.0, 1.0, n + 1))

    def disk_clearance(self, disks: np.ndarray, step: float) -> np.ndarray:
        """Distance from the piece to each disk's boundary (negative inside), exact for lines
        and arcs, from points ``step`` apart on Béziers."""
        c, r = disks[:, :2], disks[:, 2]
        if self.kind == "line":
            a, b = self.p
            d = b - a
            dd = float(d @ d)
            t = np.clip(((c - a) @ d) / dd, 0.0, 1.0) if dd > 0.0 else np.zeros(len(c))
            return np.linalg.norm(a + t[:, None] * d - c, axis=1) - r
        if self.kind == "arc":
            return _arc_distance(self.arc, c) - r
        return _point_distance(self.samples(step), c).min(axis=0) - r


def _arc_distance(arc: tuple[float, ...], q: np.ndarray) -> np.ndarray:
    """Exact distance from each point of ``q`` (m, 2) to a circle arc: to the circle where the
    point's direction from the centre lies in the swept angles, else to the nearer end."""
    cx, cy, r, a0, a1 = arc
    lo, sweep = (a0, a1 - a0) if a1 >= a0 else (a1, a0 - a1)
    v = q - np.array([cx, cy])
    rho = np.hypot(v[:, 0], v[:, 1])
    inside = np.mod(np.arctan2(v[:, 1], v[:, 0]) - lo, 2.0 * math.pi) <= sweep
    inside |= sweep >= 2.0 * math.pi
    ends = np.array([[cx + r * math.cos(a), cy + r * math.sin(a)] for a in (a0, a1)])
    to_ends = _point_distance(ends, q).min(axis=0)
    return np.where(inside, np.abs(rho - r), to_ends)


def _point_distance(pts: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(n, m) distances between ``pts`` (n, 2) and ``q`` (m, 2)."""
    return np.linalg.norm(pts[:, None, :] - q[None, :, :], axis=2)


def _cell_clearance(
    pts: np.ndarray, cells: np.ndarray, resolution: float, origin: Sequence[float]
) -> float:
    """Smallest distance from ``pts`` to a blocked square of the grid (``cells`` (h, w), True
    blocked, row 0 the top), exact; 0 inside a blocked square."""
    h, _ = cells.shape
    rows, cols = np.nonzero(cells)
    if rows.size == 0 or pts.size == 0:
        return math.inf
    half = resolution / 2.0
    centres = np.column_stack(
        [origin[0] + (cols + 0.5) * resolution, origin[1] + (h - 1 - rows + 0.5) * resolution]
    )
    best = math.inf
    for chunk in np.array_split(pts, max(1, len(pts) * len(centres) // 2_000_000)):
        gap = np.maximum(np.abs(chunk[:, None, :] - centres[None, :, :]) - half, 0.0)
        best = min(best, float(np.hypot(gap[..., 0], gap[..., 1]).min()))
    return best


def _near_cell_clearance(
    pts: np.ndarray,
    cells: np.ndarray,
    resolution: float,
    origin: Sequence[float],
    reach: float,
) -> float:
    """Smallest distance from ``pts`` to a blocked square of the grid (as
    :func:`_cell_clearance`), exact when below ``reach`` (m), ``reach`` otherwise. Only the
    cells within ``reach`` of a point are visited, by their offset from the point's own cell:
    O(points x (reach / resolution)^2), whatever the size of the map."""
    h, w = cells.shape
    up = np.asarray(cells, dtype=bool)[::-1]
    s = float(resolution)
    ox, oy = float(origin[0]), float(origin[1])
    k = math.ceil(reach / s) + 1
    col = np.floor((pts[:, 0] - ox) / s).astype(np.int64)
    row = np.floor((pts[:, 1] - oy) / s).astype(np.int64)
    best = float(reach)
    for dr in range(-k, k + 1):
        for dc in range(-k, k + 1):
            c, r = col + dc, row + dr
            inside = (c >= 0) & (c < w) & (r >= 0) & (r < h)
            hit = np.zeros(len(pts), dtype=bool)
            hit[inside] = up[r[inside], c[inside]]
            if not hit.any():
                continue
            x0, y0 = ox + c[hit] * s, oy + r[hit] * s
            px, py = pts[hit, 0], pts[hit, 1]
            dx = np.maximum(np.maximum(x0 - px, 0.0), px - (x0 + s))
            dy = np.maximum(np.maximum(y0 - py, 0.0), py - (y0 + s))
            best = min(best, float(np.hypot(dx, dy).min()))
    return best


def _bounds_clearance(pts: np.ndarray, bounds: Sequence[float]) -> float:
    """Smallest distance from ``pts`` to the edge of the box ``[x0, y0, x1, y1]`` (negative
    outside it)."""
    x0, y0, x1, y1 = (float(v) for v in bounds)
    return float(np.min([pts[:, 0] - x0, x1 - pts[:, 0], pts[:, 1] - y0, y1 - pts[:, 1]]))


# --- the whole path -------------------------------------------------------------------------


def _pose(value: Sequence[float] | None) -> tuple[np.ndarray, float | None] | None:
    if value is None:
        return None
    v = [float(x) for x in value]
    return np.array(v[:2]), (v[2] if len(v) > 2 else None)


def _end_errors(
    asked: Sequence[float] | None, xy: np.ndarray, yaw: float | None
) -> tuple[float | None, float | None]:
    """``(position error, heading error)`` of a path end against the asked pose (``None`` when
    nothing was asked; a heading error of ``inf`` when the end has no direction)."""
    pose = _pose(asked)
    if pose is None:
        return None, None
    pos = float(np.linalg.norm(xy - pose[0]))
    if pose[1] is None:
        return pos, None
    return pos, math.inf if yaw is None else wrap_angle(yaw - pose[1])


def check(
    pieces: Sequence[Mapping[str, Any]],
    disks: Any = (),
    *,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    grid: tuple[np.ndarray, float, Sequence[float]] | None = None,
    bounds: Sequence[float] | None = None,
    step: float = STEP,
    heading_tol: float = 1e-3,
    position_tol: float = 1e-6,
    g1_tol: float = 1e-3,
    curvature_limit: float | None = None,
) -> dict[str, Any]:
    """Check a record's ``path.pieces`` against the grown ``disks`` ((n, 3) ``[x, y, r]``),
    the asked ``start`` and ``goal`` poses (``[x, y, yaw]``; ``[x, y]`` checks the position
    only), an optional occupancy ``grid`` ``(cells, resolution, origin)`` (cells (h, w) bool,
    True blocked, row 0 the top) and optional free ``bounds`` ``[x0, y0, x1, y1]``.

    Returns a dict: ``start_heading_error``, ``goal_heading_error`` (rad in [0, π], ``None``
    without an asked yaw), ``start_position_error``, ``goal_position_error`` (m),
    ``max_curvature`` (1/m), ``g1_max_gap`` (largest tangent-direction jump between
    consecutive pieces, rad), ``g0_max_gap`` (largest position gap between them, m),
    ``min_clearance`` (m to the nearest disk boundary, negative inside one; ``inf`` without
    disks), ``grid_clearance`` and ``bounds_clearance`` (m, ``None`` when not given),
    ``length`` (m), and ``ok`` with ``failures``: one line per broken tolerance (headings within
    ``heading_tol``, ends within ``position_tol``, joints within ``g1_tol`` rad and
    ``position_tol`` m, every clearance >= 0, the curvature at most ``curvature_limit`` when
    given).

    Cost: O(pieces x disks) for lines and arcs; Béziers O(samples x disks), samples ``step``
    apart.
    """
    chain = [_Piece(p) for p in pieces]
    if not chain:
        raise ValueError("pieces: the path has no piece")
    disk_rows = np.asarray(disks, dtype=float).reshape(-1, 3)
    headings = [(p.heading(0), p.heading(1)) for p in chain]
    first = next((h[0] for h in headings if h[0] is not None), None)
    last = next((h[1] for h in reversed(headings) if h[1] is not None), None)
    start_pos, start_yaw = _end_errors(start, chain[0].p[0], first)
    goal_pos, goal_yaw = _end_errors(goal, chain[-1].p[-1], last)

    g0 = max(
        (float(np.linalg.norm(a.p[-1] - b.p[0])) for a, b in zip(chain, chain[1:])), default=0.0
    )
    g1, previous = 0.0, None
    for h0, h1 in headings:
        if h0 is None:
            continue  # a piece of no length has no direction to compare
        if previous is not None:
            g1 = max(g1, wrap_angle(h0 - previous))
        previous = h1

    min_clearance = math.inf
    if len(disk_rows):
        min_clearance = min(float(p.disk_clearance(disk_rows, step).min()) for p in chain)
    pts = None
    if grid is not None or bounds is not None:
        pts = np.concatenate([p.samples(step) for p in chain])
    grid_clearance = None if grid is None else _cell_clearance(pts, *grid)
    bounds_clearance = None if bounds is None else _bounds_clearance(pts, bounds)

    out: dict[str, Any] = {
        "start_heading_error": start_yaw,
        "goal_heading_error": goal_yaw,
        "start_position_error": start_pos,
        "goal_position_error": goal_pos,
        "max_curvature": max(p.max_curvature() for p in chain),
        "g1_max_gap": g1,
        "g0_max_gap": g0,
        "min_clearance": min_clearance,
        "grid_clearance": grid_clearance,
        "bounds_clearance": bounds_clearance,
        "length": sum(p.length() for p in chain),
    }
    failures = _failures(out, heading_tol, position_tol, g1_tol, curvature_limit)
    out["ok"], out["failures"] = not failures, failures
    return out


def check_record(
    record: Mapping[str, Any], scenario: Mapping[str, Any], **tolerances: Any
) -> dict[str, Any]:
    """:func:`check` of a result record (its ``pieces``, or ``path.pieces``) in the scenario
    dict it was planned in: the disks by :func:`grown_disks`, the bounds shrunk by the robot's
    radius, the asked start and goal the scenario's (``[x, y]`` or ``[x, y, yaw]``);
    ``tolerances`` as :func:`check`'s keywords."""
    pieces = record.get("pieces")
    if pieces is None:
        pieces = record["path"]["pieces"]
    grow = float((scenario.get("robot") or {}).get("radius", 0.2))
    x0, y0, x1, y1 = (float(v) for v in scenario["bounds"])
    return check(
        pieces,
        grown_disks(scenario),
        start=scenario.get("start"),
        goal=scenario.get("goal"),
        bounds=[x0 + grow, y0 + grow, x1 - grow, y1 - grow],
        **tolerances,
    )


def _failures(
    r: Mapping[str, Any],
    heading_tol: float,
    position_tol: float,
    g1_tol: float,
    curvature_limit: float | None,
    clearance_tol: float = 0.0,
) -> list[str]:
    """One line per value of ``r`` outside its tolerance."""
    bad = []
    for end in ("start", "goal"):
        h, p = r[f"{end}_heading_error"], r[f"{end}_position_error"]
        if h is not None and not h <= heading_tol:
            bad.append(f"{end} heading off by {h:.6g} rad (tolerance {heading_tol:g})")
        if p is not None and not p <= position_tol:
            bad.append(f"{end} position off by {p:.6g} m (tolerance {position_tol:g})")
    if r.get("g1_max_gap", 0.0) > g1_tol:
        bad.append(f"tangent jumps by {r['g1_max_gap']:.6g} rad at a joint (tolerance {g1_tol:g})")
    if r.get("g0_max_gap", 0.0) > position_tol:
        bad.append(f"pieces {r['g0_max_gap']:.6g} m apart at a joint (tolerance {position_tol:g})")
    for key in ("min_clearance", "grid_clearance", "bounds_clearance"):
        v = r.get(key)
        if v is not None and v < -clearance_tol:
            bad.append(f"{key} {v:.6g} m: the path enters an obstacle")
    if curvature_limit is not None and not r["max_curvature"] <= curvature_limit:
        bad.append(f"curvature {r['max_curvature']:.6g} 1/m above the limit {curvature_limit:g}")
    return bad


def check_poses(
    poses: Any,
    disks: Any = (),
    *,
    start: Sequence[float] | None = None,
    goal: Sequence[float] | None = None,
    bounds: Sequence[float] | None = None,
    grid: tuple[np.ndarray, float, Sequence[float]] | None = None,
    grid_radius: float = 0.0,
    heading_tol: float = 1e-3,
    position_tol: float = 1e-6,
    max_spacing: float | None = None,
    clearance_tol: float = 0.0,
) -> dict[str, Any]:
    """Check dense poses ((n, 3) ``[x, y, yaw]`` rows) against the grown ``disks``, the asked
    ``start`` and ``goal`` poses, the free ``bounds`` and an optional occupancy ``grid``
    ``(cells, resolution, origin)`` (as :func:`check`'s) whose cells are grown by
    ``grid_radius`` (m): the first and last pose's position and heading errors (keys as
    :func:`check`), ``min_clearance``, ``bounds_clearance`` and ``grid_clearance`` (m from the
    grown cells, the distance to the nearest blocked square less ``grid_radius``; exact up to
    ``grid_radius`` + one cell, that much beyond; ``None`` without a grid) of the positions,
    ``max_spacing`` (the longest step between consecutive positions, m; a failure above the
    ``max_spacing`` argument when given), ``length`` (the polyline's), ``ok`` and ``failures``
    (a clearance below ``-clearance_tol`` fails: what a path checked only at discrete states
    may cut into an obstacle)."""
    p = np.asarray(poses, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise ValueError(f"poses: must be an (n, 3) array of [x, y, yaw], got shape {p.shape}")
    disk_rows = np.asarray(disks, dtype=float).reshape(-1, 3)
    start_pos, start_yaw = _end_errors(start, p[0, :2], float(p[0, 2]))
    goal_pos, goal_yaw = _end_errors(goal, p[-1, :2], float(p[-1, 2]))
    steps = np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1)
    min_clearance = math.inf
    if len(disk_rows):
        dist = _point_distance(p[:, :2], disk_rows[:, :2]) - disk_rows[None, :, 2]
        min_clearance = float(dist.min())
    bounds_clearance = None if bounds is None else _bounds_clearance(p[:, :2], bounds)
    grid_clearance = None
    if grid is not None:
        reach = float(grid_radius) + float(grid[1])
        grid_clearance = _near_cell_clearance(p[:, :2], *grid, reach) - float(grid_radius)
    out: dict[str, Any] = {
        "start_heading_error": start_yaw,
        "goal_heading_error": goal_yaw,
        "start_position_error": start_pos,
        "goal_position_error": goal_pos,
        "min_clearance": min_clearance,
        "bounds_clearance": bounds_clearance,
        "grid_clearance": grid_clearance,
        "max_spacing": float(steps.max()) if steps.size else 0.0,
        "length": float(steps.sum()),
    }
    failures = _failures(out, heading_tol, position_tol, math.inf, None, clearance_tol)
    if max_spacing is not None and out["max_spacing"] > max_spacing:
        failures.append(f"poses {out['max_spacing']:.6g} m apart (at most {max_spacing:g})")
    out["ok"], out["failures"] = not failures, failures
    return out
