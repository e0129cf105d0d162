"""Occupancy grids: maps read as map_server and MovingAI define them, and every planned path
checked against the cells themselves by numpy (cells read from the array or the file by the
test, distances to each blocked square computed here), sharing no code with the core."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mrrt
from mrrt import ScenarioError, timecheck

MAPS = Path(__file__).resolve().parents[2] / "examples" / "maps"


# -- the independent oracle -----------------------------------------------------------------


def read_movingai(path: Path) -> np.ndarray:
    """The cells of a MovingAI map, row 0 the top, True blocked (read by this test)."""
    lines = path.read_text().splitlines()
    h = int(lines[1].split()[1])
    rows = lines[4 : 4 + h]
    return np.array([[ch in "@OTW" for ch in row] for row in rows], dtype=bool)


def sample(pieces, step: float) -> np.ndarray:
    out = []
    for piece in pieces:
        p = np.asarray(piece.points, dtype=float)
        if piece.kind == "arc":
            cx, cy, r, a0, a1 = piece.arc
            n = max(2, math.ceil(abs(a1 - a0) * r / step) + 1)
            a = np.linspace(a0, a1, n)
            out.append(np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)]))
            continue
        n = max(2, math.ceil(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)) / step) + 1)
        t = np.linspace(0.0, 1.0, n)[:, None]
        if piece.kind == "line":
            out.append(p[0] + t * (p[1] - p[0]))
        else:
            assert piece.kind == "quad_bezier", piece.kind
            out.append((1 - t) ** 2 * p[0] + 2 * (1 - t) * t * p[1] + t**2 * p[2])
    return np.concatenate(out)


def distance_to_cells(
    points: np.ndarray, cells: np.ndarray, res: float, origin, reach: float
) -> np.ndarray:
    """Distance from each point to the nearest blocked square (cells row 0 at the top), exact
    up to `reach`: the in-time check's own, which shares no code with the core."""
    return timecheck.cell_distance(points, cells, res, origin, reach)


def check_path(result, cells, res, origin, radius, bounds) -> None:
    pts = sample(result.pieces, step=min(res, radius if radius > 0 else res) * 0.1)
    assert np.allclose(pts[0], result.start) and np.allclose(pts[-1], result.goal)
    d = distance_to_cells(pts, cells, res, origin, radius + res)
    assert d.min() >= radius - 1e-9, f"a point is {d.min()} from a blocked cell"
    x0, y0, x1, y1 = bounds
    assert pts[:, 0].min() >= x0 + radius - 1e-9 and pts[:, 0].max() <= x1 - radius + 1e-9
    assert pts[:, 1].min() >= y0 + radius - 1e-9 and pts[:, 1].max() <= y1 - radius + 1e-9


def free_cells(cells: np.ndarray, res: float, origin, radius: float) -> np.ndarray:
    """Centres of cells (at most 4000 of them, drawn evenly) whose centre is at least `radius`
    (plus a little) from every blocked cell and from the map's edge."""
    h, w = cells.shape
    rr, cc = np.nonzero(~cells)
    if len(rr) > 4000:
        keep = np.linspace(0, len(rr) - 1, 4000).astype(int)
        rr, cc = rr[keep], cc[keep]
    pts = np.stack([origin[0] + (cc + 0.5) * res, origin[1] + (h - 1 - rr + 0.5) * res], axis=1)
    d = distance_to_cells(pts, cells, res, origin, radius + res)
    edge = np.minimum.reduce(
        [pts[:, 0] - origin[0], origin[0] + w * res - pts[:, 0], pts[:, 1] - origin[1],
         origin[1] + h * res - pts[:, 1]]
    )  # fmt: skip
    return pts[(d > radius + 1e-6) & (edge > radius + 1e-6)]


# -- random grids -----------------------------------------------------------------------------


@st.composite
def grid_problems(draw):
    h = draw(st.integers(4, 24))
    w = draw(st.integers(4, 24))
    seed = draw(st.integers(0, 2**32 - 1))
    fill = draw(st.floats(0.0, 0.45))
    rng = np.random.default_rng(seed)
    cells = rng.random((h, w)) < fill
    res = draw(st.sampled_from([0.05, 0.5, 1.0, 2.0]))
    radius = draw(st.sampled_from([0.0, 0.05, 0.3])) * res
    origin = (draw(st.floats(-50, 50)), draw(st.floats(-50, 50)))
    free = free_cells(cells, res, origin, radius)
    if len(free) < 2:
        return None
    i, j = rng.choice(len(free), 2, replace=False)
    return cells, res, origin, radius, free[i], free[j]


