"""``mrrt bench --dynamic``: closed-loop runs among moving obstacles, M-RRT against RRT
replanning (docs/dynamic.md).

Protocol: on each of the paper's five maps (series1 .. series5, 20 to 100 static obstacles),
run ``r`` = 0 .. reps-1 draws its world with world seed ``r`` and ``MOVING[r % 5]`` moving
obstacles (5 to 50) at speeds up to ``SPEEDS[r % 2]`` times the node's own (the core's
:func:`mrrt.dynamic_scenario`); every planner drives that same world with planner seed ``r``.
Each log is re-checked by the independent :mod:`mrrt.timecheck` (:meth:`mrrt.SimLog.check`).
Runs go on threads (the core releases the GIL).
"""

from __future__ import annotations

import concurrent.futures as cf
import csv
import math
import os
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import plot, sim
from ..api import ParameterError
from . import pool
from .progress import Progress, Silent
from .report import fmt, ms
from .runner import PAPER_MAPS, machine

MAPS = PAPER_MAPS
PLANNERS = ("mrrt", "rrt")
MOVING = (5, 10, 20, 35, 50)
#: Top obstacle speed as a fraction of the node's speed (the node's is 1 m/s on these maps).
SPEEDS = (0.5, 1.0)
NODE_SPEED = 1.0
REPS = 100
QUICK_REPS = 10

Record = dict[str, Any]

CSV_COLUMNS = (
    "map", "run", "world_seed", "n_moving", "max_speed", "planner", "seed", "outcome",
    "success", "collisions_avoidable", "collisions_unavoidable", "time_to_goal",
    "driven_length", "sim_time", "replans", "latency_median", "latency_p99", "latency_max",
    "min_clearance", "max_abs_u", "dt", "stops", "check_ok", "check_avoidable", "check_unavoidable",
    "check_obstacle_deviation", "check_verdict", "wall_time", "error",
)  # fmt: skip


def one_run(map_name: str, run: int, planner: str, params: Mapping[str, Any]) -> Record:
    """Simulate run ``run`` on ``map_name`` with ``planner``; the record of what happened."""
    n_moving, top = MOVING[run % len(MOVING)], SPEEDS[run % len(SPEEDS)] * NODE_SPEED
    rec: Record = {
        "map": map_name, "run": run, "world_seed": run, "n_moving": n_moving,
        "max_speed": top, "planner": planner, "seed": run, "error": "",
    }  # fmt: skip
    scenario = sim.dynamic_scenario(map_name, n_moving, top, run)
    t0 = time.perf_counter()
    try:
        log = sim.simulate(scenario, planner=planner, seed=run, **params)
    except RuntimeError as e:  # a core bug: recorded, not fatal to the other runs
        rec.update(outcome="error", success=False, error=str(e), wall_time=math.nan)
        rec["latencies"] = []
        return rec
    rec["wall_time"] = time.perf_counter() - t0
    st = log.stats()
    report = log.check(scenario)
    contacts = log.contacts
    rec.update(
        outcome=log.outcome,
        success=log.reached,
        collisions_avoidable=sum(1 for c in contacts if not c.get("unavoidable")),
        collisions_unavoidable=sum(1 for c in contacts if c.get("unavoidable")),
        time_to_goal=st["time_to_goal"],
        driven_length=st["driven_length"],
        sim_time=float(log.t[-1]),
        replans=int(st["replans"]),
        latency_median=st["latency_median"],
        latency_p99=st["latency_p99"],
        latency_max=float(log.latencies.max()) if log.latencies.size else math.nan,
        min_clearance=st["min_clearance"],
        dt=log.dt,
        max_abs_u=st["max_abs_u"],
        stops=len(log.stops),
        check_ok=report.ok,
        check_avoidable=len(report.avoidable),
        check_unavoidable=len(report.unavoidable),
        check_obstacle_deviation=report.obstacle_deviation,
        check_verdict=report.verdict(),
        latencies=log.latencies.tolist(),
    )
    return rec


def run_all(
    maps: Sequence[str] = MAPS,
    planners: Sequence[str] = PLANNERS,
    reps: int = REPS,
    *,
    jobs: int | None = None,
    params: Mapping[str, Any] | None = None,
    quiet: bool = False,
) -> list[Record]:
    """Every (map, run, planner), on ``jobs`` threads (default: every core), in that order;
    a progress bar on a terminal unless ``quiet``."""
    todo = [(m, r, p) for m in maps for r in range(reps) for p in planners]
    bar = Progress(len(todo), "bench --dynamic", stream=Silent() if quiet else None)
    out: list[Record | None] = [None] * len(todo)
    try:
        with pool.threads(jobs or os.cpu_count() or 1) as threads:
            futures = {threads.submit(one_run, *t, params or {}): i for i, t in enumerate(todo)}
            for fut in cf.as_completed(futures):
                out[futures[fut]] = fut.result()
                bar.update()
    finally:
        bar.close()
    host = machine()
    return [{**r, **host} for r in out if r is not None]


