"""What ``mrrt bench`` writes: the runs as CSV, a markdown summary, box plots, OMPL's
plain-text benchmark log and an SQLite database in OMPL's benchmark schema (the one Planner
Arena opens).

OMPL's formats, as its ``Benchmark`` class writes them and ``ompl_benchmark_statistics.py``
reads them: one log per experiment (here: one map family member, e.g. ``series5``, its runs
over the seeds, each seed its own world of that map), and a database with the tables
``experiments``, ``plannerConfigs``, ``enums``, ``runs`` (one row per run, one column per run
property, named as in the log with spaces turned into underscores) and ``progress`` (empty:
our planners report no progress samples).
"""

from __future__ import annotations

import csv
import json
import math
import sqlite3
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import plot
from .runner import (
    OMPL_BACKENDS,
    OMPL_PLANNERS,
    PAPER_MAPS,
    REFERENCE,
    describe,
    make_tasks,
    optimum_available,
    optimum_status,
    run,
    spec,
)

Record = Mapping[str, Any]

#: The columns of runs.csv, in order (every record has them; OMPL-only ones are blank for ours).
CSV_COLUMNS = (
    "planner", "backend", "algorithm", "map", "family", "seed", "world_seed", "success", "status",
    "time_total", "time_call", "time_search", "time_post", "time_prune", "time_smooth",
    "cpu_search", "cpu_post",
    "length", "raw_length", "optimum", "length_ratio", "max_curvature", "min_turn_radius",
    "curvature_ok", "curvature_ok_r1", "curvature_ok_r2", "smoothness", "clearance", "vertices",
    "rounds", "widenings", "graph_states", "iterations", "collision", "collision_detail",
    "time_limit", "machine", "platform", "cpu", "cores", "python", "mrrt_version", "ompl_version",
)  # fmt: skip


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("inf" if v > 0 else "-inf" if v < 0 else "nan")
    return str(v)


