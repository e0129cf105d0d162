"""The OMPL Dubins anchors (mrrt.bench.ompl_dubins) and the closed-form Dubins distance they
are bounded by (mrrt.bench.dubins_distance).

The distance is checked on poses whose shortest path is known by hand and against OMPL's own
``DubinsStateSpace.distance``. Each anchor's path is checked here once more with numpy alone:
its dense poses against the scenario's disks grown by the robot radius (read from the scenario
dict, never from the core), its ends against the asked poses, its length against the distance.
"""

from __future__ import annotations

import json
import math
import subprocess
from typing import Any

import numpy as np
import pytest

import mrrt
from conftest import small_scenario_dict
from mrrt.bench import dubins_distance, ompl_dubins, posecheck

START, GOAL = [2.0, 5.0, 0.0], [18.0, 6.0, math.pi / 2]


# --- the closed form ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("goal", "length", "moves"),
    [
        ([5.0, 0.0, 0.0], 5.0, "S"),  # straight ahead
        ([0.0, 4.0, math.pi], 2.0 * math.pi, "L"),  # a half turn left on the radius-2 circle
        ([0.0, -4.0, -math.pi], 2.0 * math.pi, "R"),  # the same to the right
        ([2.0, 4.0, math.pi / 2], math.pi + 2.0, "LS"),  # a quarter turn left, then 2 m up
        ([4.0, -4.0, 0.0], 2.0 * math.pi, "RL"),  # two quarter turns, an S bend
        ([0.0, 0.0, 0.0], 0.0, ""),  # already there
    ],
)
def test_hand_known_dubins_paths(goal: list[float], length: float, moves: str) -> None:
    got = dubins_distance.shortest([0.0, 0.0, 0.0], goal, 2.0)
    assert got.length == pytest.approx(length, abs=1e-12)
    assert sum(got.lengths) == pytest.approx(got.length)
    # The word's letters with a piece of non-zero length (an empty piece's letter is arbitrary).
    assert "".join(c for c, s in zip(got.word, got.lengths) if s > 1e-6) == moves


def test_the_closed_form_agrees_with_ompls_distance() -> None:
    try:
        from ompl import base as ob
    except ImportError:
        pytest.skip("Python OMPL not available")
    rng = np.random.default_rng(3)
    for rho in (0.5, 2.0):
        space = ob.DubinsStateSpace(rho)
        a, b = space.allocState(), space.allocState()
        for _ in range(300):
            s, g = rng.uniform([-5, -5, -4], [5, 5, 4], (2, 3))
            a.setXY(s[0], s[1])
            a.setYaw(s[2])
            b.setXY(g[0], g[1])
            b.setYaw(g[2])
            got = dubins_distance.shortest(s, g, rho).length
            assert got == pytest.approx(space.distance(a, b), rel=1e-9, abs=1e-12)


def test_a_bad_turning_radius_is_refused() -> None:
    with pytest.raises(ValueError, match="radius"):
        dubins_distance.shortest([0, 0, 0], [1, 1, 0], 0.0)


# --- the anchors ----------------------------------------------------------------------------


def numpy_clearance(poses: np.ndarray, d: dict[str, Any]) -> float:
    """Smallest distance from the poses' positions to the boundary of a disk of the scenario,
    grown by the robot radius (negative inside one)."""
    rr = d["robot"]["radius"]
    rows = [[*o["center"], o["radius"] + rr] for o in d["obstacles"]]
    for key in ("static_nodes", "mobile_nodes"):
        rows += [[*p, d[key]["radius"] + rr] for p in d[key]["positions"]]
    disks = np.asarray(rows)
    dist = np.linalg.norm(poses[:, None, :2] - disks[None, :, :2], axis=2) - disks[:, 2]
    return float(dist.min())


def test_both_anchors_find_verified_dubins_paths(dubins_anchor: Any) -> None:
    d = small_scenario_dict()
    rec = dubins_anchor(mrrt.Scenario.from_dict(d), START, GOAL, 1.0, seed=0, time_limit=2.0)
    assert rec["success"] and rec["verified"], rec["check"]
    poses = np.asarray(rec["poses"])
    # Motions checked at discrete states may cut a disk by a fraction of a millimetre.
    assert 0.0 < rec["clearance_allowance"] < 1e-3
    assert numpy_clearance(poses, d) >= -rec["clearance_allowance"]
    assert np.allclose(poses[0], START, atol=1e-9)
    assert np.allclose(poses[-1, :2], GOAL[:2], atol=1e-9)
    assert posecheck.wrap_angle(poses[-1, 2] - GOAL[2]) < 1e-9
    assert np.max(np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1)) <= 0.02 * (1 + 1e-6)
    lower = dubins_distance.shortest(START, GOAL, 1.0).length
    assert rec["lower_bound"] == lower
    assert rec["length"] >= lower
    # The Dubins length is the length of the curve the dense poses lie on.
    chords = float(np.sum(np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1)))
    assert chords == pytest.approx(rec["length"], rel=1e-3) and chords <= rec["length"] + 1e-9
    assert rec["time_total"] == pytest.approx(rec["time_solve"] + rec["time_simplify"])


