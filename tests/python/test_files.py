"""Scenario and result files: round trips through JSON and YAML."""

from __future__ import annotations

import json

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

import mrrt
from conftest import FAST, small_scenario_dict
from mrrt import _core


@pytest.mark.parametrize("suffix", [".json", ".yaml", ".yml"])
def test_scenario_round_trip(tmp_path, small, suffix):
    path = tmp_path / "sub" / f"scenario{suffix}"
    small.save(path)
    assert path.is_file()
    assert mrrt.Scenario.load(path) == small
    assert mrrt.Scenario.load(str(path)) == small


def test_scenario_json_file_is_readable_json(tmp_path, paper):
    path = tmp_path / "paper.json"
    paper.save(path)
    text = path.read_text()
    assert json.loads(text) == paper.to_dict()
    # each point stays on one line: no line holds a lone number
    lines = [line.strip().rstrip(",") for line in text.splitlines()]
    assert not [line for line in lines if line.replace(".", "").replace("-", "").isdigit()]
    assert '"positions": [' in text


def test_yaml_scenario_written_by_hand(tmp_path, small):
    path = tmp_path / "hand.yaml"
    path.write_text(yaml.safe_dump(small_scenario_dict()))
    assert mrrt.Scenario.load(path) == small


def test_json_scenario_written_by_hand(tmp_path, small):
    path = tmp_path / "hand.json"
    path.write_text(json.dumps(small_scenario_dict()))
    assert mrrt.Scenario.load(path) == small


def test_scenario_robot_optional(tmp_path):
    d = small_scenario_dict()
    del d["robot"]
    path = tmp_path / "norobot.json"
    path.write_text(json.dumps(d))
    s = mrrt.Scenario.load(path)
    assert s.world_info()["robot_radius"] == 0.2  # a mobile node by default
    assert s.world_info()["min_turn_radius"] == pytest.approx(0.3)  # R_move + R_static


_JSON_VALUES = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(min_value=-(2**63), max_value=2**63 - 1)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.floats(allow_nan=False, allow_infinity=False, width=32)
    | st.text(),
    lambda inner: st.lists(inner, max_size=6) | st.dictionaries(st.text(), inner, max_size=6),
    max_leaves=30,
)


@given(_JSON_VALUES)
def test_the_core_spells_a_file_as_python_does(value):
    """A result held by the core is saved as the core's text; it must be the very text that
    Python's json.dumps writes for the same values (numbers as repr spells them, everything
    outside printable ASCII escaped), so that a file read and saved again is the same bytes."""
    expected = json.dumps(value, separators=(",", ":"), allow_nan=False, sort_keys=True)
    assert _core._file_text(value) == expected


@pytest.mark.parametrize("x", [1e-5, 1e-4, 7.0526e-5, 1e15, 1e16, 1e22, -0.0, 5e-324, 0.1, 2.0**60])
def test_the_core_spells_the_numbers_at_the_edges_of_repr(x):
    assert _core._file_text([x, -x]) == json.dumps([x, -x], separators=(",", ":"))


def test_saving_a_plan_keeps_its_tree_in_the_core(tmp_path, small):
    """Saving (and the command's summary) writes the core's text and reads the tree path by
    its own getter: the whole record, tree included, never becomes Python values."""
    r = mrrt.plan(small, planner="mrrt", seed=2, **FAST)
    r.save(tmp_path / "result.json")
    assert len(r.raw_path) >= 2 and r.to_json()
    assert "_record" not in r.__dict__
    assert json.loads((tmp_path / "result.json").read_text()) == r.to_dict()
    assert "_record" in r.__dict__


def test_result_round_trip(tmp_path, small):
    r = mrrt.plan(small, planner="mrrt", seed=2, **FAST)
    path = tmp_path / "out" / "result.json"
    r.save(path)
    back = mrrt.Result.load(path)
    assert back == r
    assert back.to_json() == r.to_json()
    assert back.length == r.length
    assert back.raw_path.tolist() == r.raw_path.tolist()
    assert [p.to_dict() for p in back.pieces] == r.to_dict()["pieces"]


def test_result_of_failed_plan_round_trips(tmp_path):
    from conftest import enclosed_goal_dict

    r = mrrt.plan(enclosed_goal_dict(), planner="rrt", seed=0, max_iterations=500)
    path = tmp_path / "failed.json"
    r.save(path)
    text = path.read_text()
    assert '"length":null' in text  # an unbounded length is null, as in the core's file
    back = mrrt.Result.load(path)
    assert back == r
    assert not back.ok
    assert back.length == float("inf")


@pytest.mark.parametrize(
    ("content", "match"),
    [
        ("{", "not valid JSON"),
        ("[1, 2]", "JSON object"),
        ('{"format": "mrrt-result/0"}', "format"),
        ('{"format": "mrrt-result/1", "planner": "mrrt"}', "missing"),
    ],
)
def test_bad_result_files(tmp_path, content, match):
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(mrrt.ScenarioError, match=match) as e:
        mrrt.Result.load(path)
    assert str(path) in str(e.value)


def test_result_load_missing_file(tmp_path):
    with pytest.raises(mrrt.ScenarioError, match="no such file"):
        mrrt.Result.load(tmp_path / "nothing.json")
