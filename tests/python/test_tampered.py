"""Tampered result, log and report files: each is refused on load with one ScenarioError that
names the file and the field, and ``mrrt show`` of a tampered result exits 2 with one line on
stderr, no traceback.

The files are the product's own (``mrrt plan``, ``mrrt simulate`` and ``mrrt wsn`` on the
shipped examples), edited one field at a time by the table below. A hypothesis test edits
random leaves of them (other types, NaN, huge numbers, deletions, shorter lists) and asserts
that a file either is refused with a ScenarioError or loads, and then every getter, sampling,
the independent check and drawing work, the load and the reading within a second each.
"""

from __future__ import annotations

import copy
import io
import json
import math
import pickle
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mrrt
from mrrt import animate, cli, plot, plot_wsn

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
WORLD = EXAMPLES / "world.yaml"
LOADERS: dict[str, Any] = {
    "result": mrrt.Result,
    "arcs": mrrt.Result,
    "log": mrrt.SimLog,
    "report": mrrt.WsnReport,
}
NAN, INF = math.nan, math.inf

Edit = Callable[[dict], Any]


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The product's files: a plan (lines and Béziers), an exact plan (arcs), a simulation log
    and a mission report."""
    out = tmp_path_factory.mktemp("written")
    commands = {
        "result": ["plan", str(WORLD)],
        "arcs": ["plan", str(WORLD), "--planner", "visibility"],
        "log": ["simulate", str(EXAMPLES / "crossing.json")],
        "report": ["wsn", str(EXAMPLES / "field.yaml")],
    }
    paths = {}
    for name, args in commands.items():
        paths[name] = out / f"{name}.json"
        assert cli.main([*args, "--out", str(paths[name]), "-q"]) == 0
    return paths


@pytest.fixture(scope="module")
def records(files: dict[str, Path]) -> dict[str, dict]:
    return {name: json.loads(path.read_text()) for name, path in files.items()}


def _write(directory: Path, record: dict, edit: Edit | None = None) -> Path:
    data = copy.deepcopy(record)
    if edit is not None:
        edit(data)
    path = directory / "tampered.json"
    path.write_text(json.dumps(data))  # NaN and Infinity as Python's json writes them
    return path


def test_the_files_load_and_round_trip_exactly(files):
    for name, path in files.items():
        loaded = LOADERS[name].load(path)
        assert loaded.to_json() + "\n" == path.read_text(), name


def test_the_files_hold_what_the_table_edits(records):
    r, a, log, rep = (records[k] for k in ("result", "arcs", "log", "report"))
    assert [p["type"] for p in r["pieces"][:2]] == ["line", "quad_bezier"]
    assert r["corners"] and len(r["tree"]["points"]) > 8 and r["tree"]["parents"][:3] == [-1, 0, 0]
    assert a["pieces"][1]["type"] == "arc"
    assert log["plans"][1]["pieces"][0]["type"] == "arc" and log["replans"]
    assert len(log["obstacle_positions"][0]) == 1 and len(log["samples"]) > 6
    assert [n["status"] for n in rep["nodes"]] == ["moved"] * 3 and len(rep["targets"]) == 3
    assert rep["nodes"][1]["pieces"][1]["type"] == "quad_bezier"


# --- the table: one edit, the field its message must name --------------------------------------


def put(value: Any, *route: str | int) -> Edit:
    """Set the field at ``route`` to ``value``."""

    def edit(rec: dict) -> None:
        node = rec
        for key in route[:-1]:
            node = node[key]
        node[route[-1]] = value

    return edit


def drop(*route: str | int) -> Edit:
    """Delete the field at ``route``."""

    def edit(rec: dict) -> None:
        node = rec
        for key in route[:-1]:
            node = node[key]
        del node[route[-1]]

    return edit


def keep(n: int, *route: str | int) -> Edit:
    """Keep the first ``n`` entries of the list at ``route``."""

    def edit(rec: dict) -> None:
        node = rec
        for key in route[:-1]:
            node = node[key]
        node[route[-1]] = node[route[-1]][:n]

    return edit


def cycle(rec: dict) -> None:
    rec["tree"]["parents"][1], rec["tree"]["parents"][2] = 2, 1


def shift_path(rec: dict) -> None:
    """Move the first piece's first point off the start (the chain still joins)."""
    rec["pieces"][0]["points"][0] = [3.0, 3.0]


