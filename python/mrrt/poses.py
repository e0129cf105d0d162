"""Poses along a path: what a controller follows (x, y, yaw, curvature, arc length) and the
fields of a ROS 2 ``nav_msgs/Path``, so that a node can publish a plan without mrrt on the
robot.

Every value comes from the pieces' closed forms: the position and the tangent of a line, a
quadratic Bézier or a circle arc at each parameter, the signed curvature ``(B' x B'') / |B'|^3``
(positive turning left), and the arc length integrated by Gauss-Legendre quadrature on each
step (exact for lines and arcs, to about 1e-12 m for the Béziers mrrt draws).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from ._convert import Piece

#: Columns of :func:`poses`.
MAX_POSES = 10_000_000
"""The most poses one call returns."""

COLUMNS = ("x", "y", "yaw", "curvature", "s")

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(8)


def _derivs(piece: Piece, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position, first and second derivative with respect to the parameter at ``t``."""
    if piece.kind == "arc" and piece.arc is not None:
        cx, cy, r, a0, a1 = piece.arc
        da = a1 - a0
        a = a0 + da * t
        c, s = np.cos(a), np.sin(a)
        pos = np.column_stack([cx + r * c, cy + r * s])
        d1 = np.column_stack([-r * s * da, r * c * da])
        d2 = np.column_stack([-r * c * da * da, -r * s * da * da])
        return pos, d1, d2
    p = np.asarray(piece.points, dtype=float)
    tt = t[:, None]
    if piece.kind == "line":
        d = p[1] - p[0]
        return p[0] + tt * d, np.tile(d, (len(t), 1)), np.zeros((len(t), 2))
    pos = (1 - tt) ** 2 * p[0] + 2 * (1 - tt) * tt * p[1] + tt**2 * p[2]
    d1 = 2 * (1 - tt) * (p[1] - p[0]) + 2 * tt * (p[2] - p[1])
    d2 = np.tile(2 * (p[2] - 2 * p[1] + p[0]), (len(t), 1))
    return pos, d1, d2


def _speed(piece: Piece, t: np.ndarray) -> np.ndarray:
    return np.linalg.norm(_derivs(piece, t)[1], axis=1)


def _lengths(piece: Piece, t: np.ndarray) -> np.ndarray:
    """Arc length from ``t[0]`` to each ``t[k]``."""
    out = np.zeros(len(t))
    for k in range(1, len(t)):
        a, b = t[k - 1], t[k]
        x = 0.5 * (b - a) * _GAUSS_X + 0.5 * (a + b)
        out[k] = out[k - 1] + 0.5 * (b - a) * float(np.dot(_GAUSS_W, _speed(piece, x)))
    return out


def poses(pieces: Sequence[Piece], step: float = 0.05) -> np.ndarray:
    """An (n, 5) array of ``x, y, yaw, curvature, s`` along the pieces, start and end
    included, consecutive rows at most ``step`` metres of arc apart (yaw in radians, unwrapped
    so it runs continuously; curvature in 1/m, positive turning left; ``s`` the arc length
    from the start). Empty (0, 5) without pieces."""
    if not (isinstance(step, (int, float)) and step > 0 and math.isfinite(step)):
        from ._core import ParameterError

        raise ParameterError(f"step: must be a positive finite number of metres, got {step!r}")
    total = sum(max(1, math.ceil(p.span() / step)) for p in pieces)
    if total > MAX_POSES:
        from ._core import ParameterError

        raise ParameterError(
            f"step: {step:g} m gives {total:.3g} poses along the path, more than {MAX_POSES:,}: "
            "give a larger step"
        )
    rows = []
    s0 = 0.0
    for i, piece in enumerate(pieces):
        span = piece.span()
        n = max(1, math.ceil(span / step))
        t = np.linspace(0.0, 1.0, n + 1)
        pos, d1, d2 = _derivs(piece, t)
        speed = np.linalg.norm(d1, axis=1)
        yaw = np.arctan2(d1[:, 1], d1[:, 0])
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            curv = np.where(speed > 0, cross / speed**3, 0.0)
        s = s0 + _lengths(piece, t)
        block = np.column_stack([pos, yaw, curv, s])
        # Each piece starts where the one before ends: its first row is that one's last.
        rows.append(block if i == 0 else block[1:])
        s0 = float(s[-1])
    if not rows:
        return np.empty((0, 5))
    out = np.concatenate(rows)
    out[:, 2] = np.unwrap(out[:, 2])
    return out


def write_csv(path: Any, table: np.ndarray) -> None:
    """The poses as CSV with a header row (``x,y,yaw,curvature,s``), full precision, written
    whole or not at all."""
    from . import io as _io

    text = io.StringIO()
    w = csv.writer(text, lineterminator="\n")
    w.writerow(COLUMNS)
    for row in table:
        w.writerow([repr(float(v)) for v in row])
    _io.write_text(path, text.getvalue())


def nav_path(table: np.ndarray, frame_id: str = "map", stamp: float = 0.0) -> dict[str, Any]:
    """The fields of a ``nav_msgs/Path`` for the poses ``table`` (from :func:`poses`): a
    header (``stamp`` in seconds split into ``sec`` and ``nanosec``, ``frame_id``) and one
    ``geometry_msgs/PoseStamped`` per row, its orientation the quaternion of the yaw about z."""
    if not isinstance(frame_id, str) or not frame_id:
        from ._core import ParameterError

        raise ParameterError(f"frame_id: must be a non-empty string, got {frame_id!r}")
    sec = math.floor(stamp)
    header = {"stamp": {"sec": int(sec), "nanosec": round((stamp - sec) * 1e9)},
              "frame_id": frame_id}  # fmt: skip
    out = []
    for x, y, yaw, _, _ in table:
        out.append(
            {
                "header": dict(header),
                "pose": {
                    "position": {"x": float(x), "y": float(y), "z": 0.0},
                    "orientation": {
                        "x": 0.0,
                        "y": 0.0,
                        "z": math.sin(yaw / 2.0),
                        "w": math.cos(yaw / 2.0),
                    },
                },
            }
        )
    return {"header": header, "poses": out}
