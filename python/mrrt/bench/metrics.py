"""What the benchmark measures on a path, independently of the core.

Everything here is plain numpy over the world the core describes
(:meth:`mrrt.Scenario.world_info`: the disks already inflated by the robot radius, the bounds
already shrunk by it). The collision verdict in particular never asks the core: a bug in the
core's checks cannot hide itself behind them.

A path is a list of pieces as the result record stores them (docs/result-format.md): ``line``
(two points), ``quad_bezier`` (three control points) or ``arc`` (``center``, ``radius``,
``start_angle``, ``end_angle``, radians, counter-clockwise positive). A polyline (OMPL's
answer, a raw tree path) becomes line pieces with :func:`polyline_pieces`.

>>> import numpy as np
>>> w = DiskWorld(np.array([[5.0, 5.0]]), np.array([1.0]), (0.0, 0.0, 10.0, 10.0))
>>> collision(polyline_pieces([[1, 5], [9, 5]]), w).verdict
'collision'
>>> collision(polyline_pieces([[1, 6], [9, 6]]), w).verdict  # touches the disk: free
'free'
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np

#: Largest spacing of the samples on curved pieces, metres (the collision check and clearance).
CURVE_STEP = 0.01
#: How deep a path may enter a disk, or leave the bounds, and still count as free, metres.
TOLERANCE = 1e-9
#: Spacing of the resampled path the smoothness is computed on, metres.
SMOOTHNESS_STEP = 0.05

Piece = Mapping[str, Any]


class DiskWorld(NamedTuple):
    """Inflated disks (centres ``(n, 2)``, radii ``(n,)``) and the free bounds
    ``(x0, y0, x1, y1)`` of a point robot."""

    centers: np.ndarray
    radii: np.ndarray
    bounds: tuple[float, float, float, float]

    @classmethod
    def from_info(cls, info: Mapping[str, Any]) -> DiskWorld:
        """The world of :meth:`mrrt.Scenario.world_info`."""
        disks = info["disks"]
        centers = np.array([d["center"] for d in disks], dtype=float).reshape(-1, 2)
        radii = np.array([d["radius"] for d in disks], dtype=float)
        x0, y0, x1, y1 = (float(v) for v in info["free_bounds"])
        return cls(centers, radii, (x0, y0, x1, y1))


def polyline_pieces(points: Any) -> list[dict[str, Any]]:
    """Line pieces joining consecutive points."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    return [
        {"type": "line", "points": [p[i].tolist(), p[i + 1].tolist()]} for i in range(len(p) - 1)
    ]


def _bezier(points: np.ndarray, t: np.ndarray) -> np.ndarray:
    t = t[:, None]
    return (1 - t) ** 2 * points[0] + 2 * (1 - t) * t * points[1] + t**2 * points[2]


def _curve_points(piece: Piece, step: float) -> np.ndarray:
    """Points along a curved piece, both ends included, at most ``step`` apart."""
    if piece["type"] == "quad_bezier":
        p = np.asarray(piece["points"], dtype=float)
        # The control polygon is at least as long as the curve.
        span = float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        n = max(1, math.ceil(span / step))
        return _bezier(p, np.linspace(0.0, 1.0, n + 1))
    if piece["type"] == "arc":
        c = np.asarray(piece["center"], dtype=float)
        r = float(piece["radius"])
        a0, a1 = float(piece["start_angle"]), float(piece["end_angle"])
        n = max(1, math.ceil(r * abs(a1 - a0) / step))
        a = np.linspace(a0, a1, n + 1)
        return c + r * np.column_stack([np.cos(a), np.sin(a)])
    raise ValueError(f"pieces: unknown piece type {piece['type']!r}")


def piece_points(piece: Piece, step: float) -> np.ndarray:
    """Points along any piece, both ends included, at most ``step`` apart."""
    if piece["type"] == "line":
        a, b = (np.asarray(q, dtype=float) for q in piece["points"])
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / step))
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        return a + t * (b - a)
    return _curve_points(piece, step)


def dense_points(pieces: Sequence[Piece], step: float = CURVE_STEP) -> np.ndarray:
    """The whole path as points at most ``step`` apart (``(0, 2)`` for no path)."""
    if not pieces:
        return np.empty((0, 2))
    chunks = [piece_points(p, step) for p in pieces]
    return np.concatenate([chunks[0]] + [c[1:] for c in chunks[1:]])


def length(pieces: Sequence[Piece]) -> float:
    """Arc length: exact for lines and arcs, the 1 cm polyline for Béziers."""
    total = 0.0
    for p in pieces:
        if p["type"] == "line":
            a, b = (np.asarray(q, dtype=float) for q in p["points"])
            total += float(np.linalg.norm(b - a))
        elif p["type"] == "arc":
            total += float(p["radius"]) * abs(float(p["end_angle"]) - float(p["start_angle"]))
        else:
            q = _curve_points(p, CURVE_STEP)
            total += float(np.sum(np.linalg.norm(np.diff(q, axis=0), axis=1)))
    return total


