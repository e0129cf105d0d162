"""SimLog on hand-made ``mrrt-sim/1`` logs: parsing and validation, save/load, the independent
check (a drive clear of a crossing obstacle, one through it, one waiting while it is rammed),
and the animation (a valid multi-frame GIF).

The logs are written here by hand (positions worked out on paper, not by mrrt.timecheck), so
these tests do not need the simulator.
"""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from PIL import Image

import mrrt
from mrrt import animate
from mrrt.sim import SimLog

BOUNDS = [0.0, 0.0, 20.0, 12.0]


def crossing_scenario() -> dict:
    """An empty 20 x 12 m room; one obstacle (r = 1) goes up x = 10 from y = 1 at 1 m/s and
    comes back down after touching the top wall (centre at y = 11 at t = 10 s)."""
    return {
        "format": "mrrt-scenario/1",
        "name": "crossing",
        "bounds": BOUNDS,
        "robot": {"radius": 0.2, "speed": 1.0, "max_angular_speed": 2.0},
        "obstacles": [{"type": "circle", "center": [4.0, 10.0], "radius": 1.0}],
        "moving_obstacles": [{"center": [10.0, 1.0], "radius": 1.0, "velocity": [0.0, 1.0]}],
        "start": [2.0, 6.0],
        "goal": [18.0, 6.0],
    }


def obstacle_y(t: np.ndarray) -> np.ndarray:
    """Worked out by hand: up from 1 to 11 in 10 s, then down."""
    return np.where(t <= 10.0, 1.0 + t, 21.0 - t)


def handmade_log(xs: np.ndarray, t: np.ndarray, outcome: str = "reached") -> dict:
    """A log of a node at (xs[k], 6) at t[k], heading east."""
    ys = obstacle_y(t)
    u = np.zeros_like(t)
    return {
        "format": "mrrt-sim/1",
        "planner": "mrrt",
        "seed": 0,
        "config": {"control_hz": 10.0, "horizon_s": 3.0},
        "samples": [
            {"t": float(a), "x": float(x), "y": 6.0, "theta": 0.0, "u": float(w)}
            for a, x, w in zip(t, xs, u)
        ],
        "obstacle_positions": [[[10.0, float(y)]] for y in ys],
        "replans": [{"t": 3.0, "latency_s": 0.0021, "reason": "predicted collision"}],
        "plans": [
            {"t": 0.0, "pieces": [{"type": "line", "points": [[2, 6], [18, 6]]}]},
            {
                "t": 3.0,
                "pieces": [
                    {"type": "line", "points": [[5, 6], [9, 6]]},
                    {"type": "quad_bezier", "points": [[9, 6], [10, 6], [11, 6]]},
                    {"type": "line", "points": [[11, 6], [18, 6]]},
                ],
            },
        ],
        "contacts": [],
        "stops": [],
        "speed": 1.0,
        "max_angular_speed": 2.0,
        "outcome": outcome,
        "min_clearance": 1.8,
        "driven_length": float(xs[-1] - xs[0]),
        "time_to_goal": float(t[-1]) if outcome == "reached" else None,
        "scenario": crossing_scenario(),
    }


def clear_drive() -> dict:
    # Passes x = 10 at t = 8 s, when the obstacle is at y = 9: 3 m apart, clear.
    t = np.round(np.arange(0, 16.01, 0.1), 10)
    return handmade_log(2.0 + t, t)


def test_parse_a_log_into_arrays():
    log = SimLog(clear_drive())
    n = 161
    assert log.t.shape == (n,) and log.xy.shape == (n, 2) and log.obstacles.shape == (n, 1, 2)
    assert log.reached and log.outcome == "reached"
    assert log.time_to_goal == 16.0 and log.driven_length == pytest.approx(16.0)
    assert log.latencies.tolist() == [0.0021]
    assert [p.kind for p in log.plan_at(2.0)] == ["line"]
    assert [p.kind for p in log.plan_at(5.0)] == ["line", "quad_bezier", "line"]
    np.testing.assert_allclose(log.position_at(8.05), [10.05, 6.0])
    st = log.stats()
    assert st["replans"] == 1 and st["latency_median"] == pytest.approx(0.0021)