def pull_control_point(rec: dict) -> None:
    """A Bézier's middle control point 1e11 m away: the ends still join, the length lies."""
    rec["pieces"][1]["points"][1] = [1e11, 1e11]


def sweep(turns: float) -> Edit:
    def edit(rec: dict) -> None:
        arc = rec["pieces"][1]
        arc["end_angle"] = arc["start_angle"] + turns

    return edit


def nested(depth: int) -> Any:
    """A number in ``depth`` lists (deep enough to pass Python's recursion limit in a copy)."""
    value: Any = 1.0
    for _ in range(depth):
        value = [value]
    return value


def case(kind: str, field: str, edit: Edit, what: str) -> Any:
    return pytest.param(kind, edit, field, id=f"{kind}-{what}")


RESULT_CASES = [
    case("result", "format", put("mrrt-result/2", "format"), "format"),
    case("result", "tree", drop("tree"), "no-tree"),
    case("result", "planner", put(7, "planner"), "planner-number"),
    case("result", "seed", put(-1, "seed"), "seed-negative"),
    case("result", "seed", put(True, "seed"), "seed-bool"),
    case("result", "status", put("great", "status"), "status-unknown"),
    case("result", "pieces", put("timeout", "status"), "status-timeout-with-path"),
    case("result", "params.step", put(-5.0, "params", "step"), "param-out-of-range"),
    case("result", "params.smoothing", put("cubic", "params", "smoothing"), "param-choice"),
    case("result", "params.prune", put("yes", "params", "prune"), "param-bool"),
    case("result", "params.max_iterations", put(2.5, "params", "max_iterations"), "param-int"),
    case("result", "start", put([1.0], "start"), "start-short"),
    case("result", "goal[0]", put([INF, 0.0], "goal"), "goal-infinite"),
    case("result", "raw_path[1]", put([[1, 2], [3]], "raw_path"), "raw-path-ragged"),
    case("result", "pruned_path", put("x", "pruned_path"), "pruned-path-string"),
    case("result", "pieces", put({}, "pieces"), "pieces-object"),
    case("result", "pieces[0]", put("line", "pieces", 0), "piece-string"),
    case("result", "pieces[1].type", put("spline", "pieces", 1, "type"), "piece-type"),
    case("result", "pieces[1].type", drop("pieces", 1, "type"), "piece-no-type"),
    case("result", "pieces[0].points", keep(1, "pieces", 0, "points"), "line-1-point"),
    case("result", "pieces[1].points", keep(2, "pieces", 1, "points"), "bezier-2-points"),
    case("result", "pieces[0].points[1][0]", put([NAN, 1.0], "pieces", 0, "points", 1), "nan"),
    case("result", "pieces[0].points[1][1]", put([9.0, 1e308], "pieces", 0, "points", 1), "1e308"),
    case("result", "pieces[2].points[0][0]", put(["a", 1], "pieces", 2, "points", 0), "str-point"),
    case(
        "result", "pieces[2].points[0][1]", put([1, True], "pieces", 2, "points", 0), "bool-point"
    ),
    case("result", "pieces[2]", put([0.0, 0.0], "pieces", 2, "points", 0), "chain-broken"),
    case("result", "pieces[0]", shift_path, "off-start"),
    case("result", "length", pull_control_point, "control-point-far"),
    case("arcs", "pieces[1].end_angle", put(1e12, "pieces", 1, "end_angle"), "arc-1e12"),
    case("arcs", "pieces[1].end_angle", sweep(7.0), "arc-over-a-turn"),
    case("arcs", "pieces[1].start_angle", drop("pieces", 1, "start_angle"), "arc-no-angle"),
    case("arcs", "pieces[1].radius", put(0.0, "pieces", 1, "radius"), "arc-radius-0"),
    case("arcs", "pieces[1].radius", put(-1.4, "pieces", 1, "radius"), "arc-radius-negative"),
    case("arcs", "pieces[1].center", put("c", "pieces", 1, "center"), "arc-center"),
    case("arcs", "pieces[1]", put(1.3, "pieces", 1, "radius"), "arc-radius-breaks-chain"),
    case("result", "length", put("44", "length"), "length-string"),
    case("result", "length", put(-1.0, "length"), "length-negative"),
    case("result", "length", put(1.0, "length"), "length-not-the-pieces"),
    case("result", "length", put(None, "length"), "length-null-with-path"),
    case("result", "max_curvature", put(-2.0, "max_curvature"), "max-curvature"),
    case("result", "min_turn_radius", put(NAN, "min_turn_radius"), "min-turn-radius"),
    case("result", "curvature_ok", put("true", "curvature_ok"), "curvature-ok"),
    case("result", "corners", put({}, "corners"), "corners-object"),
    case("result", "corners[0].index", put(999, "corners", 0, "index"), "corner-index"),
    case("result", "corners[0].interior_angle", put(4.0, "corners", 0, "interior_angle"), "angle"),
    case("result", "corners[0].feasible", put("yes", "corners", 0, "feasible"), "corner-feasible"),
    case("result", "corners[0].cut", drop("corners", 0, "cut"), "corner-no-cut"),
    case("result", "repair.attempts", put(-3, "repair", "attempts"), "repair-attempts"),
    case("result", "repair.actions[0]", put([1], "repair", "actions"), "repair-action"),
    case("result", "timing", put([1, 2], "timing"), "timing-list"),
    case("result", "timing.total", put(-1.0, "timing", "total"), "timing-negative"),
    case("result", "timing.search", put(NAN, "timing", "search"), "timing-nan"),
    case("result", "timing.total", drop("timing", "total"), "timing-no-total"),
    case("result", "stats", put("many", "stats"), "stats-string"),
    case("result", "stats.iterations", put(1.5, "stats", "iterations"), "stats-float"),
    case("result", "stats.tree_nodes", put(True, "stats", "tree_nodes"), "stats-bool"),
    case("result", "stats.round_widths[1]", put([10, "x"], "stats", "round_widths"), "widths"),
    case("result", "tree.parents[7]", put(912, "tree", "parents", 7), "parent-out-of-range"),
    case("result", "tree.parents[3]", put(-2, "tree", "parents", 3), "parent-negative"),
    case("result", "tree.parents", keep(5, "tree", "parents"), "parents-short"),
    case("result", "tree.parents[1]", cycle, "parents-cycle"),
    case("result", "tree.parents[4]", put(4.0, "tree", "parents", 4), "parent-float"),
    case("result", "tree.points[3]", put([1, 2, 3], "tree", "points", 3), "tree-point"),
    case("result", "areas", put({}, "areas"), "areas-object"),
    case("result", "areas[0][0]", put([[1, 2, 3]], "areas", 0), "area-point"),
    case("result", "rho", put("dense", "rho"), "rho-string"),
    case("result", "rho", put(-0.1, "rho"), "rho-negative"),
    case("result", "note", put(NAN, "note"), "extra-key-nan"),
    case("result", "note", put(nested(48), "note"), "extra-key-deep"),
]

