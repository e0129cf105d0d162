"""mrrt.simulate and ``mrrt simulate`` against the core's simulator, checked independently.

Small worlds (30 x 12 m) so that the whole file stays quick: obstacles that stand still give
one plan and no replan; one obstacle scripted to cross the path makes the node replan before
the contact it would otherwise have; the tracker keeps |u| <= U_max and stays on the plan; a
seeded sweep of both planners is re-checked by mrrt.timecheck; logs round-trip; the command's
exit codes and its GIF.
"""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from PIL import Image

import mrrt
from mrrt import cli, timecheck

ROBOT = {"radius": 0.2, "speed": 1.0, "max_angular_speed": 1.0}  # R_min = 1 m


def corridor(moving=(), obstacles=()) -> dict:
    """A 30 x 12 m room, start (2, 6), goal (28, 6)."""
    return {
        "format": "mrrt-scenario/1",
        "name": "corridor",
        "bounds": [0.0, 0.0, 30.0, 12.0],
        "robot": dict(ROBOT),
        "obstacles": [dict(o) for o in obstacles],
        "moving_obstacles": [dict(m) for m in moving],
        "start": [2.0, 6.0],
        "goal": [28.0, 6.0],
    }


STILL = [
    {"center": [10.0, 9.0], "radius": 1.0, "velocity": [0.0, 0.0]},
    {"center": [20.0, 3.0], "radius": 1.5, "velocity": [0.0, 0.0]},
]
# Crosses y = 6 at x = 15 at t = 13 s (up at 0.35 m/s from y = 1.45), when a node driving
# straight at 1 m/s from x = 2 would be there too.
CROSSER = {"center": [15.0, 1.45], "radius": 1.0, "velocity": [0.0, 0.35]}
STATIC = [{"type": "circle", "center": [8.0, 4.0], "radius": 1.0}]
# Three big disks across the room, the outer two on the floor and the middle one on the
# ceiling, so that every way through is an S that turns at about the plan's radius (a shorter
# way round on one side, which tightening would find, does not exist).
SLALOM = [
    {"type": "circle", "center": [6.0, 2.5], "radius": 4.5},
    {"type": "circle", "center": [14.0, 9.5], "radius": 4.5},
    {"type": "circle", "center": [22.0, 2.5], "radius": 4.5},
]


