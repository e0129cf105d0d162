"""``mrrt reproduce``: the paper's Figs 15-20 and their numbers, regenerated from nothing
(docs/reproduce.md).

Figs 15-18 draw M-RRT and RRT on the low-density map and on the 100-obstacle map (world seed 0,
planner seed 0). Figs 19-20 show every one of ``reps`` repetitions (planner seeds 0 .. reps-1)
with the median and interquartile range per planner, on the five maps of 20 to 100 obstacles,
each drawn once with world seed 0, as the paper repeats its runs on fixed maps (the times are
heavy-tailed: a mean lies far above most runs); the table gives mean, median, p95 and the
success rate per planner and map, and each length over the exact optimum (planner
``visibility``, when the core has it). Every table reports both M-RRT presets: ``paper`` (the
paper's §4 procedure) and ``default`` (ours).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import api, plot
from . import runner
from .report import finite, fmt

#: The planners of the figures and the table (runner labels) and how the figures name them.
PLANNERS = {"rrt": "RRT", "mrrt_paper": "M-RRT (paper preset)", "mrrt_default": "M-RRT (default)"}
#: The maps of Figs 15-18: (map, M-RRT figure, RRT figure).
PATH_FIGURES = (("low_density", 15, 16), ("hundred", 17, 18))
#: The five maps of Figs 19-20.
SERIES = runner.PAPER_MAPS
WORLD_SEED = 0
#: Seconds each run may take (the planners' own default time limit).
TIME_LIMIT = 10.0
QUICK_REPS = 10


def _obstacles(map_name: str) -> int:
    return len(api.Scenario.paper_default(WORLD_SEED, map=map_name).obstacles)


def run(reps: int, jobs: int | None = None, quiet: bool = False) -> list[dict[str, Any]]:
    """The records of every repetition (and one run of the exact planner per map)."""
    maps = [m for m, _, _ in PATH_FIGURES] + list(SERIES)
    tasks = runner.make_tasks(
        list(PLANNERS),
        maps,
        seeds=range(reps),
        time_limit=TIME_LIMIT,
        full_metrics=False,
        world_seed=WORLD_SEED,
    )
    if runner.optimum_available():
        tasks += runner.make_tasks(
            [runner.REFERENCE], maps, seeds=[0], time_limit=TIME_LIMIT, full_metrics=False,
            world_seed=WORLD_SEED,
        )  # fmt: skip
    return runner.run(tasks, jobs=jobs, progress=None if quiet else "reproduce")


def _stats(values: Sequence[float]) -> tuple[float, float, float]:
    a = finite(values)
    if not a.size:
        return (math.nan, math.nan, math.nan)
    return (float(np.mean(a)), float(np.median(a)), float(np.percentile(a, 95)))


def table_rows(records: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One row per map and planner: runs, success rate, time (s) and length (m) mean, median
    and p95 over the successful runs, the optimum and the length ratio's statistics."""
    rows = []
    for m in [m for m, _, _ in PATH_FIGURES] + list(SERIES):
        for p in PLANNERS:
            rs = [r for r in records if r["map"] == m and r["planner"] == p]
            ok = [r for r in rs if r["success"]]
            t = _stats([r["time_total"] for r in ok])
            length = _stats([r["length"] for r in ok])
            ratio = _stats([r["length_ratio"] for r in ok])
            rows.append(
                {
                    "map": m,
                    "obstacles": _obstacles(m),
                    "planner": p,
                    "runs": len(rs),
                    "success_rate": len(ok) / len(rs) if rs else math.nan,
                    "time_mean": t[0], "time_median": t[1], "time_p95": t[2],
                    "length_mean": length[0], "length_median": length[1], "length_p95": length[2],
                    "optimum": rs[0]["optimum"] if rs else math.nan,
                    "ratio_mean": ratio[0], "ratio_median": ratio[1], "ratio_p95": ratio[2],
                }
            )  # fmt: skip
    return rows


def table_markdown(rows: Sequence[Mapping[str, Any]], optimum: bool) -> str:
    na = "" if optimum else f" (n/a: {runner.optimum_status()[1]})"
    lines = [
        "| map | obstacles | planner | runs | success | time mean | time median | time p95 | "
        "length mean (m) | length median (m) | length p95 (m) | optimum (m) | "
        f"length/opt mean | length/opt median | length/opt p95{na} |",
        "|" + " --- |" * 15,
    ]
    for r in rows:
        ms = [fmt(r[k] * 1e3, 3, " ms") for k in ("time_mean", "time_median", "time_p95")]
        ln = [fmt(r[k], 5) for k in ("length_mean", "length_median", "length_p95")]
        ra = [fmt(r[k], 5) for k in ("ratio_mean", "ratio_median", "ratio_p95")]
        lines.append(
            f"| {r['map']} | {r['obstacles']} | {r['planner']} | {r['runs']} | "
            f"{fmt(100 * r['success_rate'], 3, '%')} | "
            + " | ".join(ms)
            + " | "
            + " | ".join(ln)
            + f" | {fmt(r['optimum'], 5)} | "
            + " | ".join(ra)
            + " |"
        )
    return "\n".join(lines)