LOG_CASES = [
    case("log", "format", put("mrrt-sim/2", "format"), "format"),
    case("log", "samples", put([], "samples"), "no-samples"),
    case("log", "samples[3].theta", put("north", "samples", 3, "theta"), "theta-string"),
    case("log", "samples[2].x", put(NAN, "samples", 2, "x"), "x-nan"),
    case("log", "samples[2].y", put(1e300, "samples", 2, "y"), "y-huge"),
    case("log", "samples[4].u", drop("samples", 4, "u"), "no-u"),
    case("log", "samples[0].t", put(-1.0, "samples", 0, "t"), "t-negative"),
    case("log", "samples[5].t", put(0.4, "samples", 5, "t"), "t-backwards"),
    case("log", "samples[1]", put([0.1, 2.0], "samples", 1), "sample-list"),
    case("log", "obstacle_positions", keep(3, "obstacle_positions"), "positions-short"),
    case("log", "obstacle_positions[4]", put([], "obstacle_positions", 4), "positions-empty"),
    case(
        "log",
        "obstacle_positions[4][0][1]",
        put([1, "x"], "obstacle_positions", 4, 0),
        "position-string",
    ),
    case("log", "replans[0].latency_s", put(-1.0, "replans", 0, "latency_s"), "latency"),
    case("log", "replans[0].reason", put(None, "replans", 0, "reason"), "reason"),
    case("log", "replans[0].result", put("maybe", "replans", 0, "result"), "replan-result"),
    case("log", "outcome", put("crashed", "outcome"), "outcome"),
    case("log", "min_clearance", put("far", "min_clearance"), "min-clearance"),
    case("log", "plans[1].t", put("soon", "plans", 1, "t"), "plan-time"),
    case("log", "plans[1].pieces[0].type", put("spiral", "plans", 1, "pieces", 0, "type"), "type"),
    case(
        "log",
        "plans[1].pieces[0].end_angle",
        put(1e12, "plans", 1, "pieces", 0, "end_angle"),
        "plan-arc-1e12",
    ),
    case(
        "log",
        "plans[0].pieces[1].points",
        keep(1, "plans", 0, "pieces", 1, "points"),
        "plan-bezier",
    ),
    case(
        "log",
        "contacts[0].obstacle",
        put([{"t": 1.0, "kind": "moving", "obstacle": 5, "unavoidable": False}], "contacts"),
        "contact-obstacle",
    ),
    case("log", "stops[0]", put([[5.0, 2.0]], "stops"), "stop-backwards"),
    case("log", "config.horizon_s", put("long", "config", "horizon_s"), "config-string"),
    case("log", "config.control_hz", put(0.0, "config", "control_hz"), "config-range"),
    case("log", "seed", put(1.5, "seed"), "seed"),
    case("log", "speed", put(-1.0, "speed"), "speed"),
    case("log", "time_to_goal", put("late", "time_to_goal"), "time-to-goal"),
    case(
        "log",
        "scenario.obstacles[0].radius",
        put(-1.0, "scenario", "obstacles", 0, "radius"),
        "scenario-radius",
    ),
    case("log", "obstacle_positions", put([], "scenario", "moving_obstacles"), "scenario-moving"),
    case("log", "scenario.name", put(nested(48), "scenario", "name"), "scenario-deep"),
]

