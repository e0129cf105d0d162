"""The OMPL anchors of the benchmark (mrrt.bench.ompl_native, mrrt.bench.ompl_py).

OMPL is optional for users: the tests that plan skip when it is missing. The test command
installs both (scripts/install-system-deps.sh brings Debian's libompl-dev, requirements-dev.txt
pip's ompl), so there they run. What runs everywhere: the runners import without OMPL and say
what is missing, argument errors name the argument, and the Python grid checker agrees with a
brute-force numpy oracle. With OMPL, every path reported as found is checked against the
inflated disks by dense sampling (conftest's oracle, which reads the scenario dict and never
the core), and seeds are checked to reproduce runs.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import mrrt
from conftest import clearance, enclosed_goal_dict, inflated_disks, small_scenario_dict
from mrrt.bench import _ompl_common, ompl_native, ompl_py

REPO = Path(__file__).resolve().parents[2]


# --- fixtures --------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def native() -> Any:
    """The native runner, its program built from the installed package's source (skip when
    OMPL is missing)."""
    before = os.environ.pop("MRRT_OMPL_BENCH_SRC", None)
    try:
        ok, why = ompl_native.available()
        if not ok:
            pytest.skip(f"native OMPL not available: {why}")
        yield ompl_native
    finally:
        if before is not None:
            os.environ["MRRT_OMPL_BENCH_SRC"] = before


def test_the_installed_package_ships_the_native_source(monkeypatch):
    monkeypatch.delenv("MRRT_OMPL_BENCH_SRC", raising=False)
    src = ompl_native.source_path()
    assert src is not None
    assert src.is_relative_to(Path(mrrt.__file__).resolve().parent)
    shipped = {p.name for p in src.parent.iterdir()}
    assert set(ompl_native.HEADERS) <= shipped
    # Every local include of every shipped source names a shipped file, and every header is
    # used by one of them.
    included = set()
    for f in src.parent.iterdir():
        if f.suffix in (".cpp", ".h"):
            included |= set(re.findall(r'#include "([^"]+)"', f.read_text(encoding="utf-8")))
    assert included <= shipped
    assert set(ompl_native.HEADERS) <= included
    monkeypatch.setenv("MRRT_OMPL_BENCH_SRC", str(REPO / "no-such-folder"))
    assert ompl_native.source_path() is None
    ok, why = ompl_native.available()
    assert not ok and "MRRT_OMPL_BENCH_SRC" in why and "\n" not in why


@pytest.fixture(scope="session")
def python_ompl() -> Any:
    """The Python runner (skip when pip's ompl is missing or does not import)."""
    ok, why = ompl_py.available()
    if not ok:
        pytest.skip(f"Python OMPL not available: {why}")
    return ompl_py


@pytest.fixture(scope="session", params=["native", "python"])
def runner(request: pytest.FixtureRequest) -> Any:
    return request.getfixturevalue("native" if request.param == "native" else "python_ompl")


def easy_problems() -> list[dict[str, Any]]:
    """The small three-disk wall and two paper maps (20 and 100 obstacles)."""
    return [
        small_scenario_dict(),
        mrrt.Scenario.paper_default(seed=3, map="series1").to_dict(),
        mrrt.Scenario.paper_default(seed=4, map="series5").to_dict(),
    ]


def dense(path: list[list[float]], step: float = 0.01) -> np.ndarray:
    """Points along a polyline, at most ``step`` apart, vertices included."""
    p = np.asarray(path, dtype=float)
    out = [p[:1]]
    for a, b in zip(p[:-1], p[1:]):
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / step))
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def path_clearance(path: list[list[float]], d: dict[str, Any], step: float = 0.01) -> float:
    """Smallest signed distance from points along ``path`` (at most ``step`` apart) to the
    inflated disks and the shrunk bounds of scenario ``d``, negative on a collision; resolved
    up to 1 m (conftest's oracle, applied chunk by chunk to the disks near each chunk so that
    long paths in dense maps stay fast)."""
    points = dense(path, step)
    centres, radii = inflated_disks(d)
    worst = clearance(points, {**d, "obstacles": [], "static_nodes": None, "mobile_nodes": None})
    for chunk in np.array_split(points, max(1, len(points) // 256)):
        lo, hi = chunk.min(axis=0), chunk.max(axis=0)
        near = np.all(
            (centres > lo - radii[:, None] - 1.0) & (centres < hi + radii[:, None] + 1.0), axis=1
        )
        if near.any():
            gaps = np.linalg.norm(chunk[:, None, :] - centres[None, near], axis=2) - radii[near]
            worst = min(worst, float(gaps.min()))
    return worst


def without_times(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if not k.startswith(("time_", "cpu_"))} for r in records]


# --- without OMPL ----------------------------------------------------------------------------


def test_python_runner_without_ompl_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    # A None entry in sys.modules makes `import ompl` raise ImportError, as when it is missing.
    for name in ("ompl", "ompl.base", "ompl.geometric", "ompl.util"):
        monkeypatch.setitem(sys.modules, name, None)
    ok, why = ompl_py.available()
    assert not ok and "pip install ompl==2.0.1" in why
    with pytest.raises(ompl_py.OmplUnavailableError, match="pip install ompl"):
        ompl_py.run_batch([small_scenario_dict()], "RRTConnect", [0], 1.0, True)


def test_native_runner_without_a_compiler_says_what_is_missing(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))  # no g++, no pkg-config
    ok, why = ompl_native.available()
    assert not ok and "is not installed" in why
    with pytest.raises(ompl_native.OmplUnavailableError, match="unavailable"):
        ompl_native.run_batch([small_scenario_dict()], "RRTConnect", [0], 1.0, True)