# --- Tables, plots, files ------------------------------------------------------------------


def _cell(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float) and not math.isfinite(v):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return str(v)


def write_csv(records: Sequence[Record], path: Path) -> None:
    """One row per run, :data:`CSV_COLUMNS`."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(CSV_COLUMNS)
        for r in records:
            w.writerow([_cell(r.get(c, "")) for c in CSV_COLUMNS])


def _median(values: Sequence[float]) -> float:
    a = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    return float(np.median(a)) if a.size else math.nan


def _pct(values: Sequence[float], q: float) -> float:
    a = np.asarray([v for v in values if math.isfinite(v)], dtype=float)
    return float(np.percentile(a, q)) if a.size else math.nan


def _row(label: str, rs: Sequence[Record]) -> str:
    ok = [r for r in rs if r["success"]]
    lat = [x for r in rs for x in r.get("latencies", [])]
    avoid = sum(r.get("collisions_avoidable", 0) for r in rs)
    unavoid = sum(r.get("collisions_unavoidable", 0) for r in rs)
    failed_checks = sum(1 for r in rs if not r.get("check_ok", False))
    outcomes = {o: sum(1 for r in rs if r["outcome"] == o) for o in (*sim.OUTCOMES, "error")}
    cells = [
        label,
        str(len(rs)),
        f"{100.0 * len(ok) / len(rs):.0f} %" if rs else "n/a",
        str(avoid),
        str(unavoid),
        f"{outcomes['timeout']} / {outcomes['stuck']}"
        + (f" ({outcomes['error']} errors)" if outcomes["error"] else ""),
        fmt(_median([r["time_to_goal"] for r in ok]), 4, " s"),
        fmt(_median([r["driven_length"] for r in ok]), 4, " m"),
        fmt(_median([float(r.get("replans", math.nan)) for r in rs]), 3) + f" ({len(lat)})",
        ms(_pct(lat, 50)),
        ms(_pct(lat, 99)),
        f"{len(rs) - failed_checks} / {len(rs)}",
    ]
    return "| " + " | ".join(cells) + " |"


_HEAD = (
    "| | runs | reached | collisions (avoidable) | collisions (unavoidable) | timeout / stuck "
    "| time to goal (median) | driven length (median) | replans: median (total) "
    "| replan latency median | replan latency p99 | independent check ok |\n"
    "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
)


def summary_markdown(records: Sequence[Record]) -> str:
    """The tables: per planner, then per planner and number of moving obstacles, then per
    planner and map. Latency percentiles pool every replan of the group."""
    planners = list(dict.fromkeys(r["planner"] for r in records))
    periods = sorted({r["dt"] for r in records if math.isfinite(r.get("dt", math.nan))})
    period = f"{periods[0] * 1e3:g} ms" if len(periods) == 1 else "see runs.csv"
    parts = [
        "Replan latency is wall-clock time on this machine, with the runs sharing its cores "
        f"(the control period is {period}). Time to goal and driven length: runs that reached "
        "the goal.\n",
        "### All runs\n",
        _HEAD,
    ]
    parts += [
        _row(plot.planner_label(p), [r for r in records if r["planner"] == p]) for p in planners
    ]
    parts += ["", "### By number of moving obstacles\n", _HEAD]
    for n in sorted({r["n_moving"] for r in records}):
        for p in planners:
            rs = [r for r in records if r["planner"] == p and r["n_moving"] == n]
            parts.append(_row(f"{plot.planner_label(p)}, {n} moving", rs))
    parts += ["", "### By map\n", _HEAD]
    for m in dict.fromkeys(r["map"] for r in records):
        for p in planners:
            rs = [r for r in records if r["planner"] == p and r["map"] == m]
            parts.append(_row(f"{plot.planner_label(p)}, {m}", rs))
    bad = [r for r in records if not r.get("check_ok", False)]
    parts.append("")
    if bad:
        parts.append(f"Runs the independent check did not pass ({len(bad)}):\n")
        parts += [
            f"- {r['planner']} on {r['map']} run {r['run']} ({r['outcome']}): "
            f"{r.get('check_verdict') or r.get('error')}"
            for r in bad
        ]
    else:
        parts.append("The independent check (mrrt.timecheck) passed every run.")
    return "\n".join(parts) + "\n"


def write_plots(records: Sequence[Record], out: Path) -> list[Path]:
    """``latency.png`` (every replan's latency) and ``time_to_goal.png``, per planner."""
    planners = list(dict.fromkeys(r["planner"] for r in records))

    def by(key: str) -> dict[str, dict[str, list[float]]]:
        return {
            f"{n} moving": {
                plot.planner_label(p): (
                    [1e3 * x for r in records if r["planner"] == p and r["n_moving"] == n
                     for x in r.get("latencies", [])]
                    if key == "latency"
                    else [r[key] if r["success"] else math.inf for r in records
                          if r["planner"] == p and r["n_moving"] == n]
                )
                for p in planners
            }
            for n in sorted({r["n_moving"] for r in records})
        }  # fmt: skip

    lat, ttg = out / "latency.png", out / "time_to_goal.png"
    plot.distributions(
        lat, by("latency"), xlabel="replan latency (ms, log scale)", log=True,
        title="Replan latency, every replan, by number of moving obstacles", dpi=90,
    )  # fmt: skip
    plot.distributions(
        ttg, by("time_to_goal"), xlabel="time to goal (s)",
        title="Time to goal of the runs that reached it, by number of moving obstacles", dpi=90,
    )  # fmt: skip
    return [lat, ttg]


def protocol(records: Sequence[Record], reps: int, wall: float) -> str:
    """What was run, on what machine."""
    host = machine()
    maps = ", ".join(dict.fromkeys(r["map"] for r in records))
    moving = ", ".join(str(n) for n in MOVING[: min(reps, len(MOVING))])
    speeds = ", ".join(f"{s:g}" for s in SPEEDS[: min(reps, len(SPEEDS))])
    return (
        f"Maps {maps}; {reps} runs each (run r: world seed r, planner seed r, "
        f"{moving} moving obstacles by r mod {len(MOVING)}, top speed {speeds} x the node's "
        f"{NODE_SPEED:g} m/s by r mod {len(SPEEDS)}); every planner on the same worlds. "
        f"{len(records)} simulations in {wall:.0f} s on {host.get('cpu', '?')} "
        f"({host.get('cores', '?')} cores), mrrt {host.get('mrrt_version', '?')}."
    )


def write_all(out: Path, records: Sequence[Record], reps: int, wall: float) -> dict[str, Path]:
    """``runs.csv``, ``summary.md``, ``latency.png``, ``time_to_goal.png`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": out / "runs.csv", "summary": out / "summary.md"}
    write_csv(records, files["csv"])
    text = "## mrrt bench --dynamic\n\n" + protocol(records, reps, wall) + "\n\n"
    files["summary"].write_text(text + summary_markdown(records), encoding="utf-8")
    for p in write_plots(records, out):
        files[p.stem] = p
    return files


def write_doc(
    path: Path, records: Sequence[Record], reps: int, wall: float, command: str
) -> list[Path]:
    """docs/dynamic.md: the protocol, the tables and the two figures (in ``<stem>/`` beside
    it)."""
    figs = path.parent / path.stem
    figs.mkdir(parents=True, exist_ok=True)
    written = write_plots(records, figs)
    rel = [f"{figs.name}/{p.name}" for p in written]
    text = (
        "# Moving obstacles: closed-loop runs, M-RRT against RRT\n\n"
        f"Generated by `{command}`; do not edit by hand (rerun it).\n\n"
        "Each run drives the robot from start to goal among moving obstacles, predicting them "
        "over the horizon and replanning when a collision is predicted (docs/simulate.md). "
        "A collision is *avoidable* unless the node had already stopped when the obstacle "
        "reached it; the independent check (`mrrt.timecheck`, numpy only) recomputes the "
        "obstacles from each scenario's motion spec and re-checks every driven trajectory, "
        "conservatively between samples.\n\n"
        "## Protocol\n\n" + protocol(records, reps, wall) + "\n\n"
        "## Results\n\n" + summary_markdown(records) + "\n"
        f"![replan latency]({rel[0]})\n\n![time to goal]({rel[1]})\n"
    )
    path.write_text(text, encoding="utf-8")
    return [path, *written]


def cli(args: Any) -> int:
    """``mrrt bench --dynamic`` (its flags: --out, --report, --maps, --planners, --reps,
    --jobs, -q); exit status 3 when a run collided avoidably or failed the independent check."""
    import sys

    reps = args.reps or REPS
    maps = args.maps or list(MAPS)
    planners = args.planners or list(PLANNERS)
    for p in planners:
        if p not in PLANNERS:
            raise ParameterError(
                f"--planners: with --dynamic, one of {', '.join(PLANNERS)}, got {p!r}"
            )
    from .. import io as _io

    if args.report is None:
        _io.prepare_folder(args.out)
    else:
        _io.prepare_output(args.report)
    t0 = time.perf_counter()
    records = run_all(maps, planners, reps, jobs=args.jobs, quiet=args.quiet)
    wall = time.perf_counter() - t0
    if args.report is not None:
        command = f"mrrt bench --dynamic --reps {reps} --report {args.report}"
        files = write_doc(Path(args.report), records, reps, wall, command)
    else:
        files = list(write_all(Path(args.out), records, reps, wall).values())
    if not args.quiet:
        for path in files:
            print(f"{'written':<16}{path}")
    bad = [r for r in records if not r.get("check_ok", False) or r.get("collisions_avoidable")]
    for r in bad:
        print(
            f"mrrt bench --dynamic: {r['planner']} on {r['map']} run {r['run']} "
            f"({r['outcome']}): {r.get('check_verdict') or r.get('error')}",
            file=sys.stderr,
        )
    return 3 if bad else 0
