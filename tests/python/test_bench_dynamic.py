"""``mrrt bench --dynamic``: the tables and files from records with known figures, and one
real run through the whole pipeline."""

from __future__ import annotations

import csv
import math

import pytest

from mrrt.bench import dynamic


def record(planner, n_moving, outcome, *, ttg=50.0, lat=(0.001, 0.002), check_ok=True, **kw):
    rec = {
        "map": "series1", "run": 0, "world_seed": 0, "n_moving": n_moving, "max_speed": 1.0,
        "planner": planner, "seed": 0, "outcome": outcome, "success": outcome == "reached",
        "collisions_avoidable": 1 if outcome == "collision" else 0, "collisions_unavoidable": 0,
        "time_to_goal": ttg if outcome == "reached" else math.nan, "driven_length": 60.0,
        "sim_time": 60.0, "replans": len(lat), "latency_median": math.nan,
        "latency_p99": math.nan, "latency_max": math.nan, "min_clearance": 0.3,
        "max_abs_u": 1.0, "stops": 0, "check_ok": check_ok, "check_avoidable": 0,
        "check_unavoidable": 0, "check_obstacle_deviation": 0.0,
        "check_verdict": "ok" if check_ok else "FAIL: 1 avoidable contact(s)",
        "wall_time": 0.1, "error": "", "latencies": list(lat),
    }  # fmt: skip
    rec.update(kw)
    return rec


RECORDS = [
    record("mrrt", 5, "reached", ttg=40.0),
    record("mrrt", 5, "reached", ttg=60.0, lat=(0.004,)),
    record("rrt", 5, "collision", check_ok=False),
    record("rrt", 5, "timeout"),
]


def row(text: str, label: str) -> list[str]:
    line = next(ln for ln in text.splitlines() if ln.startswith(f"| {label} |"))
    return [c.strip() for c in line.strip("|").split("|")]


def test_summary_table_figures():
    text = dynamic.summary_markdown(RECORDS)
    m = row(text, "M-RRT")
    # runs, reached, avoidable, unavoidable, timeout / stuck, time to goal, length, replans,
    # latency median (pooled 1, 2, 4 ms -> 2 ms), p99, check ok
    assert m[1:6] == ["2", "100 %", "0", "0", "0 / 0"]
    assert m[6] == "50 s" and m[9] == "2 ms" and m[11] == "2 / 2"
    r = row(text, "RRT")
    assert r[1:6] == ["2", "0 %", "1", "0", "1 / 0"]
    assert r[6] == "n/a" and r[11] == "1 / 2"
    assert "did not pass (1)" in text and "rrt on series1 run 0 (collision)" in text


def test_files_are_written(tmp_path):
    files = dynamic.write_all(tmp_path, RECORDS, reps=1, wall=1.0)
    with open(files["csv"], newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 4 and rows[2]["outcome"] == "collision"
    assert rows[0]["check_ok"] == "true" and rows[2]["check_ok"] == "false"
    assert (tmp_path / "latency.png").stat().st_size > 1000
    assert (tmp_path / "time_to_goal.png").stat().st_size > 1000
    assert "mrrt bench --dynamic" in files["summary"].read_text()


@pytest.mark.slow
def test_one_real_run_through_the_pipeline(tmp_path):
    records = dynamic.run_all(["series1"], ["mrrt"], reps=1, jobs=1)
    (rec,) = records
    assert rec["outcome"] in ("reached", "collision", "timeout", "stuck")
    assert rec["check_ok"], rec["check_verdict"]
    paths = dynamic.write_doc(tmp_path / "dynamic.md", records, 1, 1.0, "mrrt bench --dynamic")
    assert all(p.exists() for p in paths)