def distance_to_polyline(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    a, b = poly[:-1], poly[1:]
    ab = b - a
    keep = np.sum(ab * ab, axis=1) > 0  # pieces share their ends: drop zero-length segments
    a, ab = a[keep], ab[keep]
    t = np.clip(
        np.einsum("pkd,kd->pk", points[:, None, :] - a[None], ab) / np.sum(ab * ab, axis=1),
        0.0,
        1.0,
    )
    nearest = a[None] + t[..., None] * ab[None]
    return np.min(np.linalg.norm(points[:, None, :] - nearest, axis=2), axis=1)


def plan_polyline(pieces) -> np.ndarray:
    return np.concatenate([p.eval(np.linspace(0.0, 1.0, 60)) for p in pieces])


def test_obstacles_that_stand_still_give_one_plan_and_no_replan():
    scenario = corridor(moving=STILL, obstacles=STATIC)
    log = mrrt.simulate(scenario, planner="mrrt", seed=0)
    assert log.outcome == "reached"
    assert log.replans == []
    assert len(log.plans) == 1 and log.plans[0][0] == 0.0
    # It drove that plan: every sample within the tracking margin of it.
    tol = float(log.config["track_margin"])
    off = distance_to_polyline(log.xy, plan_polyline(log.plans[0][1]))
    assert off.max() <= tol, (off.max(), tol)
    assert log.check(scenario).ok


def test_the_tracker_respects_u_max_and_stays_on_the_plan():
    scenario = corridor(moving=[CROSSER], obstacles=SLALOM)
    log = mrrt.simulate(scenario, planner="mrrt", seed=0)
    assert log.outcome == "reached"
    u_max = ROBOT["max_angular_speed"]
    assert log.max_angular_speed == pytest.approx(u_max)
    assert np.max(np.abs(log.u)) <= u_max + 1e-9
    assert np.max(np.abs(log.u)) > 0.5 * u_max  # it did turn hard: the bound was tested
    # Heading changes between samples agree with the logged u (theta' = u, Eq. 9).
    dtheta = np.angle(np.exp(1j * np.diff(log.theta)))
    assert np.all(np.abs(dtheta) <= u_max * np.diff(log.t) + 1e-9)
    # Each sample within the tracking margin of the plan in force at its time.
    tol = float(log.config["track_margin"])
    for (t0, pieces), t1 in zip(log.plans, [p[0] for p in log.plans[1:]] + [np.inf]):
        if not pieces:
            continue
        mine = (log.t >= t0) & (log.t < t1)
        if mine.any():
            off = distance_to_polyline(log.xy[mine], plan_polyline(pieces))
            assert off.max() <= tol, (t0, off.max(), tol)


def test_a_crossing_obstacle_causes_a_replan_before_contact_and_no_collision():
    scenario = corridor(moving=[CROSSER])
    # Without replanning: straight at 1 m/s, the node would touch the crosser at about 13 s.
    t = np.arange(0.0, 26.01, 0.1)
    blind = (t, np.column_stack([2.0 + t, np.full_like(t, 6.0)]), 0.2, 1.0)
    (crash,) = timecheck.check_tracks(
        [blind, *timecheck.moving_obstacle_tracks(scenario, t)], pairs="first"
    )
    assert 10.0 < crash.t0 < 13.0
    log = mrrt.simulate(scenario, planner="mrrt", seed=0)
    assert log.replans, "no replan"
    assert log.replans[0]["t"] < crash.t0
    assert log.outcome == "reached"
    assert [c for c in log.contacts if not c["unavoidable"]] == []
    report = log.check(scenario)
    assert report.ok, report.verdict()


def sweep_scenario(k: int) -> dict:
    rng = np.random.default_rng(1000 + k)
    moving = []
    for _ in range(4):
        speed = rng.uniform(0.2, 1.0)
        heading = rng.uniform(0, 2 * np.pi)
        moving.append(
            {
                "center": [float(rng.uniform(6, 24)), float(rng.uniform(1.5, 10.5))],
                "radius": float(rng.uniform(0.4, 0.9)),
                "velocity": [float(speed * np.cos(heading)), float(speed * np.sin(heading))],
            }
        )
    return corridor(moving=moving, obstacles=STATIC)


@pytest.mark.parametrize("planner", ["mrrt", "rrt"])
def test_independent_check_of_a_seeded_sweep(planner):
    failures = []
    for k in range(10):
        scenario = sweep_scenario(k)
        log = mrrt.simulate(scenario, planner=planner, seed=k)
        report = log.check(scenario)
        if not report.ok:
            failures.append((k, log.outcome, report.verdict()))
        # The simulator's own account agrees: an avoidable contact is a collision.
        avoidable = [c for c in log.contacts if not c["unavoidable"]]
        assert (log.outcome == "collision") == bool(avoidable), (k, log.outcome, avoidable)
    assert failures == []


def test_same_seed_same_run():
    scenario = corridor(moving=[CROSSER])
    a = mrrt.simulate(scenario, planner="rrt", seed=3)
    b = mrrt.simulate(scenario, planner="rrt", seed=3)
    np.testing.assert_array_equal(a.xy, b.xy)
    assert [r["t"] for r in a.replans] == [r["t"] for r in b.replans]


def test_log_round_trip(tmp_path):
    log = mrrt.simulate(corridor(moving=[CROSSER]), seed=0)
    log.save(tmp_path / "log.json")
    again = mrrt.SimLog.load(tmp_path / "log.json")
    assert again == log
    assert json.loads((tmp_path / "log.json").read_text())["format"] == "mrrt-sim/1"
    assert again.check().ok  # from the file alone: the log holds its scenario


def test_bad_parameters_and_scenarios_name_the_field():
    with pytest.raises(mrrt.ParameterError, match="horizon_s"):
        mrrt.simulate(corridor(), horizon_s=-1.0)
    bad = corridor(moving=[{"center": [15.0, 6.0], "radius": -1.0, "velocity": [0, 0]}])
    with pytest.raises(mrrt.ScenarioError, match=r"moving_obstacles\[0\]\.radius"):
        mrrt.simulate(bad)


# --- The command line -------------------------------------------------------------------------


@pytest.fixture
def crossing_file(tmp_path):
    path = tmp_path / "crossing.json"
    path.write_text(json.dumps(corridor(moving=[CROSSER])))
    return path


@pytest.mark.cli
def test_cli_reached_writes_log_and_gif(tmp_path, crossing_file, capsys):
    gif, out = tmp_path / "run.gif", tmp_path / "log.json"
    status = cli.main(
        [
            "simulate", str(crossing_file), "--seed", "0", "--gif", str(gif), "--out", str(out),
            "--frames", "24",
        ]
    )  # fmt: skip
    text = capsys.readouterr().out
    assert status == 0, text
    for word in ("reached", "replans", "latency median", "min clearance", "check", "ok"):
        assert word in text
    assert mrrt.SimLog.load(out).outcome == "reached"
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames >= 24


@pytest.mark.cli
def test_cli_not_reached_exits_1(crossing_file, capsys):
    assert cli.main(["simulate", str(crossing_file), "--set", "t_max=3", "-q"]) == 1
    assert capsys.readouterr().out == ""


@pytest.mark.cli
@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (["--set", "horizon_s=-1"], "horizon_s"),
        (["--set", "no_such_param=1"], "no_such_param"),
        (["--gif", "anim.png"], "--gif"),
        (["--planner", "nope"], "planner"),
        (["--moving", "3"], "--moving"),
    ],
)
def test_cli_bad_input_exits_2_with_one_line(crossing_file, capsys, argv, field):
    assert cli.main(["simulate", str(crossing_file), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and field in err, err


@pytest.mark.cli
def test_cli_bad_scenario_file_exits_2(tmp_path, capsys):
    data = corridor(moving=[copy.deepcopy(CROSSER)])
    data["moving_obstacles"][0]["velocity"] = [float("nan"), 0.0]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    assert cli.main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "moving_obstacles[0].velocity" in err, err


@pytest.mark.cli
def test_cli_params_simulate_lists_the_simulator_parameters(capsys):
    assert cli.main(["params", "simulate"]) == 0
    text = capsys.readouterr().out
    for name in ("control_hz", "horizon_s", "margin0"):
        assert name in text


@pytest.mark.cli
def test_cli_mp4_without_ffmpeg_is_refused_before_running(crossing_file, tmp_path, capsys):
    from mrrt import animate

    if animate.has_ffmpeg():
        pytest.skip("ffmpeg is installed here: MP4s are written")
    assert cli.main(["simulate", str(crossing_file), "--mp4", str(tmp_path / "a.mp4")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--mp4" in err and "ffmpeg" in err
    assert not (tmp_path / "a.mp4").exists()


@pytest.mark.cli
@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (["--map", "nope"], "--map"),
        (["--moving", "5000"], "--moving"),
        (["--max-speed", "-1"], "--max-speed"),
    ],
)
def test_cli_bad_built_in_world_names_the_flag(capsys, argv, field):
    assert cli.main(["simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"error: {field}:" in err, err
