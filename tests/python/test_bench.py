"""The benchmark runner, its metrics and its outputs (mrrt.bench.runner, .metrics, .report).

The collision verdict is checked against paths whose answer is known by construction, so a
check that always said "free" would fail here.
"""

from __future__ import annotations

import doctest
import math
import sqlite3

import numpy as np
import pytest

import mrrt
from mrrt.bench import doc, metrics, ompl_format, report, runner

PLANNERS = ["rrt", "mrrt_paper", "mrrt_default"]
MAPS = ["series1", "walls"]
SEEDS = [0, 1]
TIMING = ("time_", "cpu_")


@pytest.fixture(scope="module")
def records() -> list[dict]:
    return runner.run(runner.make_tasks(PLANNERS, MAPS, SEEDS, time_limit=5.0), jobs=2)


def without_timing(r: dict) -> dict:
    return {k: v for k, v in r.items() if not k.startswith(TIMING)}


def test_every_run_has_every_field_and_is_free(records: list[dict]) -> None:
    assert len(records) == len(PLANNERS) * len(MAPS) * len(SEEDS)
    for r in records:
        missing = [c for c in report.CSV_COLUMNS if c not in r]
        assert not missing, missing
        assert r["success"], r
        assert r["collision"] == "free", r["collision_detail"]
        assert r["clearance"] >= -metrics.TOLERANCE
        assert r["length"] >= math.dist(*_ends(r)) - 1e-9
        assert r["cores"] >= 1 and r["mrrt_version"] == mrrt.__version__
    # The raw RRT path keeps its corners; the post-processed ones are much shorter.
    by = {(r["planner"], r["map"], r["seed"]): r for r in records}
    for m in MAPS:
        for s in SEEDS:
            assert by[("mrrt_default", m, s)]["length"] < by[("rrt", m, s)]["length"]
            assert not by[("rrt", m, s)]["curvature_ok"]


def _ends(r: dict) -> tuple[list[float], list[float]]:
    s = mrrt.Scenario.paper_default(r["world_seed"], map=r["map"])
    return s.start.tolist(), s.goal.tolist()


def test_same_seeds_give_the_same_runs(records: list[dict]) -> None:
    again = runner.run(runner.make_tasks(PLANNERS, MAPS, SEEDS, time_limit=5.0), jobs=1)
    assert [without_timing(r) for r in again] == [without_timing(r) for r in records]


