"""What ``mrrt bench`` writes: the runs as CSV, a markdown summary, box plots, and (through
:mod:`.ompl_format`) OMPL's plain-text benchmark logs and an SQLite database in OMPL's
benchmark schema, the one Planner Arena opens; and :func:`bench`, which runs the benchmark and
writes them all. docs/benchmarks.md is written by :mod:`.doc`.
"""

from __future__ import annotations

import csv
import math
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .. import plot
from .ompl_format import write_ompl_logs, write_sqlite
from .runner import (
    DISCRETE,
    OMPL_BACKENDS,
    OMPL_PLANNERS,
    REFERENCE,
    describe,
    make_tasks,
    optimum_available,
    optimum_status,
    run,
    seed_range,
    spec,
    tolerated,
    violations,
)

Record = Mapping[str, Any]

#: The columns of runs.csv, in order (every record has them; OMPL-only ones are blank for ours).
CSV_COLUMNS = (
    "planner", "backend", "algorithm", "map", "family", "seed", "world_seed", "success", "status",
    "time_total", "time_call", "time_read", "time_search", "time_post", "time_prune", "time_smooth",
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
    ("ompl_native_RRTConnect_discrete", "mrrt_default"),
    ("ompl_py_RRTConnect_discrete", "mrrt_default"),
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
        f"- seeds: {seed_range(d['seeds'])} (each seed draws the world and seeds the planner)",
        f"- exact optimum: {optimum}",
    ]
    return "\n".join(lines + [f"- {n}" for n in notes])


def shorter_than_optimum(records: Sequence[Record], tol: float = 1e-9) -> list[Record]:
    """Runs whose path is shorter than the exact optimum (impossible unless one is wrong)."""
    return [r for r in records if float(r["length_ratio"]) < 1.0 - tol]


def planners_legend(records: Sequence[Record]) -> str:
    """What each planner label of the records stands for."""
    return "\n".join(f"- `{p}`: {spec(p).about}" for p in planners_in(records))


def summary_markdown(records: Sequence[Record], notes: Sequence[str] = ()) -> str:
    bad = violations(records)
    loose = tolerated(records)
    parts = ["# mrrt bench", "", header(records, notes), "", planners_legend(records), ""]
    if bad:
        parts += ["## COLLISIONS (independent check)", ""]
        parts += [
            f"- {r['planner']} on {r['map']} seed {r['seed']}: {r['collision_detail']}" for r in bad
        ]
        parts.append("")
    if loose:
        parts += ["## Paths of discrete motion checks in collision (OMPL's known limit)", ""]
        parts += [
            f"- {r['planner']} on {r['map']} seed {r['seed']}: {r['collision_detail']}"
            for r in loose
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
        "Median time of one planner over the median time of another, per family (above 1: the "
        "second is faster).",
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
            # The speed floors' anchor: OMPL's own (discrete) motion checks.
            labels.append(f"{OMPL_BACKENDS[b]}_RRTConnect{DISCRETE}")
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
    progress: str | None = "bench",
) -> tuple[list[dict[str, Any]], dict[str, Path], list[str]]:
    """Run the benchmark and write every output; returns the records, the files and the
    notes (skipped OMPL backends, collisions). ``progress`` labels the bar on stderr (drawn
    on a terminal); ``None`` draws none."""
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
    records = run(tasks, jobs=jobs, scheduler=scheduler, progress=progress)
    total = time.monotonic() - t0
    notes.append(
        f"{len(records)} runs in {total:.1f} s, "
        + (
            f"on the Dask cluster at {scheduler}"
            if scheduler
            else f"{jobs} at a time"
            if jobs
            else "on every core"
        )
        + f", time limit {time_limit:g} s per run"
    )
    files = write_all(records, out, total, notes)
    return records, files, notes