REPORT_CASES = [
    case("report", "format", put("mrrt-wsn/0", "format"), "format"),
    case("report", "scenario", drop("scenario"), "no-scenario"),
    case(
        "report",
        "scenario.static_nodes.sensing_radius",
        put(-1.0, "scenario", "static_nodes", "sensing_radius"),
        "sensing-radius",
    ),
    case("report", "scenario.bounds[2]", put(1e300, "scenario", "bounds", 2), "scenario-huge"),
    case("report", "params.turn_weight", put("heavy", "params", "turn_weight"), "param"),
    case("report", "params.planner.step", put(0.0, "params", "planner", "step"), "planner-param"),
    case("report", "failed[1]", put([7, 7], "failed"), "failed-twice"),
    case("report", "failed[0]", put([999], "failed"), "failed-missing-node"),
    case("report", "coverage_after_repair", put(1.5, "coverage_after_repair"), "coverage"),
    case("report", "coverage_before", put(NAN, "coverage_before"), "coverage-nan"),
    case("report", "free_coverage", put([0.9], "free_coverage"), "free-coverage"),
    case("report", "targets[0]", put([29.0], "targets", 0), "target"),
    case("report", "target_gains", put([1.0], "target_gains"), "gains"),
    case("report", "candidates", put(3.5, "candidates"), "candidates"),
    case("report", "cost_matrix[0][1]", put(-3.0, "cost_matrix", 0, 1), "cost"),
    case("report", "assignment[0]", put(7, "assignment", 0), "assignment-range"),
    case("report", "assignment", keep(2, "assignment"), "assignment-short"),
    case("report", "priority_order[1]", put([0, 9], "priority_order"), "priority-order"),
    case("report", "nodes[1].status", put("lost", "nodes", 1, "status"), "node-status"),
    case("report", "nodes[0].index", put(3, "nodes", 0, "index"), "node-index"),
    case("report", "nodes[2].target", put(None, "nodes", 2, "target"), "moved-no-target"),
    case("report", "nodes[1].pieces[1].type", put("circle", "nodes", 1, "pieces", 1, "type"), "t"),
    case(
        "report",
        "nodes[0].pieces[0].points[1][1]",
        put([9.0, 1e13], "nodes", 0, "pieces", 0, "points", 1),
        "node-point-huge",
    ),
    case("report", "nodes[0].length", put("long", "nodes", 0, "length"), "node-length"),
    case("report", "nodes[0].plan_seed", put(-1, "nodes", 0, "plan_seed"), "plan-seed"),
    case("report", "trajectories[1][2][1]", put([0.1, "x", 2.0], "trajectories", 1, 2), "traj"),
    case("report", "trajectories[0]", put([], "trajectories", 0), "trajectory-empty"),
    case("report", "trajectories[0][2][0]", put(0.0, "trajectories", 0, 2, 0), "traj-backwards"),
    case("report", "time_step", put(0.0, "time_step"), "time-step"),
    case("report", "speed", put(True, "speed"), "speed-bool"),
    case("report", "makespan", put(-1.0, "makespan"), "makespan"),
]