@pytest.mark.parametrize("module", [ompl_native, ompl_py])
@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"planner": "PRM"}, "planner"),
        ({"seeds": [-1]}, "seeds"),
        ({"seeds": [1.5]}, "seeds"),
        ({"time_limit": 0.0}, "time_limit"),
        ({"step": math.nan}, "step"),
        ({"motion": "coarse"}, "motion"),
        ({"motion": "discrete", "motion_resolution": 0.0}, "motion_resolution"),
        ({"motion": "discrete", "motion_resolution": math.inf}, "motion_resolution"),
        ({"motion_resolution": 0.1}, "motion_resolution"),  # exact checks have none
    ],
)
def test_bad_arguments_name_the_argument(module: Any, kwargs: dict[str, Any], field: str) -> None:
    args = {"planner": "RRTConnect", "seeds": [0], "time_limit": 1.0, "simplify": True}
    args.update(kwargs)
    with pytest.raises(mrrt.ParameterError, match=f"^{field}:"):
        module.run_batch([small_scenario_dict()], **args)


def test_default_step_and_goal_bias_are_those_of_our_rrt() -> None:
    specs = {s["name"]: s["default"] for s in mrrt.param_specs("rrt")}
    assert _ompl_common.rrt_default("step") == specs["step"]
    assert _ompl_common.rrt_default("goal_bias") == specs["goal_bias"]


def test_world_is_the_cores_inflated_world() -> None:
    d = small_scenario_dict()
    w = _ompl_common.world(d)
    rr = d["robot"]["radius"]
    assert w["free_bounds"] == [rr, rr, 20.0 - rr, 12.0 - rr]
    radii = sorted(r for _, _, r in w["disks"])
    expected = sorted(
        [o["radius"] + rr for o in d["obstacles"]]
        + [0.1 + rr] * len(d["static_nodes"]["positions"])
        + [0.2 + rr] * len(d["mobile_nodes"]["positions"])
    )
    assert radii == pytest.approx(expected)


def pinhole_dict() -> dict[str, Any]:
    """One small disk (0.5 m inflated) on the start-goal line, off the states a 5 m discrete
    check of that line would test."""
    return small_scenario_dict(
        bounds=[0.0, 0.0, 20.0, 10.0],
        obstacles=[{"type": "circle", "center": [10.3, 5.0], "radius": 0.3}],
        static_nodes={"radius": 0.1, "positions": []},
        mobile_nodes={"radius": 0.2, "positions": []},
        start=[1.0, 5.0],
        goal=[18.0, 5.0],
    )