def test_save_load_round_trip(tmp_path):
    log = SimLog(clear_drive())
    log.save(tmp_path / "log.json")
    again = SimLog.load(tmp_path / "log.json")
    assert again == log
    np.testing.assert_array_equal(again.xy, log.xy)


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d.update(format="mrrt-sim/2"), "format"),
        (lambda d: d.pop("outcome"), "outcome"),
        (lambda d: d.update(outcome="crashed"), "outcome"),
        (lambda d: d["samples"][3].pop("theta"), r"samples\[3\]\.theta"),
        (lambda d: d["samples"][4].update(t=0.0), r"samples\[4\]\.t"),
        (lambda d: d["samples"][2].update(u="fast"), r"samples\[2\]\.u"),
        (lambda d: d["obstacle_positions"].pop(), "obstacle_positions"),
        (lambda d: d["obstacle_positions"][5].append([1, 1]), "obstacle_positions"),
        (lambda d: d["replans"][0].pop("latency_s"), r"replans\[0\]\.latency_s"),
        (lambda d: d.update(samples=[]), "samples"),
    ],
)
def test_bad_logs_are_refused_naming_the_field(tmp_path, edit, field):
    data = clear_drive()
    edit(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(mrrt.ScenarioError, match=field):
        SimLog.load(path)


def test_independent_check_passes_a_clear_drive():
    log = SimLog(clear_drive())
    report = log.check(crossing_scenario())
    assert report.ok, report.verdict()
    assert report.obstacle_deviation < 1e-9
    assert report.verdict().startswith("ok")


def test_independent_check_catches_driving_into_the_obstacle():
    # Starting from x = 5, the node is at x = 10 at t = 5 s, when the obstacle is at y = 6:
    # right on it.
    t = np.round(np.arange(0, 13.01, 0.1), 10)
    report = SimLog(handmade_log(5.0 + t, t, outcome="collision")).check(crossing_scenario())
    assert not report.ok
    assert [c.kind for c in report.avoidable] == ["pair"]
    c = report.avoidable[0]
    assert c.t0 < 5.0 < c.t1 and c.lower_bound_clearance < -1.0
    assert "moving obstacle 0" in report.verdict()


def test_an_obstacle_ramming_a_stopped_node_is_unavoidable():
    # The node drives from x = 9 to x = 10 in the first second and waits there; the obstacle
    # comes up x = 10 and runs into it (centre distance < 1.2 m for t in (3.8, 6.2) s).
    t = np.round(np.arange(0, 8.01, 0.1), 10)
    xs = np.where(t < 1.0, 9.0 + t, 10.0)
    report = SimLog(handmade_log(xs, t, outcome="collision")).check(crossing_scenario())
    assert report.avoidable == [] and len(report.unavoidable) == 1
    assert report.ok and "1 unavoidable" in report.verdict()


def test_wrong_logged_obstacle_positions_are_flagged():
    data = clear_drive()
    data["obstacle_positions"][40] = [[10.0, 3.0]]  # should be (10, 5) at t = 4
    report = SimLog(data).check(crossing_scenario())
    assert report.obstacle_deviation == pytest.approx(2.0)
    assert not report.ok and "off by up to 2" in report.verdict()


def test_static_obstacle_contact_is_avoidable():
    scenario = copy.deepcopy(crossing_scenario())
    scenario["obstacles"].append({"type": "circle", "center": [15.0, 6.5], "radius": 0.5})
    report = SimLog(clear_drive()).check(scenario)
    assert [(c.kind, c.j) for c in report.avoidable] == [("static", 1)]


def test_gif_is_a_valid_multi_frame_image(tmp_path):
    log = SimLog(clear_drive())
    out = animate.animate(tmp_path / "a.gif", log, max_frames=20, hold=2)
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.n_frames >= 20
        assert im.size[0] > 100 and im.size[1] > 100


def test_frame_times_keep_every_replan():
    data = clear_drive()
    data["replans"] = [
        {"t": float(t), "latency_s": 0.001, "reason": "r"} for t in (0.3, 0.7, 4.4, 9.9)
    ]
    times = animate.frame_times(SimLog(data), max_frames=12)
    assert len(times) <= 12 and times[-1] == 16.0
    for t in (0.3, 0.7, 4.4, 9.9):
        assert np.any(np.isclose(times, t))


def test_animation_refuses_bad_targets(tmp_path):
    log = SimLog(clear_drive())
    with pytest.raises(mrrt.ScenarioError, match="gif"):
        animate.animate(tmp_path / "a.png", log)
    if not animate.has_ffmpeg():
        with pytest.raises(mrrt.ScenarioError, match="ffmpeg"):
            animate.animate(tmp_path / "a.mp4", log)
