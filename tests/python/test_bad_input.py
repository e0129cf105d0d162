"""Every kind of bad input gets one clear error naming the field and what is allowed: from
Python a ScenarioError or ParameterError (both ValueError), from the CLI one line on stderr and
exit status 2. Never a panic, a traceback or a hang."""

from __future__ import annotations

import copy
import functools
import json
import math
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

import mrrt
from conftest import FAST, small_scenario_dict
from mrrt import _core
from mrrt.cli import main

NAN, INF = math.nan, math.inf


def _set(d: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    """``d`` with the entry at ``path`` (``a.b[2].c``) replaced; ``...`` deletes it."""
    d = copy.deepcopy(d)
    keys: list[Any] = []
    for part in path.replace("]", "").replace("[", ".").split("."):
        keys.append(int(part) if part.isdigit() else part)
    node = d
    for k in keys[:-1]:
        node = node[k]
    if value is ...:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return d


# (case id, field path to change, new value, text the error must contain)
SCENARIO_CASES = [
    # NaN or infinite numbers anywhere
    ("nan-bounds", "bounds[0]", NAN, "bounds[0]"),
    ("inf-bounds", "bounds[3]", INF, "bounds[3]"),
    ("nan-start", "start[1]", NAN, "start"),
    ("inf-goal", "goal[0]", -INF, "goal"),
    ("nan-obstacle-center", "obstacles[1].center[0]", NAN, "obstacles[1].center"),
    ("nan-obstacle-radius", "obstacles[0].radius", NAN, "obstacles[0].radius"),
    ("inf-obstacle-radius", "obstacles[2].radius", INF, "obstacles[2].radius"),
    ("nan-static-position", "static_nodes.positions[2][1]", NAN, "static_nodes.positions[2]"),
    ("inf-static-radius", "static_nodes.radius", INF, "static_nodes.radius"),
    ("nan-mobile-position", "mobile_nodes.positions[0][0]", NAN, "mobile_nodes.positions[0]"),
    ("nan-robot-radius", "robot.radius", NAN, "robot.radius"),
    ("nan-speed", "robot.speed", NAN, "robot.speed"),
    ("inf-angular-speed", "robot.max_angular_speed", INF, "robot.max_angular_speed"),
    # negative radii, zero obstacle and node radii
    ("negative-obstacle-radius", "obstacles[0].radius", -1.0, "obstacles[0].radius"),
    ("zero-obstacle-radius", "obstacles[1].radius", 0.0, "obstacles[1].radius"),
    ("negative-static-radius", "static_nodes.radius", -0.1, "static_nodes.radius"),
    ("zero-static-radius", "static_nodes.radius", 0.0, "static_nodes.radius"),
    ("zero-mobile-radius", "mobile_nodes.radius", 0, "mobile_nodes.radius"),
    ("negative-robot-radius", "robot.radius", -0.2, "robot.radius"),
    # empty or inverted bounds
    ("empty-bounds", "bounds", [0, 0, 0, 12], "bounds"),
    ("inverted-bounds", "bounds", [20, 0, 0, 12], "bounds"),
    ("short-bounds", "bounds", [0, 0, 20], "bounds"),
    # start or goal outside the bounds or inside an inflated obstacle
    ("start-outside", "start", [-1.0, 5.0], "start"),
    ("goal-outside", "goal", [25.0, 6.0], "goal"),
    ("start-on-edge", "start", [0.1, 5.0], "start"),  # inside the edge band of the robot radius
    ("start-in-obstacle", "start", [10.0, 3.0], "start"),
    ("goal-in-inflation", "goal", [12.1, 3.0], "goal"),  # 2.1 m from a 2 m disk, robot 0.2 m
    ("goal-in-static-node", "goal", [15.0, 9.2], "goal"),
    # unknown fields
    ("unknown-top-field", "colour", "red", "colour"),
    ("unknown-robot-field", "robot.wheels", 3, "wheels"),
    ("unknown-obstacle-field", "obstacles[0].height", 1.0, "height"),
    ("unknown-obstacle-type", "obstacles[0].type", "square", "obstacles[0].type"),
    # speed or angular speed <= 0
    ("zero-speed", "robot.speed", 0.0, "robot.speed"),
    ("negative-speed", "robot.speed", -1.0, "robot.speed"),
    ("zero-angular-speed", "robot.max_angular_speed", 0.0, "robot.max_angular_speed"),
    ("negative-angular-speed", "robot.max_angular_speed", -2.0, "robot.max_angular_speed"),
    # wrong types and missing fields
    ("wrong-format", "format", "mrrt-scenario/9", "format"),
    ("string-bounds", "bounds", "big", "bounds"),
    ("string-coordinate", "start", [1.0, "two"], "start[1]"),
    ("missing-goal", "goal", ..., "goal"),
    ("huge-integer", "bounds[2]", 10**400, "bounds[2]"),
    # booleans where numbers are meant
    ("bool-obstacle-radius", "obstacles[0].radius", True, "obstacles[0].radius: must be a number"),
    ("bool-coordinate", "start", [True, 5.0], "start[0]: must be a number"),
    ("bool-bounds", "bounds[2]", False, "bounds[2]: must be a number"),
    ("bool-robot-radius", "robot.radius", True, "robot.radius: must be a number"),
    (
        "bool-static-position",
        "static_nodes.positions[0]",
        [4.0, True],
        "static_nodes.positions[0][1]",
    ),
    ("bool-failure-index", "failures", {"nodes": [True]}, "failures.nodes[0]"),
    ("bool-in-disk-rows", "obstacles", [[10.0, 3.0, True]], "obstacles"),
    # magnitudes beyond the range the geometry is exact in
    ("huge-bounds", "bounds[2]", 1e155, "bounds[2]: 1e155 is out of range"),
    ("huge-obstacle-radius", "obstacles[0].radius", 1e153, "obstacles[0].radius: 1e153 is out"),
    ("huge-obstacle-center", "obstacles[0].center", [1e300, 3.0], "obstacles[0].center[0]"),
    ("huge-node-position", "mobile_nodes.positions[0]", [2e6, 4.0], "mobile_nodes.positions[0]"),
    ("tiny-bounds", "bounds", [0.0, 0.0, 20.0, 1e-7], "bounds: spans 20 x 1e-7 m"),
    ("huge-turn-radius", "robot", {"radius": 0.2, "min_turn_radius": 1e9}, "robot.min_turn_radius"),
    (
        "tiny-turn-radius",
        "robot",
        {"radius": 0.2, "min_turn_radius": 1e-9},
        "robot.min_turn_radius",
    ),
    ("huge-speed-ratio", "robot.max_angular_speed", 1e-7, "robot.max_angular_speed"),
    # shapes and kinds, in the file's terms
    (
        "long-point",
        "goal",
        [18.0, 6.0, 0.0, 1.0],
        "goal: must be a point [x, y] or a pose [x, y, yaw], got a list of 4",
    ),
    ("untyped-obstacle", "obstacles[0].type", ..., "obstacles[0].type: is required"),
    ("obstacle-not-object", "obstacles", [{"type": "circle"}, 3], "obstacles[0].center"),
    ("negative-failure-index", "failures", {"nodes": [-1]}, "must be a whole number >= 0, got -1"),
    ("failure-out-of-range", "failures", {"nodes": [3]}, "3 static nodes (indices 0 to 2)"),
    ("deep-nesting", "name", functools.reduce(lambda v, _: [v], range(100), "x"), "nested "),
]


def _bad(case: tuple[str, str, Any, str]) -> dict[str, Any]:
    _, path, value, _ = case
    return _set(small_scenario_dict(), path, value)


@pytest.mark.parametrize("case", SCENARIO_CASES, ids=[c[0] for c in SCENARIO_CASES])
def test_bad_scenario_raises_scenario_error_naming_the_field(case):
    with pytest.raises(mrrt.ScenarioError) as e:
        mrrt.Scenario.from_dict(_bad(case))
    message = str(e.value)
    assert case[3] in message
    assert "\n" not in message
    # the same dict handed to plan() directly fails the same way
    with pytest.raises(mrrt.ScenarioError, match=_literal(case[3])):
        mrrt.plan(_bad(case), planner="mrrt", seed=0, **FAST)


def test_robot_radius_zero_is_a_point_robot():
    s = mrrt.Scenario.from_dict(_set(small_scenario_dict(), "robot.radius", 0.0))
    assert s.world_info()["robot_radius"] == 0.0
    assert mrrt.plan(s, planner="mrrt", seed=0, **FAST).ok


@pytest.mark.cli
@pytest.mark.parametrize("case", SCENARIO_CASES, ids=[c[0] for c in SCENARIO_CASES])
def test_bad_scenario_file_cli_exits_2_with_one_line(tmp_path, capsys, case):
    path = tmp_path / "bad.json"
    # Python's json writes NaN and Infinity, as many tools do; the core refuses them by field.
    path.write_text(json.dumps(_bad(case)))
    assert main(["plan", str(path), "--set", "max_iterations=100"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1, err
    assert case[3] in err
    assert str(path) in err
    assert "Traceback" not in err


# (case id, file name, file content, text the error must contain)
FILE_CASES = [
    (
        "malformed-json",
        "s.json",
        '{"format": "mrrt-scenario/1", "bounds": [0, 0, 1, 1],',
        "not valid JSON",
    ),
    ("json-trailing-comma", "s.json", '{"format": "mrrt-scenario/1",}', "line 1"),
    ("empty-json", "s.json", "", "not valid JSON"),
    ("malformed-yaml", "s.yaml", "format: mrrt-scenario/1\nbounds: [0, 0, 1\n", "not valid YAML"),
    ("yaml-tab-indent", "s.yml", "robot:\n\tradius: 1\n", "not valid YAML"),
    ("empty-yaml", "s.yaml", "", "scenario"),
    ("yaml-list", "s.yaml", "- 1\n- 2\n", "scenario"),
    ("yaml-nan", "s.yaml", None, "bounds[0]"),
    ("json-array", "s.json", "[1, 2, 3]", "scenario"),
    ("json-nan-literal", "s.json", None, "obstacles[0].radius"),
    ("not-utf8", "s.json", b"\xff\xfe{}", "UTF-8"),
]


def _file_content(case_id: str, content: Any) -> Any:
    if case_id == "yaml-nan":
        import yaml

        d = small_scenario_dict()
        d["bounds"][0] = ".nan-placeholder"
        return yaml.safe_dump(d).replace(".nan-placeholder", ".nan")
    if case_id == "json-nan-literal":
        return json.dumps(small_scenario_dict()).replace('"radius": 2.0', '"radius": NaN')
    return content


@pytest.mark.parametrize("case", FILE_CASES, ids=[c[0] for c in FILE_CASES])
def test_bad_scenario_files(tmp_path, capsys, case):
    case_id, name, content, needle = case
    path = tmp_path / name
    content = _file_content(case_id, content)
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    with pytest.raises(mrrt.ScenarioError, match=_literal(needle)) as e:
        mrrt.Scenario.load(path)
    assert str(path) in str(e.value)
    assert main(["plan", str(path)]) == 2
    _, err = capsys.readouterr()
    assert err.count("\n") == 1 and needle in err, err


def test_missing_and_unreadable_files(tmp_path, capsys):
    with pytest.raises(mrrt.ScenarioError, match="no such file"):
        mrrt.Scenario.load(tmp_path / "absent.json")
    with pytest.raises(mrrt.ScenarioError, match="directory"):
        mrrt.Scenario.load(tmp_path)
    assert main(["plan", str(tmp_path / "absent.yaml")]) == 2
    assert main(["show", str(tmp_path / "absent.yaml"), "-o", str(tmp_path / "f.png")]) == 2
    _, err = capsys.readouterr()
    assert err.count("\n") == 2
    assert "absent.yaml: no such file" in err
    assert not (tmp_path / "f.png").exists()


# (case id, planner, params, text the error must contain)
PARAM_CASES = [
    ("unknown-planner", "rrt*", {}, "planner"),
    ("unknown-parameter", "mrrt", {"stepsize": 2.0}, "stepsize"),
    ("rrt-has-no-corridor", "rrt", {"d_free_init": 5.0}, "d_free_init"),
    ("negative-step", "mrrt", {"step": -1.0}, "step"),
    ("zero-step", "rrt", {"step": 0.0}, "step"),
    ("goal-bias-above-one", "mrrt", {"goal_bias": 1.5}, "goal_bias"),
    ("zero-iterations", "mrrt", {"max_iterations": 0}, "max_iterations"),
    ("fractional-iterations", "mrrt", {"max_iterations": 1.5}, "max_iterations"),
    ("zero-time-limit", "rrt", {"time_limit": 0.0}, "time_limit"),
    ("nan-step", "mrrt", {"step": NAN}, "step"),
    ("inf-time-limit", "mrrt", {"time_limit": INF}, "time_limit"),
    ("string-step", "mrrt", {"step": "long"}, "step"),
    ("bad-smoothing", "mrrt", {"smoothing": "spline"}, "smoothing"),
    ("bad-preset", "mrrt", {"preset": "fastest"}, "preset"),
    ("bad-bool", "mrrt", {"prune": "maybe"}, "prune"),
    ("negative-turn-radius", "mrrt", {"min_turn_radius": -1.0}, "min_turn_radius"),
    ("list-value", "mrrt", {"step": [1, 2]}, "step"),
]


@pytest.mark.parametrize("case", PARAM_CASES, ids=[c[0] for c in PARAM_CASES])
def test_bad_parameters_raise_parameter_error(small, case):
    _, planner, params, needle = case
    with pytest.raises(mrrt.ParameterError, match=_literal(needle)) as e:
        mrrt.plan(small, planner=planner, seed=0, **params)
    assert "\n" not in str(e.value)


@pytest.mark.cli
@pytest.mark.parametrize(
    "case",
    [c for c in PARAM_CASES if c[0] != "list-value"],
    ids=[c[0] for c in PARAM_CASES if c[0] != "list-value"],
)
def test_bad_parameters_cli_exits_2(tmp_path, capsys, small, case):
    _, planner, params, needle = case
    path = tmp_path / "s.json"
    small.save(path)
    argv = ["plan", str(path), "--planner", planner]
    for k, v in params.items():
        argv += ["--set", f"{k}={v}"]
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and needle in err, err


@pytest.mark.parametrize("seed", [-1, 2**64, 1.5, "7", None])
def test_bad_seed(small, seed):
    with pytest.raises(mrrt.ParameterError, match="seed"):
        mrrt.plan(small, planner="mrrt", seed=seed)


@pytest.mark.parametrize(
    ("path", "needle"),
    [
        ([[0.0, 0.0], [NAN, 1.0]], "path[1]"),
        ([[1.0, 1.0], [2.0, INF]], "path[1]"),
        ([[1.0, 2.0, 3.0]], "path"),
        ("abc", "path"),
        ([[1.0], [2.0, 3.0]], "path"),
    ],
)
def test_bad_paths(small, path, needle):
    for fn in (mrrt.prune, mrrt.tighten, mrrt.smooth):
        with pytest.raises(mrrt.ParameterError, match=_literal(needle)):
            fn(small, path)


def test_bad_smooth_parameters(small):
    free = [[2, 5], [4, 11], [18, 11], [18, 6]]  # around the wall (a leg through it is refused)
    with pytest.raises(mrrt.ParameterError, match="smoothing"):
        mrrt.smooth(small, free, smoothing="cubic")
    with pytest.raises(mrrt.ParameterError, match="step"):
        mrrt.smooth(small, free, step=3.0)  # a search parameter, not post-processing


def test_bad_scenario_argument_type():
    with pytest.raises(mrrt.ScenarioError, match="scenario"):
        mrrt.plan(42)  # type: ignore[arg-type]
    with pytest.raises(mrrt.ScenarioError, match="scenario"):
        mrrt.Scenario.from_dict({1: 2})  # type: ignore[dict-item]


def _literal(text: str) -> str:
    import re

    return re.escape(text)


# --- no panic on any input --------------------------------------------------------------------

_numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.sampled_from([0, -0.0, 1e-300, 1e300, -1e-12]),
)
_values = st.recursive(
    st.one_of(_numbers, st.none(), st.booleans(), st.text(max_size=5)),
    lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=5), inner, max_size=3)
    ),
    max_leaves=8,
)
_fields = st.sampled_from(
    [
        "bounds", "bounds[0]", "bounds[3]", "start", "start[0]", "goal", "goal[1]", "robot",
        "robot.radius", "robot.speed", "robot.max_angular_speed", "robot.min_turn_radius",
        "obstacles", "obstacles[0]", "obstacles[0].center", "obstacles[0].radius",
        "obstacles[1].type", "static_nodes", "static_nodes.radius", "static_nodes.positions",
        "static_nodes.positions[0]", "mobile_nodes.radius", "mobile_nodes", "format", "name",
    ]
)  # fmt: skip


