"""Random small worlds: every smoothed path starts at the start, ends at the goal, is one
connected chain, stays in free space and keeps its curvature promise, all checked by dense
sampling in numpy against the raw disks of the scenario dict (conftest's oracle, not the
core's checker); and the same seed gives the same result."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import mrrt
from conftest import clearance, dense_points, max_curvature, without_timing

TOL = 1e-6  # metres: the core lets the robot touch an inflated disk, not enter it


@st.composite
def small_worlds(draw: Any) -> dict[str, Any]:
    w = draw(st.floats(6.0, 30.0))
    h = draw(st.floats(6.0, 30.0))
    rr = draw(st.sampled_from([0.0, 0.1, 0.3]))
    free = st.tuples(st.floats(rr + 0.01, w - rr - 0.01), st.floats(rr + 0.01, h - rr - 0.01))
    start, goal = draw(free), draw(free)
    circles = draw(
        st.lists(st.tuples(st.floats(0.0, w), st.floats(0.0, h), st.floats(0.2, 3.0)), max_size=8)
    )
    nodes = draw(st.lists(st.tuples(st.floats(0.0, w), st.floats(0.0, h)), max_size=6))

    def leaves_ends_free(cx: float, cy: float, r: float) -> bool:
        return all(math.hypot(cx - px, cy - py) > r + rr + 1e-3 for px, py in (start, goal))

    robot = {"radius": rr}
    if draw(st.booleans()):
        robot["min_turn_radius"] = draw(st.floats(0.05, 1.0))
    return {
        "format": "mrrt-scenario/1",
        "bounds": [0.0, 0.0, w, h],
        "robot": robot,
        "obstacles": [
            {"type": "circle", "center": [x, y], "radius": r}
            for x, y, r in circles
            if leaves_ends_free(x, y, r)
        ],
        "static_nodes": {
            "radius": 0.1,
            "positions": [[x, y] for x, y in nodes if leaves_ends_free(x, y, 0.1)],
        },
        "start": list(start),
        "goal": list(goal),
    }


def _check_path(result: mrrt.Result, d: dict[str, Any]) -> None:
    pieces = result.to_dict()["pieces"]
    start, goal = np.asarray(d["start"]), np.asarray(d["goal"])
    if np.array_equal(start, goal):
        # Already there: the core returns no pieces and length 0.
        assert result.length == 0.0
        return
    assert pieces, "an exact result has a smoothed path"
    np.testing.assert_allclose(pieces[0]["points"][0], start, atol=1e-9)
    np.testing.assert_allclose(pieces[-1]["points"][-1], goal, atol=1e-9)
    for a, b in zip(pieces, pieces[1:]):
        np.testing.assert_allclose(a["points"][-1], b["points"][0], atol=1e-9)
    pts = dense_points(pieces, step=0.005)
    assert clearance(pts, d) >= -TOL, (
        "the smoothed path enters an inflated disk or leaves the bounds"
    )
    # the raw tree path and the pruned path are free too
    for poly in (result.raw_path, result.pruned_path):
        lines = [
            {"type": "line", "points": [p, q]}
            for p, q in zip(poly[:-1].tolist(), poly[1:].tolist())
        ]
        if lines:
            assert clearance(dense_points(lines, step=0.005), d) >= -TOL
    if result.curvature_ok:
        limit = 1.0 / result.min_turn_radius
        assert all(max_curvature(p) <= limit * (1 + 1e-6) + 1e-9 for p in pieces)
        _check_tangent_continuity(pieces)
    chord = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    assert chord <= result.length * (1 + 1e-6) + 1e-9


def _check_tangent_continuity(pieces: list[dict[str, Any]]) -> None:
    def direction(p: list[list[float]], end: bool) -> np.ndarray | None:
        pts = np.asarray(p, dtype=float)
        seq = pts[::-1] if end else pts
        for q in seq[1:]:
            v = (seq[0] - q) if end else (q - seq[0])
            n = np.linalg.norm(v)
            if n > 1e-12:
                return v / n
        return None

    for a, b in zip(pieces, pieces[1:]):
        ta, tb = direction(a["points"], end=True), direction(b["points"], end=False)
        if ta is not None and tb is not None:
            assert float(np.dot(ta, tb)) > 1 - 1e-6, "a corner was left sharp"


@settings(max_examples=60)
@given(small_worlds(), st.integers(0, 2**32), st.sampled_from(["mrrt", "rrt"]))
def test_smoothed_paths_are_free_and_join_start_to_goal(d, seed, planner):
    scenario = mrrt.Scenario.from_dict(d)
    result = mrrt.plan(scenario, planner=planner, seed=seed, max_iterations=3000, time_limit=10.0)
    assert result.status in ("exact", "timeout")
    if result.ok:
        _check_path(result, scenario.to_dict())
    again = mrrt.plan(scenario, planner=planner, seed=seed, max_iterations=3000, time_limit=10.0)
    assert without_timing(again.to_dict()) == without_timing(result.to_dict())


@settings(max_examples=25)
@given(small_worlds(), st.integers(0, 2**32), st.sampled_from(["paper", "optimal"]))
def test_post_processing_keeps_paths_free(d, seed, smoothing):
    scenario = mrrt.Scenario.from_dict(d)
    result = mrrt.plan(scenario, planner="rrt", seed=seed, max_iterations=3000)
    if not result.ok:
        return
    pruned = mrrt.prune(scenario, result.raw_path)
    tight = mrrt.tighten(scenario, pruned)
    for poly in (pruned, tight):
        np.testing.assert_allclose(poly[[0, -1]], result.raw_path[[0, -1]], atol=1e-9)
        lines = [
            {"type": "line", "points": [p, q]}
            for p, q in zip(poly[:-1].tolist(), poly[1:].tolist())
        ]
        if lines:
            assert clearance(dense_points(lines, step=0.005), d) >= -TOL
    sm = mrrt.smooth(scenario, tight, smoothing=smoothing)
    if sm.pieces:
        assert clearance(dense_points(sm.to_dict()["pieces"], step=0.005), d) >= -TOL
