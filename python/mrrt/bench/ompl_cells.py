"""An occupancy grid as the OMPL Dubins anchors (:mod:`.ompl_dubins`) are given it: the blocked
cells, each grown by the robot's radius into a rounded square, as mrrt's own grid worlds grow
them (docs/maps.md, "Collision, exactly").

A position ``p`` hits the grid when some blocked cell's square ``[x, x + s] x [y, y + s]``
(``x = ox + c s``, ``y = oy + j s``, ``j`` counted from the bottom row) lies closer to ``p``
than ``radius``; the radius is at least a billionth of a cell's side, so a point robot may
come as near a cell as it likes but not touch it. Touching the grown cell counts as free.

:class:`Cells` answers that query in Python (for pip's OMPL) and writes the grid for the
native program (``native/cell_grid.h`` answers it the same way in C++): the cells top row
first, row by row, as run lengths of alternating free and blocked cells.

Use::

    cells = Cells.of(scenario)          # None without a grid
    cells.hits(3.2, 4.5), cells.to_json()["runs"][:4]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import api

#: The least growth of a cell, as a fraction of its side (the core's "touch").
TOUCH = 1e-9


def runs(blocked: np.ndarray) -> list[int]:
    """The cells (``(h, w)`` bool, row 0 the top) read row by row from the top as run lengths
    of alternating free and blocked cells, free first (a leading 0 when the first cell is
    blocked)."""
    flat = np.asarray(blocked, dtype=bool).ravel()
    if flat.size == 0:
        return []
    change = np.flatnonzero(flat[1:] != flat[:-1]) + 1
    edges = np.concatenate([[0], change, [flat.size]])
    lengths = np.diff(edges).tolist()
    return ([0] if flat[0] else []) + [int(n) for n in lengths]


@dataclass(frozen=True)
class Cells:
    """Blocked cells (``blocked`` (h, w) bool, row 0 the top) of side ``resolution`` (m) with
    the lower-left corner at ``origin`` (m), grown by ``radius`` (m)."""

    blocked: np.ndarray
    resolution: float
    origin: tuple[float, float]
    radius: float
    # Per cell (row 0 the bottom): whether a blocked cell lies within the reach of a point in
    # it, so most free space is answered without looking at any cell.
    _near: np.ndarray = field(init=False, repr=False, compare=False)
    _reach: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        up = np.ascontiguousarray(np.asarray(self.blocked, dtype=bool)[::-1])
        if not (self.resolution > 0 and math.isfinite(self.resolution)):
            raise api.ParameterError(f"resolution: must be > 0 m, got {self.resolution!r}")
        grown = max(float(self.radius), TOUCH * self.resolution)
        object.__setattr__(self, "radius", grown)
        object.__setattr__(self, "blocked", up[::-1])
        k = math.ceil(grown / self.resolution) + 1
        object.__setattr__(self, "_reach", k)
        object.__setattr__(self, "_near", _dilate(up, k))

    @classmethod
    def of(cls, scenario: api.Scenario) -> Cells | None:
        """The grid of ``scenario`` grown by its robot radius, ``None`` without a grid."""
        g = scenario.grid
        if g is None:
            return None
        radius = float(scenario.world_info()["robot_radius"])
        origin = (float(g["origin"][0]), float(g["origin"][1]))
        return cls(scenario.grid_cells(), float(g["resolution"]), origin, radius)

    @property
    def shape(self) -> tuple[int, int]:
        """``(height, width)`` in cells."""
        return self.blocked.shape  # type: ignore[return-value]

    def hits(self, x: float, y: float) -> bool:
        """Whether ``(x, y)`` lies inside a grown cell (strictly closer than ``radius`` to a
        blocked square). Cost: O(1) away from the cells, else the (2 radius / resolution + 2)^2
        cells around the point."""
        s, (ox, oy), r = self.resolution, self.origin, self.radius
        h, w = self.shape
        c, j = math.floor((x - ox) / s), math.floor((y - oy) / s)
        if 0 <= c < w and 0 <= j < h and not self._near[j, c]:
            return False
        c0, c1 = math.floor((x - r - ox) / s), math.floor((x + r - ox) / s)
        j0, j1 = math.floor((y - r - oy) / s), math.floor((y + r - oy) / s)
        if c1 < 0 or j1 < 0 or c0 >= w or j0 >= h:
            return False
        c0, c1, j0, j1 = max(c0, 0), min(c1, w - 1), max(j0, 0), min(j1, h - 1)
        up = self.blocked[::-1]
        jj, cc = np.nonzero(up[j0 : j1 + 1, c0 : c1 + 1])
        if jj.size == 0:
            return False
        bx0 = ox + (cc + c0) * s
        by0 = oy + (jj + j0) * s
        dx = np.maximum(np.maximum(bx0 - x, 0.0), x - (bx0 + s))
        dy = np.maximum(np.maximum(by0 - y, 0.0), y - (by0 + s))
        return bool(np.any(dx * dx + dy * dy < r * r))

    def to_json(self) -> dict[str, Any]:
        """The grid as the native program reads it: ``width``, ``height``, ``resolution``,
        ``origin`` ``[ox, oy]``, ``radius`` and ``runs`` (:func:`runs`)."""
        h, w = self.shape
        return {
            "width": int(w),
            "height": int(h),
            "resolution": float(self.resolution),
            "origin": [float(self.origin[0]), float(self.origin[1])],
            "radius": float(self.radius),
            "runs": runs(self.blocked),
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> Cells:
        """The inverse of :meth:`to_json`."""
        lengths = np.asarray(d["runs"], dtype=np.int64)
        flat = np.repeat(np.arange(lengths.size) % 2 == 1, lengths)
        cells = flat.reshape(int(d["height"]), int(d["width"]))
        o: Sequence[float] = d["origin"]
        return cls(cells, float(d["resolution"]), (float(o[0]), float(o[1])), float(d["radius"]))


def _dilate(cells: np.ndarray, k: int) -> np.ndarray:
    """Whether any cell of ``cells`` lies within ``k`` cells (in both directions) of each cell,
    by running sums along each axis."""
    out = cells.astype(np.int32)
    for axis in (0, 1):
        n = out.shape[axis]
        total = np.cumsum(out, axis=axis)
        total = np.concatenate([np.zeros_like(total.take([0], axis=axis)), total], axis=axis)
        hi = np.minimum(np.arange(n) + k + 1, n)
        lo = np.maximum(np.arange(n) - k, 0)
        out = total.take(hi, axis=axis) - total.take(lo, axis=axis)
    return out > 0