@given(st.lists(st.tuples(_fields, _values), min_size=1, max_size=3))
def test_no_panic_on_any_scenario(edits):
    d = small_scenario_dict()
    for field, value in edits:
        try:
            d = _set(d, field, value)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier edit removed the parent
    try:
        mrrt.Scenario.from_dict(d)
    except mrrt.ScenarioError as e:
        assert "\n" not in str(e)  # one line, never RuntimeError (a caught panic)


_param_names = st.sampled_from([s["name"] for s in _core.param_specs("mrrt")] + ["nope", ""])


@given(st.dictionaries(_param_names, _values, max_size=4), st.sampled_from(["mrrt", "rrt", "x"]))
def test_no_panic_on_any_parameters(params, planner):
    params = {k: v for k, v in params.items() if k not in ("max_iterations", "time_limit")}
    # keep every run short whatever else was drawn
    params.update(max_iterations=300, time_limit=2.0)
    try:
        _core.World(small_scenario_dict()).plan(planner, 0, params)
    except mrrt.ParameterError as e:
        assert "\n" not in str(e)


_coords = st.one_of(st.floats(-5, 25), st.floats(allow_nan=True, allow_infinity=True))


@given(
    st.lists(st.tuples(_coords, _coords), max_size=6),
    st.sampled_from(["prune", "tighten", "smooth"]),
    st.sampled_from(["none", "paper", "optimal"]),
)
def test_no_panic_on_any_path(points, op, smoothing):
    # Points anywhere: outside the bounds, inside obstacles, repeated, too few, non-finite.
    path = [list(p) for p in points]
    world = _core.World(small_scenario_dict())
    try:
        if op == "smooth":
            world.smooth(path, {"smoothing": smoothing})
        else:
            getattr(world, op)(path)
    except mrrt.ParameterError as e:
        assert "\n" not in str(e)
