"""OMPL's benchmark formats for our records: the plain-text log its ``Benchmark`` class
writes and the SQLite database ``ompl_benchmark_statistics.py`` builds from such logs (the one
Planner Arena opens).

One experiment per map (e.g. ``series5``): its runs over the seeds, each seed its own world of
that map. The database has the tables ``experiments``, ``plannerConfigs``, ``enums``, ``runs``
(one row per run, one column per run property, named as in the log with spaces turned into
underscores) and ``progress`` (empty: our planners report no progress samples).
"""

from __future__ import annotations

import json
import math
import sqlite3
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .runner import describe, seed_range, spec

Record = Mapping[str, Any]


def _by_planner(records: Sequence[Record]) -> dict[str, list[Record]]:
    out: dict[str, list[Record]] = {}
    for r in records:
        out.setdefault(r["planner"], []).append(r)
    return out


#: OMPL's PlannerStatus names, in its enum order.
STATUS = ("Unknown status", "Invalid start", "Invalid goal", "Unrecognized goal type", "Timeout",
          "Approximate solution", "Exact solution", "Crash", "Abort", "Infeasible")  # fmt: skip
_OUR_STATUS = {"exact": 6, "timeout": 4, "invalid_start": 1, "invalid_goal": 2}

#: The run properties, as OMPL's log declares them (name words, then the type).
RUN_PROPERTIES = (
    ("time", "REAL"), ("solved", "BOOLEAN"), ("approximate solution", "BOOLEAN"),
    ("correct solution", "BOOLEAN"), ("status", "ENUM"), ("graph states", "INTEGER"),
    ("solution length", "REAL"), ("solution segments", "INTEGER"),
    ("simplification time", "REAL"), ("simplified solution length", "REAL"),
    ("simplified solution segments", "INTEGER"), ("simplified solution clearance", "REAL"),
    ("total time", "REAL"), ("seed", "INTEGER"), ("length ratio", "REAL"),
    ("max curvature", "REAL"), ("curvature ok", "BOOLEAN"), ("nav2 smoothness", "REAL"),
    ("widening rounds", "INTEGER"),
)  # fmt: skip


def _status(r: Record) -> int:
    if r["backend"] == "mrrt":
        return _OUR_STATUS.get(str(r["status"]), 0)
    return STATUS.index(r["status"]) if r["status"] in STATUS else 0


def run_values(r: Record) -> list[Any]:
    """The values of :data:`RUN_PROPERTIES` for one run (``None``: not measured). For our
    planners the "solution" is the tree path and the "simplified solution" the final one;
    for OMPL the solution length before simplifyMax is not reported by the runners."""
    ok = bool(r["success"])
    ours = r["backend"] == "mrrt"
    fin = lambda v: float(v) if v is not None and math.isfinite(float(v)) else None  # noqa: E731
    return [
        fin(r["time_search"]), ok, False, r.get("collision") == "free" if ok else False, _status(r),
        int(r["graph_states"]), fin(r["raw_length"]) if ours and ok else None, None,
        fin(r["time_post"]), fin(r["length"]) if ok else None,
        max(0, int(r["vertices"]) - 1) if ok else None, fin(r.get("clearance")) if ok else None,
        fin(r["time_total"]), int(r["seed"]), fin(r["length_ratio"]), fin(r["max_curvature"]),
        bool(r["curvature_ok"]), fin(r.get("smoothness")) if ok else None, int(r["widenings"]),
    ]  # fmt: skip


def _planner_name(label: str) -> str:
    return f"geometric_{label}"


def _settings(label: str) -> list[str]:
    s = spec(label)
    lines = [f"backend STRING = {s.backend}", f"algorithm STRING = {s.algorithm}"]
    lines += [f"{k} {type(v).__name__.upper()} = {json.dumps(v)}" for k, v in s.params]
    return lines


def _experiments(records: Sequence[Record]) -> list[tuple[str, list[Record]]]:
    maps: dict[str, list[Record]] = {}
    for r in records:
        maps.setdefault(r["map"], []).append(r)
    return list(maps.items())