def test_discrete_resolution_is_a_tenth_of_the_smallest_disk_radius() -> None:
    w = _ompl_common.world(small_scenario_dict())
    assert _ompl_common.discrete_resolution(w) == pytest.approx(0.03)  # static nodes: 0.1 + 0.2
    w = _ompl_common.world(pinhole_dict())
    assert _ompl_common.discrete_resolution(w) == pytest.approx(0.05)
    w["disks"] = []
    assert _ompl_common.discrete_resolution(w) == pytest.approx(0.01 * math.hypot(19.6, 9.6))
    assert _ompl_common.resolution("exact", None, w) == 0.0
    assert _ompl_common.resolution("discrete", 0.7, w) == 0.7


def test_bench_labels_name_the_motion_checks() -> None:
    from mrrt.bench.runner import spec

    d = spec("ompl_native_RRTConnect_discrete")
    assert (d.backend, d.algorithm, dict(d.params)["motion"]) == (
        "ompl_native",
        "RRTConnect",
        "discrete",
    )
    e = spec("ompl_py_RRT")
    assert (e.backend, e.algorithm, dict(e.params)["motion"]) == ("ompl_py", "RRT", "exact")
    assert e.label == "ompl_py_RRT" and d.label == "ompl_native_RRTConnect_discrete"
    with pytest.raises(mrrt.ParameterError, match=r"^planners:"):
        spec("ompl_native_RRTConnect_coarse")


def test_the_path_oracle_sees_collisions() -> None:
    d = small_scenario_dict()
    assert path_clearance([[2.0, 5.0], [18.0, 6.0]], d) < -1.0  # straight through the wall
    assert path_clearance([[2.0, 5.0], [2.0, 11.9]], d) < 0.0  # out of the shrunk bounds
    assert path_clearance([[2.0, 5.0], [2.0, 11.0], [18.0, 11.0], [18.0, 6.0]], d) > 0.0


def test_python_grid_checker_agrees_with_brute_force() -> None:
    # The exact circle tests of ompl_py.DiskGrid against a plain numpy distance computation,
    # on random disks of mixed sizes (the grid must not drop a disk that spans several cells).
    rng = np.random.default_rng(7)
    bounds = [0.2, 0.2, 39.8, 29.8]
    centres = rng.uniform([-2, -2], [42, 32], size=(60, 2))
    radii = np.concatenate([rng.uniform(0.3, 0.5, 40), rng.uniform(1.0, 6.0, 20)])
    grid = ompl_py.DiskGrid(bounds, np.column_stack([centres, radii]).tolist())

    def oracle_point(p: np.ndarray) -> bool:
        inside = bounds[0] <= p[0] <= bounds[2] and bounds[1] <= p[1] <= bounds[3]
        return inside and bool(np.all(np.linalg.norm(centres - p, axis=1) >= radii))

    def oracle_segment(a: np.ndarray, b: np.ndarray) -> bool:
        d = b - a
        t = np.clip(((centres - a) @ d) / max(float(d @ d), 1e-300), 0.0, 1.0)
        closest = a + t[:, None] * d
        return bool(np.all(np.linalg.norm(closest - centres, axis=1) >= radii))

    points = rng.uniform([0, 0], [40, 30], size=(3000, 2))
    for p in points:
        assert grid.point_free(*p) == oracle_point(p), p
    for _ in range(3000):
        a = rng.uniform([0.2, 0.2], [39.8, 29.8])
        # Both ends inside the bounds, as for every motion OMPL checks (its end states are free).
        b = np.clip(a + rng.normal(0.0, 8.0, 2), [0.2, 0.2], [39.8, 29.8])
        assert grid.segment_free(*a, *b) == oracle_segment(a, b), (a, b)
    # Tangent segments count as free, as in the core: a segment touching a disk from outside.
    g = ompl_py.DiskGrid([0, 0, 10, 10], [[5.0, 5.0, 1.0]])
    assert g.segment_free(0.0, 6.0, 10.0, 6.0)
    assert not g.segment_free(0.0, 5.999, 10.0, 5.999)
    assert g.point_free(5.0, 6.0) and not g.point_free(5.0, 5.9)