def _csv_value(v: Any) -> str:
    if isinstance(v, float) and not math.isfinite(v):
        return "n/a"
    return str(v)


def write_table(
    rows: Sequence[Mapping[str, Any]], out: Path, optimum: bool, reps: int
) -> list[Path]:
    md, cs = out / "table.md", out / "table.csv"
    head = (
        f"# M-RRT vs RRT on the paper's maps ({reps} repetitions per planner and map)\n\n"
        f"World seed {WORLD_SEED}, planner seeds 0..{reps - 1}; times are the whole plan "
        "(search and post-processing) in wall-clock time, over the successful runs.\n\n"
    )
    md.write_text(head + table_markdown(rows, optimum) + "\n", encoding="utf-8")
    with open(cs, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(list(rows[0]))
        for r in rows:
            w.writerow([_csv_value(v) for v in r.values()])
    return [md, cs]


def draw_paths(out: Path, dpi: float = 110) -> list[Path]:
    """Figs 15-18: M-RRT (both presets) and RRT, world seed 0, planner seed 0."""
    written = []
    for m, fig_mrrt, fig_rrt in PATH_FIGURES:
        scenario = api.Scenario.paper_default(WORLD_SEED, map=m)
        for label, fig in (("mrrt_paper", fig_mrrt), ("mrrt_default", fig_mrrt), ("rrt", fig_rrt)):
            s = runner.OURS[label]
            result = api.plan(scenario, planner=s.algorithm, seed=0, **dict(s.params))
            path = out / f"fig{fig}_{label}_{m}.png"
            plot.save(path, scenario, result, dpi=dpi)
            written.append(path)
    return written


def _runs(
    records: Sequence[Mapping[str, Any]], m: str, p: str, key: str, scale: float = 1.0
) -> list[float]:
    """One value per run of planner ``p`` on map ``m`` (NaN for a failed run)."""
    return [
        scale * r[key] if r["success"] else math.nan
        for r in records
        if r["map"] == m and r["planner"] == p
    ]


def draw_series(
    records: Sequence[Mapping[str, Any]],
    rows: Sequence[Mapping[str, Any]],
    out: Path,
    reps: int,
    dpi: float = 110,
) -> list[Path]:
    """Fig 19 (plan time) and Fig 20 (path length) over the five maps: per planner and map,
    the median and the interquartile range of the successful runs, every run as a point."""
    by = {(r["map"], r["planner"]): r for r in rows}
    groups = [f"{by[(m, 'rrt')]['obstacles']} obstacles" for m in SERIES]
    times = {
        PLANNERS[p]: [_runs(records, m, p, "time_total", 1e3) for m in SERIES] for p in PLANNERS
    }
    lengths = {PLANNERS[p]: [_runs(records, m, p, "length") for m in SERIES] for p in PLANNERS}
    opt = [by[(m, "rrt")]["optimum"] for m in SERIES]
    f19, f20 = out / "fig19_search_time.png", out / "fig20_path_length.png"
    plot.strips(
        f19, groups, times, ylabel="plan time (ms, log scale)", log=True,
        title=f"Fig. 19: plan time (search + post-processing), {reps} runs per planner and map",
        dpi=dpi,
    )  # fmt: skip
    plot.strips(
        f20, groups, lengths, ylabel="path length (m)", dpi=dpi,
        reference=opt if all(math.isfinite(v) for v in opt) else None,
        reference_label="exact optimum (visibility)",
        zoom=[PLANNERS["mrrt_paper"], PLANNERS["mrrt_default"]],
        title=f"Fig. 20: path length, {reps} runs per planner and map",
    )  # fmt: skip
    return [f19, f20]


def reproduce(
    out: Path, reps: int = QUICK_REPS, jobs: int | None = None, quiet: bool = False
) -> list[Path]:
    """Every figure and table in ``out``; returns the files written. A progress bar goes to
    stderr on a terminal unless ``quiet``."""
    if isinstance(reps, bool) or not isinstance(reps, int) or reps < 1:
        raise api.ParameterError(f"reps: must be an integer >= 1, got {reps!r}")
    out.mkdir(parents=True, exist_ok=True)
    records = run(reps, jobs, quiet)
    rows = table_rows(records)
    files = write_table(rows, out, runner.optimum_available(), reps)
    files += draw_paths(out)
    files += draw_series(records, rows, out, reps)
    return files
