"""The independent pose checker (mrrt.bench.posecheck) on hand-built pieces whose answers are
known in closed form, against dense evaluation on random pieces, and on a planned path."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import mrrt
from conftest import FAST, small_scenario_dict
from mrrt.bench import posecheck


def arc(cx: float, cy: float, r: float, a0: float, a1: float) -> dict[str, Any]:
    return {"type": "arc", "center": [cx, cy], "radius": r, "start_angle": a0, "end_angle": a1}


QUARTER = arc(0.0, 0.0, 2.0, 0.0, math.pi / 2)
PARABOLA = {"type": "quad_bezier", "points": [[-1.0, 1.0], [0.0, -1.0], [1.0, 1.0]]}  # y = x^2


def test_a_quarter_circle_has_its_radius_length_and_end_headings() -> None:
    disks = [[0.0, 0.0, 1.0], [5.0, 5.0, 1.0], [0.0, -3.0, 0.5]]
    r = posecheck.check([QUARTER], disks, start=[2.0, 0.0, math.pi / 2], goal=[0.0, 2.0, math.pi])
    assert r["ok"], r["failures"]
    assert r["max_curvature"] == pytest.approx(0.5)
    assert r["length"] == pytest.approx(math.pi)
    assert r["start_heading_error"] == pytest.approx(0.0, abs=1e-12)
    assert r["goal_heading_error"] == pytest.approx(0.0, abs=1e-12)
    # The centre disk is 1 m inside the arc; (5, 5) faces the arc's middle; (0, -3) is
    # nearest to the arc's first end (2, 0).
    expected = min(1.0, math.hypot(5, 5) - 2.0 - 1.0, math.hypot(2, 3) - 0.5)
    assert r["min_clearance"] == pytest.approx(expected, abs=1e-12)


def test_a_clockwise_arc_heads_the_other_way() -> None:
    r = posecheck.check(
        [arc(0.0, 0.0, 2.0, math.pi / 2, 0.0)], start=[0.0, 2.0, 0.0], goal=[2.0, 0.0, -math.pi / 2]
    )
    assert r["ok"], r["failures"]


def test_a_line_beside_a_disk_has_the_exact_gap() -> None:
    line = {"type": "line", "points": [[0.0, 0.0], [10.0, 0.0]]}
    r = posecheck.check([line], [[5.0, 1.0, 0.7], [12.0, 0.0, 1.0]], start=[0, 0, 0])
    assert r["min_clearance"] == pytest.approx(0.3, abs=1e-12)
    assert r["max_curvature"] == 0.0 and r["length"] == pytest.approx(10.0)
    assert r["ok"]
    hit = posecheck.check([line], [[5.0, 0.5, 0.7]])
    assert not hit["ok"] and hit["min_clearance"] == pytest.approx(-0.2)
    assert any("min_clearance" in f for f in hit["failures"])


def test_a_parabola_has_curvature_two_at_its_vertex() -> None:
    r = posecheck.check([PARABOLA], [[0.0, -1.0, 0.5]], start=[-1.0, 1.0, math.atan2(-2, 1)])
    assert r["max_curvature"] == pytest.approx(2.0, rel=1e-12)
    assert r["length"] == pytest.approx(math.sqrt(5) + math.asinh(2) / 2, rel=1e-12)
    assert r["min_clearance"] == pytest.approx(0.5, abs=1e-4)
    assert r["start_heading_error"] == pytest.approx(0.0, abs=1e-12)
    assert r["ok"]
    assert not posecheck.check([PARABOLA], curvature_limit=1.9)["ok"]


def test_mismatched_headings_are_rejected() -> None:
    r = posecheck.check([QUARTER], start=[2.0, 0.0, 0.0], goal=[0.0, 2.0, -math.pi])
    assert r["start_heading_error"] == pytest.approx(math.pi / 2)
    assert r["goal_heading_error"] == pytest.approx(0.0, abs=1e-12)  # -pi and pi are one yaw
    assert not r["ok"]
    assert len(r["failures"]) == 1 and r["failures"][0].startswith("start heading")
    flipped = posecheck.check([QUARTER], goal=[0.0, 2.0, 0.0])
    assert flipped["goal_heading_error"] == pytest.approx(math.pi) and not flipped["ok"]


def test_joints_report_tangent_jumps_and_position_gaps() -> None:
    smooth = [
        {"type": "line", "points": [[0.0, 0.0], [1.0, 0.0]]},
        arc(1.0, 1.0, 1.0, -math.pi / 2, 0.0),
        {"type": "line", "points": [[2.0, 1.0], [2.0, 3.0]]},
    ]
    r = posecheck.check(smooth, start=[0, 0, 0], goal=[2.0, 3.0, math.pi / 2])
    assert r["ok"], r["failures"]
    assert r["g1_max_gap"] == pytest.approx(0.0, abs=1e-12) and r["g0_max_gap"] < 1e-15
    assert r["length"] == pytest.approx(3.0 + math.pi / 2)
    corner = [smooth[0], {"type": "line", "points": [[1.0, 0.0], [1.0, 2.0]]}]
    assert posecheck.check(corner)["g1_max_gap"] == pytest.approx(math.pi / 2)
    torn = [smooth[0], {"type": "line", "points": [[1.0, 0.1], [3.0, 0.1]]}]
    r = posecheck.check(torn)
    assert r["g0_max_gap"] == pytest.approx(0.1) and not r["ok"]


def test_grid_and_bounds_clearance() -> None:
    line = {"type": "line", "points": [[0.5, 0.25], [2.5, 0.25]]}
    # Two rows of 3 unit cells from the origin; the top row's middle cell, [1, 2] x [1, 2],
    # is blocked: 0.75 m above the line.
    cells = np.array([[False, True, False], [False, False, False]])
    r = posecheck.check([line], grid=(cells, 1.0, (0.0, 0.0)), bounds=[0.0, 0.0, 3.0, 2.0])
    assert r["grid_clearance"] == pytest.approx(0.75)
    assert r["bounds_clearance"] == pytest.approx(0.25)
    blocked = posecheck.check([line], grid=(cells[::-1], 1.0, (0.0, 0.0)))
    assert blocked["grid_clearance"] == 0.0 and r["ok"]


def test_closed_forms_agree_with_dense_evaluation_on_random_pieces() -> None:
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 1.0, 20_001)[:, None]
    for _ in range(50):
        p = rng.uniform(-3.0, 3.0, (3, 2))
        d1 = 2 * (1 - t) * (p[1] - p[0]) + 2 * t * (p[2] - p[1])
        d2 = 2 * (p[2] - 2 * p[1] + p[0])
        kappa = np.abs(d1[:, 0] * d2[1] - d1[:, 1] * d2[0]) / np.linalg.norm(d1, axis=1) ** 3
        piece = {"type": "quad_bezier", "points": p.tolist()}
        got = posecheck.check([piece])["max_curvature"]
        # Sampling can only miss a sharp peak: the closed form is never below it.
        assert got >= kappa.max() * (1 - 1e-12)
        if kappa.max() < 100.0:
            assert got == pytest.approx(kappa.max(), rel=1e-4)

        cx, cy, r = *rng.uniform(-2.0, 2.0, 2), rng.uniform(0.5, 3.0)
        a0, a1 = rng.uniform(-4.0, 4.0, 2)
        disks = np.column_stack([rng.uniform(-6.0, 6.0, (20, 2)), rng.uniform(0.0, 0.5, 20)])
        piece = arc(cx, cy, r, a0, a1)
        a = a0 + (a1 - a0) * t[:, 0]
        pts = np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])
        dense = np.linalg.norm(pts[:, None, :] - disks[None, :, :2], axis=2) - disks[:, 2]
        got = posecheck.check([piece], disks)["min_clearance"]
        assert got == pytest.approx(dense.min(), abs=1e-5) and got <= dense.min() + 1e-12


def test_check_poses_reads_dense_poses() -> None:
    a = np.linspace(0.0, math.pi / 2, 200)
    poses = np.column_stack([2 * np.cos(a), 2 * np.sin(a), a + math.pi / 2])
    r = posecheck.check_poses(
        poses, [[0.0, 0.0, 1.0]], start=[2, 0, math.pi / 2], goal=[0, 2, math.pi], max_spacing=0.02
    )
    assert r["ok"], r["failures"]
    assert r["min_clearance"] == pytest.approx(1.0)
    assert r["length"] == pytest.approx(math.pi, rel=1e-4)
    bad = posecheck.check_poses(poses, start=[2, 0, 0])
    assert not bad["ok"] and bad["start_heading_error"] == pytest.approx(math.pi / 2)


def test_grown_disks_read_the_scenario_dict() -> None:
    d = small_scenario_dict()
    disks = posecheck.grown_disks(d)
    assert disks.shape == (7, 3)
    assert disks[0].tolist() == [10.0, 3.0, 2.2]
    assert disks[3].tolist() == pytest.approx([4.0, 2.0, 0.3])
    assert disks[-1].tolist() == pytest.approx([16.0, 4.0, 0.4])


def test_a_planned_path_passes_and_agrees_with_the_result() -> None:
    d = small_scenario_dict()
    result = mrrt.plan(mrrt.Scenario.from_dict(d), seed=0, **FAST)
    assert result.ok
    r = posecheck.check_record(result.to_dict(), d)
    assert r["ok"], r["failures"]
    assert r["max_curvature"] == pytest.approx(result.max_curvature, rel=1e-6)
    assert r["length"] == pytest.approx(result.length, rel=1e-6)
