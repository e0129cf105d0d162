"""Sensor-network missions (mrrt wsn) against oracles that share no code with the core:
brute-force assignment, hand-computed coverage, mrrt.timecheck for the joint execution and the
numpy clearance check of conftest for every path."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mrrt
from conftest import clearance, dense_points
from mrrt import cli, timecheck
from mrrt.wsn import WsnReport, check_report, coverage_bracket

# --- assignment ----------------------------------------------------------------------------------


def _brute(cost):
    """(pairs matched, least total) over every way of matching rows to distinct columns."""
    n, m = len(cost), len(cost[0])
    best = (0, 0.0)
    for cols in itertools.product([None, *range(m)], repeat=n):
        used = [c for c in cols if c is not None]
        if len(set(used)) != len(used):
            continue
        if any(c is not None and cost[i][c] is None for i, c in enumerate(cols)):
            continue
        score = (len(used), sum(cost[i][c] for i, c in enumerate(cols) if c is not None))
        if score[0] > best[0] or (score[0] == best[0] and score[1] < best[1]):
            best = score
    return best


@given(
    st.integers(1, 4).flatmap(
        lambda n: st.integers(1, 4).flatmap(
            lambda m: st.lists(
                st.lists(st.one_of(st.none(), st.floats(0, 100)), min_size=m, max_size=m),
                min_size=n,
                max_size=n,
            )
        )
    )
)
def test_assignment_equals_brute_force(cost):
    got = mrrt.assign(cost)
    assert len(got) == len(cost)
    used = [c for c in got if c is not None]
    assert len(set(used)) == len(used)
    total = sum(cost[i][c] for i, c in enumerate(got) if c is not None)
    pairs, best = _brute(cost)
    assert len(used) == pairs
    assert total == pytest.approx(best, abs=1e-9)


# --- coverage ------------------------------------------------------------------------------------

BOX = [0.0, 0.0, 20.0, 10.0]


def _lens(r1, r2, d):
    a1 = math.acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1))
    a2 = math.acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2))
    k = (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)
    return r1 * r1 * a1 + r2 * r2 * a2 - 0.5 * math.sqrt(k)


@pytest.mark.parametrize(
    ("discs", "area"),
    [
        ([[6, 5, 3]], math.pi * 9),  # inside
        ([[0, 5, 2]], math.pi * 2),  # half, left edge
        ([[12, 10, 2]], math.pi * 2),  # half, top edge
        ([[20, 0, 3]], math.pi * 9 / 4),  # quarter, corner
        ([[0, 10, 1.5]], math.pi * 2.25 / 4),  # quarter, corner
        ([[5, 5, 2], [7, 5, 2]], 2 * math.pi * 4 - _lens(2, 2, 2)),  # lens
        ([[5, 5, 3], [7.5, 4, 1.5]], math.pi * (9 + 2.25) - _lens(3, 1.5, math.hypot(2.5, 1))),
        ([[3, 3, 1], [10, 5, 2], [16, 6, 1.5]], math.pi * (1 + 4 + 2.25)),  # disjoint
        ([[10, 5, 100]], 200.0),  # covers everything
    ],
)
def test_coverage_equals_hand_computed_values(discs, area):
    assert mrrt.coverage(discs, BOX) == pytest.approx(area / 200.0, rel=1e-12, abs=1e-15)
    lo, hi = coverage_bracket(np.asarray(discs, float), BOX, strips=4000)
    assert lo <= area / 200.0 <= hi + 1e-12


@given(st.lists(st.tuples(st.floats(-3, 23), st.floats(-3, 13), st.floats(0.2, 6)), max_size=12))
def test_exact_coverage_lies_in_the_independent_bracket(discs):
    exact = mrrt.coverage(discs, BOX)
    lo, hi = coverage_bracket(np.asarray(discs, float).reshape(-1, 3), BOX, strips=2000)
    assert lo - 1e-12 <= exact <= hi + 1e-12
    assert hi - lo < 0.02


# --- two nodes, one gap --------------------------------------------------------------------------


def gap_scenario() -> dict:
    """A 40 m x 20 m field cut by a wall at x = 20 with a single 1 m gap at y = 10 (one node at a
    time: two side by side need about 1.0 m between the edges plus their margins), static nodes
    covering the left half only, and two mobile nodes the same distance from the gap."""
    wall = [*np.arange(11.5, 21.0, 1.8), *np.arange(8.5, -1.0, -1.8)]
    return {
        "format": "mrrt-scenario/1",
        "name": "gap",
        "bounds": [0, 0, 40, 20],
        "robot": {"radius": 0.2, "speed": 1.0},
        "obstacles": [{"type": "circle", "center": [20.0, float(y)], "radius": 1.0} for y in wall],
        "static_nodes": {
            "radius": 0.1,
            "sensing_radius": 4.0,
            "positions": [[x, y] for x in (3.0, 9.0, 15.0) for y in (3.0, 10.0, 17.0)],
        },
        "mobile_nodes": {"radius": 0.2, "sensing_radius": 4.0, "positions": [[14, 6], [14, 14]]},
        "start": [1, 1],
        "goal": [2, 2],
    }


@pytest.fixture(scope="module")
def gap_report() -> WsnReport:
    return mrrt.wsn_mission(gap_scenario())


def test_two_nodes_through_one_gap_do_not_collide_and_one_waits(gap_report):
    r = gap_report.to_dict()
    assert all(n["status"] == "moved" for n in r["nodes"])
    assert all(x > 21 for x, _ in r["targets"]), "both targets lie beyond the wall"
    waits = [n["wait"] for n in r["nodes"]]
    assert max(waits) > 0 and min(waits) == 0.0, waits
    tracks = [
        (np.asarray(tr)[:, 0], np.asarray(tr)[:, 1:], r["node_radius"], r["speed"])
        for tr in r["trajectories"]
    ]
    assert timecheck.check_tracks(tracks, pairs="all") == []
    # Without the wait the same paths would collide: the check can fail.
    waiting = int(np.argmax(waits))
    xy = np.asarray(r["trajectories"][waiting])[:, 1:]
    moving = xy[np.r_[True, np.any(np.diff(xy, axis=0) != 0, axis=1)]]
    t = np.arange(len(moving)) * r["time_step"]
    rushed = list(tracks)
    rushed[waiting] = (t, moving, r["node_radius"], r["speed"])
    assert [c.kind for c in timecheck.check_tracks(rushed, pairs="all")] == ["pair"]
    assert gap_report.check().ok, gap_report.check().problems


# --- the default mission -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def default_report() -> WsnReport:
    return mrrt.wsn_mission(mrrt.Scenario.paper_default(0, map="wsn"))


def test_default_mission_passes_the_independent_checks(default_report):
    r = default_report.to_dict()
    assert r["coverage_before"] > r["coverage_after_failure"]
    assert r["coverage_after_repair"] > r["coverage_after_failure"]
    check = default_report.check()
    assert check.ok, check.problems
    for lo_hi in check.coverage.values():
        assert lo_hi[2] - lo_hi[1] < 1e-3
    # Every path clear of the obstacles, the static nodes and the other mobile nodes at their
    # starts and targets (assumption 1), by conftest's numpy check.
    s = r["scenario"]
    starts = s["mobile_nodes"]["positions"]
    for i, node in enumerate(r["nodes"]):
        assert node["status"] == "moved"
        others = [p for k, p in enumerate(starts) if k != i]
        others += [p for k, p in enumerate(r["targets"]) if k != node["target"]]
        world = dict(s, robot={"radius": r["node_radius"]})
        world["mobile_nodes"] = {"radius": r["node_radius"], "positions": others}
        assert clearance(dense_points(node["pieces"]), world) > 0
        assert node["energy"] == pytest.approx(
            node["length"] + r["params"]["turn_weight"] * node["turning"]
        )
        assert node["length"] == pytest.approx(r["cost_matrix"][i][node["target"]])


def test_report_round_trips_and_is_seeded(tmp_path, default_report):
    path = tmp_path / "report.json"
    default_report.save(path)
    back = WsnReport.load(path)
    assert back == default_report
    assert check_report(json.loads(path.read_text()), strips=2000).ok
    again = mrrt.wsn_mission(mrrt.Scenario.paper_default(0, map="wsn")).to_dict()
    mine = default_report.to_dict()
    for key in ("timing",):
        again.pop(key)
        mine.pop(key)
    assert again == mine


def test_a_tampered_report_fails_the_check(default_report):
    rec = default_report.to_dict()
    rec["coverage_after_repair"] += 0.01
    assert any("coverage_after_repair" in p for p in check_report(rec, strips=2000).problems)
    rec = default_report.to_dict()
    rec["failed"] = rec["failed"][1:]
    assert any(p.startswith("failed:") for p in check_report(rec, strips=2000).problems)
    rec = default_report.to_dict()
    tr = rec["trajectories"][1]
    rec["trajectories"][1] = [tr[0], *rec["trajectories"][0][1:]]  # jump onto node 0's path
    assert not check_report(rec, strips=2000).ok


# --- scenario fields and the command line --------------------------------------------------------


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["static_nodes"].pop("sensing_radius"), "static_nodes.sensing_radius"),
        (lambda d: d.update(failures={"nodes": [3, 300]}), "failures.nodes[1]"),
        (lambda d: d.update(failures={"nodes": [3, 3]}), "failures.nodes[1]"),
        (lambda d: d.update(failures={"count": 500, "seed": 1}), "failures.count"),
        (lambda d: d.update(failures={"count": 2, "nodes": [1]}), "failures"),
        (lambda d: d["static_nodes"].update(sensing_radius=-1), "static_nodes.sensing_radius"),
        (lambda d: d["mobile_nodes"].update(positions=[]), "mobile_nodes.positions"),
        (
            lambda d: d["mobile_nodes"]["positions"].__setitem__(1, d["obstacles"][0]["center"]),
            "mobile_nodes.positions[1]",
        ),
    ],
)
def test_bad_mission_input_exits_2_naming_the_field(tmp_path, capsys, edit, field):
    d = mrrt.Scenario.paper_default(0, map="wsn").to_dict()
    edit(d)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d))
    assert cli.main(["wsn", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field + ":" in err[0], err


def test_bad_parameter_exits_2(capsys):
    assert cli.main(["wsn", "--set", "time_step=0.5"]) == 2
    assert "time_step" in capsys.readouterr().err
    assert cli.main(["wsn", "--set", "nonsense=1"]) == 2
    assert "unknown parameter for wsn" in capsys.readouterr().err


def test_failures_drawn_with_a_seed_are_seeded():
    d = mrrt.Scenario.paper_default(0, map="wsn").to_dict()
    d["failures"] = {"count": 5, "seed": 9}
    a = mrrt.wsn_mission(d, candidate_spacing=4.0).failed
    assert a == mrrt.wsn_mission(d, candidate_spacing=4.0).failed and len(set(a)) == 5
    d["failures"] = {"nodes": [7, 2]}
    assert mrrt.wsn_mission(d, candidate_spacing=4.0).failed == [2, 7]


def test_cli_prints_the_mission_and_writes_files(tmp_path, capsys):
    out, fig = tmp_path / "r.json", tmp_path / "f.png"
    assert cli.main(["wsn", "--out", str(out), "--plot", str(fig), "--check"]) == 0
    printed = capsys.readouterr().out
    for needle in ("after failure", "after repair", "node 4", "energy", "check           passed"):
        assert needle in printed
    assert WsnReport.load(out).coverage_after_repair > 0
    assert fig.stat().st_size > 10_000
    specs = {s["name"] for s in mrrt.wsn_param_specs()}
    assert {"candidate_spacing", "turn_weight", "priority", "step"} <= specs


def test_cli_is_the_installed_command():
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "wsn", "--help"], capture_output=True, text=True, timeout=60
    )
    assert p.returncode == 0 and "--world-seed" in p.stdout


def test_docstring_examples():
    import doctest

    import mrrt.wsn

    failures, tried = doctest.testmod(mrrt.wsn, optionflags=doctest.ELLIPSIS)
    assert tried > 0 and failures == 0


def test_docs_list_every_mission_parameter():
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[2] / "docs" / "wsn.md").read_text()
    mission = {s["name"] for s in mrrt.wsn_param_specs()} - {
        s["name"] for s in mrrt.param_specs("mrrt")
    }
    assert mission >= {"candidate_spacing", "turn_weight", "priority", "time_step"}
    for name in mission:
        assert f"| `{name}` |" in doc, name


def test_scenario_keyword_constructor_takes_the_mission_fields():
    s = mrrt.Scenario(
        bounds=[0, 0, 10, 10],
        start=[1, 1],
        goal=[9, 9],
        static_nodes={"sensing_radius": 3, "positions": [[2, 2], [8, 8]]},
        mobile_nodes={"positions": [[5, 5]]},
        failures={"nodes": [1]},
    )
    assert s.failures == {"nodes": [1]}
    assert s.static_nodes["sensing_radius"] == 3.0
    r = mrrt.wsn_mission(s, candidate_spacing=0.5)
    assert r.failed == [1]
    # One disc of radius 3 at (2, 2) inside [0, 10]^2 (it pokes out on two sides).
    assert r.coverage_after_failure == pytest.approx(mrrt.coverage([[2, 2, 3]], [0, 0, 10, 10]))
    assert r.coverage_after_repair > r.coverage_after_failure
    with pytest.raises(mrrt.ScenarioError, match=r"failures\.nodes\[0\]"):
        mrrt.Scenario(
            bounds=[0, 0, 10, 10],
            start=[1, 1],
            goal=[9, 9],
            static_nodes={"positions": [[2, 2]]},
            failures={"nodes": [4]},
        )


# --- a mission on an occupancy grid --------------------------------------------------------------


def room_mission() -> dict:
    """MovingAI's room-64-64-8 (8 m rooms, 1 m doors): a static node near each room's corner,
    the nine in the top-right rooms failed, three mobile nodes in the bottom-left rooms."""
    path = str(Path(__file__).resolve().parents[2] / "examples/maps/movingai/room-64-64-8.map")
    cells, _, _ = timecheck.static_grid({"grid": {"file": path}})
    h = cells.shape[0]

    def snap(x: int, y: int) -> list[float]:
        near = sorted(
            itertools.product(range(-3, 4), repeat=2), key=lambda d: abs(d[0]) + abs(d[1])
        )
        for dx, dy in near:
            c, r = x + dx, h - 1 - (y + dy)
            if 1 <= c < 63 and 1 <= r < 63 and not cells[r - 1 : r + 2, c - 1 : c + 2].any():
                return [x + dx + 0.5, y + dy + 0.5]
        raise AssertionError((x, y))

    statics = [snap(8 * i + 3, 8 * j + 3) for i in range(8) for j in range(8)]
    mobiles = [snap(5, 5 + 8 * k) for k in range(3)]
    return {
        "format": "mrrt-scenario/1",
        "name": "rooms",
        "bounds": [0, 0, 64, 64],
        "robot": {"radius": 0.2, "speed": 1.0},
        "grid": {"file": path},
        "static_nodes": {"radius": 0.1, "sensing_radius": 5.0, "positions": statics},
        "mobile_nodes": {"radius": 0.2, "positions": mobiles},
        "failures": {"nodes": [k for k, (x, y) in enumerate(statics) if x > 40 and y > 40]},
    }


def test_a_mission_on_a_grid_map_passes_the_independent_checks(tmp_path):
    report = mrrt.wsn_mission(room_mission())
    r = report.to_dict()
    assert [n["status"] for n in r["nodes"]] == ["moved"] * 3
    assert all(x > 40 and y > 40 for x, y in r["targets"])
    # The free coverage counts the blocked cells out: repaired above failed, and the report's
    # values inside the brackets of check_report, which reads the cells itself.
    assert r["free_coverage"][2] > r["free_coverage"][1] + 0.03
    check = report.check()
    assert check.ok, check.problems
    assert {"free_coverage[0]", "free_coverage[2]"} <= set(check.coverage)
    # Every trajectory sample keeps the node radius from every blocked cell (numpy here).
    cells, res, (ox, oy) = timecheck.static_grid(r["scenario"])
    rows, cols = np.nonzero(cells)
    x0 = ox + cols * res
    y0 = oy + (cells.shape[0] - 1 - rows) * res
    for traj in r["trajectories"]:
        xy = np.asarray(traj)[::5, 1:]
        dx = np.maximum(np.maximum(x0[None] - xy[:, :1], xy[:, :1] - x0[None] - res), 0)
        dy = np.maximum(np.maximum(y0[None] - xy[:, 1:], xy[:, 1:] - y0[None] - res), 0)
        assert np.hypot(dx, dy).min() >= r["node_radius"] - 1e-9
    # A cell blocked under a node's way (the map given inline with it) fails the check: the
    # check reads the cells, and can fail.
    bad = report._full_record()
    _, x, y = bad["trajectories"][0][len(bad["trajectories"][0]) // 2]
    cells[cells.shape[0] - 1 - int(y), int(x)] = True
    rows = ["".join("#" if c else "." for c in row) for row in cells]
    bad["scenario"]["grid"] = {"rows": rows, "resolution": 1.0, "origin": [0.0, 0.0]}
    problems = check_report(bad, strips=2000).problems
    assert any(p.startswith("contact: cell 0") for p in problems), problems
    from mrrt import plot_wsn

    out = tmp_path / "rooms.png"
    plot_wsn.save(out, report)
    assert out.stat().st_size > 20_000


# --- a mission among polygons --------------------------------------------------------------------

WALLS = [
    [[[20, 0], [21, 0], [21, 9], [20, 9]]],
    [[[20, 11], [21, 11], [21, 20], [20, 20]]],
    [[[28, 2], [33, 3], [29, 6]]],
    [
        [[36, 11], [39.5, 11], [39.5, 15], [36, 15]],
        [[37, 12], [37, 14], [38.5, 14], [38.5, 12]],
    ],
]


def polygon_mission(polygons: dict) -> dict:
    """A wall with one door (two rectangles) between the working nodes and the failed ones, a
    triangle and a square with a square hole in the far room."""
    statics = [[x, y] for x in (4, 11, 17, 26, 34) for y in (4, 10, 16)]
    return {
        "format": "mrrt-scenario/1",
        "name": "door",
        "bounds": [0, 0, 40, 20],
        "robot": {"radius": 0.2, "speed": 1.0},
        "polygons": polygons,
        "static_nodes": {"radius": 0.1, "sensing_radius": 4.0, "positions": statics},
        "mobile_nodes": {"radius": 0.2, "positions": [[8, 7], [8, 13]]},
        "failures": {"nodes": list(range(9, 15))},
    }


def test_a_mission_among_polygons_passes_the_independent_checks(tmp_path):
    import shapely

    report = mrrt.wsn_mission(polygon_mission({"shapes": WALLS}))
    r = report.to_dict()
    assert any(n["status"] == "moved" for n in r["nodes"])
    assert all(x > 21 for x, _ in r["targets"])
    assert r["free_coverage"][2] > r["free_coverage"][1] + 0.02
    check = report.check()
    assert check.ok, check.problems
    assert {"free_coverage[0]", "free_coverage[2]"} <= set(check.coverage)
    # The brackets are shapely's polygon areas: narrow, and the exact value inside.
    got, lo, hi = check.coverage["free_coverage[2]"]
    assert lo <= got <= hi and hi - lo < 2e-3
    # Every trajectory sample keeps the node radius from the polygons (shapely here).
    union = shapely.union_all([shapely.Polygon(p[0], p[1:]) for p in WALLS])
    for traj in r["trajectories"]:
        pts = shapely.points(np.asarray(traj)[:, 1:])
        assert not shapely.intersects(union, pts).any()
        assert shapely.distance(union, pts).min() >= r["node_radius"] - 1e-9
    # A polygon laid across a node's way fails the check, and a free coverage moved by 1 % too:
    # the check reads the polygons, and can fail.
    bad = report._full_record()
    _, x, y = bad["trajectories"][0][len(bad["trajectories"][0]) // 2]
    block = [[[x - 0.3, y - 0.3], [x + 0.3, y - 0.3], [x + 0.3, y + 0.3], [x - 0.3, y + 0.3]]]
    bad["scenario"]["polygons"] = {"shapes": [*WALLS, block]}
    problems = check_report(bad, strips=2000).problems
    assert any(p.startswith("contact: polygon 0") for p in problems), problems
    moved = report._full_record()
    moved["free_coverage"][2] += 0.01
    problems = check_report(moved, strips=2000).problems
    assert any(p.startswith("free_coverage[2]") for p in problems), problems
    from mrrt import plot_wsn

    out = tmp_path / "door.png"
    plot_wsn.save(out, report)
    assert out.stat().st_size > 20_000


def test_cli_takes_a_mission_file_naming_a_polygon_file_beside_it(tmp_path, capsys):
    features = [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": p}}
        for p in WALLS
    ]
    (tmp_path / "walls.geojson").write_text(
        json.dumps({"type": "FeatureCollection", "features": features})
    )
    mission = tmp_path / "door.json"
    mission.write_text(json.dumps(polygon_mission({"file": "walls.geojson"})))
    assert cli.main(["wsn", str(mission), "--check"]) == 0
    assert "check           passed" in capsys.readouterr().out
    # A grid beside the polygons is refused, naming the field.
    both = polygon_mission({"file": "walls.geojson"})
    both["grid"] = {"rows": ["." * 40] * 20, "resolution": 1.0, "origin": [0, 0]}
    mission.write_text(json.dumps(both))
    assert cli.main(["wsn", str(mission)]) == 2
    assert "polygons" in capsys.readouterr().err
