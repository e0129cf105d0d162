"""Polygon obstacles with holes: every planned path checked against the polygons by shapely
(distance of densely sampled path points to the polygons, computed by GEOS), sharing no code
with the core; the loaders' errors; the command line and the plots."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon, box

import mrrt
from mrrt import ScenarioError

ROOT = Path(__file__).resolve().parents[2]
FLOOR = ROOT / "examples" / "maps" / "polygons" / "floor.geojson"

from test_grids import sample  # noqa: E402  (the shared path sampler, numpy only)


def check_path(result, obstacles, radius: float, bounds) -> None:
    """Every sampled point at least `radius` from the obstacles (and never strictly inside
    one), inside the bounds shrunk by the radius: judged by shapely."""
    pts = sample(result.pieces, step=0.01)
    assert np.allclose(pts[0], result.start) and np.allclose(pts[-1], result.goal)
    points = shapely.points(pts)
    d = shapely.distance(obstacles, points)
    assert d.min() >= radius - 1e-9, f"a point is {d.min()} from a polygon (radius {radius})"
    assert not shapely.contains_properly(obstacles, points).any()
    x0, y0, x1, y1 = bounds
    assert pts[:, 0].min() >= x0 + radius - 1e-9 and pts[:, 0].max() <= x1 - radius + 1e-9
    assert pts[:, 1].min() >= y0 + radius - 1e-9 and pts[:, 1].max() <= y1 - radius + 1e-9


# -- random polygon worlds --------------------------------------------------------------------


def star(rng, cx, cy, size, n):
    t = (np.arange(n) + rng.uniform(0, 0.8, n)) / n * 2 * np.pi
    r = rng.uniform(0.5 * size, size, n)
    return np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)])


@st.composite
def polygon_problems(draw):
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    polys = []
    for _ in range(draw(st.integers(1, 8))):
        cx, cy = rng.uniform(1, 19, 2)
        kind = rng.integers(3)
        if kind == 0:  # a star, sometimes with a hole
            shell = star(rng, cx, cy, rng.uniform(0.8, 3.0), int(rng.integers(3, 9)))
            p = Polygon(shell)
            if rng.random() < 0.5:
                hole = p.centroid.buffer(0.25 * p.length / (2 * np.pi), quad_segs=3)
                if p.contains(hole):
                    p = Polygon(shell, [np.asarray(hole.exterior.coords)[::-1]])
        elif kind == 1:  # a room: a frame with a gap (a shell with a hole, cut open)
            w, h = rng.uniform(2, 6, 2)
            frame = box(cx, cy, cx + w, cy + h).difference(
                box(cx + 0.3, cy + 0.3, cx + w - 0.3, cy + h - 0.3)
            )
            p = frame.difference(box(cx + w / 2 - 0.5, cy - 1, cx + w / 2 + 0.5, cy + 1))
        else:  # two boxes sharing an edge (touching polygons)
            w, h = rng.uniform(0.5, 3, 2)
            polys.append(box(cx, cy, cx + w, cy + h))
            p = box(cx + w, cy, cx + 2 * w, cy + h)
        polys.extend(getattr(p, "geoms", [p]))
    polys = [p for p in polys if p.is_valid and not p.is_empty and p.area > 1e-6]
    if not polys:
        return None
    radius = draw(st.sampled_from([0.0, 0.0, 0.1, 0.35]))
    bounds = (0.0, 0.0, 20.0, 20.0)
    union = shapely.union_all(polys)
    cand = rng.uniform(0.5, 19.5, (400, 2))
    far = shapely.distance(union, shapely.points(cand)) > radius + 1e-3
    inside = (cand.min(axis=1) > radius + 1e-3) & (cand.max(axis=1) < 20 - radius - 1e-3)
    free = cand[far & inside]
    if len(free) < 2:
        return None
    return polys, union, radius, bounds, free[0], free[-1]


@settings(max_examples=200)
@given(
    polygon_problems(),
    st.sampled_from(["mrrt", "rrt", "rrt_connect", "rrt_star", "informed_rrt_star"]),
)
def test_paths_among_random_polygons_keep_the_robot_radius(problem, planner):
    if problem is None:
        return
    polys, union, radius, bounds, start, goal = problem
    s = mrrt.Scenario.from_polygons(
        polys, start=start, goal=goal, robot_radius=radius, bounds=bounds
    )
    r = mrrt.plan(s, planner=planner, seed=0, max_iterations=2000)
    assert r.status in ("exact", "timeout"), r.status
    if r.ok:
        check_path(r, union, radius, bounds)


def test_polygons_combine_with_disks():
    wall = box(9, 0, 10, 8)
    s = mrrt.Scenario.from_polygons(
        [wall], start=[2, 4], goal=[18, 4], robot_radius=0.3, bounds=[0, 0, 20, 10],
        disks=[[9.5, 9.3, 0.5]],
    )  # fmt: skip
    r = mrrt.plan(s, seed=1)
    assert r.ok
    disk = shapely.Point(9.5, 9.3).buffer(0.5, quad_segs=256)
    check_path(r, shapely.union_all([wall, disk]), 0.3 - 1e-4, s.bounds)


def test_the_example_floor_plans_with_every_planner_and_post_processing():
    s = mrrt.Scenario.from_polygons(FLOOR, start=[2, 2], goal=[27, 17], robot_radius=0.25)
    assert s.bounds == (-0.5, -0.5, 30.5, 20.5)  # the file's bbox
    union = shapely.union_all([shapely.Polygon(r[0], r[1:]) for r in s.polygons["shapes"]])
    for planner in ["mrrt", "rrt_connect", "rrt_star", "informed_rrt_star", "rrt"]:
        r = mrrt.plan(s, planner=planner, seed=0, max_iterations=20000)
        assert r.ok, (planner, r.status)
        check_path(r, union, 0.25, s.bounds)
    a, b = (mrrt.plan(s, seed=3) for _ in range(2))
    assert a.length == b.length and np.array_equal(a.sample(50), b.sample(50))


def test_shapely_geometries_and_rings_make_the_same_scenario():
    shell = [(0, 0), (4, 0), (4, 4), (0, 4)]
    hole = [(1, 1), (1, 3), (3, 3), (3, 1)]
    kw = {"start": [2, 2], "goal": [6, 6], "robot_radius": 0.2, "bounds": [-1, -1, 7, 7]}
    a = mrrt.Scenario.from_polygons(Polygon(shell, [hole]), **kw)
    b = mrrt.Scenario.from_polygons([[shell, hole]], **kw)
    c = mrrt.Scenario.from_polygons(MultiPolygon([Polygon(shell, [hole])]), **kw)
    assert a.polygons == b.polygons == c.polygons
    assert len(a.polygons["shapes"][0]) == 2
    # The start lies in the hole: free space, walled in.
    assert mrrt.plan(a, planner="rrt_connect", seed=0, max_iterations=500).status != "exact"
    d = mrrt.Scenario.from_polygons([shell], start=[4.3, 4.3], goal=[-0.3, -0.3], robot_radius=0.2)
    assert [round(v, 3) for v in d.bounds] == [-0.6, -0.6, 4.6, 4.6]  # 5 % of 4 m + 0.4 m


def test_a_scenario_file_names_its_polygon_file_relative_to_itself(tmp_path):
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "w.wkt").write_text("POLYGON((4 0, 5 0, 5 6, 4 6, 4 0))\n")
    sc = tmp_path / "s.yaml"
    sc.write_text(
        "format: mrrt-scenario/1\nbounds: [0, 0, 10, 8]\npolygons: {file: maps/w.wkt}\n"
        "start: [1, 1]\ngoal: [9, 1]\n"
    )
    s = mrrt.Scenario.load(sc)
    r = mrrt.plan(s, seed=0)
    assert r.ok
    check_path(r, box(4, 0, 5, 6), 0.2, s.bounds)


@pytest.mark.parametrize(
    ("body", "name", "field"),
    [
        ("{", "b.geojson", "file: is not valid JSON"),
        ('{"type": "Point", "coordinates": [1, 2]}', "b.geojson", "geometry.type: is Point"),
        ('{"type": "Polygon", "coordinates": [[[0,0],[1,1],[0,0]]]}', "b.geojson",
         "geometry.coordinates[0]: a ring needs at least 3 distinct points"),
        ('{"type": "Polygon", "coordinates": [[[0,0],[2,2],[2,0],[0,2],[0,0]]]}', "b.geojson",
         "geometry.coordinates[0]: the ring crosses"),
        ('{"type": "Polygon", "coordinates": [[[0,0],[2,0],[2,2],[0,2]],[[3,3],[4,3],[4,4]]]}',
         "b.geojson", "geometry.coordinates[1]: this hole is not inside"),
        ('{"type": "Polygon", "coordinates": [[[0,0],[2,0],[2,"x"]]]}', "b.geojson", ""),
        ("POLYGON((0 0, 1 0, 1e999 1, 0 0))", "b.wkt", "POLYGON ring 0: point 2"),
        ("LINESTRING(0 0, 1 1)", "b.wkt", "geometry: is a LINESTRING"),
    ],
)  # fmt: skip
def test_bad_polygon_files_are_refused_in_one_line(tmp_path, body, name, field):
    f = tmp_path / name
    f.write_text(body)
    with pytest.raises(ScenarioError) as e:
        mrrt.Scenario.from_polygons(f, start=[0, 0], goal=[1, 1])
    msg = str(e.value)
    assert "\n" not in msg and f"{name}: {field}" in msg, msg


def test_bad_polygons_from_python_name_the_item():
    with pytest.raises(ScenarioError, match=r"polygons\[0\]: is a Point"):
        mrrt.Scenario.from_polygons([shapely.Point(1, 1)], start=[0, 0], goal=[1, 1])
    with pytest.raises(
        ScenarioError, match=r"polygons.shapes\[0\]\[0\]\[1\]\[0\]: must be a finite number"
    ):
        mrrt.Scenario.from_polygons(
            [[[0, 0], [float("nan"), 0], [1, 1]]], start=[5, 5], goal=[6, 6], bounds=[0, 0, 9, 9]
        )
    with pytest.raises(ScenarioError, match=r"^start: .* inside a polygon"):
        mrrt.Scenario.from_polygons([box(0, 0, 4, 4)], start=[2, 2], goal=[4.3, 4.3])


def brute_shortest(union, radius: float, start, goal) -> float:
    """The shortest path by a visibility graph built with shapely alone: the vertices of the
    obstacles (grown by `radius` with shapely's buffer, whose chords lie inside the true grown
    region, so the graph is never longer than the exact path by more than rounding), start and
    goal, every pair joined whose segment keeps out of the interior."""
    grown = union.buffer(radius, quad_segs=16) if radius > 0 else union
    parts = getattr(grown, "geoms", [grown])
    pts = [tuple(start), tuple(goal)]
    for part in parts:
        for ring in [part.exterior, *part.interiors]:
            pts += [tuple(c) for c in ring.coords[:-1]]
    xy = np.asarray(pts)
    n = len(pts)
    dist = np.full(n, np.inf)
    dist[0] = 0.0
    done = np.zeros(n, dtype=bool)
    for _ in range(n):
        i = int(np.argmin(np.where(done, np.inf, dist)))
        if done[i] or not np.isfinite(dist[i]):
            break
        done[i] = True
        todo = np.nonzero(~done)[0]
        segs = shapely.linestrings(
            np.stack([np.broadcast_to(xy[i], (len(todo), 2)), xy[todo]], axis=1)
        )
        ok = shapely.relate_pattern(segs, grown, "F********")
        step = np.linalg.norm(xy[todo] - xy[i], axis=1)
        dist[todo[ok]] = np.minimum(dist[todo[ok]], dist[i] + step[ok])
    return float(dist[1])


def stars(rng, most: int) -> list[Polygon]:
    """1 to ``most - 1`` random stars in [1.5, 8.5]^2."""
    polys = []
    for _ in range(int(rng.integers(1, most))):
        cx, cy = rng.uniform(2, 8, 2)
        polys.append(Polygon(star(rng, cx, cy, rng.uniform(0.5, 1.5), int(rng.integers(3, 7)))))
    return polys


def visibility_is_the_brute_shortest(rng, polys, radius, disks=(), depth=1e-7) -> None:
    """Between two random points clear of ``union`` (the polygons and the disks, as shapely
    sees them), `visibility` is ok, keeps ``radius - depth`` from the union (shapely), and
    agrees with the shapely-only visibility graph."""
    circles = [shapely.Point(x, y).buffer(r, quad_segs=16) for x, y, r in disks]
    union = shapely.union_all(polys + circles)
    cand = rng.uniform(0, 10, (200, 2))
    free = cand[shapely.distance(union, shapely.points(cand)) > radius + 1e-3]
    if len(free) < 2:
        return
    start, goal = free[0], free[-1]
    s = mrrt.Scenario.from_polygons(
        polys, start=start, goal=goal, robot_radius=radius, bounds=[-6, -6, 16, 16],
        disks=list(disks),
    )  # fmt: skip
    r = mrrt.plan(s, planner="visibility")
    assert r.ok, r.status
    check_path(r, union, radius - depth, s.bounds)
    want = brute_shortest(union, radius, start, goal)
    assert want <= r.length + 1e-7, (r.length, want)
    assert r.length <= want * (1 + 1e-3) + 1e-3, (r.length, want)


@settings(max_examples=60)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.0, 0.15]))
def test_visibility_among_polygons_is_the_shortest_path(seed, radius):
    rng = np.random.default_rng(seed)
    visibility_is_the_brute_shortest(rng, stars(rng, 5), radius)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.0, 0.15]))
def test_visibility_among_polygons_and_disks_is_the_shortest_path(seed, radius):
    # The disks join the polygons in shapely's union: the brute graph sees both. The buffered
    # circles lie inside the true ones (chords), so the check is looser by their chord depth:
    # 1.2e-3 of a radius at 64 sides.
    rng = np.random.default_rng(seed)
    polys = stars(rng, 4)
    disks = [[*rng.uniform(1, 9, 2), rng.uniform(0.3, 1.0)] for _ in range(int(rng.integers(1, 4)))]
    visibility_is_the_brute_shortest(rng, polys, radius, disks, depth=1.3e-3)


def run_cli(*args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mrrt", *args], capture_output=True, text=True, cwd=cwd,
        check=False,
    )  # fmt: skip


@pytest.mark.cli
def test_the_cli_plans_on_a_polygon_file_and_draws_it(tmp_path):
    png = tmp_path / "floor.png"
    p = run_cli(
        "plan", str(FLOOR), "--start", "2", "2", "--goal", "27", "17", "--robot-radius", "0.25",
        "--plot", str(png),
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert "status          exact" in p.stdout and png.stat().st_size > 10_000
    bad = tmp_path / "bad.geojson"
    bad.write_text(json.dumps({"type": "LineString", "coordinates": [[0, 0], [1, 1]]}))
    p = run_cli("plan", str(bad), "--start", "0", "0", "--goal", "1", "1")
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
    assert "bad.geojson: geometry.type: is LineString" in p.stderr


@pytest.mark.cli
def test_simulate_drives_among_polygons_and_its_check_reads_them(tmp_path):
    sc = tmp_path / "s.json"
    sc.write_text(
        json.dumps(
            {
                "format": "mrrt-scenario/1",
                "bounds": [0, 0, 30, 12],
                "robot": {"radius": 0.2, "speed": 1.0, "max_angular_speed": 1.0},
                "polygons": {"file": str(tmp_path / "w.wkt")},
                "moving_obstacles": [{"center": [15, 1.45], "radius": 1.0, "velocity": [0, 0.35]}],
                "start": [2, 6],
                "goal": [28, 6],
            }
        )
    )
    (tmp_path / "w.wkt").write_text(
        "MULTIPOLYGON(((8 2,10 2,10 7,8 7,8 2)),((20 0,21 0,21 5,20 5,20 0)))"
    )
    p = run_cli("simulate", str(sc), "--out", str(tmp_path / "log.json"))
    assert p.returncode == 0, p.stderr
    assert "check             ok" in p.stdout
    walls = mrrt.timecheck.static_polygons(mrrt.Scenario.load(sc))
    assert walls.area == pytest.approx(15.0)
    # A track through a wall is a polygon contact.
    t = np.linspace(0, 10, 101)
    xy = np.column_stack([np.linspace(5, 13, 101), np.full(101, 4.0)])
    contacts = mrrt.timecheck.check_tracks([(t, xy, 0.2, 1.0)], polygons=walls)
    assert [c.kind for c in contacts] == ["polygon"]