@settings(max_examples=150)
@given(grid_problems(), st.sampled_from(["mrrt", "rrt_connect", "rrt_star"]))
def test_paths_on_random_grids_never_touch_a_blocked_cell(problem, planner):
    if problem is None:
        return
    cells, res, origin, radius, start, goal = problem
    s = mrrt.Scenario.from_grid(
        cells, resolution=res, origin=origin, start=start, goal=goal, robot_radius=radius
    )
    r = mrrt.plan(s, planner=planner, seed=0, max_iterations=3000)
    assert r.status in ("exact", "timeout")
    if r.ok:
        check_path(r, cells, res, origin, radius, s.bounds)
        assert r.curvature_ok or r.max_curvature > 1.0 / r.min_turn_radius


def test_same_seed_same_path_on_a_grid():
    cells = read_movingai(MAPS / "movingai" / "room-64-64-8.map")
    s = mrrt.Scenario.from_grid(cells, start=[1.5, 1.5], goal=[60.5, 60.5], robot_radius=0.05)
    a, b = (mrrt.plan(s, seed=7) for _ in range(2))
    assert a.ok and a.length == b.length
    assert all(np.array_equal(p.points, q.points) for p, q in zip(a.pieces, b.pieces))


def test_preparing_a_world_changes_no_plan_that_takes_the_guide():
    # The guide's raster and its landmarks are built by prepare() or by the first plan that
    # needs them; either way every plan, first or later, is the same.
    cells = read_movingai(MAPS / "movingai" / "room-64-64-8.map")
    worlds = [
        lambda: mrrt.Scenario.from_grid(
            cells, start=[1.5, 1.5], goal=[60.5, 60.5], robot_radius=0.05
        ),
        lambda: mrrt.Scenario.paper_default(3, map="nested"),
        lambda: mrrt.Scenario.paper_default(1, map="walls"),
    ]
    for make in worlds:
        prepared, fresh = make(), make()
        prepared._compiled().prepare("mrrt", {})
        runs = [mrrt.plan(s, seed=5) for s in (prepared, fresh, fresh, prepared)]
        assert all(r.ok for r in runs)
        first = runs[0]
        for r in runs[1:]:
            assert r.length == first.length
            assert all(np.array_equal(p.points, q.points) for p, q in zip(r.pieces, first.pieces))


# -- the shipped real maps --------------------------------------------------------------------


def real_maps():
    out = [(p, 0.05) for p in sorted((MAPS / "movingai").glob("*.map"))]
    out += [(p, 0.2) for p in sorted((MAPS / "ros").glob("*.yaml"))]
    return out


@pytest.mark.slow
@pytest.mark.parametrize(("path", "radius"), real_maps(), ids=lambda v: getattr(v, "name", str(v)))
def test_far_apart_queries_on_every_shipped_map(path, radius):
    """Queries at least 40 % of the diagonal apart (of the free space's box: a Nav2 map's
    unknown surroundings are blocked); every path valid by the cells."""
    info = mrrt._core.read_map(str(path), None, True)
    h, w, res = info["height"], info["width"], info["resolution"]
    cells = np.frombuffer(info["cells"], dtype=np.uint8).reshape(h, w) == 1
    origin = info["origin"]
    if path.suffix == ".map":
        assert np.array_equal(cells, read_movingai(path))
    free = free_cells(cells, res, origin, radius)
    rng = np.random.default_rng(1)
    diag = float(np.hypot(*(free.max(axis=0) - free.min(axis=0))))
    found = tried = 0
    for _ in range(400):
        if tried == 6:
            break
        a, b = free[rng.choice(len(free), 2, replace=False)]
        if np.linalg.norm(a - b) < 0.4 * diag:
            continue
        tried += 1
        s = mrrt.Scenario.from_map(path, start=a, goal=b, robot_radius=radius)
        r = mrrt.plan(s, seed=tried)
        if r.ok:
            found += 1
            check_path(r, cells, res, origin, radius, s.bounds)
        if path.suffix == ".map":
            # The exact reference: valid by the cells, and never longer than a valid path.
            v = mrrt.plan(s, planner="visibility")
            assert v.ok, v.status
            check_path(v, cells, res, origin, radius, s.bounds)
            if r.ok:
                assert v.length <= r.length + 1e-9
    assert tried == 6 and found >= 4, f"{found} of {tried}"


