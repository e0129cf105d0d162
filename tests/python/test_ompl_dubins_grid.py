"""The OMPL Dubins anchors on occupancy grids (mrrt.bench.ompl_dubins with mrrt.bench.ompl_cells).

Every path is checked here once more with numpy alone: each dense pose against every blocked
cell's square (the distance must not fall below the robot radius by more than what a motion
checked at discrete states may cut) and against the bounds shrunk by the radius. The grid's
own point query is checked against a brute force over all cells, and its encoding for the
native program against the cells read from a map file by mrrt.timecheck.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import mrrt
from mrrt import timecheck
from mrrt.bench import grids, ompl_cells

RES, RADIUS = 0.25, 0.2  # metres
START, GOAL = [1.0, 5.0, 0.0], [14.0, 5.0, 0.0]


def wall_cells() -> np.ndarray:
    """40 x 60 cells (10 x 15 m), row 0 the top: a wall two cells thick with gaps above and
    below, and a block off the straight line."""
    cells = np.zeros((40, 60), dtype=bool)
    cells[5:35, 29:31] = True
    cells[12:16, 44:47] = True
    return cells


def brute_distance(pts: np.ndarray, cells: np.ndarray, res: float) -> np.ndarray:
    """Per point, the distance to the nearest blocked square (origin (0, 0), row 0 the top)."""
    rows, cols = np.nonzero(cells)
    x0 = cols * res
    y0 = (cells.shape[0] - 1 - rows) * res
    dx = np.maximum(np.maximum(x0[None] - pts[:, :1], 0.0), pts[:, :1] - (x0[None] + res))
    dy = np.maximum(np.maximum(y0[None] - pts[:, 1:2], 0.0), pts[:, 1:2] - (y0[None] + res))
    return np.hypot(dx, dy).min(axis=1)


def test_both_anchors_avoid_every_grown_cell(dubins_anchor: Any) -> None:
    cells = wall_cells()
    s = mrrt.Scenario.from_grid(
        cells, resolution=RES, start=START[:2], goal=GOAL[:2], robot_radius=RADIUS
    )
    rec = dubins_anchor(s, START, GOAL, 1.0, seed=0, time_limit=5.0)
    assert rec["success"] and rec["verified"], rec["check"]
    poses = np.asarray(rec["poses"])
    allowance = rec["clearance_allowance"]
    assert allowance < 1e-3
    assert brute_distance(poses[:, :2], cells, RES).min() >= RADIUS - allowance
    w, h = cells.shape[1] * RES, cells.shape[0] * RES
    assert poses[:, 0].min() >= RADIUS and poses[:, 0].max() <= w - RADIUS
    assert poses[:, 1].min() >= RADIUS and poses[:, 1].max() <= h - RADIUS
    # The wall is in the way: the path goes round it, longer than the straight 13 m.
    assert rec["length"] > 13.0 + 1.0
    assert rec["motion_resolution"] == pytest.approx(0.1 * RES)


def test_a_walled_in_goal_is_no_success(dubins_anchor: Any) -> None:
    cells = wall_cells()
    # A ring of blocked cells around the goal (14, 5): columns 52..59, rows from the bottom 17..22.
    ring = np.zeros_like(cells)
    ring[40 - 1 - 23 : 40 - 1 - 16 + 1, 52:60] = True
    ring[40 - 1 - 22 : 40 - 1 - 17 + 1, 53:59] = False
    s = mrrt.Scenario.from_grid(
        cells | ring, resolution=RES, start=START[:2], goal=GOAL[:2], robot_radius=RADIUS
    )
    grown = ompl_cells.Cells.of(s)
    assert grown is not None and not grown.hits(*GOAL[:2])  # the goal itself is free
    rec = dubins_anchor(s, START, GOAL, 1.0, seed=0, time_limit=0.5)
    assert not rec["success"] and not rec["verified"]
    assert rec["length"] == math.inf and rec["poses"] == []


def test_the_grid_query_matches_a_brute_force_over_all_cells() -> None:
    rng = np.random.default_rng(3)
    cells = rng.random((30, 40)) < 0.15
    res, radius = 0.5, 0.3
    grid = ompl_cells.Cells(cells, res, (0.0, 0.0), radius)
    pts = rng.uniform([-1.0, -1.0], [21.0, 16.0], (4000, 2))
    # Points at exactly the radius from a square's side or corner touch it: free.
    r, c = np.argwhere(cells)[0]
    x0, y0 = c * res, (cells.shape[0] - 1 - r) * res
    edge = np.array([[x0 - radius, y0 + res / 2], [x0 + res + radius, y0 + res / 2]])
    pts = np.vstack([pts, edge])
    want = brute_distance(pts, cells, res) < radius
    got = np.array([grid.hits(x, y) for x, y in pts])
    assert (got == want).all()
    assert want.any() and not want.all()


def test_the_run_lengths_encode_a_map_files_cells() -> None:
    path = next(m for m in grids.default_maps() if m.endswith("den312d.map"))
    s = mrrt.Scenario.from_map(path, start=[5.5, 60.5], goal=[50.5, 10.5], robot_radius=0.05)
    cells = ompl_cells.Cells.of(s)
    assert cells is not None
    file_cells, res, origin = timecheck.static_grid({"grid": {"file": path}})
    encoded = cells.to_json()
    assert sum(encoded["runs"]) == file_cells.size
    back = ompl_cells.Cells.from_json(encoded)
    assert (back.blocked == file_cells).all()
    assert (back.resolution, back.origin, back.radius) == (res, origin, 0.05)
    assert ompl_cells.runs(np.array([[True, True, False]])) == [0, 2, 1]
