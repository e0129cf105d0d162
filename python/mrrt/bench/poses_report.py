"""What ``mrrt bench --poses`` writes (:mod:`.poses` runs it): ``poses.json`` (every row),
``summary.md`` (the tables below) and ``times.png`` / ``length_ratio.png`` (box plots per
family).

- per family and planner: runs, successes, rows that passed the independent check, the largest
  heading error at either end, the largest curvature times R_min, length and time (median and
  p95 over the successful runs);
- paired with OMPL's Dubins anchors on the same world and seed (both found a path): our length
  over OMPL's (median, p95) and OMPL's time over ours (median);
- the preferred-clearance pairs on the paper maps: median clearance without and with it, and
  the length it costs (preferred / plain - 1, median and p95).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from .. import plot
from . import poses, runner
from .report import fmt, median, ms, p95

Row = Mapping[str, Any]

FORMAT = "mrrt-bench-poses/1"


def _in_order(values: Iterable[str]) -> list[str]:
    return list(dict.fromkeys(values))


def _max(values: Iterable[Any]) -> float:
    xs = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    return max(xs) if xs else math.nan


def _sci(v: float) -> str:
    return "n/a" if not math.isfinite(v) else f"{v:.2g}"


def family_table(rows: Sequence[Row]) -> str:
    """One line per family and planner (see the module doc)."""
    lines = [
        "| family | planner | runs | success | passed check | max heading error (rad) | "
        "max curvature x R_min | length median, p95 (m) | time median, p95 |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for fam in _in_order(r["family"] for r in rows):
        for planner in _in_order(r["planner"] for r in rows):
            rs = [r for r in rows if r["family"] == fam and r["planner"] == planner]
            if not rs:
                continue
            ok = [r for r in rs if r["success"]]
            passed = sum(bool(r["passed"]) for r in ok)
            heading = _max(
                r.get(k) for r in ok for k in ("start_heading_error", "goal_heading_error")
            )
            curv = _max(r.get("curvature_r_min") for r in ok) if rs[0]["ours"] else math.nan
            lengths = [r["length"] for r in ok]
            times = [r["time"] for r in ok]
            lines.append(
                f"| {fam} | {planner} | {len(rs)} | {len(ok)} ({100 * len(ok) / len(rs):.0f} %) | "
                f"{passed}/{len(ok)} | {_sci(heading)} | "
                f"{'n/a' if not math.isfinite(curv) else f'{curv:.12g}'} | "
                f"{fmt(median(lengths), 4)}, {fmt(p95(lengths), 4)} | "
                f"{ms(median(times))}, {ms(p95(times))} |"
            )
    return "\n".join(lines)


def pairs(rows: Sequence[Row], ours: str, other: str) -> list[tuple[Row, Row]]:
    """``(ours, other)`` rows on the same world and seed where both found a path."""
    by = {(r["world"], r["seed"]): r for r in rows if r["planner"] == other and r["success"]}
    return [
        (r, by[(r["world"], r["seed"])])
        for r in rows
        if r["planner"] == ours and r["success"] and (r["world"], r["seed"]) in by
    ]


def paired_table(rows: Sequence[Row]) -> str:
    """Per family, ours against each OMPL anchor that ran (see the module doc)."""
    lines = [
        "| family | ours | OMPL | pairs | length ours / OMPL median, p95 | "
        "time OMPL / ours median |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    planners = _in_order(r["planner"] for r in rows)
    others = [p for p in poses.OMPL.values() if p in planners]
    fams = _in_order(r["family"] for r in rows if r["planner"] in others)
    for fam in [*fams, "all"]:
        rs = [r for r in rows if fam in ("all", r["family"])]
        for ours in [p for p in poses.OURS if p in planners]:
            for other in others:
                ps = pairs(rs, ours, other)
                lr = [a["length"] / b["length"] for a, b in ps]
                tr = [b["time"] / a["time"] for a, b in ps if a["time"] > 0]
                lines.append(
                    f"| {fam} | {ours} | {other} | {len(ps)} | "
                    f"{fmt(median(lr), 4)}, {fmt(p95(lr), 4)} | {fmt(median(tr), 3)} |"
                )
    return "\n".join(lines)


def clearance_table(rows: Sequence[Row]) -> str:
    """Per paper map and over all: the preferred-clearance pairs (see the module doc)."""
    lines = [
        "| map | pairs | median min clearance plain (m) | median min clearance preferred (m) | "
        "length cost median, p95 |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name in [*_in_order(r["world"] for r in rows), "all"]:
        rs = [r for r in rows if name in ("all", r["world"])]
        both = [r for r in rs if r["plain_success"] and r["preferred_success"]]
        cost = [r["length_cost"] for r in both]
        lines.append(
            f"| {name} | {len(both)}/{len(rs)} | "
            f"{fmt(median([r['plain_clearance'] for r in both]), 3)} | "
            f"{fmt(median([r['preferred_clearance'] for r in both]), 3)} | "
            f"{_pct(median(cost))}, {_pct(p95(cost))} |"
        )
    return "\n".join(lines)


def _pct(v: float) -> str:
    return "n/a" if not math.isfinite(v) else f"{100 * v:+.2f} %"


def failed(rows: Sequence[Row]) -> list[Row]:
    """Our rows with a path that failed the independent check."""
    return [r for r in rows if r["ours"] and r["success"] and not r["passed"]]


def summary(
    rows: Sequence[Row],
    clearance: Sequence[Row],
    meta: Mapping[str, Any],
    notes: Sequence[str],
    pictures: Sequence[str] = (),
) -> str:
    """The text of summary.md, showing the ``pictures`` (file names beside it)."""
    host = meta["machine"]
    parts = [
        "# mrrt bench --poses",
        "",
        f"- machine: `{host['machine']}`, {host['platform']}, {host['cpu']}, "
        f"{host['cores']} cores; mrrt {host['mrrt_version']}, Python {host['python']}",
        f"- seeds: {runner.seed_range(meta['seeds'])}; time limit {meta['time_limit']:g} s "
        "per run; headings uniform in [-π, π), seeded by the seed and the world's name",
        f"- judged by `mrrt.bench.posecheck` (ours): headings within {poses.HEADING_TOL:g} rad, "
        f"curvature at most 1/R_min + {poses.CURVATURE_TOL:g}, clearance at least the hard "
        "clearance (grid cells count, less the robot radius), G1 joints; OMPL: its record's "
        "`verified` (dense poses checked against the disks, the grid's grown cells and the asked "
        "poses; on a real map again against the cells read from the map file)",
        *[f"- {n}" for n in notes],
        "",
    ]
    bad = failed(rows)
    if bad:
        parts += ["## FAILED THE INDEPENDENT CHECK", ""]
        parts += [
            f"- {r['planner']} on {r['world']} seed {r['seed']}: {'; '.join(r['failures'])} "
            f"(the record's own curvature_ok: {str(r['curvature_ok']).lower()})"
            for r in bad
        ]
        parts.append("")
    crashed = [r for r in rows if str(r.get("status", "")).startswith("crashed")]
    if crashed:
        parts += ["## Anchor runs that crashed", ""]
        parts += [
            f"- {r['planner']} on {r['world']} seed {r['seed']}: {r['status']} (counted as no path)"
            for r in crashed
        ]
        parts.append("")
    parts += [
        "## Per family and planner",
        "",
        "Success: the planner returned a path (ours: status `exact`). Heading error and "
        "curvature x R_min are the largest over the successful runs (OMPL's curvature is 1/R_min "
        "by construction and is not measured). Times are the planners' own: ours `timing.total`, "
        "OMPL solve() + simplifyMax().",
        "",
        family_table(rows),
        "",
        "## Paired against OMPL's Dubins RRTConnect + simplifyMax",
        "",
        "Same world, seed and headings, both found a path. On the real maps OMPL is given the "
        "cells grown by the robot radius.",
        "",
        paired_table(rows),
        "",
        f"## Preferred clearance ({poses.PREFERRED:g} m), paper maps, no headings",
        "",
        "M-RRT default, once plain and once with `preferred_clearance`; min clearance from "
        "`mrrt.bench.posecheck` (to the grown disks), length cost = preferred / plain - 1.",
        "",
        clearance_table(clearance),
        "",
        *[f"![{Path(p).stem}]({p})" for p in pictures],
        "",
    ]
    return "\n".join(parts)


def _plain(v: Any) -> Any:
    """``v`` with non-finite floats as ``None`` (JSON has no inf or nan)."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def write_plots(rows: Sequence[Row], out: Path) -> list[Path]:
    """``times.png`` (time per run, per planner) and ``length_ratio.png`` (our length over OMPL
    native Dubins on the same world and seed), one panel per family."""
    fams = _in_order(r["family"] for r in rows)
    planners = _in_order(r["planner"] for r in rows)
    times = {
        f: {
            p: [r["time"] * 1e3 if r["success"] else math.inf for r in rows
                if r["family"] == f and r["planner"] == p]
            for p in planners
            if any(r["family"] == f and r["planner"] == p for r in rows)
        }
        for f in fams
    }  # fmt: skip
    plot.distributions(
        out / "times.png", times, xlabel="plan time (ms, log scale)", log=True,
        title="Plan time per run with random start and goal headings, by family",
    )  # fmt: skip
    written = [out / "times.png"]
    native = poses.OMPL["native"]
    ratios: dict[str, dict[str, list[float]]] = {}
    for f in fams:
        in_family = [r for r in rows if r["family"] == f]
        panel = {
            p: [a["length"] / b["length"] for a, b in pairs(in_family, p, native)]
            for p in poses.OURS
            if p in planners
        }
        panel = {p: v for p, v in panel.items() if v}
        if panel:  # a family where OMPL never found a path has nothing to compare
            ratios[f] = panel
    if ratios:
        plot.distributions(
            out / "length_ratio.png", ratios, xlabel="length / OMPL native Dubins length",
            title="Path length over OMPL's Dubins RRTConnect + simplifyMax, same world and seed",
            reference=1.0,
        )  # fmt: skip
        written.append(out / "length_ratio.png")
    return written