def write_csv(records: Sequence[Record], path: Path) -> None:
    """One row per run, :data:`CSV_COLUMNS`."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        for r in records:
            w.writerow([_cell(r.get(c)) for c in CSV_COLUMNS])


# --- statistics ----------------------------------------------------------------------------


def finite(values: Sequence[float]) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    return a[np.isfinite(a)]


def median(values: Sequence[float]) -> float:
    a = finite(values)
    return float(np.median(a)) if a.size else math.nan


def p95(values: Sequence[float]) -> float:
    a = finite(values)
    return float(np.percentile(a, 95)) if a.size else math.nan


def pct(flags: Sequence[bool]) -> float:
    return 100.0 * sum(bool(x) for x in flags) / len(flags) if flags else math.nan


def select(
    records: Sequence[Record], planner: str, maps: Sequence[str] | None = None
) -> list[Record]:
    return [r for r in records if r["planner"] == planner and (maps is None or r["map"] in maps)]


def column(records: Sequence[Record], key: str, only_success: bool = True) -> list[float]:
    return [float(r[key]) for r in records if r["success"] or not only_success]


def fmt(v: float, digits: int = 3, unit: str = "") -> str:
    if v is None or not math.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}{unit}" if abs(v) < 10**digits else f"{v:.0f}{unit}"


def ms(v: float) -> str:
    return fmt(v * 1e3, 3, " ms") if v is not None and math.isfinite(v) else "n/a"


def ratio_of_medians(
    records: Sequence[Record], num: str, den: str, maps: Sequence[str], key: str = "time_total"
) -> float:
    """median(``key`` of ``num``) / median(``key`` of ``den``) over successful runs on ``maps``."""
    a = median(column(select(records, num, maps), key))
    b = median(column(select(records, den, maps), key))
    return a / b if b > 0 else math.nan


def planners_in(records: Sequence[Record]) -> list[str]:
    seen: dict[str, None] = {}
    for r in records:
        seen.setdefault(r["planner"], None)
    return list(seen)


def families_in(records: Sequence[Record]) -> list[str]:
    seen: dict[str, None] = {}
    for r in records:
        seen.setdefault(r["family"], None)
    return list(seen)


def maps_of(records: Sequence[Record], fam: str) -> list[str]:
    return sorted({r["map"] for r in records if r["family"] == fam})


def summary_rows(records: Sequence[Record]) -> list[dict[str, Any]]:
    """One row per (family, planner): runs, success, time and length-ratio medians and p95,
    curvature_ok shares, widening rounds, collisions."""
    rows = []
    for fam in families_in(records):
        maps = maps_of(records, fam)
        for p in planners_in(records):
            rs = select(records, p, maps)
            if not rs:
                continue
            ok = [r for r in rs if r["success"]]
            rows.append(
                {
                    "family": fam,
                    "planner": p,
                    "runs": len(rs),
                    "success": pct([r["success"] for r in rs]),
                    "time_median": median(column(rs, "time_total")),
                    "time_p95": p95(column(rs, "time_total")),
                    "ratio_median": median(column(rs, "length_ratio")),
                    "ratio_p95": p95(column(rs, "length_ratio")),
                    "curv_ok": pct([r["curvature_ok"] for r in ok]),
                    "curv_ok_r1": pct([r.get("curvature_ok_r1", False) for r in ok]),
                    "curv_ok_r2": pct([r.get("curvature_ok_r2", False) for r in ok]),
                    "widenings_median": median(column(rs, "widenings")),
                    "widenings_max": max((r["widenings"] for r in ok), default=0),
                    "smoothness_median": median(column(rs, "smoothness")),
                    "clearance_median": median(column(rs, "clearance")),
                    "vertices_median": median(column(rs, "vertices")),
                    "collisions": sum(r.get("collision") == "collision" for r in rs),
                }
            )
    return rows


def summary_table(records: Sequence[Record]) -> str:
    """The per-family, per-planner table of :func:`summary_rows` in markdown."""
    head = (
        "| family | planner | runs | success | time median | time p95 | length/opt median | "
        "length/opt p95 | curvature_ok (R_min world / 1 m / 2 m) | widenings median (max) | "
        "smoothness median (m²) | clearance median (m) | vertices | collisions |"
    )
    lines = [head, "|" + " --- |" * 14]
    for r in summary_rows(records):
        lines.append(
            f"| {r['family']} | {r['planner']} | {r['runs']} | {fmt(r['success'], 3, '%')} | "
            f"{ms(r['time_median'])} | {ms(r['time_p95'])} | {fmt(r['ratio_median'], 5)} | "
            f"{fmt(r['ratio_p95'], 5)} | {fmt(r['curv_ok'], 3, '%')} / "
            f"{fmt(r['curv_ok_r1'], 3, '%')} / {fmt(r['curv_ok_r2'], 3, '%')} | "
            f"{fmt(r['widenings_median'])} ({r['widenings_max']}) | "
            f"{fmt(r['smoothness_median'], 3)} | {fmt(r['clearance_median'], 3)} | "
            f"{fmt(r['vertices_median'])} | {r['collisions']} |"
        )
    return "\n".join(lines)


def ratio_table(records: Sequence[Record], pairs: Sequence[tuple[str, str]]) -> str:
    """Ratios of median total times, ``num / den``, per family (above 1: ``den`` is faster)."""
    planners = set(planners_in(records))
    pairs = [(a, b) for a, b in pairs if a in planners and b in planners]
    if not pairs:
        return "(no pair of planners to compare ran)"
    fams = families_in(records)
    lines = [
        "| time ratio (median / median) | " + " | ".join(fams) + " |",
        "|" + " --- |" * (len(fams) + 1),
    ]
    for a, b in pairs:
        cells = [fmt(ratio_of_medians(records, a, b, maps_of(records, f)), 3) for f in fams]
        lines.append(f"| {a} / {b} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


DEFAULT_PAIRS = (
    ("ompl_native_RRTConnect", "mrrt_default"),
    ("ompl_py_RRTConnect", "mrrt_default"),
    ("ompl_native_RRTConnect", "mrrt_paper"),
    ("rrt_post", "mrrt_default"),
    ("rrt_connect", "mrrt_default"),
    ("informed_rrt_star", "mrrt_default"),
    ("mrrt_paper", "mrrt_default"),
)


def header(records: Sequence[Record], notes: Sequence[str] = ()) -> str:
    d = describe(records)
    ompl = ", ".join(d["ompl_versions"]) or "not run"
    optimum = (
        "planner `visibility` on the same world"
        if any(r["planner"] == REFERENCE for r in records)
        else f"n/a ({optimum_status()[1]})"
    )
    lines = [
        f"- machine: `{d['machine']}`, {d['platform']}, {d['cpu']}, {d['cores']} cores",
        f"- versions: mrrt {d['mrrt_version']}, Python {d['python']}, numpy {d['numpy']}, "
        f"OMPL {ompl}",
        f"- seeds: {_seed_range(d['seeds'])} (each seed draws the world and seeds the planner)",
        f"- exact optimum: {optimum}",
    ]
    return "\n".join(lines + [f"- {n}" for n in notes])


def _seed_range(seeds: Sequence[int]) -> str:
    if seeds and list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}"
    return ", ".join(map(str, seeds))


def shorter_than_optimum(records: Sequence[Record], tol: float = 1e-9) -> list[Record]:
    """Runs whose path is shorter than the exact optimum (impossible unless one is wrong)."""
    return [r for r in records if float(r["length_ratio"]) < 1.0 - tol]


def summary_markdown(records: Sequence[Record], notes: Sequence[str] = ()) -> str:
    bad = [r for r in records if r.get("collision") == "collision"]
    parts = ["# mrrt bench", "", header(records, notes), ""]
    if bad:
        parts += ["## COLLISIONS (independent check)", ""]
        parts += [
            f"- {r['planner']} on {r['map']} seed {r['seed']}: {r['collision_detail']}" for r in bad
        ]
        parts.append("")
    short = shorter_than_optimum(records)
    if short:
        parts += ["## SHORTER THAN THE EXACT OPTIMUM (a bug in the planner or the reference)", ""]
        parts += [
            f"- {r['planner']} on {r['map']} seed {r['seed']}: {r['length_ratio']!r}" for r in short
        ]
        parts.append("")
    parts += [
        "## Per planner and map family",
        "",
        "Times are wall-clock seconds of the whole plan (search and post-processing; OMPL: "
        "solve() + simplifyMax()), over successful runs; length/opt is the length over the "
        "exact optimum on the same world.",
        "",
        summary_table(records),
        "",
        "## Time ratios",
        "",
        ratio_table(records, DEFAULT_PAIRS),
        "",
    ]
    return "\n".join(parts)


# --- plots ---------------------------------------------------------------------------------


def write_plots(records: Sequence[Record], out: Path) -> list[Path]:
    """``times.png`` and ``length_ratio.png``: box plots per planner, one panel per family."""
    written = []
    fams = families_in(records)
    planners = planners_in(records)

    def panels(
        key: str, scale: float, skip: Sequence[str] = ()
    ) -> dict[str, dict[str, list[float]]]:
        return {
            f: {
                p: [
                    float(r[key]) * scale if r["success"] else math.inf
                    for r in select(records, p, maps_of(records, f))
                ]
                for p in planners
                if p not in skip and select(records, p, maps_of(records, f))
            }
            for f in fams
        }

    plot.distributions(
        out / "times.png", panels("time_total", 1e3), xlabel="plan time (ms, log scale)",
        title="Plan time per run (search + post-processing), by map family", log=True,
    )  # fmt: skip
    written.append(out / "times.png")
    if any(math.isfinite(float(r["length_ratio"])) for r in records):
        plot.distributions(
            out / "length_ratio.png", panels("length_ratio", 1.0, skip=(REFERENCE,)),
            xlabel="length / exact optimum",
            title="Path length over the exact optimum, by map family",
            reference=1.0,
        )  # fmt: skip
        written.append(out / "length_ratio.png")
    return written


# --- OMPL's log and database ----------------------------------------------------------------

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
    planners = planners_in(records)
    runs_per = max(len(select(records, p)) for p in planners)
    out = [
        f"mrrt version {d['mrrt_version']}",
        f"Experiment {name}",
        f"Running on {d['machine']}",
        f"Starting at {time.strftime('%Y-%m-%d %H:%M:%S')}",
        "<<<|",
        f"mrrt benchmark map {name}: one world per seed ({_seed_range(seeds)}), "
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
        rs = select(records, p)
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
        for p in planners_in(records):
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
                    max(len(select(rs, p)) for p in planners_in(rs)), f"mrrt {d['mrrt_version']}",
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


def write_all(
    records: Sequence[Record], out: Path, total_time: float, notes: Sequence[str] = ()
) -> dict[str, Path]:
    """Every output of ``mrrt bench`` in ``out``; returns them by kind."""
    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": out / "runs.csv", "summary": out / "summary.md", "sqlite": out / "benchmark.db"}
    write_csv(records, files["csv"])
    files["summary"].write_text(summary_markdown(records, notes), encoding="utf-8")
    write_sqlite(records, files["sqlite"], total_time)
    for i, p in enumerate(write_ompl_logs(records, out / "ompl_logs", total_time)):
        files[f"log{i}"] = p
    for p in write_plots(records, out):
        files[p.stem] = p
    return files


# --- `mrrt bench` ------------------------------------------------------------------------------


def ompl_planners(backends: Sequence[str]) -> tuple[list[str], list[str]]:
    """The OMPL planner labels of the requested backends that work here, and a note for each
    backend that does not (``native``/``python``)."""
    from . import ompl_native, ompl_py

    labels, notes = [], []
    for b in backends:
        mod = ompl_native if b == "native" else ompl_py
        ok, why = mod.available()
        if ok:
            labels += [f"{OMPL_BACKENDS[b]}_{p}" for p in OMPL_PLANNERS]
        else:
            notes.append(f"OMPL {b} skipped: {why}")
    return labels, notes


def bench(
    out: Path,
    *,
    planners: Sequence[str],
    maps: Sequence[str],
    seeds: Sequence[int],
    time_limit: float,
    ompl: Sequence[str],
    first_solution: bool,
    jobs: int | None,
    scheduler: str | None,
) -> tuple[list[dict[str, Any]], dict[str, Path], list[str]]:
    """Run the benchmark and write every output; returns the records, the files and the
    notes (skipped OMPL backends, collisions)."""
    extra, notes = ompl_planners(ompl)
    labels = list(dict.fromkeys([*planners, *extra]))
    if optimum_available() and REFERENCE not in labels:
        labels.append(REFERENCE)  # the optimum every length is measured against
    if not optimum_available():
        notes.append(f"length ratios n/a: {optimum_status()[1]}")
    if any(spec(p).algorithm in ("RRTstar", "InformedRRTstar") for p in labels):
        notes.append(
            "OMPL RRTstar and InformedRRTstar stop at their first solution"
            if first_solution
            else "OMPL RRTstar and InformedRRTstar refine until the time limit"
        )
    tasks = make_tasks(labels, maps, seeds, time_limit, first_solution=first_solution)
    t0 = time.monotonic()
    records = run(tasks, jobs=jobs, scheduler=scheduler)
    total = time.monotonic() - t0
    notes.append(
        f"{len(records)} runs in {total:.1f} s, "
        + (f"on the Dask cluster at {scheduler}" if scheduler else f"{jobs or 'all'} jobs")
        + f", time limit {time_limit:g} s per run"
    )
    files = write_all(records, out, total, notes)
    return records, files, notes


# --- docs/benchmarks.md ----------------------------------------------------------------------

DOC_SEEDS = 20
DOC_TIME_LIMIT = 2.0
SCALE_SIZES = (100, 300, 1000, 3000, 10000, 30000, 100000)
SCALE_SEEDS = (0, 1, 2)
SCALE_TIME_LIMIT = 60.0
MRRT = "mrrt_default"
NATIVE = "ompl_native_RRTConnect"
PYTHON = "ompl_py_RRTConnect"


def _met(ok: bool | None) -> str:
    return "n/a" if ok is None else ("**met**" if ok else "**not met**")


def floors(records: Sequence[Record]) -> list[tuple[str, str, str]]:
    """(floor, what was measured, met / not met / n/a) for the issue's four floors, on the
    paper maps."""
    maps = list(PAPER_MAPS)
    mine = select(records, MRRT, maps)
    t_call = median(column(mine, "time_call"))
    t_core = median(column(mine, "time_total"))
    out = []
    for other, floor in ((NATIVE, 5.0), (PYTHON, 100.0)):
        t = median(column(select(records, other, maps), "time_total"))
        r_call, r_core = t / t_call, t / t_core
        out.append(
            (
                f"M-RRT complete at least {floor:g}x faster than {other} (+ simplifyMax)",
                f"median {ms(t)} vs {ms(t_call)} called from Python ({ms(t_core)} in the core): "
                f"{fmt(r_call)}x ({fmt(r_core)}x)",
                _met(r_call >= floor if math.isfinite(r_call) else None),
            )
        )
    ratio = column(mine, "length_ratio")
    m, p = median(ratio), p95(ratio)
    out.append(
        (
            "M-RRT median length / exact optimum <= 1.005 on the paper maps",
            f"median {fmt(m, 5)}, p95 {fmt(p, 5)}",
            _met(m <= 1.005 if math.isfinite(m) else None),
        )
    )
    ref = column(select(records, NATIVE, maps), "length_ratio")
    rm, rp = median(ref), p95(ref)
    ok = None if not (math.isfinite(m) and math.isfinite(rm)) else (m <= rm and p <= rp)
    out.append(
        (
            f"M-RRT no longer than {NATIVE} + simplifyMax at median and p95",
            f"M-RRT {fmt(m, 5)} / {fmt(p, 5)} vs OMPL {fmt(rm, 5)} / {fmt(rp, 5)}",
            _met(ok),
        )
    )
    return out


def key_table(records: Sequence[Record], maps: Sequence[str]) -> str:
    lines = [
        "| planner | runs | success | time median | time p95 | time median, Python call | "
        "length/opt median | length/opt p95 | curvature_ok R_min world / 1 m / 2 m |",
        "|" + " --- |" * 9,
    ]
    for p in planners_in(records):
        rs = select(records, p, maps)
        ok = [r for r in rs if r["success"]]
        lines.append(
            f"| {p} | {len(rs)} | {fmt(pct([r['success'] for r in rs]), 3, '%')} | "
            f"{ms(median(column(rs, 'time_total')))} | {ms(p95(column(rs, 'time_total')))} | "
            f"{ms(median(column(rs, 'time_call')))} | "
            f"{fmt(median(column(rs, 'length_ratio')), 5)} | "
            f"{fmt(p95(column(rs, 'length_ratio')), 5)} | "
            + " / ".join(
                fmt(pct([r.get(k, False) for r in ok]), 3, "%")
                for k in ("curvature_ok", "curvature_ok_r1", "curvature_ok_r2")
            )
            + " |"
        )
    return "\n".join(lines)


def hard_table(records: Sequence[Record]) -> str:
    fams = [f for f in families_in(records) if f != "paper"]
    ours = [p for p in planners_in(records) if spec(p).ours and p != REFERENCE]
    lines = [
        "| planner | " + " | ".join(f"{f}: success, widenings median (max)" for f in fams) + " |",
        "|" + " --- |" * (len(fams) + 1),
    ]
    for p in ours:
        cells = []
        for f in fams:
            rs = select(records, p, maps_of(records, f))
            ok = [r["widenings"] for r in rs if r["success"]]
            cells.append(
                f"{fmt(pct([r['success'] for r in rs]), 3, '%')}, "
                f"{fmt(median(ok))} ({max(ok, default=0)})"
            )
        lines.append(f"| {p} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def scale_section(rows: Sequence[Mapping[str, Any]], figure: str) -> str:
    base = rows[0]["maxrss_mib"]
    lines = [
        "| obstacles | side (m) | runs | success | plan time median | Python call median | "
        "length median (m) | time per metre | peak memory (MiB, VmHWM) | "
        "over an empty process (MiB) | collisions |",
        "|" + " --- |" * 11,
    ]
    for r in rows[1:]:
        lines.append(
            f"| {r['obstacles']} | {r['side']:.0f} | {r['runs']} | {r['success']} | "
            f"{ms(r['time_total'])} | {ms(r['time_call'])} | {fmt(r['length'], 5)} | "
            f"{fmt(r['time_per_metre'] * 1e6, 3, ' µs/m')} | {r['maxrss_mib']:.0f} | "
            f"{r['maxrss_mib'] - base:.0f} | {r['collisions']} |"
        )
    by = {r["obstacles"]: r for r in rows}
    text = [
        "\n".join(lines),
        "",
        f"An empty process (Python, numpy, mrrt imported) peaks at {base:.0f} MiB. Each size "
        "runs in a process of its own; its peak is VmHWM, not getrusage's maxrss, which on "
        "Linux carries the starting process's peak over exec into the child.",
    ]
    if 100 in by and 10000 in by:
        k = by[10000]["time_per_metre"] / by[100]["time_per_metre"]
        text.append(
            f"On the 1000 m x 1000 m world with 10,000 obstacles M-RRT takes "
            f"{fmt(by[10000]['time_per_metre'] * 1e6, 3, ' µs')} per metre of path against "
            f"{fmt(by[100]['time_per_metre'] * 1e6, 3, ' µs')} on the 100 m map: {fmt(k)}x."
        )
    text += ["", f"![plan time against obstacle count]({figure})"]
    return "\n".join(text)


def write_doc(
    path: Path, *, jobs: int | None = None, seeds: int = DOC_SEEDS, scale: bool = True
) -> Path:
    """Run the documented protocol and write ``path`` (docs/benchmarks.md) with its figures in
    ``<path stem>/`` beside it; the raw outputs of the run go to ``out/benchmarks``."""
    from .runner import HARD_MAPS, default_planners, scale_study

    jobs = jobs or 1
    raw = Path("out/benchmarks")
    records, _, notes = bench(
        raw, planners=default_planners(), maps=list(PAPER_MAPS + HARD_MAPS), seeds=range(seeds),
        time_limit=DOC_TIME_LIMIT, ompl=("native", "python"), first_solution=True, jobs=jobs,
        scheduler=None,
    )  # fmt: skip
    figs = path.parent / path.stem
    figs.mkdir(parents=True, exist_ok=True)
    pictures = write_plots(records, figs)
    rows = []
    if scale:
        sizes = SCALE_SIZES
        rows = scale_study(sizes[:-1], SCALE_SEEDS, SCALE_TIME_LIMIT)
        rows += scale_study(sizes[-1:], SCALE_SEEDS[:1], SCALE_TIME_LIMIT)[1:]
        ok = [r for r in rows[1:] if r["success"]]
        plot.scaling(
            figs / "scale.png", [r["obstacles"] for r in ok],
            {"M-RRT (default), plan time in the core": [r["time_total"] * 1e3 for r in ok],
             "the same, Python call (world built, result converted)":
                 [r["time_call"] * 1e3 for r in ok]},
            xlabel="obstacles (the 100-obstacle map's density, side grown to match)",
            ylabel="median time (ms)", title="Plan time against obstacle count",
        )  # fmt: skip
    vis = column(select(records, REFERENCE), "time_total")
    bad = [r for r in records if r.get("collision") == "collision"]
    rel = lambda p: p.relative_to(path.parent).as_posix()  # noqa: E731
    parts = [
        "# Benchmarks",
        "",
        "<!-- Generated by `mrrt bench --report docs/benchmarks.md`: every number below comes "
        "from one run of that command. Do not edit by hand. -->",
        "",
        f"Generated {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} by "
        "`mrrt bench --report docs/benchmarks.md`; raw runs in `out/benchmarks/` "
        "(runs.csv, benchmark.db for Planner Arena, ompl_logs/).",
        "",
        header(records, notes),
        "",
        "The machine is shared and has 2 cores: absolute times move from run to run by tens of "
        "percent; medians and ratios from one run are what to read.",
        "",
        "## Floors (paper maps, series1 .. series5)",
        "",
        "| floor | measured | verdict |",
        "| --- | --- | --- |",
        *[f"| {a} | {b} | {c} |" for a, b, c in floors(records)],
        "",
        "## Paper maps: time and length per planner",
        "",
        key_table(records, PAPER_MAPS),
        "",
        "## Hard families: success and widening rounds",
        "",
        hard_table(records),
        "",
        f"Exact reference planner `visibility`: median time {ms(median(vis))}, p95 "
        f"{ms(p95(vis))} over {len(vis)} worlds."
        if vis
        else "Exact reference planner `visibility`: n/a (not in this build of the core).",
        "",
        "## Independent collision check",
        "",
        (f"{len(bad)} paths in collision:\n\n" + "\n".join(
            f"- {r['planner']} on {r['map']} seed {r['seed']}: {r['collision_detail']}"
            for r in bad))
        if bad
        else f"All {sum(r['success'] for r in records)} paths found are free of collisions.",
        "",
        f"Paths shorter than the exact optimum (length/opt < 1 - 1e-9, which would be a bug): "
        f"{len(shorter_than_optimum(records))}.",
        "",
        "## Every planner and family",
        "",
        summary_table(records),
        "",
        ratio_table(records, DEFAULT_PAIRS),
        "",
        *[f"![{p.stem}]({rel(p)})" for p in pictures],
        "",
    ]  # fmt: skip
    if rows:
        parts += ["## Scale", "", scale_section(rows, rel(figs / "scale.png")), ""]
    parts += [DEFINITIONS]
    path.write_text("\n".join(parts), encoding="utf-8")
    return path


DEFINITIONS = """## What is measured