def test_a_tight_turning_radius_can_take_a_shorter_path(dubins_anchor: Any) -> None:
    w = {"free_bounds": [0.0, 0.0, 20.0, 12.0], "disks": []}
    wide = dubins_anchor(w, START, GOAL, 3.0, seed=1)
    tight = dubins_anchor(w, START, GOAL, 0.5, seed=1)
    assert wide["verified"] and tight["verified"]
    assert wide["lower_bound"] > tight["lower_bound"]
    assert wide["length"] >= wide["lower_bound"] and tight["length"] >= tight["lower_bound"]


def test_a_goal_inside_a_disk_is_no_success(dubins_anchor: Any) -> None:
    w = {"free_bounds": [0.0, 0.0, 20.0, 12.0], "disks": [[18.0, 6.0, 1.0]]}
    rec = dubins_anchor(w, START, GOAL, 1.0, seed=0, time_limit=0.2)
    assert not rec["success"] and not rec["verified"] and rec["poses"] == []
    assert rec["length"] == math.inf and rec["check"] is None


def test_equal_seeds_reproduce_native_runs(dubins_native: Any) -> None:
    d = small_scenario_dict()
    runs = ompl_dubins.run_native_batch(
        [{"problem": d, "start": START, "goal": GOAL, "turning_radius": 1.0, "seed": 5}] * 2
    )
    assert runs[0]["poses"] == runs[1]["poses"] and runs[0]["length"] == runs[1]["length"]


def test_unknown_options_and_bad_poses_are_refused() -> None:
    w = {"free_bounds": [0.0, 0.0, 20.0, 12.0], "disks": []}
    with pytest.raises(mrrt.ParameterError, match="sed"):
        ompl_dubins.run_py(w, START, GOAL, 1.0, sed=3)
    with pytest.raises(mrrt.ParameterError, match="start"):
        ompl_dubins.run_native(w, START[:2], GOAL, 1.0)
    with pytest.raises(mrrt.ParameterError, match="turning_radius"):
        ompl_dubins.run_py(w, START, GOAL, -1.0)


def test_native_program_reports_bad_lines_and_goes_on(dubins_native: Any) -> None:
    good = {
        "id": 1,
        "free_bounds": [0, 0, 10, 10],
        "disks": [],
        "start": [1, 1, 0],
        "goal": [8, 8, 1],
        "turning_radius": 1.0,
        "seed": 0,
        "motion_resolution": 0.05,
    }
    bad = {**good, "id": 0, "turning_radius": 0.0}
    text = "\n".join(json.dumps(x) for x in (bad, good)) + "\n"
    exe = str(ompl_dubins.binary())
    out = subprocess.run([exe], input=text, capture_output=True, text=True, check=True).stdout
    first, second = (json.loads(line) for line in out.splitlines())
    assert first == {"id": 0, "error": "turning_radius: must be > 0 metres"}
    assert second["id"] == 1 and second["success"] and len(second["poses"][0]) == 3


def test_poses_stay_within_pose_step_on_a_long_path(dubins_anchor: Any) -> None:
    # OMPL's PathGeometric.interpolate(count) shares the states among the edges by length and
    # left some edges' poses 0.02001 m apart on a 140 m path; each edge is now cut on its own.
    scenario = mrrt.Scenario.paper_default(seed=0, map="low_density")
    start, goal = [*scenario.start, 0.0], [*scenario.goal, 0.0]
    rec = dubins_anchor(scenario, start, goal, 1.0, seed=0, time_limit=2.0)
    assert rec["success"] and rec["verified"], rec["check"]
    steps = np.linalg.norm(np.diff(np.asarray(rec["poses"])[:, :2], axis=0), axis=1)
    assert steps.max() <= rec["pose_step"] * (1 + 1e-9) and rec["length"] > 100.0


_ABORTING_RUNNER = """#!{python}
import json, os, signal, sys
for line in sys.stdin:
    job = json.loads(line)
    if job["seed"] == 7:
        sys.stderr.write("DubinsStateSpace.cpp:89: Assertion failed\\n")
        sys.stderr.flush()
        os.kill(os.getpid(), signal.SIGABRT)
    print(json.dumps({{
        "id": job["id"], "seed": job["seed"], "ompl_seed": job["seed"] + 1,
        "status": "Timeout", "success": False, "time_solve": 0.1, "time_simplify": 0.0,
        "time_total": 0.1, "cpu_solve": 0.1, "cpu_simplify": 0.0, "length": None,
        "poses": [], "n_vertices": 0, "simplified_valid": None, "ompl_version": "test",
    }}), flush=True)
"""


def test_a_run_the_native_process_dies_on_is_recorded_and_the_rest_go_on(
    tmp_path: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    import sys

    exe = tmp_path / "aborting"
    exe.write_text(_ABORTING_RUNNER.format(python=sys.executable))
    exe.chmod(0o755)
    monkeypatch.setattr(ompl_dubins, "binary", lambda rebuild=False: exe)
    w = {"free_bounds": [0.0, 0.0, 20.0, 12.0], "disks": []}
    jobs = [
        {"problem": w, "start": START, "goal": GOAL, "turning_radius": 1.0, "seed": s}
        for s in (3, 7, 4, 7, 5)
    ]
    recs = ompl_dubins.run_native_batch(jobs)
    assert [r["seed"] for r in recs] == [3, 7, 4, 7, 5]
    for r in recs:
        assert not r["success"] and not r["verified"]
        if r["seed"] == 7:
            assert r["status"] == "crashed (signal 6): DubinsStateSpace.cpp:89: Assertion failed"
            assert math.isnan(r["time_total"])
        else:
            assert r["status"] == "Timeout" and r["time_total"] == 0.1