def test_outputs_exist_and_the_database_has_ompls_tables(records: list[dict], tmp_path) -> None:
    files = report.write_all(records, tmp_path, total_time=1.0)
    for key in ("csv", "summary", "sqlite", "times"):
        assert files[key].is_file() and files[key].stat().st_size > 0, key
    assert len(list((tmp_path / "ompl_logs").glob("*.log"))) == len(MAPS)
    lines = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + len(records)
    assert "mrrt_default" in (tmp_path / "summary.md").read_text()
    con = sqlite3.connect(files["sqlite"])
    try:
        tables = {t for (t,) in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        assert {"experiments", "plannerConfigs", "enums", "runs", "progress"} <= tables
        assert con.execute("SELECT count(*) FROM experiments").fetchone()[0] == len(MAPS)
        assert con.execute("SELECT count(*) FROM plannerConfigs").fetchone()[0] == len(PLANNERS)
        assert con.execute("SELECT count(*) FROM runs").fetchone()[0] == len(records)
        cols = {c[1] for c in con.execute("PRAGMA table_info(runs)")}
        assert {"time", "solved", "graph_states", "solution_length", "simplification_time",
                "simplified_solution_length", "status"} <= cols  # fmt: skip
        solved, correct = con.execute(
            "SELECT min(solved), min(correct_solution) FROM runs"
        ).fetchone()
        assert (solved, correct) == (1, 1)
    finally:
        con.close()


def test_ompl_log_reads_back_as_ompl_writes_it(records: list[dict]) -> None:
    text = ompl_format.ompl_log("walls", [r for r in records if r["map"] == "walls"], 1.0)
    lines = text.splitlines()
    assert lines[1] == "Experiment walls" and lines[2].startswith("Running on ")
    assert f"{len(PLANNERS)} planners" in lines
    n = len(ompl_format.RUN_PROPERTIES)
    runs = [ln for ln in lines if ln.endswith("; ")]
    assert len(runs) == len(PLANNERS) * len(SEEDS)
    assert all(len(ln.split("; ")[:-1]) == n for ln in runs)
    assert lines[-1] == "."


def test_the_dask_cluster_gives_the_local_results(records: list[dict]) -> None:
    distributed = pytest.importorskip("dask.distributed")
    tasks = runner.make_tasks(PLANNERS, MAPS, SEEDS, time_limit=5.0)
    with distributed.LocalCluster(
        processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None
    ) as cluster:
        remote = runner.run(tasks, scheduler=cluster.scheduler_address)
    assert [without_timing(r) for r in remote] == [without_timing(r) for r in records]


# --- the independent collision check ----------------------------------------------------------


@pytest.fixture(scope="module")
def world() -> tuple[mrrt.Scenario, metrics.DiskWorld]:
    s = mrrt.Scenario.paper_default(0, map="series5")
    return s, metrics.DiskWorld.from_info(s.world_info())


def test_only_planners_claiming_exact_checks_fail_the_bench_on_a_collision() -> None:
    from mrrt.bench.runner import approximate, tolerated, violations

    runs = [
        {"planner": p, "collision": c}
        for p in ("mrrt_default", "ompl_native_RRTConnect", "ompl_py_RRTConnect_discrete")
        for c in ("free", "collision")
    ]
    assert [(r["planner"], r["collision"]) for r in violations(runs)] == [
        ("mrrt_default", "collision"),
        ("ompl_native_RRTConnect", "collision"),
    ]
    assert [(r["planner"], r["collision"]) for r in tolerated(runs)] == [
        ("ompl_py_RRTConnect_discrete", "collision")
    ]
    assert approximate("ompl_native_RRTConnect_discrete") and not approximate("rrt_post")


def test_the_check_catches_a_path_through_an_obstacle(world) -> None:
    scenario, w = world
    result = mrrt.plan(scenario, planner="mrrt", seed=0)
    pieces = result.to_dict()["pieces"]
    assert metrics.collision(pieces, w).verdict == "free"
    # Route the path through the centre of the first obstacle: the check must say so.
    c = np.asarray(scenario.world_info()["disks"][0]["center"])
    bad = metrics.polyline_pieces([scenario.start, c, scenario.goal])
    v = metrics.collision(bad, w)
    assert v.verdict == "collision" and v.clearance.distance < -1.0, v
    assert "enters disk" in v.detail


def test_segments_are_checked_exactly_and_curves_densely() -> None:
    w = metrics.DiskWorld(np.array([[5.0, 5.0]]), np.array([1.0]), (0.0, 0.0, 10.0, 10.0))
    # A chord whose end points are far outside but which grazes 1e-6 m into the disk.
    graze = metrics.polyline_pieces([[0.0, 6.0 - 1e-6], [10.0, 6.0 - 1e-6]])
    assert metrics.collision(graze, w).verdict == "collision"
    touch = metrics.polyline_pieces([[0.0, 6.0], [10.0, 6.0]])
    assert metrics.collision(touch, w).verdict == "free"
    # An arc on the rim is free; one 1 mm inside is not.
    rim = [{"type": "arc", "center": [5, 5], "radius": 1.0, "start_angle": 0.0, "end_angle": 3.0}]
    assert metrics.collision(rim, w).verdict == "free"
    inside = [dict(rim[0], radius=0.999)]
    assert metrics.collision(inside, w).verdict == "collision"
    # A Bézier bulging into the disk between free end points.
    bulge = [{"type": "quad_bezier", "points": [[3.0, 6.5], [5.0, 5.2], [7.0, 6.5]]}]
    assert metrics.collision(bulge, w).verdict == "collision"
    outside = metrics.polyline_pieces([[1.0, 1.0], [11.0, 1.0]])
    assert metrics.collision(outside, w).verdict == "collision"


def test_smoothness_is_nav2s_sum_of_squared_second_differences() -> None:
    straight = metrics.polyline_pieces([[0, 0], [10, 0]])
    assert metrics.smoothness(straight) == pytest.approx(0.0, abs=1e-20)
    # A right-angle corner: one resampled point sits at the corner, its neighbours h away on
    # either leg, so the only non-zero term is |(h, h)|² = 2 h² with h = 0.05 m.
    corner = metrics.polyline_pieces([[0, 0], [1, 0], [1, 1]])
    assert metrics.smoothness(corner) == pytest.approx(2 * 0.05**2, rel=1e-6)


def test_length_is_exact_on_lines_and_arcs() -> None:
    arc = [
        {"type": "arc", "center": [0, 0], "radius": 2.0, "start_angle": 0.0, "end_angle": -np.pi}
    ]
    assert metrics.length(arc) == pytest.approx(2 * np.pi)
    assert metrics.length(metrics.polyline_pieces([[0, 0], [3, 4]])) == 5.0


@pytest.mark.parametrize("module", [metrics, runner], ids=lambda m: m.__name__)
def test_docstring_examples(module) -> None:
    failures, tried = doctest.testmod(module)
    assert tried > 0 and failures == 0


def test_scale_probe_plans_checks_and_measures_each_world() -> None:
    from mrrt.bench.scale import scale_probe

    r = scale_probe(100, [0, 1, 2], 10.0)
    assert (r["obstacles"], r["runs"], r["success"], r["collisions"]) == (100, 3, 3, 0)
    assert r["side"] == pytest.approx(100.0)
    assert 0 < r["time_total"] <= r["time_call"] and r["length"] > 90.0
    assert math.isfinite(r["time_per_metre"]) and r["time_per_metre"] > 0
    assert r["maxrss_mib"] > 0


def test_scale_pair_times_both_sizes_in_turn_and_the_floor_reads_it() -> None:
    from mrrt.bench.scale import scale_pair

    p = scale_pair(100, 300, [0, 1], 10.0, repeats=2)
    assert (p["small"], p["large"], p["seeds"], p["repeats"]) == (100, 300, 2, 2)
    assert (p["failed_small"], p["failed_large"]) == (0, 0)
    assert p["per_metre_small"] > 0 and p["per_metre_large"] > 0
    assert p["ratio"] == pytest.approx(p["per_metre_large"] / p["per_metre_small"])
    rows = [{"obstacles": 0, "maxrss_mib": 30.0}] + [
        {"obstacles": n, "side": math.sqrt(n) * 10, "runs": 1, "success": 1, "time_total": t,
         "time_call": t, "length": 100.0, "time_per_metre": t / 100.0, "maxrss_mib": 31.0,
         "collisions": 0}
        for n, t in ((100, 1e-4), (10000, 5e-4))
    ]  # fmt: skip
    # The probes say 5x; the side-by-side measurement decides the verdict, and both are shown.
    text = doc.scale_section(rows, "scale.png", dict(p, ratio=2.5))
    assert "2.5x (floor: at most 3x, **met**" in text
    assert "give 5 µs per metre of path against 1 µs on the 100 m map: 5x" in text
    assert "**not met**" in doc.scale_section(rows, "scale.png", dict(p, ratio=3.5))
    assert "**not met**" in doc.scale_section(rows, "scale.png")


def _rec(planner: str, map_: str, t: float, ratio: float = 1.002, **extra: object) -> dict:
    r = {"planner": planner, "map": map_, "success": True, "time_total": t, "time_call": t,
         "time_read": 0.0, "length_ratio": ratio, "collision": "free", "curvature_ok": True,
         "curvature_ok_r1": True, "curvature_ok_r2": True}  # fmt: skip
    r.update(extra)
    return r


def _world_of_records(ours: float, native: float, native_d: float, py: float, py_d: float,
                      ompl_ratio: float = 1.004) -> list[dict]:  # fmt: skip
    out = []
    for m in runner.PAPER_MAPS:
        out.append(_rec("mrrt_default", m, ours))
        out.append(_rec(runner.REFERENCE, m, 3e-4, ratio=1.0))
        for name, t in ((doc.NATIVE, native), (doc.NATIVE_D, native_d), (doc.PYTHON, py),
                        (doc.PYTHON_D, py_d)):  # fmt: skip
            out.append(_rec(name, m, t, ratio=ompl_ratio))
    return out


def test_speed_floors_judge_the_issues_set_up_and_the_stronger_ompl_is_shown() -> None:
    # 3x against OMPL with our exact motion validator, 27x against its discrete checks.
    recs = _world_of_records(1e-4, 3e-4, 2.7e-3, 1.05e-2, 0.16)
    rows = doc.floors(recs)
    speed = [r for r in rows if "faster than" in r[0]]
    assert [r[0].split(" faster than ")[1].split(" ")[0] for r in speed] == [
        doc.NATIVE_D, doc.PYTHON_D]  # fmt: skip
    assert all(r[2] == "**met**" for r in speed)
    assert "27x" in speed[0][1]
    shown = doc.stronger(recs)
    assert [r[2] for r in shown] == ["3x", "105x"]
    # A slower M-RRT misses the native floor, and the verdict says so.
    slow = doc.floors(_world_of_records(6e-4, 3e-4, 2.7e-3, 1.05e-2, 0.16))
    assert [r[2] for r in slow if "faster than" in r[0]] == ["**not met**", "**met**"]
    # Without OMPL the speed floors cannot be judged.
    alone = doc.floors([r for r in recs if not r["planner"].startswith("ompl")])
    assert [r[2] for r in alone if "faster than" in r[0]] == ["n/a", "n/a"]


def test_the_length_floor_holds_against_both_ompl_set_ups() -> None:
    recs = _world_of_records(1e-4, 3e-4, 2.7e-3, 1.05e-2, 0.16)
    row = next(r for r in doc.floors(recs) if r[0].startswith("M-RRT no longer"))
    assert row[2] == "**met**" and doc.NATIVE in row[1] and doc.NATIVE_D in row[1]
    # Shorter discrete-OMPL paths (which may cut disks) alone make it fail.
    for r in recs:
        if r["planner"] == doc.NATIVE_D:
            r["length_ratio"] = 1.001
    row = next(r for r in doc.floors(recs) if r[0].startswith("M-RRT no longer"))
    assert row[2] == "**not met**"


def test_long_commands_announce_every_phase():
    import io

    from mrrt.bench import doc, progress

    out = io.StringIO()
    phases = progress.Phases("mrrt bench --report", doc.PHASES, stream=out)
    for name in doc.PHASES:
        phases.begin(name, "detail")
    bar = phases.bar(3, "runs")
    bar.update(3)
    bar.close()
    lines = out.getvalue().splitlines()
    n = len(doc.PHASES)
    assert [line.split(": ")[1] for line in lines] == [
        f"[{k}/{n}] {name}" for k, name in enumerate(doc.PHASES, 1)
    ]
    assert all(line.endswith("s so far)") for line in lines)  # no bar drawn off a terminal
    quiet = progress.Phases("x", ["a"], quiet=True)
    quiet.begin("a")  # writes nowhere