def write_all(
    rows: Sequence[Row],
    clearance: Sequence[Row],
    out: Path,
    meta: Mapping[str, Any],
    notes: Sequence[str],
) -> dict[str, Path]:
    """Every output in ``out``; returns them by kind."""
    out.mkdir(parents=True, exist_ok=True)
    files = {"json": out / "poses.json", "summary": out / "summary.md"}
    doc = {"format": FORMAT, **meta, "notes": list(notes), "runs": rows, "clearance": clearance}
    files["json"].write_text(json.dumps(_plain(doc), indent=1) + "\n", encoding="utf-8")
    for p in write_plots(rows, out):
        files[p.stem] = p
    pictures = [files[k].name for k in ("times", "length_ratio") if k in files]
    text = summary(rows, clearance, meta, notes, pictures)
    files["summary"].write_text(text, encoding="utf-8")
    return files


def bench(
    out: Path,
    *,
    built_in: Sequence[str],
    maps: Sequence[str],
    seeds: Sequence[int],
    time_limit: float,
    ompl: Sequence[str],
) -> tuple[list[dict[str, Any]], dict[str, Path], list[str]]:
    """Run both parts (:func:`mrrt.bench.poses.run_poses` on ``built_in`` maps and real map
    files ``maps``, :func:`mrrt.bench.poses.run_clearance` on the paper maps among
    ``built_in``) and write every output; returns the pose rows, the files and the notes."""
    backends, notes = poses.ompl_available(ompl)
    if not poses.dubins_baseline_available():
        notes.append("rrt_connect_dubins skipped: this build's rrt_connect has no `steering`")
    t0 = time.monotonic()
    rows = poses.run_poses(built_in, seeds, time_limit, backends, maps)
    paper = [m for m in built_in if m in runner.PAPER_MAPS]
    clearance = poses.run_clearance(paper, seeds, time_limit)
    notes.append(
        f"{len(rows)} pose runs and {2 * len(clearance)} clearance runs in "
        f"{time.monotonic() - t0:.1f} s, one at a time"
    )
    meta = {"machine": runner.machine(), "seeds": list(seeds), "time_limit": time_limit}
    files = write_all(rows, clearance, out, meta, notes)
    return rows, files, notes