CASES = RESULT_CASES + LOG_CASES + REPORT_CASES


def test_the_table_is_large_and_every_edit_distinct():
    assert len(CASES) >= 60
    assert len({c.id for c in CASES}) == len(CASES)


@pytest.mark.parametrize(("kind", "edit", "field"), CASES)
def test_a_tampered_file_is_refused_naming_the_field(tmp_path, records, kind, edit, field):
    path = _write(tmp_path, records[kind], edit)
    with pytest.raises(mrrt.ScenarioError) as e:
        LOADERS[kind].load(path)
    message = str(e.value)
    assert message.startswith(f"{path}: {field}: "), message
    assert "\n" not in message


@pytest.mark.cli
@pytest.mark.parametrize(("kind", "edit", "field"), RESULT_CASES)
def test_mrrt_show_of_a_tampered_result_exits_2_with_one_line(
    tmp_path, capsys, records, kind, edit, field
):
    path = _write(tmp_path, records[kind], edit)
    picture = tmp_path / "picture.png"
    assert cli.main(["show", str(WORLD), str(path), "-o", str(picture), "-q"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert err.startswith(f"mrrt show: error: {path}: {field}: "), err
    assert not picture.exists()


@pytest.mark.cli
@pytest.mark.parametrize(
    ("edit", "field"),
    [(put(1e12, "pieces", 1, "end_angle"), "pieces[1].end_angle"), (cycle, "tree.parents[1]")],
)
def test_mrrt_show_as_a_command_prints_no_traceback(tmp_path, records, edit, field):
    # An arc sampled over 1e12 rad would allocate hundreds of TiB; a cycle of parents would
    # never reach a root. Both must be one line and exit 2, at once.
    record = records["arcs"] if "angle" in field else records["result"]
    path = _write(tmp_path, record, edit)
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "mrrt",
            "show",
            str(WORLD),
            str(path),
            "-o",
            str(tmp_path / "p.png"),
        ],
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        timeout=60,
    )
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr, done.stderr
    assert f"{path}: {field}: " in done.stderr


