"""Scenario and result files: round trips through JSON and YAML."""

from __future__ import annotations

import json

import pytest
import yaml

import mrrt
from conftest import FAST, small_scenario_dict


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
