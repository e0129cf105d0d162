"""Paths made of pieces, as a record holds them (docs/result-format.md): their fields, and that
they join end to end, run between the ends the record names and are as long as it says."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from .fields import COORD, bad, get, got, listing, mapping, number, numeric, rows, xy

ANGLE = 1e6
"""Radians: the largest magnitude an arc's start or end angle may have."""
TURN = 2.0 * math.pi + 1e-9
"""Radians: the most an arc may turn (a whole circle, and round-off)."""


class Chain(NamedTuple):
    """What :func:`pieces` found: how many pieces, where the chain starts and ends, and
    bounds of its exact length (a line's and an arc's own; a quadratic Bézier's between its
    two-chord lower bound and its control polygon)."""

    count: int
    start: np.ndarray
    end: np.ndarray
    shortest: float
    longest: float


_CONTROL_POINTS = {"line": 2, "quad_bezier": 3}
_KINDS = ("line", "quad_bezier", "arc")


def pieces(value: Any, path: str) -> Chain:
    """A chain of pieces (docs/result-format.md): ``line`` (2 points), ``quad_bezier``
    (3 control points) and ``arc`` (``center``, ``radius`` > 0, ``start_angle`` and
    ``end_angle`` at most :data:`TURN` apart), each starting where the previous one ends.

    Each piece's keys are looked at in Python, the control points of all of them at once by
    numpy (then, if they are bad, piece by piece to name the first bad one)."""
    seq = listing(value, path, "a list of pieces")
    n = len(seq)
    heads, tails = np.zeros((n, 2)), np.zeros((n, 2))
    lo, hi = np.zeros(n), np.zeros(n)
    lines: list[int] = []
    curves: list[int] = []
    offset = np.zeros(n, dtype=np.int64)  # of a piece's first control point in `flat`
    flat: list[Any] = []
    for i, p in enumerate(seq):
        where = f"{path}[{i}]"
        m = mapping(p, where)
        kind = get(m, "type", where)
        if kind == "arc":
            h, t, lo[i] = _arc(m, where)
            heads[i], tails[i], hi[i] = h, t, lo[i]
            continue
        if not (isinstance(kind, str) and kind in _CONTROL_POINTS):
            raise bad(f"{where}.type", f"must be one of {', '.join(_KINDS)}, got {got(kind)}")
        pts = get(m, "points", where)
        if not isinstance(pts, (list, tuple)) or len(pts) != _CONTROL_POINTS[kind]:
            _curve(m, where, kind)  # names what is wrong
        (lines if kind == "line" else curves).append(i)
        offset[i] = len(flat)
        flat.extend(pts)
    if flat:
        arr = numeric(flat)
        if arr is None or arr.shape != (len(flat), 2) or not bool(np.all(np.abs(arr) <= COORD)):
            for i in sorted(lines + curves):
                _curve(seq[i], f"{path}[{i}]", seq[i]["type"])
            arr = np.array(flat, dtype=float)
        li = offset[lines]
        heads[lines], tails[lines] = arr[li], arr[li + 1]
        lo[lines] = hi[lines] = np.linalg.norm(arr[li + 1] - arr[li], axis=1)
        ci = offset[curves]
        p0, p1, p2 = arr[ci], arr[ci + 1], arr[ci + 2]
        heads[curves], tails[curves] = p0, p2
        a, b = p1 - p0, p2 - p1
        # The curve passes through its midpoint, (3a + b) / 4 past p0: the two chords through it
        # are a lower bound of its length (at least half the control polygon, the upper one).
        two_chords = (np.linalg.norm(3 * a + b, axis=1) + np.linalg.norm(a + 3 * b, axis=1)) / 4
        lo[curves] = np.maximum(np.linalg.norm(p2 - p0, axis=1), two_chords)
        hi[curves] = np.linalg.norm(a, axis=1) + np.linalg.norm(b, axis=1)
    if n > 1:
        gaps = np.linalg.norm(heads[1:] - tails[:-1], axis=1)
        far = gaps > joint_tolerance(heads, tails)
        if far.any():
            i = int(np.flatnonzero(far)[0])
            raise bad(
                f"{path}[{i + 1}]",
                f"starts {gaps[i]:.3g} m from where {path}[{i}] ends (pieces join end to end)",
            )
    start = heads[0] if n else np.zeros(2)
    end = tails[-1] if n else np.zeros(2)
    return Chain(n, start, end, float(lo.sum()), float(hi.sum()))


def joint_tolerance(*points: np.ndarray) -> float:
    """How far apart two points may be and still be one joint: round-off at the scale of
    ``points``."""
    scale = max((float(np.max(np.abs(p))) for p in points if p.size), default=0.0)
    return 1e-9 * (1.0 + scale)


def _curve(m: Mapping[str, Any], where: str, kind: str) -> None:
    """A line's or a quadratic Bézier's points, one by one: raises naming the first bad one."""
    n = _CONTROL_POINTS[kind]
    pts = rows(get(m, "points", where), f"{where}.points")
    if len(pts) != n:
        raise bad(f"{where}.points", f"a {kind} has {n} points, got {len(pts)}")


def _arc(
    m: Mapping[str, Any], where: str
) -> tuple[tuple[float, float], tuple[float, float], float]:
    """An arc's two ends and its length."""
    cx, cy = xy(get(m, "center", where), f"{where}.center")
    r = number(get(m, "radius", where), f"{where}.radius", 0.0, COORD, above=True)
    a0 = number(get(m, "start_angle", where), f"{where}.start_angle", -ANGLE, ANGLE)
    a1 = number(get(m, "end_angle", where), f"{where}.end_angle", -ANGLE, ANGLE)
    assert r is not None and a0 is not None and a1 is not None
    sweep = abs(a1 - a0)
    if sweep > TURN:
        raise bad(
            f"{where}.end_angle",
            f"{a1!r} is {sweep:.6g} rad from start_angle {a0!r}: an arc turns at most 2π",
        )
    ends = [(cx + r * math.cos(a), cy + r * math.sin(a)) for a in (a0, a1)]
    return ends[0], ends[1], r * sweep


def chain_ends(
    c: Chain,
    path: str,
    start: np.ndarray,
    end: np.ndarray,
    names: tuple[str, str],
    end_within: float = 0.0,
) -> None:
    """A non-empty chain runs from ``start`` to ``end`` (``names`` says what they are, as
    ``("start", "goal")``), or to a point within ``end_within`` of ``end`` (a goal region)."""
    if not c.count:
        return
    tol = joint_tolerance(c.start, c.end, start, end)
    if np.hypot(*(c.start - start)) > tol:
        raise bad(f"{path}[0]", f"starts at {_shown(c.start)}, not at {names[0]} {_shown(start)}")
    if np.hypot(*(c.end - end)) > tol + end_within:
        where = f"{path}[{c.count - 1}]"
        region = f" or within {end_within:g} m of it" if end_within > 0 else ""
        raise bad(where, f"ends at {_shown(c.end)}, not at {names[1]} {_shown(end)}{region}")


def _shown(p: np.ndarray) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def chain_length(value: Any, path: str, c: Chain, what: str) -> float:
    """The length of the pieces ``what`` names: a number within the bounds of ``c``."""
    length = number(value, path, 0.0, COORD)
    assert length is not None
    slack = 1e-6 * c.longest + 1e-9
    if not c.shortest - slack <= length <= c.longest + slack:
        raise bad(
            path,
            f"{length!r} m is not the length of {what} (between {c.shortest:.6g} and "
            f"{c.longest:.6g} m)",
        )
    return length