def _near(world: DiskWorld, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Indices of the disks that may come within reach of the box ``[lo, hi]``."""
    c, r = world.centers, world.radii
    keep = np.all(c + r[:, None] >= lo, axis=1) & np.all(c - r[:, None] <= hi, axis=1)
    return np.nonzero(keep)[0]


class Clearance(NamedTuple):
    """The smallest distance from a path to the disks' boundaries (negative: inside one),
    where it is reached (``piece`` index, ``point``, ``disk`` index; ``-1`` when no disk is
    near), and how far the path leaves the free bounds (``outside``, metres, 0 inside)."""

    distance: float
    piece: int
    point: tuple[float, float]
    disk: int
    outside: float


def clearance(pieces: Sequence[Piece], world: DiskWorld, step: float = CURVE_STEP) -> Clearance:
    """Segments exactly (point-to-segment distance from every disk centre), curves at samples
    at most ``step`` apart. Only the disks within 1 m of a piece's box are measured first; when
    none is that close, all of them are. Cost: O(pieces x disks near each)."""
    near = _clearance(pieces, world, step, reach=1.0)
    return near if near.distance <= 1.0 else _clearance(pieces, world, step, reach=math.inf)


def _clearance(pieces: Sequence[Piece], world: DiskWorld, step: float, reach: float) -> Clearance:
    best = Clearance(math.inf, -1, (math.nan, math.nan), -1, 0.0)
    x0, y0, x1, y1 = world.bounds
    outside = 0.0
    for i, piece in enumerate(pieces):
        if piece["type"] == "line":
            a, b = (np.asarray(q, dtype=float) for q in piece["points"])
            pts = np.stack([a, b])
        else:
            pts = _curve_points(piece, step)
        outside = max(
            outside,
            float(
                np.max(
                    np.maximum.reduce(
                        [x0 - pts[:, 0], pts[:, 0] - x1, y0 - pts[:, 1], pts[:, 1] - y1]
                    )
                )
            ),
        )
        near = _near(world, pts.min(axis=0) - reach, pts.max(axis=0) + reach)
        if near.size == 0:
            continue
        c, r = world.centers[near], world.radii[near]
        if piece["type"] == "line":
            ab = b - a
            den = float(ab @ ab)
            t = np.zeros(len(c)) if den == 0.0 else np.clip(((c - a) @ ab) / den, 0.0, 1.0)
            foot = a + t[:, None] * ab
            gap = np.linalg.norm(c - foot, axis=1) - r
            k = int(np.argmin(gap))
            where = foot[k]
        else:
            gaps = np.linalg.norm(pts[:, None, :] - c[None, :, :], axis=2) - r[None, :]
            j, k = np.unravel_index(int(np.argmin(gaps)), gaps.shape)
            gap = gaps[j]
            where = pts[j]
        if float(gap[k]) < best.distance:
            best = Clearance(
                float(gap[k]), i, (float(where[0]), float(where[1])), int(near[k]), 0.0
            )
    return best._replace(outside=max(0.0, outside))


class Verdict(NamedTuple):
    """``verdict`` is ``"free"``, ``"collision"`` or ``"no path"``; ``clearance`` the
    :class:`Clearance`; ``detail`` a sentence saying where a collision is."""

    verdict: str
    clearance: Clearance
    detail: str


def collision(pieces: Sequence[Piece], world: DiskWorld, tol: float = TOLERANCE) -> Verdict:
    """The independent collision check: free when no point of the path is deeper than ``tol``
    inside an inflated disk or farther than ``tol`` outside the free bounds (segments exactly,
    curves and arcs sampled at most 1 cm apart)."""
    if not pieces:
        return Verdict("no path", Clearance(math.nan, -1, (math.nan, math.nan), -1, 0.0), "")
    c = clearance(pieces, world)
    if c.distance < -tol:
        x, y = c.point
        return Verdict(
            "collision",
            c,
            f"piece {c.piece} ({pieces[c.piece]['type']}) enters disk {c.disk} by "
            f"{-c.distance:.3g} m at ({x:.4f}, {y:.4f})",
        )
    if c.outside > tol:
        return Verdict("collision", c, f"the path leaves the free bounds by {c.outside:.3g} m")
    return Verdict("free", c, "")


def resample(pieces: Sequence[Piece], step: float = SMOOTHNESS_STEP) -> np.ndarray:
    """``n + 1`` points evenly spaced by arc length along the path, ``n = ceil(L / step)``
    (spacing ``L / n <= step``), interpolated on the 1 cm dense path."""
    dense = dense_points(pieces, CURVE_STEP)
    if len(dense) < 2:
        return dense
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    n = max(1, math.ceil(s[-1] / step - 1e-9))  # 2 m at 5 cm: 40 intervals, not 41
    at = np.linspace(0.0, s[-1], n + 1)
    return np.column_stack([np.interp(at, s, dense[:, 0]), np.interp(at, s, dense[:, 1])])


def smoothness(pieces: Sequence[Piece], step: float = SMOOTHNESS_STEP) -> float:
    """Nav2's smoother-benchmark smoothness: the sum over the resampled path
    (:func:`resample`, ``step`` metres) of ``|p[i+1] - 2 p[i] + p[i-1]|²``, square metres.
    Lower is smoother; a straight line gives 0. Only paths resampled at the same step compare."""
    p = resample(pieces, step)
    if len(p) < 3:
        return 0.0 if len(p) else math.nan
    d2 = p[2:] - 2.0 * p[1:-1] + p[:-2]
    return float(np.sum(d2 * d2))


def polyline_max_curvature(points: Any, tol: float = 1e-9) -> float:
    """0 for a straight polyline, ``inf`` when any vertex turns (a sharp corner)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(p) < 3:
        return 0.0 if len(p) == 2 else math.nan
    u, v = p[1:-1] - p[:-2], p[2:] - p[1:-1]
    cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
    dot = np.sum(u * v, axis=1)
    scale = np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1)
    straight = (cross <= tol * np.maximum(scale, 1e-300)) & (dot > 0)
    return 0.0 if bool(np.all(straight)) else math.inf
