"""The binding of the closed-loop simulation (mrrt._core.simulate and friends): the log's
keys, errors by field, the declared parameters, the dynamic scenarios."""

from __future__ import annotations

import json
import math

import numpy as np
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
    log, samples, positions, k = _core.simulate(SCENE, "mrrt", 1, {"t_max": 100})
    assert log["format"] == "mrrt-sim/1"
    assert log["outcome"] == "reached"
    for key in ("replans", "min_clearance", "plans", "contacts", "stops"):
        assert key in log
    # The long fields come apart, as the bytes of (n, 5) and (n, k, 2) f64 arrays.
    assert log["samples"] == [] and log["obstacle_positions"] == []
    table = np.frombuffer(samples, dtype=np.float64).reshape(-1, 5)
    centres = np.frombuffer(positions, dtype=np.float64).reshape(len(table), k, 2)
    assert k == 1 and len(table) > 100
    assert np.all(np.diff(table[:, 0]) > 0)
    # The obstacle crosses the straight line at t = 18: a replan before it, and no contact.
    assert log["replans"] and log["replans"][0]["t"] < 18 and not log["contacts"]
    assert all(r["latency_s"] < 0.1 for r in log["replans"])
    # Obstacle positions as the scenario says (straight up at 0.5 m/s, no wall reached yet).
    early = table[:, 0] < 30
    np.testing.assert_allclose(centres[early, 0, 1], 1 + 0.5 * table[early, 0], atol=1e-9)


def test_log_arrays_are_written_as_the_file_format_says():
    table = np.array([[0.0, 1.5, -2.0, 0.25, 1e-7], [0.1, 2.0, 3.0, -0.5, 0.0]])
    centres = np.array([[[1.0, 2.0], [3.0, 4.0]], [[5.0, 6.0], [7.0, 8.5]]])
    text, pos = _core.log_arrays_json(table.tobytes(), centres.tobytes(), 2)
    samples = json.loads(text)
    assert samples == [dict(zip(("t", "x", "y", "theta", "u"), row)) for row in table.tolist()]
    assert json.loads(pos) == centres.tolist()
    assert json.loads(_core.log_arrays_json(table.tobytes(), b"", 0)[1]) == [[], []]
    with pytest.raises(mrrt.ParameterError, match="finite numbers only"):
        _core.log_arrays_json(np.array([[0.0, math.nan, 0, 0, 0]]).tobytes(), b"", 0)
    with pytest.raises(mrrt.ParameterError, match=r"do not make \(n, 5\)"):
        _core.log_arrays_json(table.tobytes()[:-8], centres.tobytes(), 2)
    with pytest.raises(mrrt.ParameterError, match=r"\(n, 3, 2\)"):
        _core.log_arrays_json(table.tobytes(), centres.tobytes(), 3)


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
