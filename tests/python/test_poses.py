"""Poses out: every column checked another way (finite differences of the sampled points for
yaw and curvature, chords of a dense sampling for arc length), on M-RRT's Bézier paths and on
the exact planner's arcs; the nav_msgs/Path fields and the CLI files."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import mrrt
from conftest import FAST, max_curvature
from mrrt import ParameterError


def _chord_length(result, n=200_000) -> np.ndarray:
    pts = result.sample(n)
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])


@pytest.mark.parametrize("planner", ["mrrt", "visibility"])
def test_poses_agree_with_the_path_measured_another_way(planner):
    world = mrrt.Scenario.paper_default(seed=1, map="hundred")
    r = mrrt.plan(world, planner=planner, seed=0, **({} if planner == "visibility" else FAST))
    assert r.ok
    p = r.poses(0.05)
    assert p.shape[1] == 5 and len(p) > 100
    assert np.allclose(p[0, :2], r.start) and np.allclose(p[-1, :2], r.goal, atol=1e-9)
    ds = np.diff(p[:, 4])
    assert (ds > 0).all() and ds.max() <= 0.05 + 1e-12
    assert abs(p[-1, 4] - r.length) <= 1e-9 * r.length
    # Arc length against chords of a dense sampling.
    assert abs(_chord_length(r)[-1] - p[-1, 4]) < 1e-6 * r.length
    # Yaw against the direction between neighbouring samples (mid-chord, so within the turn
    # over one step).
    chord = np.diff(p[:, :2], axis=0)
    heading = np.arctan2(chord[:, 1], chord[:, 0])
    mid = 0.5 * (p[:-1, 2] + p[1:, 2])
    err = np.angle(np.exp(1j * (heading - mid)))
    assert np.abs(err).max() < 0.05 * np.abs(p[:, 3]).max() + 1e-9
    # Continuous (G1): no jump of the yaw between rows beyond the turn a step allows.
    assert np.abs(np.diff(p[:, 2])).max() <= 0.05 * np.abs(p[:, 3]).max() + 1e-9
    # Curvature: no larger than the pieces' own sampled maximum, and signed by the turn.
    biggest = max((max_curvature(pc.to_dict()) for pc in r.pieces if pc.kind != "arc"), default=0)
    if planner == "visibility":
        biggest = max([biggest] + [1 / pc.arc[2] for pc in r.pieces if pc.kind == "arc"])
    assert np.abs(p[:, 3]).max() <= biggest * (1 + 1e-9) + 1e-12
    a, b = chord[:-1], chord[1:]
    turning = np.sign(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    strong = np.abs(p[1:-1, 3]) > 1e-3
    assert strong.sum() > 10
    assert (turning[strong] == np.sign(p[1:-1, 3][strong])).mean() > 0.99


def test_nav_path_has_the_fields_of_a_ros_message(paper):
    r = mrrt.plan(paper, seed=0, **FAST)
    msg = r.to_nav_path(frame_id="odom", step=0.5, stamp=12.25)
    assert msg["header"] == {"stamp": {"sec": 12, "nanosec": 250_000_000}, "frame_id": "odom"}
    table = r.poses(0.5)
    assert len(msg["poses"]) == len(table)
    for pose, row in zip(msg["poses"], table):
        q = pose["pose"]["orientation"]
        assert math.isclose(q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2 + q["w"] ** 2, 1.0)
        yaw = 2 * math.atan2(q["z"], q["w"])
        assert abs(math.remainder(yaw - row[2], 2 * math.pi)) < 1e-12
        assert pose["pose"]["position"] == {"x": row[0], "y": row[1], "z": 0.0}
        assert pose["header"]["frame_id"] == "odom"
    json.dumps(msg)  # plain values only


def test_bad_steps_and_frames_are_refused(paper):
    r = mrrt.plan(paper, seed=0, **FAST)
    for step in (0, -1, math.nan, math.inf):
        with pytest.raises(ParameterError, match=r"^step: must be a positive finite number"):
            r.poses(step)
    with pytest.raises(ParameterError, match=r"^frame_id: must be a non-empty string"):
        r.to_nav_path(frame_id="")


@pytest.mark.cli
def test_the_cli_writes_poses_and_a_nav_path(tmp_path):
    csv_path, nav = tmp_path / "p.csv", tmp_path / "path.json"
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "plan", "--poses-out", str(csv_path), "--nav-path",
         str(nav), "--pose-step", "0.25"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert "poses written" in p.stdout
    with csv_path.open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["x", "y", "yaw", "curvature", "s"]
    table = np.array(rows[1:], dtype=float)
    msg = json.loads(nav.read_text())
    assert len(msg["poses"]) == len(table) and msg["header"]["frame_id"] == "map"
    assert np.diff(table[:, 4]).max() <= 0.25 + 1e-12
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "plan", "--poses-out", str(csv_path), "--pose-step", "0"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 2 and "--pose-step" in p.stderr
