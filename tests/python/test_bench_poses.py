"""mrrt bench --poses: headings drawn reproducibly in [-π, π), every path of ours passing the
independent check, the outputs and their tables written."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

import mrrt
from mrrt.bench import poses


def test_headings_are_seeded_per_world_and_in_range():
    a = poses.headings("series1", 0)
    assert a == poses.headings("series1", 0)
    assert a != poses.headings("series1", 1) and a != poses.headings("walls", 0)
    drawn = [y for s in range(200) for y in poses.headings("trap", s)]
    assert all(-math.pi <= y < math.pi for y in drawn)
    # Both halves of the circle are drawn: not a heading range folded by mistake.
    assert min(drawn) < -2.5 and max(drawn) > 2.5


def test_the_judge_fails_a_path_that_misses_the_asked_heading():
    s = mrrt.Scenario.paper_default(0, map="series1")
    asked = poses.with_headings(s, 0.3, -1.0)
    r = mrrt.plan(asked, planner="mrrt", seed=0, time_limit=2.0)
    assert r.ok
    r_min = asked.world_info()["min_turn_radius"]
    good = poses.judge(r.to_dict(), asked.to_dict(), None, r_min)
    assert good["passed"], good["failures"]
    assert good["start_heading_error"] <= poses.HEADING_TOL
    # The same path judged against another start heading: the check must notice.
    other = poses.with_headings(s, 0.3 + 1e-6, -1.0).to_dict()
    bad = poses.judge(r.to_dict(), other, None, r_min)
    assert not bad["passed"] and any("start heading" in f for f in bad["failures"])
    # And against a turning radius the path's arcs are below.
    tight = poses.judge(r.to_dict(), asked.to_dict(), None, 2.0 * r_min)
    assert not tight["passed"] and any("curvature" in f for f in tight["failures"])


@pytest.mark.cli
def test_a_tiny_run_writes_its_tables_and_every_path_passes(tmp_path):
    out = tmp_path / "poses"
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "bench", "--poses", "--maps", "series1,trap",
         "--real-maps", "maze-32-32-2.map", "--seeds", "2", "--time-limit", "0.3",
         "--out", str(out), "-q"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    for name in ("poses.json", "summary.md", "times.png"):
        assert (out / name).stat().st_size > 0, name
    doc = json.loads((out / "poses.json").read_text())
    assert doc["format"] == "mrrt-bench-poses/1" and doc["seeds"] == [0, 1]
    ours = [r for r in doc["runs"] if r["ours"]]
    assert {(r["world"], r["seed"]) for r in ours if r["planner"] == "mrrt"} == {
        (w, s) for w in ("series1", "trap", "maze-32-32-2.map") for s in (0, 1)
    }
    for r in ours:
        yaws = (r["start"][2], r["goal"][2])
        assert yaws == poses.headings(r["world"], r["seed"])
        if r["success"]:
            assert r["passed"], (r["world"], r["seed"], r["failures"])
            assert max(r["start_heading_error"], r["goal_heading_error"]) <= 1e-9
            assert r["curvature_r_min"] <= 1.0 + 1e-9 * r["turning_radius"] + 1e-12
            assert r["min_clearance"] >= r["hard_clearance"] - 1e-9
    assert sum(r["success"] for r in ours if r["planner"] == "mrrt") >= 4
    # OMPL's Dubins anchors run on the real map too, their poses checked against its cells.
    backends, _ = poses.ompl_available(["native", "python"])
    on_map = [r for r in doc["runs"] if not r["ours"] and r["world"] == "maze-32-32-2.map"]
    assert len(on_map) == 2 * len(backends)
    assert all(r["passed"] for r in on_map if r["success"]), [r["failures"] for r in on_map]
    assert len(doc["clearance"]) == 2  # series1, two seeds
    text = (out / "summary.md").read_text()
    for heading in ("## Per family and planner", "## Paired against OMPL",
                    "## Preferred clearance"):  # fmt: skip
        assert heading in text
    assert "| paper | mrrt | 2 |" in text and "| movingai | mrrt | 2 |" in text
    assert "| series1 | " in text and "FAILED" not in text


def test_docstring_examples():
    import doctest

    failures, tried = doctest.testmod(poses)
    assert tried > 0 and failures == 0


@pytest.mark.cli
def test_a_real_map_that_is_not_there_is_named(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "bench", "--poses", "--real-maps", "nowhere.map",
         "--out", str(tmp_path / "o")],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert p.returncode == 2 and "--real-maps: nowhere.map: no such map" in p.stderr