# --- with OMPL -------------------------------------------------------------------------------


@pytest.mark.parametrize("planner", list(_ompl_common.PLANNERS))
@pytest.mark.parametrize("simplify", [False, True])
def test_found_paths_are_collision_free(runner: Any, planner: str, simplify: bool) -> None:
    problems = easy_problems()
    records = runner.run_batch(problems, planner, [0, 1, 2], 2.0, simplify, first_solution=True)
    assert len(records) == len(problems) * 3
    assert all(r["planner"] == f"ompl_{runner.BACKEND}_{planner}" for r in records)
    for r in records:
        d = problems[r["problem"]]
        assert r["success"], r["status"]
        path = np.asarray(r["path"])
        assert r["n_vertices"] == len(path) >= 2
        assert path[0] == pytest.approx(d["start"]) and path[-1] == pytest.approx(d["goal"])
        assert path_clearance(r["path"], d) >= -1e-9, (r["problem"], r["seed"])
        assert r["length"] == pytest.approx(
            float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
        )
        assert r["time_total"] == pytest.approx(r["time_solve"] + r["time_simplify"])
        assert (r["time_simplify"] > 0) == simplify


def test_discrete_motion_checks_are_ompls_own(runner: Any) -> None:
    # A 5 m resolution steps over the 1 m disk on the straight line, so simplifyMax's shortcut
    # goes through it; the default resolution (r/10) and exact checks never do.
    d = pinhole_dict()
    seeds = [0, 1, 2]
    coarse = runner.run_batch([d], "RRTConnect", seeds, 2.0, True, motion="discrete",
                              motion_resolution=5.0)  # fmt: skip
    assert all(r["success"] and r["motion_resolution"] == 5.0 for r in coarse)
    assert all(path_clearance(r["path"], d) < -0.4 for r in coarse)
    for motion in ("exact", "discrete"):
        records = runner.run_batch([d], "RRTConnect", seeds, 2.0, True, motion=motion)
        for r in records:
            assert r["success"] and path_clearance(r["path"], d) >= -1e-9
            assert r["motion_resolution"] == (0.0 if motion == "exact" else pytest.approx(0.05))
    problems = easy_problems()
    for r in runner.run_batch(problems, "RRTConnect", seeds, 2.0, True, motion="discrete"):
        # r/10 apart: a motion can cut unseen into a disk of radius r by (r/10)^2 / (8 r).
        assert r["success"] and path_clearance(r["path"], problems[r["problem"]]) >= -4e-4


def test_anytime_rrt_star_refines_within_its_time_limit(runner: Any) -> None:
    problems = [small_scenario_dict()]
    records = runner.run_batch(problems, "RRTstar", [0], 0.2, False)
    (r,) = records
    assert r["success"] and r["time_solve"] > 0.19  # the clock starts just before solve()
    assert path_clearance(r["path"], problems[0]) >= -1e-9


def test_an_unreachable_goal_is_reported_as_no_success(runner: Any) -> None:
    (r,) = runner.run_batch([enclosed_goal_dict()], "RRTConnect", [0], 0.2, True)
    assert not r["success"] and r["path"] == [] and r["length"] == math.inf


def test_native_and_python_agree_on_success(native: Any, python_ompl: Any) -> None:
    problems = easy_problems()
    for planner in ("RRT", "RRTConnect"):
        a = native.run_batch(problems, planner, [0, 1, 2, 3], 2.0, True)
        b = python_ompl.run_batch(problems, planner, [0, 1, 2, 3], 2.0, True)
        assert [r["success"] for r in a] == [r["success"] for r in b]
        assert all(r["success"] for r in a)