def test_a_nav2_map_is_read_as_map_server_reads_it(tmp_path):
    # 4 x 3 pixels, top row first: black (occupied), white (free), grey 205 (unknown).
    pixels = np.array(
        [[0, 254, 254, 205], [254, 254, 254, 254], [254, 254, 0, 254]], dtype=np.uint8
    )
    (tmp_path / "m.pgm").write_bytes(b"P5\n4 3\n255\n" + pixels.tobytes())
    yaml = tmp_path / "m.yaml"
    yaml.write_text(
        "image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    info = mrrt._core.read_map(str(yaml), None, True)
    cells = np.frombuffer(info["cells"], dtype=np.uint8).reshape(3, 4) == 1
    assert cells.tolist() == [
        [True, False, False, True],
        [False, False, False, False],
        [False, False, True, False],
    ]
    assert info["bounds"] == (-1.0, 2.0, 1.0, 3.5)
    free = mrrt._core.read_map(str(yaml), "free", True)
    assert free["blocked"] == 2
    # The top-left pixel is the square [-1, -0.5] x [3, 3.5]: a start there is refused, the
    # map file named.
    with pytest.raises(ScenarioError, match=r"m\.yaml: start: .* blocked cell"):
        mrrt.Scenario.from_map(yaml, start=[-0.75, 3.25], goal=[0.25, 2.75], robot_radius=0.0)
    s = mrrt.Scenario.from_map(yaml, start=[-0.75, 2.75], goal=[0.25, 3.25], robot_radius=0.0)
    assert s.grid_cells().tolist() == cells.tolist()
    with_unknown_free = mrrt.Scenario.from_map(
        yaml, start=[-0.75, 2.75], goal=[0.25, 3.25], robot_radius=0.0, unknown="free"
    )
    assert with_unknown_free.grid["blocked"] == 2


def test_a_scenario_file_names_its_map_relative_to_itself(tmp_path):
    (tmp_path / "maps").mkdir()
    src = MAPS / "movingai" / "maze-32-32-2.map"
    (tmp_path / "maps" / "maze.map").write_text(src.read_text())
    (tmp_path / "s.yaml").write_text(
        "format: mrrt-scenario/1\nbounds: [0, 0, 32, 32]\nrobot: {radius: 0.05}\n"
        "grid: {file: maps/maze.map}\nstart: [1.5, 1.5]\ngoal: [30.5, 30.5]\n"
        "obstacles: [{type: circle, center: [16, 16], radius: 0.3}]\n"
    )
    s = mrrt.Scenario.load(tmp_path / "s.yaml")
    assert s.grid["width"] == 32
    r = mrrt.plan(s, seed=0)
    assert r.ok
    pts = sample(r.pieces, 0.005)
    assert np.hypot(pts[:, 0] - 16, pts[:, 1] - 16).min() >= 0.35 - 1e-9  # the disk too
    check_path(r, read_movingai(src), 1.0, (0.0, 0.0), 0.05, s.bounds)


def test_grid_plots_draw_the_cells(tmp_path):
    cells = np.zeros((20, 30), dtype=bool)
    cells[5:15, 14:16] = True
    s = mrrt.Scenario.from_grid(cells, resolution=0.5, start=[1, 5], goal=[14, 5])
    r = mrrt.plan(s, seed=0)
    from mrrt import plot

    png = plot.png(s, r)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


# -- bad input ----------------------------------------------------------------------------------


def run_cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "mrrt", *args], capture_output=True, text=True, cwd=cwd, timeout=120
    )


@pytest.mark.cli
def test_the_cli_plans_on_a_map_file_and_refuses_bad_maps_in_one_line(tmp_path):
    maze = str(MAPS / "movingai" / "maze-32-32-2.map")
    p = run_cli(
        "plan", maze, "--start", "1.5", "1.5", "--goal", "30.5", "30.5", "--robot-radius", "0.05"
    )
    assert p.returncode == 0, p.stderr
    assert "status          exact" in p.stdout
    p = run_cli("plan", maze, "--start", "1.5", "1.5")
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "--goal X Y" in p.stderr
    bad = tmp_path / "bad.yaml"
    for body, field in [
        ("image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.2\n", "image"),
        ("image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.2\n", "resolution"),
        ("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.7\n", "free_thresh"),
        ("image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 0\nmode: odd\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.2\n", "mode"),
    ]:  # fmt: skip
        bad.write_text(body)
        before = bad.read_bytes()
        p = run_cli("plan", str(bad), "--start", "1", "1", "--goal", "2", "2", cwd=tmp_path)
        assert p.returncode == 2, p.stderr
        assert p.stderr.count("\n") == 1 and f"bad.yaml: {field}:" in p.stderr, p.stderr
        assert "Traceback" not in p.stderr and bad.read_bytes() == before
    short = tmp_path / "short.map"
    short.write_text("type octile\nheight 3\nwidth 3\nmap\n...\n..\n...\n")
    p = run_cli("plan", str(short), "--start", "0.5", "0.5", "--goal", "2.5", "2.5")
    assert p.returncode == 2 and "short.map: line 6: row 1 has 2 cells" in p.stderr