@pytest.mark.cli
def test_mrrt_show_of_a_log_or_a_report_names_the_format(tmp_path, capsys, files):
    for name in ("log", "report"):
        assert cli.main(["show", str(WORLD), str(files[name]), "-o", str(tmp_path / "p.png")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"{files[name]}: format: a result must have" in err


def test_a_100k_point_tree_is_checked_fast(tmp_path, records):
    rec = copy.deepcopy(records["result"])
    n = 100_000
    rec["tree"] = {
        "points": [[float(i % 300) / 10, float(i // 300) / 10] for i in range(n)],
        "parents": [-1, *range(n - 1)],  # one chain: 100k deep
    }
    started = time.perf_counter()
    result = mrrt.Result(rec)  # the checks alone: a file of this size takes longer to parse
    assert time.perf_counter() - started < 1.0
    assert result.tree_parents[-1] == n - 2 and result.tree_points.shape == (n, 2)
    assert mrrt.Result.load(_write(tmp_path, rec)) == result


# --- random leaves -----------------------------------------------------------------------------

SWAPS = [
    *("x", "line", True, False, None, [], {}, [1.0, 2.0]),
    *(0, -1, 3, 2.5, 1e-300, 1e11, -1e12, 1e308, -1e13, 10**30, NAN, INF, -INF),
]
MUTATIONS = [("swap", v) for v in SWAPS] + [("delete", None), ("truncate", None), ("nudge", None)]

edits = st.lists(
    st.tuples(
        st.lists(st.integers(0, 2**16), min_size=1, max_size=7),  # the way down to a field
        st.sampled_from(MUTATIONS),
        st.integers(0, 3),  # how many entries a truncated list keeps
    ),
    min_size=1,
    max_size=3,
)


def _mutate(record: dict, route: list[int], mutation: tuple[str, Any], k: int) -> None:
    """Go down ``route`` (each step picks a key or an index, modulo their number) and change
    what is there."""
    parent: Any = None
    key: Any = None
    node: Any = record
    for step in route:
        if isinstance(node, dict) and node:
            key = list(node)[step % len(node)]
        elif isinstance(node, list) and node:
            key = step % len(node)
        else:
            break
        parent, node = node, node[key]
    if parent is None:
        return
    what, value = mutation
    if what == "delete":
        del parent[key]
    elif what == "truncate":
        parent[key] = node[:k] if isinstance(node, (list, str)) else []
    elif what == "nudge":
        if isinstance(node, (int, float)) and not isinstance(node, bool):
            parent[key] = node * (1 + 1e-3) + 1e-3
    else:
        parent[key] = copy.deepcopy(value)


def _read_result(result: mrrt.Result) -> None:
    _ = (result.status, result.ok, result.planner, result.seed, result.params, result.length)
    _ = (result.max_curvature, result.min_turn_radius, result.curvature_ok, result.corners)
    _ = (result.repair, result.timing, result.stats, result.rho, result.raw_path)
    _ = (result.pruned_path, result.pieces, result.start, result.goal, result.areas)
    _ = (result.tree_points, result.tree_parents, repr(result), result.to_dict())
    assert pickle.loads(pickle.dumps(result)) == mrrt.Result(json.loads(result.to_json()))
    if result.pieces:
        assert result.sample(50).shape == (50, 2)
        step = max(1e-3, result.length / 2000) if math.isfinite(result.length) else 0.05
        result.points(step)


def _read_log(log: mrrt.SimLog) -> None:
    _ = (log.outcome, log.reached, log.replans, log.latencies, log.min_clearance)
    _ = (log.contacts, log.stops, log.config, log.speed, log.max_angular_speed, log.dt)
    _ = (log.max_cross_track, log.planner, log.seed, log.scenario, log.driven_length)
    _ = (log.time_to_goal, log.stats(), repr(log), log.to_json())
    middle = float(log.t[len(log.t) // 2])
    _ = (log.position_at(middle), log.plan_at(middle), animate.frame_times(log, 20))
    log.check(None if log.scenario is not None else CROSSING)


def _read_report(report: mrrt.WsnReport) -> None:
    _ = (report.scenario, report.coverage_before, report.coverage_after_failure)
    _ = (report.coverage_after_repair, report.failed, report.targets, report.assignment)
    _ = (report.nodes, report.params, report.timing, repr(report), report.to_json())
    for i in range(len(report.nodes)):
        _ = (report.pieces(i), report.trajectory(i))
    report.check(strips=200)


def _draw(kind: str, loaded: Any, directory: Path) -> None:
    if kind in ("result", "arcs"):
        fig = plot.figure(mrrt.Scenario.load(WORLD), loaded, size=(4, 3))
        fig.savefig(io.BytesIO(), format="png", dpi=20)
    elif kind == "log":
        middle = float(loaded.t[len(loaded.t) // 2])
        own = loaded.scenario is not None
        animate.snapshot(directory / "frame.png", loaded, middle, None if own else CROSSING, dpi=20)
    else:
        plot_wsn.figure(loaded).savefig(io.BytesIO(), format="png", dpi=20)


READERS: dict[str, Callable[[Any], None]] = {
    "result": _read_result,
    "arcs": _read_result,
    "log": _read_log,
    "report": _read_report,
}
CROSSING = json.loads((EXAMPLES / "crossing.json").read_text())


def _loads_or_refuses(directory: Path, kind: str, record: dict, changes: list) -> None:
    """Apply ``changes`` to ``record``: the file is refused with a ScenarioError naming it, or
    it loads, and everything about it reads, within a second each. Drawing it takes most of a
    second on its own (the text, the layout) and several on a busy machine: fifteen catch a
    drawing that would never end."""
    data = copy.deepcopy(record)
    for route, mutation, k in changes:
        _mutate(data, route, mutation, k)
    path = directory / "mutated.json"
    path.write_text(json.dumps(data))
    started = time.perf_counter()
    try:
        loaded = LOADERS[kind].load(path)
    except mrrt.ScenarioError as e:
        assert str(e).startswith(f"{path}: ") and "\n" not in str(e), str(e)
        return
    finally:
        assert time.perf_counter() - started < 1.0
    started = time.perf_counter()
    READERS[kind](loaded)
    assert time.perf_counter() - started < 1.0
    started = time.perf_counter()
    _draw(kind, loaded, directory)
    assert time.perf_counter() - started < 15.0


@pytest.fixture(scope="module")
def scratch(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("mutated")


@pytest.mark.slow
@settings(max_examples=50)
@given(changes=edits)
def test_a_result_with_random_leaves_changed_loads_and_draws_or_is_refused(
    scratch, records, changes
):
    for kind in ("result", "arcs"):
        _loads_or_refuses(scratch, kind, records[kind], changes)


@pytest.mark.slow
@settings(max_examples=50)
@given(changes=edits)
def test_a_log_with_random_leaves_changed_loads_and_draws_or_is_refused(scratch, records, changes):
    _loads_or_refuses(scratch, "log", records["log"], changes)


@pytest.mark.slow
@settings(max_examples=50)
@given(changes=edits)
def test_a_report_with_random_leaves_changed_loads_and_draws_or_is_refused(
    scratch, records, changes
):
    _loads_or_refuses(scratch, "report", records["report"], changes)