def test_equal_seeds_reproduce_native_rrt_connect_runs(native: Any) -> None:
    # Each run re-seeds OMPL before it builds anything, so a seed gives the same run whether
    # it is first in its process or comes after other runs.
    problems = easy_problems()
    first = native.run_batch(problems, "RRTConnect", [0, 1, 2], 2.0, True)
    again = native.run_batch(problems, "RRTConnect", [0, 1, 2], 2.0, True)
    assert without_times(first) == without_times(again)
    alone = native.run_batch(problems[2:], "RRTConnect", [2], 2.0, True)
    assert alone[0]["path"] == first[-1]["path"]
    assert len({json.dumps(r["path"]) for r in first[6:]}) > 1  # seeds do matter


def test_equal_seeds_reproduce_python_rrt_connect_runs(python_ompl: Any) -> None:
    problems = easy_problems()[2:]
    first = python_ompl.run_batch(problems, "RRTConnect", [0, 1], 2.0, True)
    again = python_ompl.run_batch(problems, "RRTConnect", [1, 0], 2.0, True)
    assert without_times(first) == without_times(again[::-1])


def test_paired_batches_run_the_ith_problem_with_the_ith_seed(
    native: Any, python_ompl: Any
) -> None:
    # The benchmark runs all seeds of a map in one batch, each seed on its own world.
    problems = easy_problems()
    seeds = [2, 0, 1][: len(problems)]
    for runner in (native, python_ompl):
        paired = runner.run_batch(problems, "RRTConnect", seeds, 2.0, True, paired=True)
        alone = [
            runner.run_batch([p], "RRTConnect", [s], 2.0, True)[0] for p, s in zip(problems, seeds)
        ]
        assert [r["path"] for r in paired] == [r["path"] for r in alone]
        assert [r["problem"] for r in paired] == list(range(len(problems)))
        with pytest.raises(ValueError, match="paired"):
            runner.run_batch(problems, "RRTConnect", [0], 2.0, True, paired=True)


@pytest.mark.parametrize("planner", ["RRT", "RRTConnect"])
def test_pip_and_debian_ompl_give_identical_runs(
    native: Any, python_ompl: Any, planner: str
) -> None:
    # OMPL 1.5.2 (Debian, C++) and 2.0.1 (pip): same seed, same samples, same exact checks,
    # the same path to the last bit, simplified or not.
    problems = easy_problems()
    for simplify in (False, True):
        a = native.run_batch(problems, planner, [0, 1, 2], 2.0, simplify)
        b = python_ompl.run_batch(problems, planner, [0, 1, 2], 2.0, simplify)
        keys = ("success", "path", "length", "tree_states", "seed", "problem")
        assert [[x[k] for k in keys] for x in a] == [[y[k] for k in keys] for y in b]


def test_native_program_reports_bad_lines_and_goes_on(native: Any) -> None:
    w = _ompl_common.world(small_scenario_dict())
    good = json.dumps({"id": 1, **w, "planner": "RRTConnect", "seed": 0})
    bad_res = json.dumps({"id": 2, **w, "planner": "RRTConnect", "seed": 0,
                          "motion_resolution": -1.0})  # fmt: skip
    text = "\n".join(["not json", json.dumps({"id": 0, "planner": "RRTConnect"}), good, bad_res])
    text += "\n"
    done = subprocess.run(
        [str(native.binary())], input=text, capture_output=True, text=True, check=True
    )
    lines = [json.loads(line) for line in done.stdout.splitlines()]
    assert "not valid JSON" in lines[0]["error"]
    assert lines[1]["id"] == 0 and lines[1]["error"].startswith("free_bounds:")
    assert lines[2]["id"] == 1 and lines[2]["success"] and lines[2]["ompl_seed"] == 1
    assert lines[2]["motion_resolution"] == 0.0
    assert lines[3]["id"] == 2 and lines[3]["error"].startswith("motion_resolution:")