- **time**: wall-clock seconds of one plan. Ours: `timing.total` as the core reports it (search,
  pruning and tightening, smoothing and repair); "Python call" adds building the world from the
  scenario and converting the result, i.e. `mrrt.plan()` timed around. OMPL: `solve()` plus
  `simplifyMax()` (setup excluded), in C++ (native) or from Python (collision checks in Python).
  Medians and p95 are over the successful runs.
- **length/opt**: path length over the exact shortest path of the same world (planner
  `visibility`).
- **curvature_ok**: every corner of the path meets the turning radius R_min (the world's own,
  then R_min = 1 m and 2 m by smoothing the same polyline again with `min_turn_radius`). A
  path with sharp corners (no smoothing: rrt, OMPL) has unbounded curvature and is never ok.
- **smoothness** (Nav2's smoother benchmark): the path resampled at equal arc-length spacing
  h = L / ceil(L / 0.05 m), then the sum over interior points of |p[i+1] - 2 p[i] + p[i-1]|²,
  in m²; 0 for a straight line, only comparable between paths resampled alike.
- **clearance**: the smallest distance from the path to the boundary of any inflated disk
  (obstacles and nodes grown by the robot radius); 0 for a path that touches one.
- **collision**: the independent check in `mrrt.bench.metrics` (numpy, never the core): exact
  point-to-segment distances for straight pieces, samples at most 1 cm apart on curves and
  arcs, against the inflated disks of `Scenario.world_info()`, and the free bounds; a path is
  free when it enters no disk deeper than 1e-9 m.
- **widening rounds**: M-RRT's search rounds after the first (each widens the corridor).
- **vertices**: points of the polyline that was smoothed (OMPL: of the simplified path).
"""


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m mrrt.bench.report [FILE.md]``: the same as ``mrrt bench --report``."""
    import sys

    args = list(sys.argv[1:] if argv is None else argv)
    target = Path(args[0] if args else "docs/benchmarks.md")
    write_doc(target)
    print(f"report written  {target}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
