"""The shortest Dubins path between two poses, ignoring obstacles (numpy-free closed form): the
lower bound every forward-only path of bounded curvature between them has.

Dubins (1957): a shortest path of curvature at most ``1 / radius`` is one of six words, three
pieces each, ``L`` and ``R`` arcs of the turning radius and ``S`` a straight segment: LSL,
RSR, LSR, RSL, RLR, LRL. In the frame where the start is at the origin heading ``alpha``, the
goal at ``(d, 0)`` heading ``beta`` (lengths in turning radii), each word's piece lengths have
a closed form (Shkel and Lumelsky 2001). Each candidate is then driven from the start, and only
those that arrive at the goal pose are kept, so a word whose formula does not apply (an
unreachable tangent, a negative root) is dropped by construction rather than by case analysis.

Cost: constant (six words, each a few trigonometric calls).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

__all__ = ["DubinsPath", "shortest"]

TAU = 2.0 * math.pi


class DubinsPath(NamedTuple):
    """A Dubins path: ``word`` (like ``"LSR"``), the three pieces' ``lengths`` (metres) and
    their sum ``length``."""

    word: str
    lengths: tuple[float, float, float]
    length: float


def _mod(a: float) -> float:
    return a % TAU


def _candidates(d: float, a: float, b: float) -> list[tuple[str, float, float, float]]:
    """Each word's three piece lengths (turning radii; arcs as angles) where its formula has a
    real answer."""
    sa, sb, ca, cb = math.sin(a), math.sin(b), math.cos(a), math.cos(b)
    cab = math.cos(a - b)
    out = []
    p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)
    if p2 >= 0.0:
        th = math.atan2(cb - ca, d + sa - sb)
        out.append(("LSL", _mod(th - a), math.sqrt(p2), _mod(b - th)))
    p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)
    if p2 >= 0.0:
        th = math.atan2(ca - cb, d - sa + sb)
        out.append(("RSR", _mod(a - th), math.sqrt(p2), _mod(th - b)))
    p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)
    if p2 >= 0.0:
        p = math.sqrt(p2)
        th = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        out.append(("LSR", _mod(th - a), p, _mod(th - b)))
    p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb)
    if p2 >= 0.0:
        p = math.sqrt(p2)
        th = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        out.append(("RSL", _mod(a - th), p, _mod(b - th)))
    c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0
    if abs(c) <= 1.0:
        p = _mod(TAU - math.acos(c))
        t = _mod(a - math.atan2(ca - cb, d - sa + sb) + p / 2.0)
        out.append(("RLR", t, p, _mod(a - b - t + p)))
    c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0
    if abs(c) <= 1.0:
        p = _mod(TAU - math.acos(c))
        t = _mod(-a + math.atan2(cb - ca, d + sa - sb) + p / 2.0)
        out.append(("LRL", t, p, _mod(b - a - t + p)))
    return out


def _drive(word: str, lengths: Sequence[float]) -> tuple[float, float, float]:
    """The pose reached from the origin heading 0 along ``word`` (unit turning radius)."""
    x = y = h = 0.0
    for letter, s in zip(word, lengths):
        if letter == "S":
            x, y = x + s * math.cos(h), y + s * math.sin(h)
        elif letter == "L":
            x, y, h = x + math.sin(h + s) - math.sin(h), y - math.cos(h + s) + math.cos(h), h + s
        else:
            x, y, h = x - math.sin(h - s) + math.sin(h), y + math.cos(h - s) - math.cos(h), h - s
    return x, y, h


def shortest(start: Sequence[float], goal: Sequence[float], radius: float) -> DubinsPath:
    """The shortest Dubins path from pose ``start`` to pose ``goal`` (``[x, y, yaw]``, metres and
    radians) with turning radius ``radius`` (metres, > 0), obstacles ignored."""
    if not (radius > 0.0 and math.isfinite(radius)):
        raise ValueError(f"radius: must be a positive number of metres, got {radius!r}")
    x0, y0, h0 = (float(v) for v in start)
    x1, y1, h1 = (float(v) for v in goal)
    dx, dy = (x1 - x0) / radius, (y1 - y0) / radius
    d = math.hypot(dx, dy)
    th = math.atan2(dy, dx) if d > 0.0 else 0.0
    a, b = _mod(h0 - th), _mod(h1 - th)
    # The goal in the frame of the start (origin, heading 0), unit turning radius.
    gx = dx * math.cos(h0) + dy * math.sin(h0)
    gy = -dx * math.sin(h0) + dy * math.cos(h0)
    gh = h1 - h0
    best: DubinsPath | None = None
    for word, *pieces in _candidates(d, a, b):
        x, y, h = _drive(word, pieces)
        if (
            math.hypot(x - gx, y - gy) > 1e-6 * max(1.0, d)
            or abs(math.remainder(h - gh, TAU)) > 1e-6
        ):
            continue
        total = sum(pieces) * radius
        if best is None or total < best.length:
            best = DubinsPath(word, tuple(s * radius for s in pieces), total)  # type: ignore[arg-type]
    if best is None:  # never: LSL or RSR exists between any two poses
        raise ArithmeticError(f"no Dubins word reaches {goal} from {start}")
    return best
