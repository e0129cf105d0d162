"""The Python API: scenarios, plan, results, post-processing."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import mrrt
from conftest import (
    FAST,
    clearance,
    dense_points,
    small_scenario_dict,
    without_timing,
)


def test_exports_and_version():
    assert isinstance(mrrt.__version__, str)
    assert mrrt.__version__.count(".") == 2
    assert issubclass(mrrt.ScenarioError, ValueError)
    assert issubclass(mrrt.ParameterError, ValueError)
    assert not issubclass(mrrt.ScenarioError, mrrt.ParameterError)
    for name in mrrt.__all__:
        assert hasattr(mrrt, name), name


def test_planner_names():
    assert set(mrrt.planner_names()) >= {"rrt", "mrrt"}


@pytest.mark.parametrize("planner", ["rrt", "mrrt"])
def test_param_specs_are_declared_with_defaults_and_ranges(planner):
    specs = mrrt.param_specs(planner)
    names = [s["name"] for s in specs]
    assert len(names) == len(set(names))
    assert {"step", "max_iterations", "time_limit"} <= set(names)
    for s in specs:
        assert set(s) == {"name", "kind", "default", "min", "max", "unit", "doc"}
        assert s["doc"]
        if (
            s["min"] is not None
            and isinstance(s["default"], (int, float))
            and not isinstance(s["default"], bool)
        ):
            assert s["min"] <= s["default"] <= (s["max"] if s["max"] is not None else math.inf)


def test_resolved_params_are_the_declared_defaults(small):
    # The result lists every parameter; without overrides each is its declared default.
    result = mrrt.plan(small, planner="mrrt", seed=0)
    defaults = {s["name"]: s["default"] for s in mrrt.param_specs("mrrt")}
    defaults.pop("preset")
    assert result.params == defaults


def test_param_override_is_used(small):
    result = mrrt.plan(small, planner="mrrt", seed=0, step=1.5, goal_bias=0.2, **FAST)
    assert result.params["step"] == 1.5
    assert result.params["goal_bias"] == 0.2
    assert result.params["max_iterations"] == FAST["max_iterations"]
    # numpy scalars are plain numbers to the core
    again = mrrt.plan(small, planner="mrrt", seed=0, step=np.float64(1.5), goal_bias=0.2, **FAST)
    assert without_timing(again.to_dict()) == without_timing(result.to_dict())


def test_scenario_keyword_constructor_mirrors_the_file(small):
    d = small_scenario_dict()
    s = mrrt.Scenario(
        name=d["name"],
        bounds=np.array(d["bounds"]),
        robot=d["robot"],
        obstacles=d["obstacles"],
        static_nodes={"radius": 0.1, "positions": np.array(d["static_nodes"]["positions"])},
        mobile_nodes=d["mobile_nodes"],
        start=(2, 5),
        goal=np.array([18.0, 6.0]),
    )
    assert s == small
    assert s.to_dict() == small.to_dict()
    assert s.bounds == (0.0, 0.0, 20.0, 12.0)
    np.testing.assert_array_equal(s.start, [2.0, 5.0])
    assert len(s.obstacles) == 3
    assert "small" in repr(s)


def test_scenario_normalised_fills_defaults():
    s = mrrt.Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[9, 9])
    d = s.to_dict()
    assert d["format"] == mrrt.SCENARIO_FORMAT
    assert d["obstacles"] == []
    assert all(isinstance(v, float) for v in d["bounds"])
    # to_dict is a copy
    d["bounds"][0] = 5.0
    assert s.bounds[0] == 0.0


def test_world_info(small):
    info = small.world_info()
    assert set(info) >= {"rho", "robot_radius", "min_turn_radius", "free_bounds", "disks"}
    assert info["robot_radius"] == 0.2
    assert info["min_turn_radius"] == pytest.approx(0.5)  # v / U_max = 1 / 2 (Eq. 10)
    assert info["free_bounds"] == pytest.approx([0.2, 0.2, 19.8, 11.8])
    kinds = [d["kind"] for d in info["disks"]]
    assert kinds.count("obstacles") == 3
    assert kinds.count("static_nodes") == 3
    assert kinds.count("mobile_nodes") == 1
    # Eq. 1: obstacle and static-node area (mobile nodes count as obstacles) over the workspace
    area = math.pi * (2.0**2 + 1.5**2 + 1.0**2) + 3 * math.pi * 0.1**2 + math.pi * 0.2**2
    assert info["rho"] == pytest.approx(area / (20 * 12))


def test_paper_default_is_the_papers_world_and_seeded():
    a = mrrt.Scenario.paper_default(seed=0)
    assert a == mrrt.Scenario.paper_default(seed=0)
    assert a != mrrt.Scenario.paper_default(seed=1)
    assert a.bounds == (0.0, 0.0, 100.0, 100.0)
    assert len(a.static_nodes["positions"]) == 120
    assert a.static_nodes["radius"] == 0.1
    assert a.mobile_nodes["radius"] == 0.2
    # the paper's five mobile nodes: the robot and four others
    assert len(a.mobile_nodes["positions"]) == 4
    assert a.robot["radius"] == 0.2
    assert 0 < a.world_info()["rho"] < 0.1  # low density
    hundred = mrrt.Scenario.paper_default(seed=0, map="hundred")
    assert len(hundred.obstacles) == 100
    with pytest.raises(mrrt.ParameterError, match="map"):
        mrrt.Scenario.paper_default(map="nope")


@pytest.mark.parametrize("planner", ["rrt", "mrrt"])
def test_plan_result_arrays(small, planner):
    r = mrrt.plan(small, planner=planner, seed=3, **FAST)
    assert isinstance(r, mrrt.Result)
    assert r.ok
    assert r.status == "exact"
    assert r.planner == planner
    assert r.seed == 3
    for a in (r.raw_path, r.pruned_path, r.tree_points):
        assert a.dtype == np.float64
        assert a.ndim == 2
        assert a.shape[1] == 2
    assert r.tree_parents.dtype == np.int64
    assert r.tree_parents[0] == -1
    assert len(r.tree_parents) == len(r.tree_points)
    roots = np.flatnonzero(r.tree_parents == -1)
    # one tree, or a start tree followed by a goal tree (bidirectional search in the corridor)
    assert roots[0] == 0 and len(roots) in (1, 2)
    if len(roots) == 1:
        assert r.stats["tree_nodes"] == len(r.tree_points)
    else:
        np.testing.assert_allclose(r.tree_points[roots[1]], small.goal)
        # stats count the start tree only (see the report to the core)
        assert r.stats["tree_nodes"] <= len(r.tree_points)
    for i in range(1, len(r.tree_parents)):
        if r.tree_parents[i] >= 0:
            assert r.tree_parents[i] < i
            assert (roots <= i).sum() == (roots <= r.tree_parents[i]).sum()  # same tree
    np.testing.assert_allclose(r.raw_path[0], small.start)
    np.testing.assert_allclose(r.raw_path[-1], small.goal)
    np.testing.assert_allclose(r.pieces[0].points[0], small.start)
    np.testing.assert_allclose(r.pieces[-1].points[-1], small.goal)
    assert all(p.kind in ("line", "quad_bezier") for p in r.pieces)
    assert math.isfinite(r.length)
    assert r.length >= np.linalg.norm(small.goal - small.start) - 1e-9
    assert set(r.timing) == {"search", "prune", "smooth", "total"}
    assert r.timing["total"] >= r.timing["search"] >= 0
    assert {"iterations", "tree_nodes", "rounds", "round_widths", "collision_checks"} <= set(
        r.stats
    )
    assert isinstance(r.curvature_ok, bool)
    assert (len(r.areas) > 0) == (planner == "mrrt")
    assert r.rho == pytest.approx(small.world_info()["rho"])
    assert planner in repr(r)


def test_paper_default_plans(paper, paper_result):
    r = paper_result
    assert r.ok
    assert r.curvature_ok
    assert r.max_curvature <= 1.0 / r.min_turn_radius + 1e-9
    assert clearance(dense_points(r.to_dict()["pieces"]), paper.to_dict()) >= -1e-6
    # M-RRT's smoothed path is short: within 10% of the straight line on the sparse map
    assert r.length < 1.1 * float(np.linalg.norm(paper.goal - paper.start))


def test_same_seed_same_result_different_seed_different_tree(small):
    a = mrrt.plan(small, planner="mrrt", seed=11, **FAST)
    b = mrrt.plan(small, planner="mrrt", seed=11, **FAST)
    c = mrrt.plan(small, planner="mrrt", seed=12, **FAST)
    assert without_timing(a.to_dict()) == without_timing(b.to_dict())
    assert not np.array_equal(a.tree_points, c.tree_points)


def test_no_path_is_a_status_not_an_error():
    from conftest import enclosed_goal_dict

    r = mrrt.plan(
        enclosed_goal_dict(), planner="mrrt", seed=0, max_iterations=3000, time_limit=10.0
    )
    assert not r.ok
    assert r.status == "timeout"
    assert r.length == math.inf
    assert r.pieces == []
    assert r.points().shape == (0, 2)
    assert r.sample(10).shape == (0, 2)
    assert r.stats["iterations"] <= 3000
    json.loads(r.to_json())  # still a valid result file


def test_points_and_sample_follow_the_pieces(paper_result):
    r = paper_result
    pts = r.points(step=0.1)
    assert pts.ndim == 2
    assert pts.shape[1] == 2
    np.testing.assert_allclose(pts[0], r.start)
    np.testing.assert_allclose(pts[-1], r.goal)
    assert np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) <= 0.1 + 1e-9
    chord = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    assert chord == pytest.approx(r.length, rel=1e-4)
    s = r.sample(101)
    assert s.shape == (101, 2)
    np.testing.assert_allclose(s[0], r.start, atol=1e-9)
    np.testing.assert_allclose(s[-1], r.goal, atol=1e-9)
    gaps = np.linalg.norm(np.diff(s, axis=0), axis=1)
    np.testing.assert_allclose(gaps, r.length / 100, rtol=1e-2)
    with pytest.raises(mrrt.ParameterError):
        r.sample(1)
    with pytest.raises(mrrt.ParameterError):
        r.points(step=0.0)


def test_to_json_is_the_record(paper_result):
    d = json.loads(paper_result.to_json())
    assert d["format"] == mrrt.RESULT_FORMAT
    assert d == paper_result.to_dict()
    assert list(d)[:4] == ["format", "planner", "seed", "status"]


def test_prune_tighten_smooth(small):
    r = mrrt.plan(small, planner="rrt", seed=5, **FAST)
    raw = r.raw_path
    pruned = mrrt.prune(small, raw)
    assert pruned.shape[1] == 2
    assert 2 <= len(pruned) <= len(raw)
    np.testing.assert_allclose(pruned[0], raw[0])
    np.testing.assert_allclose(pruned[-1], raw[-1])
    tight = mrrt.tighten(small, pruned)
    assert _length(tight) <= _length(pruned) + 1e-9
    sm = mrrt.smooth(small, tight, smoothing="optimal")
    assert isinstance(sm, mrrt.Smoothed)
    assert sm.curvature_ok
    assert sm.length <= _length(sm.polyline) + 1e-9
    assert clearance(dense_points(sm.to_dict()["pieces"]), small.to_dict()) >= -1e-6
    np.testing.assert_allclose(sm.sample(20)[[0, -1]], [raw[0], raw[-1]], atol=1e-9)
    # a plain list of tuples works as well as an array
    assert mrrt.prune(small, [tuple(p) for p in raw]).tolist() == pruned.tolist()


def test_smooth_none_keeps_the_polyline(small):
    path = [[2.0, 5.0], [4.0, 11.0], [18.0, 11.0], [18.0, 6.0]]
    sm = mrrt.smooth(small, path, smoothing="none")
    assert [p.kind for p in sm.pieces] == ["line", "line", "line"]
    assert sm.max_curvature == math.inf
    assert not sm.curvature_ok


def _length(p: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def test_type_stubs_match_the_extension_module():
    import ast
    from pathlib import Path

    from mrrt import _core

    package = Path(mrrt.__file__).parent
    assert (package / "py.typed").is_file()
    tree = ast.parse((package / "_core.pyi").read_text())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    stubbed |= {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign)}
    public = {n for n in dir(_core) if not n.startswith("__") or n == "__version__"}
    assert stubbed == public
    # Every method and getter of the core's classes, too.
    for cls in tree.body:
        if isinstance(cls, ast.ClassDef) and not issubclass(getattr(_core, cls.name), Exception):
            members = {n.name for n in cls.body if isinstance(n, ast.FunctionDef)} - {"__init__"}
            real = {n for n in vars(getattr(_core, cls.name)) if not n.startswith("_")}
            assert members == real, cls.name


def test_a_scenario_keeps_its_built_world_and_results_match_a_fresh_build(small):
    # The first plan builds the core's world and keeps it; later plans reuse it. A dict (built
    # afresh on every call) must give the same record, timings aside.
    a = mrrt.plan(small, planner="mrrt", seed=3)
    assert small._world is not None
    b = mrrt.plan(small, planner="mrrt", seed=3)
    c = mrrt.plan(small.to_dict(), planner="mrrt", seed=3)

    def untimed(r):
        d = r.to_dict()
        d.pop("timing")
        return d

    assert untimed(a) == untimed(b) == untimed(c)
    # The summary read at once agrees with the whole record fetched later.
    d = a.to_dict()
    assert a.length == (d["length"] if d["length"] is not None else math.inf)
    assert a.status == d["status"] and a.curvature_ok == d["curvature_ok"]
    np.testing.assert_array_equal(a.tree_points, np.asarray(d["tree"]["points"]).reshape(-1, 2))
    np.testing.assert_array_equal(a.raw_path, np.asarray(d["raw_path"]).reshape(-1, 2))


def test_scenario_takes_moving_obstacles_and_keeps_them():
    moving = [
        {"center": [5.0, 5.0], "radius": 0.5, "velocity": [1.0, 0.0]},
        {"radius": 0.4, "waypoints": [[2.0, 2.0], [8.0, 2.0]], "speed": 0.5},
    ]
    s = mrrt.Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[9, 9], moving_obstacles=moving)
    assert [m["radius"] for m in s.moving_obstacles] == [0.5, 0.4]
    assert mrrt.Scenario.from_dict(s.to_dict()) == s
    assert mrrt.Scenario(bounds=[0, 0, 10, 10], start=[1, 1], goal=[9, 9]).moving_obstacles == []
    with pytest.raises(mrrt.ScenarioError, match=r"moving_obstacles\[0\]"):
        mrrt.Scenario(
            bounds=[0, 0, 10, 10],
            start=[1, 1],
            goal=[9, 9],
            moving_obstacles=[{"center": [5.0, 5.0], "radius": -1.0, "velocity": [0, 0]}],
        )


def test_preparing_a_world_changes_no_result(small):
    # prepare() only builds ahead what the first plan would build (the margin world).
    fresh = mrrt.Scenario.from_dict(small.to_dict())
    fresh._compiled().prepare("mrrt", {"clearance": 0.3})
    a = mrrt.plan(fresh, planner="mrrt", seed=4, clearance=0.3).to_dict()
    b = mrrt.plan(small.to_dict(), planner="mrrt", seed=4, clearance=0.3).to_dict()
    a.pop("timing")
    b.pop("timing")
    assert a == b
    with pytest.raises(mrrt.ParameterError, match="no_such"):
        fresh._compiled().prepare("mrrt", {"no_such": 1})