def test_bad_grids_from_python_name_the_field():
    with pytest.raises(ScenarioError, match=r"^grid: must be a 2-D array"):
        mrrt.Scenario.from_grid(np.zeros(5, dtype=bool), start=[0.5, 0.5], goal=[1.5, 0.5])
    with pytest.raises(ScenarioError, match=r"^grid: cells must be booleans"):
        mrrt.Scenario.from_grid(np.full((3, 3), 0.5), start=[0.5, 0.5], goal=[1.5, 0.5])
    with pytest.raises(ScenarioError, match=r"^grid\.rows\[1\]: has 2 cells"):
        mrrt.Scenario.from_dict(
            {"format": "mrrt-scenario/1", "bounds": [0, 0, 3, 3], "start": [0.5, 0.5],
             "goal": [2.5, 2.5], "grid": {"rows": ["...", "..", "..."]}}
        )  # fmt: skip
    with pytest.raises(ScenarioError, match="either `file`"):
        mrrt.Scenario.from_dict(
            {"format": "mrrt-scenario/1", "bounds": [0, 0, 3, 3], "start": [0.5, 0.5],
             "goal": [2.5, 2.5], "grid": {}}
        )  # fmt: skip
    with pytest.raises(ScenarioError, match="this is a Nav2 map, not a scenario"):
        mrrt.Scenario.load(MAPS / "ros" / "depot.yaml")


def test_visibility_on_a_grid_with_a_disk_wraps_the_disk_exactly():
    # No blocked cell: the exact path from (1, 1) to (8, 8) past a disk centred on the line is
    # the two tangents and the arc between them, in closed form.
    cells = np.zeros((10, 10), dtype=bool)
    disk = [{"type": "circle", "center": [4.5, 4.5], "radius": 1}]
    s = mrrt.Scenario.from_grid(cells, start=[1, 1], goal=[8, 8], obstacles=disk, robot_radius=0.2)
    r = mrrt.plan(s, planner="visibility")
    assert r.ok, r.status
    big, d = 1.2, math.hypot(3.5, 3.5)
    want = 2 * math.sqrt(d * d - big * big) + big * (math.pi - 2 * math.acos(big / d))
    assert r.length == pytest.approx(want, abs=1e-9)
    pts = sample(r.pieces, step=0.01)
    assert np.hypot(pts[:, 0] - 4.5, pts[:, 1] - 4.5).min() >= big - 1e-9


# -- the independent in-time check knows the grid ----------------------------------------------


@pytest.mark.parametrize(("path", "radius"), real_maps(), ids=lambda v: getattr(v, "name", str(v)))
def test_two_independent_readers_of_every_shipped_map_agree(path, radius):
    """The core's loader and the in-time check's own (numpy and PIL) read the same cells."""
    from mrrt import timecheck

    info = mrrt._core.read_map(str(path), None, True)
    core = np.frombuffer(info["cells"], dtype=np.uint8).reshape(info["height"], info["width"])
    cells, res, origin = timecheck.static_grid({"grid": {"file": str(path)}})
    assert np.array_equal(core == 1, cells)
    assert res == info["resolution"] and origin == tuple(info["origin"])


def test_the_in_time_check_catches_a_track_through_a_blocked_cell():
    from mrrt import timecheck

    cells = np.zeros((5, 10), dtype=bool)
    cells[:, 5] = True  # a wall at x in [5, 6]
    grid = (cells, 1.0, (0.0, 0.0))
    t = np.linspace(0.0, 8.0, 81)
    through = (t, np.column_stack([0.5 + t, np.full_like(t, 2.5)]), 0.2, 1.0)
    short = (t, np.column_stack([0.5 + 0.5 * t, np.full_like(t, 2.5)]), 0.2, 0.5)
    hits = timecheck.check_tracks([through], grid=grid, pairs="none")
    assert [c.kind for c in hits] == ["cell"] and hits[0].t0 <= 4.3 and hits[0].t1 >= 5.7
    assert timecheck.check_tracks([short], grid=grid, pairs="none") == []