def ompl_log(name: str, records: Sequence[Record], total_time: float) -> str:
    """One experiment in OMPL's plain-text benchmark log format."""
    d = describe(records)
    seeds = d["seeds"]
    groups = _by_planner(records)
    planners = list(groups)
    runs_per = max(len(g) for g in groups.values())
    out = [
        f"mrrt version {d['mrrt_version']}",
        f"Experiment {name}",
        f"Running on {d['machine']}",
        f"Starting at {time.strftime('%Y-%m-%d %H:%M:%S')}",
        "<<<|",
        f"mrrt benchmark map {name}: one world per seed ({seed_range(seeds)}), "
        "the planner seeded alike.",
        f"OMPL {', '.join(d['ompl_versions']) or 'not run'}",
        "|>>>",
        "<<<|",
        f"{d['cpu']}, {d['cores']} cores, {d['platform']}",
        "|>>>",
        f"{seeds[0] if seeds else 0} is the random seed",
        f"{float(records[0]['time_limit']) if records else 0.0:g} seconds per run",
        "0 MB per run",
        f"{runs_per} runs per planner",
        f"{total_time:.6g} seconds spent to collect the data",
        "1 enum types",
        "status|" + "|".join(STATUS),
        f"{len(planners)} planners",
    ]
    for p in planners:
        rs = groups[p]
        settings = _settings(p)
        out += [_planner_name(p), f"{len(settings)} common properties", *settings]
        out.append(f"{len(RUN_PROPERTIES)} properties for each run")
        out += [f"{n} {t}" for n, t in RUN_PROPERTIES]
        out.append(f"{len(rs)} runs")
        for r in rs:
            out.append("".join(f"{_log_value(v)}; " for v in run_values(r)))
        out.append(".")
    return "\n".join(out) + "\n"


def _log_value(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    return repr(v) if isinstance(v, float) else str(v)


def write_ompl_logs(records: Sequence[Record], folder: Path, total_time: float) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, rs in _experiments(records):
        p = folder / f"{name}.log"
        p.write_text(ompl_log(name, rs, total_time), encoding="utf-8")
        paths.append(p)
    return paths


def write_sqlite(records: Sequence[Record], path: Path, total_time: float) -> None:
    """The database Planner Arena opens: OMPL's benchmark schema, one experiment per map."""
    if path.exists():
        path.unlink()
    con = sqlite3.connect(path)
    try:
        cols = ", ".join(f"{n.replace(' ', '_')} {t}" for n, t in RUN_PROPERTIES)
        con.executescript(
            f"""
            CREATE TABLE experiments (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
                totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER,
                version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT, date DATETIME,
                seed VARCHAR(24), setup TEXT);
            CREATE TABLE plannerConfigs (id INTEGER PRIMARY KEY AUTOINCREMENT,
                name VARCHAR(512) NOT NULL, settings TEXT);
            CREATE TABLE enums (name VARCHAR(512), value INTEGER, description TEXT,
                PRIMARY KEY (name, value));
            CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER,
                plannerid INTEGER, {cols},
                FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
                FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
            CREATE TABLE progress (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
                FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
            """
        )
        con.executemany(
            "INSERT INTO enums VALUES (?, ?, ?)", [("status", i, s) for i, s in enumerate(STATUS)]
        )
        planner_ids: dict[str, int] = {}
        for p in _by_planner(records):
            cur = con.execute(
                "INSERT INTO plannerConfigs (name, settings) VALUES (?, ?)",
                (_planner_name(p), "".join(s + ";" for s in _settings(p))),
            )
            planner_ids[p] = int(cur.lastrowid or 0)
        names = ["experimentid", "plannerid"] + [n.replace(" ", "_") for n, _ in RUN_PROPERTIES]
        insert = f"INSERT INTO runs ({', '.join(names)}) VALUES ({', '.join('?' * len(names))})"
        for name, rs in _experiments(records):
            d = describe(rs)
            cur = con.execute(
                "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount,"
                " version, hostname, cpuinfo, date, seed, setup)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    name, total_time, float(rs[0]["time_limit"]), 0.0,
                    max(len(g) for g in _by_planner(rs).values()), f"mrrt {d['mrrt_version']}",
                    d["machine"], f"{d['cpu']}, {d['cores']} cores, {d['platform']}",
                    time.strftime("%Y-%m-%d %H:%M:%S"), str(d["seeds"][0] if d["seeds"] else 0),
                    f"mrrt benchmark map {name}; OMPL {', '.join(d['ompl_versions']) or 'not run'}",
                ),
            )  # fmt: skip
            eid = int(cur.lastrowid or 0)
            con.executemany(insert, [[eid, planner_ids[r["planner"]], *run_values(r)] for r in rs])
        con.commit()
    finally:
        con.close()
