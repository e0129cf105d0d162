"""The binding of the closed-loop simulation (mrrt._core.simulate and friends): the log's
keys, errors by field, the declared parameters, the dynamic scenarios."""

from __future__ import annotations

import math

import pytest

import mrrt
from mrrt import _core

SCENE = {
    "format": "mrrt-scenario/1",
    "bounds": [0, 0, 40, 20],
    "start": [2, 10],
    "goal": [38, 10],
    "moving_obstacles": [{"center": [20, 1], "radius": 0.6, "velocity": [0, 0.5]}],
}


def test_simulate_returns_the_log():
    log = _core.simulate(SCENE, "mrrt", 1, {"t_max": 100})
    assert log["format"] == "mrrt-sim/1"
    assert log["outcome"] == "reached"
    for key in (
        "samples",
        "obstacle_positions",
        "replans",
        "min_clearance",
        "plans",
        "contacts",
        "stops",
    ):
        assert key in log
    assert set(log["samples"][0]) == {"t", "x", "y", "theta", "u"}
    assert len(log["obstacle_positions"]) == len(log["samples"])
    # The obstacle crosses the straight line at t = 18: a replan before it, and no contact.
    assert log["replans"] and log["replans"][0]["t"] < 18 and not log["contacts"]
    assert all(r["latency_s"] < 0.1 for r in log["replans"])
    # Obstacle positions as the scenario says (straight up at 0.5 m/s, no wall reached yet).
    for s, pos in zip(log["samples"], log["obstacle_positions"]):
        if s["t"] < 30:
            assert math.isclose(pos[0][1], 1 + 0.5 * s["t"], abs_tol=1e-9)


def test_errors_name_the_field():
    bad = dict(SCENE, moving_obstacles=[{"radius": 0.5, "waypoints": [[3, 3], [6, 3]], "speed": 0}])
    with pytest.raises(mrrt.ScenarioError, match=r"^moving_obstacles\[0\]\.speed: must be > 0"):
        _core.simulate(bad, "mrrt", 0)
    with pytest.raises(mrrt.ParameterError, match=r"^horizon_s: must be in"):
        _core.simulate(SCENE, "mrrt", 0, {"horizon_s": 0})
    with pytest.raises(mrrt.ParameterError, match=r"^planner:"):
        _core.simulate(SCENE, "nope", 0)
    with pytest.raises(mrrt.ParameterError, match=r"^max_speed:"):
        _core.dynamic_scenario("low_density", 5, 0.0, 0)
    with pytest.raises(mrrt.ParameterError, match=r"^map:"):
        _core.dynamic_scenario("nope", 5, 1.0, 0)


def test_sim_params_are_declared():
    specs = {s["name"]: s for s in _core.sim_param_specs()}
    assert {"control_hz", "horizon_s", "margin0", "margin_growth", "speed", "t_max"} <= set(specs)
    assert specs["control_hz"]["default"] == 10.0 and specs["control_hz"]["unit"] == "Hz"
    assert all(s["doc"] for s in specs.values())


def test_dynamic_scenarios_validate():
    s = _core.dynamic_scenario("hundred", 12, 0.8, 4)
    assert len(s["moving_obstacles"]) == 12
    assert _core.validate_scenario(s)["moving_obstacles"] == s["moving_obstacles"]
    assert _core.paper_scenario(4, "dynamic")["moving_obstacles"]
