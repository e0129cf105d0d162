"""Poses at the ends of a plan, checked by the independent numpy checker
(``mrrt.bench.posecheck``, closed-form curvature and exact distances, no planner code):
start and goal headings met to 1e-9 rad, G1 joints, curvature within 1/R_min, the hard
clearance kept, the goal region honoured; bad poses refused with the field named."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import mrrt
from mrrt.bench import posecheck

HEADING_TOL = 1e-9
TOL = 1e-6


@st.composite
def posed_worlds(draw: Any) -> dict[str, Any]:
    """A small world of disks with a free start and goal, each with a yaw."""
    w = draw(st.floats(10.0, 40.0))
    h = draw(st.floats(10.0, 40.0))
    rr = draw(st.sampled_from([0.0, 0.1, 0.3]))
    turn = draw(st.floats(0.1, 1.5))
    margin = rr + 0.01
    free = st.tuples(st.floats(margin, w - margin), st.floats(margin, h - margin))
    start, goal = draw(free), draw(free)
    circles = draw(
        st.lists(st.tuples(st.floats(0.0, w), st.floats(0.0, h), st.floats(0.2, 3.0)), max_size=10)
    )
    # Keep the turning circles at both ends clear, so that a heading can usually be met.
    keep = 2.0 * turn + rr + 1e-3
    obstacles = [
        {"type": "circle", "center": [x, y], "radius": r}
        for x, y, r in circles
        if all(math.hypot(x - px, y - py) > r + keep for px, py in (start, goal))
    ]
    yaw = st.floats(-math.pi, math.pi)
    return {
        "format": "mrrt-scenario/1",
        "bounds": [0.0, 0.0, w, h],
        "robot": {"radius": rr, "min_turn_radius": turn},
        "obstacles": obstacles,
        "start": [*start, draw(yaw)],
        "goal": [*goal, draw(yaw)],
    }


def _verify(r: mrrt.Result, d: dict[str, Any], hard: float = 0.0) -> dict[str, Any]:
    record = r.to_dict()
    if r.length == 0.0:
        # Standing at the goal (its yaw the start's): nothing is driven, no heading to check.
        assert math.dist(d["start"][:2], d["goal"][:2]) <= 1e-9
        if len(d["start"]) > 2 and len(d["goal"]) > 2:
            assert posecheck.wrap_angle(d["start"][2] - d["goal"][2]) <= HEADING_TOL
        if not record["pieces"]:
            return {}
    c = posecheck.check_record(record, d)
    assert c["start_position_error"] <= 1e-9, c
    if r.length == 0.0:
        return c
    for end in ("start", "goal"):
        if len(d[end]) > 2:
            assert c[f"{end}_heading_error"] <= HEADING_TOL, c
    assert c["g0_max_gap"] <= 1e-9, c
    assert c["g1_max_gap"] <= 1e-6, c
    assert c["min_clearance"] >= hard - TOL, c
    if r.curvature_ok:
        assert c["max_curvature"] <= 1.0 / r.min_turn_radius + 1e-9, c
    # The reported clearance is the measured one (the core's is a lower bound to 1e-4 m;
    # the checker samples Béziers 1 cm apart, so it may read a little high).
    if math.isfinite(c["min_clearance"]):
        assert r.min_clearance <= c["min_clearance"] + 1e-6
        assert r.min_clearance >= c["min_clearance"] - 2e-3
    else:
        assert r.min_clearance == math.inf
    return c


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(posed_worlds(), st.integers(0, 2**32 - 1))
def test_mrrt_meets_both_headings(d: dict[str, Any], seed: int) -> None:
    r = mrrt.plan(d, planner="mrrt", seed=seed)
    if r.status == "no_path":
        assert r.to_dict()["reason"].split(":")[0] in ("start yaw", "goal yaw")
        return
    if r.status == "timeout":
        # Only where every way squeezes through a gap of no width (disks that touch): the
        # exact planner finds no way for a robot 5 mm wider.
        wider = {**d, "start": d["start"][:2], "goal": d["goal"][:2]}
        wider["robot"] = {"radius": d["robot"]["radius"] + 0.005}
        assert not mrrt.plan(wider, planner="visibility").ok
        return
    assert r.status == "exact"
    _verify(r, d)
    assert r.curvature_ok
    # The same seed, the same path.
    again = mrrt.plan(d, planner="mrrt", seed=seed).to_dict()
    assert again["pieces"] == r.to_dict()["pieces"]


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(posed_worlds(), st.integers(0, 2**32 - 1))
def test_dubins_baseline_meets_both_headings(d: dict[str, Any], seed: int) -> None:
    r = mrrt.plan(d, planner="rrt_connect", seed=seed, steering="dubins", time_limit=1.0)
    if r.status != "exact":
        assert r.status == "timeout"
        return
    _verify(r, d)
    assert r.curvature_ok and r.max_curvature <= 1.0 / r.min_turn_radius + 1e-9


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(posed_worlds(), st.floats(0.05, 1.0), st.booleans(), st.integers(0, 1000))
def test_hard_clearance_is_kept(d: dict[str, Any], hard: float, posed: bool, seed: int) -> None:
    if not posed:
        d = {**d, "start": d["start"][:2], "goal": d["goal"][:2]}
    try:
        r = mrrt.plan(d, planner="mrrt", seed=seed, clearance=hard)
    except mrrt.ParameterError as e:
        # Only when an end is that close to an obstacle.
        assert str(e).startswith("clearance: ") and "leaves no free space" in str(e)
        return
    if r.ok:
        _verify(r, d, hard)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(posed_worlds(), st.floats(0.1, 3.0), st.floats(0.0, 1.0), st.integers(0, 1000))
def test_goal_region(d: dict[str, Any], radius: float, tol: float, seed: int) -> None:
    r = mrrt.plan(d, planner="mrrt", seed=seed, goal_radius=radius, goal_yaw_tolerance=tol)
    if not r.ok:
        return
    pieces = r.to_dict()["pieces"]
    end = posecheck.check(pieces, start=d["start"], goal=None)
    poses = r.poses(0.01)
    gap = math.hypot(poses[-1, 0] - d["goal"][0], poses[-1, 1] - d["goal"][1])
    assert gap <= radius + 1e-9
    assert posecheck.wrap_angle(poses[-1, 2] - d["goal"][2]) <= tol + 1e-9
    if r.length > 0:
        assert end["start_heading_error"] <= HEADING_TOL
    # No longer than the plan to the goal itself.
    whole = mrrt.plan(d, planner="mrrt", seed=seed)
    if whole.ok:
        assert r.length <= whole.length + 1e-9


def test_preferred_clearance_keeps_its_distance_on_paper_maps() -> None:
    gained, cost = [], []
    for m in ("low_density", "series2", "series4"):
        for seed in range(3):
            s = mrrt.Scenario.paper_default(seed=seed, map=m)
            plain = mrrt.plan(s, seed=seed)
            kept = mrrt.plan(s, seed=seed, preferred_clearance=1.0)
            c = posecheck.check_record(kept.to_dict(), s.to_dict())
            gained.append(c["min_clearance"])
            cost.append(kept.length / plain.length - 1.0)
    assert np.median(gained) >= 0.8
    assert np.median(cost) <= 0.03


def test_a_goal_yaw_that_cannot_be_met_is_no_path_with_the_reason() -> None:
    # The goal sits at the end of a corridor one turning diameter too narrow to turn round in.
    d = {
        "format": "mrrt-scenario/1",
        "bounds": [0.0, 0.0, 30.0, 10.0],
        "robot": {"radius": 0.0, "min_turn_radius": 2.0},
        "obstacles": [
            {"type": "circle", "center": [20.0 + k, 3.5], "radius": 1.0} for k in range(12)
        ]
        + [{"type": "circle", "center": [20.0 + k, 6.5], "radius": 1.0} for k in range(12)],
        "start": [2.0, 5.0, 0.0],
        "goal": [28.0, 5.0, math.pi],
    }
    r = mrrt.plan(d, planner="mrrt", seed=0, time_limit=1.0)
    assert r.status == "no_path"
    assert r.to_dict()["reason"].startswith("goal yaw: ")
    assert not r.curvature_ok


def test_turning_on_the_spot_is_a_loop() -> None:
    d = {
        "format": "mrrt-scenario/1",
        "bounds": [0.0, 0.0, 20.0, 20.0],
        "start": [10.0, 10.0, 0.0],
        "goal": [10.0, 10.0, math.pi / 2],
        "robot": {"radius": 0.2, "min_turn_radius": 1.0},
    }
    r = mrrt.plan(d, seed=0)
    assert r.ok and r.length > 0
    _verify(r, d)


def test_headings_in_scenario_files_round_trip(tmp_path: Any) -> None:
    d = {
        "format": "mrrt-scenario/1",
        "bounds": [0, 0, 10, 10],
        "start": [1.0, 1.0, 0.5],
        "goal": [9.0, 9.0],
    }
    s = mrrt.Scenario.from_dict(d)
    assert s.start.shape == (2,) and s.start_yaw == 0.5 and s.goal_yaw is None
    path = tmp_path / "s.json"
    s.save(path)
    assert json.loads(path.read_text())["start"] == [1.0, 1.0, 0.5]
    assert mrrt.Scenario.load(path) == s
    r = mrrt.plan(s)
    assert r.to_dict()["start_yaw"] == 0.5 and r.to_dict()["goal_yaw"] is None


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"start": [1.0, 1.0, float("nan")]}, "start[2]"),
        ({"goal": [9.0, 9.0, float("inf")]}, "goal[2]"),
        ({"start": [1.0, 1.0, 0.0, 1.0]}, "start"),
        ({"goal": [9.0, 9.0, "north"]}, "goal"),
    ],
)
def test_bad_poses_name_the_field(change: dict[str, Any], field: str) -> None:
    d = {"format": "mrrt-scenario/1", "bounds": [0, 0, 10, 10], "start": [1, 1], "goal": [9, 9]}
    with pytest.raises(mrrt.ScenarioError) as e:
        mrrt.Scenario.from_dict({**d, **change})
    assert str(e.value).startswith(f"{field}: ") or str(e.value).startswith(f"{field}[")


@pytest.mark.parametrize(
    ("planner", "params", "field"),
    [
        ("visibility", {}, "planner"),
        ("mrrt", {"goal_yaw_tolerance": -0.1}, "goal_yaw_tolerance"),
        ("mrrt", {"goal_radius": -1.0}, "goal_radius"),
        ("mrrt", {"clearance": 3.5}, "clearance"),
        ("mrrt", {"clearance": float("nan")}, "clearance"),
    ],
)
def test_bad_pose_parameters_name_the_field(
    planner: str, params: dict[str, Any], field: str
) -> None:
    d = {
        "format": "mrrt-scenario/1",
        "bounds": [0, 0, 20, 20],
        "robot": {"radius": 0.2},
        "obstacles": [{"type": "circle", "center": [5.0, 2.0], "radius": 1.0}],
        "start": [2.0, 2.0, 0.0],
        "goal": [18.0, 18.0, 1.0],
    }
    with pytest.raises(mrrt.ParameterError) as e:
        mrrt.plan(d, planner=planner, **params)
    assert str(e.value).startswith(f"{field}: "), str(e.value)


def _cli(*args: str, cwd: Any = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mrrt", *args], capture_output=True, text=True, cwd=cwd
    )


def test_cli_takes_yaws_and_writes_poses(tmp_path: Any) -> None:
    out = tmp_path / "poses.csv"
    nav = tmp_path / "path.json"
    p = _cli(
        "plan", "--start", "5", "5", "3.0", "--goal", "95", "95", "-1.5",
        "--poses-out", str(out), "--nav-path", str(nav),
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    assert abs(rows[0, 2] - 3.0) <= HEADING_TOL and abs(rows[-1, 2] + 1.5) <= HEADING_TOL
    msg = json.loads(nav.read_text())
    q = msg["poses"][0]["pose"]["orientation"]
    assert math.isclose(2.0 * math.atan2(q["z"], q["w"]), 3.0, abs_tol=1e-9)


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["--start", "5", "5", "nan", "--goal", "95", "95"], "start[2]"),
        (["--start", "5", "5", "1", "2", "--goal", "95", "95"], "--start"),
        (["--goal", "95", "95", "1", "--planner", "visibility"], "planner"),
        (["--set", "clearance=50"], "clearance"),
        (["--set", "goal_yaw_tolerance=-1"], "goal_yaw_tolerance"),
    ],
)
def test_cli_bad_poses_exit_2_and_write_nothing(tmp_path: Any, args: list[str], field: str) -> None:
    out = tmp_path / "r.json"
    p = _cli("plan", *args, "--out", str(out))
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert field in p.stderr and "Traceback" not in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert not out.exists()


def test_simulate_starts_along_the_start_yaw() -> None:
    s = mrrt.Scenario.paper_default()
    d = s.to_dict()
    d["start"] = [*d["start"][:2], math.pi]
    d["goal"] = [*d["goal"][:2], -math.pi / 2]
    log = mrrt.simulate(d, seed=0)
    assert log.outcome == "reached"
    samples = log.to_dict()["samples"]
    assert abs(posecheck.wrap_angle(samples[0]["theta"] - math.pi)) <= 1e-9
