"""One time limit bounds the whole search: a tiny step makes every CONNECT march long, and the
fallback without the clearance margin shares what is left of the limit."""

from __future__ import annotations

import time

import numpy as np
import pytest

import mrrt


@pytest.mark.parametrize(
    ("planner", "extra"),
    [
        ("rrt_connect", {}),
        ("mrrt", {"try_direct": False, "guide": False}),
        ("rrt", {"connect": True}),
    ],
)
def test_a_tiny_step_still_ends_at_the_time_limit(planner, extra):
    s = mrrt.Scenario.paper_default(seed=1, map="hundred")
    t0 = time.perf_counter()
    r = mrrt.plan(s, planner=planner, step=1e-5, time_limit=0.3, **extra)
    wall = time.perf_counter() - t0
    assert r.status == "timeout"
    # The search stops within a few clock reads of the limit (generous for a loaded machine).
    assert r.timing["search"] < 0.3 + 0.5 and wall < 3.0, (r.timing, wall)


@pytest.mark.cli
@pytest.mark.parametrize(
    "command",
    [
        ["plan", "--map", "hundred", "--planner", "rrt_connect", "--set", "step=1e-4",
         "--set", "time_limit=600"],
        ["plan", "--map", "hundred", "--set", "try_direct=false", "--set", "guide=false",
         "--set", "step=1e-4",
         "--set", "time_limit=600"],
        ["bench", "--out", "{tmp}/b", "--maps", "series1", "--seeds", "2000", "--ompl", "none"],
        ["reproduce", "--out", "{tmp}/r", "--reps", "1000"],
        ["simulate", "examples/crossing.json", "--set", "control_hz=1000", "--set",
         "t_max=1400", "--set", "stuck_s=1000000", "--set", "speed=0.001", "--set",
         "max_log_numbers=10000000", "--out", "{tmp}/log.json"],
    ],
    ids=["rrt_connect", "mrrt", "bench", "reproduce", "simulate"],
)  # fmt: skip
def test_ctrl_c_stops_a_long_search_at_once(command, tmp_path):
    import signal
    import subprocess
    import sys

    p = subprocess.Popen(
        [sys.executable, "-m", "mrrt", *(a.format(tmp=tmp_path) for a in command)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(2.0)  # well into the search (imports and world building take < 1 s)
    assert p.poll() is None, p.communicate()
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    waited = time.perf_counter() - t0
    assert p.returncode == 130, (p.returncode, err)
    assert err.strip().splitlines() == [f"mrrt {command[0]}: interrupted"], err
    assert waited < 1.0, waited
    # Nothing half-written: no temporary file anywhere under the outputs.
    assert not [f for f in tmp_path.rglob("*") if f.name.endswith(".tmp")]


@pytest.mark.cli
def test_bench_stops_at_its_wall_time_in_one_line(tmp_path, capsys):
    from mrrt.cli import main

    t0 = time.perf_counter()
    code = main(
        ["bench", "--out", str(tmp_path / "b"), "--maps", "series1", "--seeds", "2000",
         "--ompl", "none", "--wall-time", "1", "-q"]
    )  # fmt: skip
    wall = time.perf_counter() - t0
    err = capsys.readouterr().err
    assert code == 1, err
    assert err.count("\n") == 1 and "wall-clock limit of 1 s" in err, err
    # The runs under way finish (each within its own 2 s limit); none starts after.
    assert wall < 1 + 2 * 2 + 1.5, wall


@pytest.mark.cli
@pytest.mark.parametrize("command", ["bench", "reproduce"])
def test_the_command_ends_at_its_wall_time_counted_from_the_process_start(tmp_path, command):
    """The command's thread is watched: at the limit the process ends with one line, not
    after the runs under way (generous slack for a busy machine; the floor is 10 % + 0.5 s)."""
    import subprocess
    import sys

    argv = [sys.executable, "-m", "mrrt", command, "--out", str(tmp_path / "o"),
            "--wall-time", "2"]  # fmt: skip
    # Workloads far longer than the limit, however fast the plans get.
    if command == "bench":
        argv += ["--maps", "series1,walls", "--seeds", "2000", "--ompl", "none"]
    else:
        argv += ["--reps", "1000"]
    t0 = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    wall = time.perf_counter() - t0
    assert done.returncode == 1, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "wall-clock limit of 2 s" in lines[0], done.stderr
    assert wall < 2 * 1.1 + 0.5 + 1.0, wall
    assert not [f for f in tmp_path.rglob("*") if f.name.endswith(".tmp")]


def test_a_simulation_whose_log_cannot_fit_is_refused_before_it_runs():
    s = mrrt.Scenario.load("examples/crossing.json")
    t0 = time.perf_counter()
    with pytest.raises(mrrt.ParameterError, match="t_max, control_hz: a run of t_max 1000000 s"):
        mrrt.simulate(s, control_hz=1000, t_max=1e6, stuck_s=1e6)
    assert time.perf_counter() - t0 < 1.0


def test_a_simulation_ends_at_its_wall_time_with_its_log():
    s = mrrt.Scenario.load("examples/crossing.json")
    t0 = time.perf_counter()
    log = mrrt.simulate(s, control_hz=1000, t_max=1400, stuck_s=1e6, speed=0.001,
                        wall_time_s=0.3, max_log_numbers=10_000_000)  # fmt: skip
    assert log.outcome == "wall_time"
    assert 0 < log.t[-1] < 1400
    assert time.perf_counter() - t0 < 0.3 + 1.0  # the run, then handing its log over


def test_the_simulate_command_keeps_its_check_and_log_inside_its_wall_time(tmp_path):
    """The run stops early enough for the independent check and the log's writing, whose
    cost grows with the log, to end inside wall_time_s too (generous slack for a busy
    machine: before, the same command took 12 s)."""
    import subprocess
    import sys

    out = tmp_path / "log.json"
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "mrrt", "simulate", "examples/crossing.json", "--out", str(out),
         "--set", "control_hz=1000", "--set", "t_max=1400", "--set", "stuck_s=1000000",
         "--set", "speed=0.001", "--set", "wall_time_s=1", "--set", "max_log_numbers=10000000"],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    elapsed = time.perf_counter() - t0
    assert done.returncode == 1, done.stderr
    assert "wall_time" in done.stdout and done.stderr == ""
    assert len(mrrt.SimLog.load(out).t) > 1000
    assert elapsed < 1.0 * 1.1 + 0.5 + 1.5


def test_a_mission_past_its_wall_time_is_refused_naming_the_limit():
    with pytest.raises(mrrt.ParameterError, match="wall_time_s: the mission passed"):
        # Plans too slow for the limit (a tiny step, no direct try): cut short, they are no
        # answer, and the mission is refused however fast the machine.
        mrrt.wsn_mission(
            mrrt.Scenario.load("examples/field.yaml"), wall_time_s=0.01, try_direct=False,
            step=1e-4,
        )  # fmt: skip


def test_a_node_that_never_moves_is_charged_with_no_contact():
    # At 100 m/s and 10 Hz no plan is safe, so the node stands still for the whole run; the
    # check must not take it to have moved 10 m between samples.
    log = mrrt.simulate(mrrt.Scenario.load("examples/crossing.json"), speed=100.0, t_max=20.0)
    assert np.all(log.xy == log.xy[0])
    assert log.check().ok, log.check().verdict()


def test_a_mission_without_the_time_to_hand_its_trajectories_over_is_refused():
    t0 = time.perf_counter()
    with pytest.raises(mrrt.ParameterError, match=r"wall_time_s: the mission took .* hand over"):
        mrrt.wsn_mission(
            "examples/field.yaml", time_step=0.001, speed=0.05, wall_time_s=0.5,
            wall_time_per_number_us=1000.0,
        )  # fmt: skip
    assert time.perf_counter() - t0 < 0.5 + 1.0


def test_mission_trajectories_come_as_arrays_and_write_as_the_format_says():
    import json

    from mrrt import _core

    record, tracks = _core.wsn(mrrt.Scenario.load("examples/field.yaml").to_dict())
    assert record["trajectories"] == [] and len(tracks) == len(record["nodes"])
    arrays = [np.frombuffer(b, dtype=np.float64).reshape(-1, 3) for b in tracks]
    assert all(a[0, 0] == 0.0 and np.all(np.diff(a[:, 0]) > 0) for a in arrays)
    table = np.array([[0.0, 1.5, -2.0], [0.05, 1e-7, 3.0]])
    assert json.loads(_core.rows_json(table.tobytes(), 3)) == table.tolist()
    assert json.loads(_core.rows_json(b"", 3)) == []
    with pytest.raises(mrrt.ParameterError, match="finite numbers only"):
        _core.rows_json(np.array([[0.0, np.inf, 1.0]]).tobytes(), 3)
    with pytest.raises(mrrt.ParameterError, match="rows of 3"):
        _core.rows_json(table.tobytes()[:-8], 3)
    report = mrrt.wsn_mission("examples/field.yaml")
    assert mrrt.WsnReport(json.loads(report.to_json())) == report
    assert report.to_dict()["trajectories"] == [a.tolist() for a in arrays]


def test_a_run_at_a_set_speed_is_checked_at_that_speed_not_the_scenarios():
    """A scenario robot of 1000 m/s driven at --set speed=10: the check bounds the motion by
    the speed driven, so a node 10 m from the walls is not charged with touching them."""
    s = mrrt.Scenario.from_dict({
        "format": "mrrt-scenario/1", "bounds": [0, 0, 1000, 1000], "start": [10, 10],
        "goal": [990, 990], "robot": {"speed": 1000},
        "obstacles": [{"type": "circle", "center": [500, 500], "radius": 10}],
        "moving_obstacles": [{"center": [200, 1], "radius": 0.6, "velocity": [0, 0.5]}],
    })  # fmt: skip
    log = mrrt.simulate(s, speed=10, t_max=20)
    assert log.speed == 10 and log.min_clearance > 5
    report = log.check(s)
    assert report.ok, report.verdict()


@pytest.mark.parametrize(
    ("params", "field"),
    [({"raster_cell": 0.01}, "raster_cell"),
     ({"raster_cell": 10, "candidate_spacing": 0.1}, "candidate_spacing"),
     ({"raster_cell": 10, "candidate_spacing": 100}, "bounds")],
)  # fmt: skip
def test_a_mission_whose_grids_cannot_fit_is_refused_before_they_are_made(params, field):
    """A 40 km field: the coverage raster at 1 cm would take 1.5 TB (an abort, before)."""
    data = mrrt.Scenario.load("examples/field.yaml").to_dict()
    data["bounds"] = [0, 0, 40000, 30000]
    t0 = time.perf_counter()
    error = mrrt.ScenarioError if field == "bounds" else mrrt.ParameterError
    with pytest.raises(error, match=rf"^{field}: .* more than"):
        mrrt.wsn_mission(data, **params)
    assert time.perf_counter() - t0 < 1.0


@pytest.mark.cli
@pytest.mark.parametrize(
    "argv",
    [["reproduce", "--reps", "100000000"], ["bench", "--seeds", "100000000"],
     ["bench", "--dynamic", "--reps", "10001"], ["bench", "--grids", "--queries", "10001"]],
)  # fmt: skip
def test_a_benchmark_too_large_to_list_is_refused_before_it_starts(argv, tmp_path, capsys):
    """Its runs are listed up front: 1e8 repetitions took 15.7 GB before any ran."""
    from mrrt.cli import main

    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "at most 10,000" in err, err
    assert not (tmp_path / "o").exists()
