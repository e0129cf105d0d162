"""mrrt bench --grids: queries drawn as documented, .scen files read in mrrt's frame, every
path checked, lengths over the exact optimum."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mrrt import ScenarioError, timecheck
from mrrt.bench import grids

MAPS = Path(__file__).resolve().parents[2] / "examples" / "maps"
MAZE = str(MAPS / "movingai" / "maze-32-32-2.map")


def test_queries_are_far_apart_free_cell_centres():
    qs = grids.draw_queries(MAZE, 5, seed=3)
    assert len(qs) == 5 and qs == grids.draw_queries(MAZE, 5, seed=3)
    cells, res, origin = timecheck.static_grid({"grid": {"file": MAZE}})
    for q in qs:
        pts = np.array([q.start, q.goal])
        assert (timecheck.cell_distance(pts, cells, res, origin, 2.0) > q.radius).all()
        assert np.all((pts - 0.5) % 1.0 == 0.0)  # cell centres
        assert math.dist(q.start, q.goal) >= 0.4 * math.hypot(30, 30)


def test_a_scen_file_is_read_in_mrrts_frame(tmp_path):
    (tmp_path / "maze.map").write_text(Path(MAZE).read_text())
    (tmp_path / "m.scen").write_text("version 1\n0\tmaze.map\t32\t32\t1\t1\t29\t30\t40.5\n")
    [q] = grids.read_scen(str(tmp_path / "m.scen"))
    # Column 1, row 1 from the top of a 32-row map: the centre (1.5, 30.5).
    assert q.start == (1.5, 30.5) and q.goal == (29.5, 1.5)
    # Column 30 of row 30 is a wall: the line is refused, named.
    (tmp_path / "wall.scen").write_text("version 1\n0\tmaze.map\t32\t32\t1\t1\t30\t30\t40.5\n")
    with pytest.raises(ScenarioError, match=r"wall.scen: line 2: .*goal: .* blocked cell"):
        grids.read_scen(str(tmp_path / "wall.scen"))
    (tmp_path / "bad.scen").write_text("version 1\n0 maze.map 32 32 1 1\n")
    with pytest.raises(ScenarioError, match=r"bad.scen: line 2: a .scen line has 9 fields"):
        grids.read_scen(str(tmp_path / "bad.scen"))


def test_every_path_is_valid_and_never_shorter_than_the_optimum():
    records = grids.run(grids.draw_queries(MAZE, 3, seed=0), time_limit=10.0)
    for r in records:
        assert r["visibility_valid"] and r["mrrt_valid"] and r["rrt_connect_valid"]
        assert math.isfinite(r["optimum"])
        for key in ("mrrt_length", "rrt_connect_length", "astar_length"):
            assert r[key] >= r["optimum"] - 1e-9, (key, r)
    text = grids.table(records)
    assert "| maze-32-32-2.map | 3 | 3/3 |" in text and "| all | 3 |" in text


def test_each_planner_runs_a_query_as_often_as_asked_and_repeats_its_path():
    [q] = grids.draw_queries(MAZE, 1, seed=1)
    one, three = grids.run_query(q, 10.0, reps=1), grids.run_query(q, 10.0, reps=3)
    for key in ("mrrt", "rrt_connect", "visibility", "astar"):
        # One run: its time is the median and the first; three: the median of three.
        assert one[f"{key}_s"] == one[f"{key}_first_s"] > 0, key
        assert three[f"{key}_s"] > 0 and three[f"{key}_first_s"] > 0, key
    for key in ("mrrt", "rrt_connect"):
        assert three[f"{key}_repeatable"] and one[f"{key}_length"] == three[f"{key}_length"]
    assert one["optimum"] == three["optimum"]
    assert one["mrrt_setup_s"] > 0 and three["mrrt_setup_s"] > 0
    text = grids.summary([one, three])
    assert "First runs alone (caches cold)" in text and "M-RRT's set-up, outside" in text


@pytest.mark.cli
def test_the_command_reports_and_writes_the_table(tmp_path):
    out = tmp_path / "grids.md"
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "bench", "--grids", MAZE, "--queries", "2",
         "--reps", "2", "--report", str(out)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert "2 queries on 1 map; 0 with an invalid path" in p.stdout
    assert out.read_text().startswith("# Real maps")
    assert "runs each query 2 times in a row" in out.read_text()
    p = subprocess.run(
        [sys.executable, "-m", "mrrt", "bench", "--grids", "nowhere.map"],
        capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert p.returncode == 2 and "nowhere.map: no such map file" in p.stderr
