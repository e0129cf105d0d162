"""docs/benchmarks.md: the documented protocol (``mrrt bench --report FILE.md``): every
planner on the paper maps and the hard families with both OMPL anchors, the performance
floors judged on the numbers of that one run, and the scale study (:mod:`.scale`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from .. import plot
from . import metrics
from .progress import Phases
from .report import (
    DEFAULT_PAIRS,
    Record,
    bench,
    column,
    families_in,
    fmt,
    header,
    maps_of,
    median,
    ms,
    p95,
    pct,
    planners_in,
    planners_legend,
    ratio_table,
    select,
    shorter_than_optimum,
    summary_table,
    write_plots,
)
from .runner import (
    DISCRETE,
    HARD_MAPS,
    PAPER_MAPS,
    REFERENCE,
    approximate,
    default_planners,
    spec,
    tolerated,
    violations,
    world,
)
from .scale import scale_pair, scale_study

DOC_SEEDS = 20
DOC_TIME_LIMIT = 2.0
SCALE_SIZES = (100, 300, 1000, 3000, 10000, 30000, 100000)
#: Seeds per size: 20 up to the 10,000-obstacle world (the floor compares its time per metre
#: with the 100-obstacle one's, and three seeds of a small map are too few for a median), then
#: fewer as the worlds grow.
SCALE_SEEDS = {30000: tuple(range(5)), 100000: (0,)}
SCALE_SEEDS_DEFAULT = tuple(range(20))
SCALE_TIME_LIMIT = 60.0
MRRT = "mrrt_default"
NATIVE = "ompl_native_RRTConnect"
PYTHON = "ompl_py_RRTConnect"
#: The two anchors again with OMPL's own discrete motion checks (a tenth of the smallest
#: disk radius apart).
NATIVE_D = NATIVE + DISCRETE
PYTHON_D = PYTHON + DISCRETE
#: The resolutions (metres) of the native sweep: what discrete checks cost OMPL, what they miss.
SWEEP_RESOLUTIONS = (1.0, 0.5, 0.2, 0.1, 0.05, 0.03)


def _met(ok: bool | None) -> str:
    return "n/a" if ok is None else ("**met**" if ok else "**not met**")


def _speed_row(records: Sequence[Record], other: str, floor: float | None) -> tuple[str, str, str]:
    """M-RRT complete (Python call) against ``other`` on the paper maps: the floor's wording
    (or the comparison's, ``floor`` None), what was measured, and whether ``floor`` holds
    (``n/a`` when either side has no successful run)."""
    maps = list(PAPER_MAPS)
    mine = select(records, MRRT, maps)
    t_call = median(column(mine, "time_call"))
    t_core = median(column(mine, "time_total"))
    t_read = median(column(mine, "time_read"))
    theirs = select(records, other, maps)
    t = median(column(theirs, "time_total"))
    r_call, r_core = t / t_call, t / t_core
    how = "exact motion checks" if other in (NATIVE, PYTHON) else "discrete motion checks"
    free = sum(r["collision"] == "free" for r in theirs if r["success"])
    found = sum(bool(r["success"]) for r in theirs)
    what = (
        f"M-RRT complete at least {floor:g}x faster than {other} (+ simplifyMax; {how})"
        if floor
        else f"M-RRT complete against {other} (+ simplifyMax; {how})"
    )
    ok = r_call >= floor if floor and math.isfinite(r_call) else None
    return (
        what,
        f"median {ms(t)} vs {ms(t_call)} called from Python ({ms(t_core)} in the core): "
        f"{fmt(r_call)}x ({fmt(r_core)}x); reading the path's pieces and polyline then adds "
        f"{ms(t_read)}; OMPL's paths free: {free} of {found}",
        _met(ok) if floor else (f"{fmt(r_call)}x" if math.isfinite(r_call) else "n/a"),
    )


def floors(records: Sequence[Record]) -> list[tuple[str, str, str]]:
    """(floor, what was measured, met / not met / n/a) for the performance floors on the paper maps.

    The speed floors are judged against OMPL set up as the floors describe it: exact state
    checks and a motion resolution fine enough for the smallest disk (``*_discrete``, OMPL's
    own ``DiscreteMotionValidator``; its quoted 0.6 ms, 0.1 ms solve and 0.5 ms simplify, is
    this validator's cost, see :func:`motion_sweep`). The length floor holds against both
    OMPL set-ups. :func:`stronger` compares with OMPL given our exact motion validator."""
    maps = list(PAPER_MAPS)
    mine = select(records, MRRT, maps)
    out = [_speed_row(records, o, floor) for o, floor in ((NATIVE_D, 5.0), (PYTHON_D, 100.0))]
    ratio = column(mine, "length_ratio")
    m, p = median(ratio), p95(ratio)
    out.append(
        (
            "M-RRT median length / exact optimum <= 1.005 on the paper maps",
            f"median {fmt(m, 5)}, p95 {fmt(p, 5)}",
            _met(m <= 1.005 if math.isfinite(m) else None),
        )
    )
    refs = [(o, column(select(records, o, maps), "length_ratio")) for o in (NATIVE, NATIVE_D)]
    refs = [(o, median(c), p95(c)) for o, c in refs if c]
    ok = None if not (math.isfinite(m) and refs) else all(m <= rm and p <= rp for _, rm, rp in refs)
    out.append(
        (
            "M-RRT no longer than native OMPL RRTConnect + simplifyMax at median and p95",
            f"M-RRT {fmt(m, 5)} / {fmt(p, 5)} vs "
            + ("; ".join(f"{o} {fmt(rm, 5)} / {fmt(rp, 5)}" for o, rm, rp in refs) or "no OMPL"),
            _met(ok),
        )
    )
    found = [r for r in mine if r["success"]]
    shares = [pct([r.get(k, False) for r in found]) for k in
              ("curvature_ok", "curvature_ok_r1", "curvature_ok_r2")]  # fmt: skip
    out.append(
        (
            "At least 99% of successful M-RRT plans curvature_ok at the default R_min "
            "(R_min = 1 m and 2 m reported)",
            f"{fmt(shares[0], 3, '%')} of {len(found)} (1 m: {fmt(shares[1], 3, '%')}, 2 m: "
            f"{fmt(shares[2], 3, '%')})",
            _met(shares[0] >= 99.0 if found else None),
        )
    )
    vis = median(column(select(records, REFERENCE, maps), "time_total"))
    out.append(
        (
            "visibility median under 5 ms on the paper maps",
            f"median {ms(vis)}",
            _met(vis < 5e-3 if math.isfinite(vis) else None),
        )
    )
    return out


def stronger(records: Sequence[Record]) -> list[tuple[str, str, str]]:
    """M-RRT against the two OMPL anchors given our exact motion validator (a stronger,
    faster OMPL than the floors' set-up, no floor attached): (anchor, measured, ratio)."""
    return [_speed_row(records, other, None) for other in (NATIVE, PYTHON)]


def motion_sweep(seeds: int, on_batch: Callable[[], None] | None = None) -> list[dict[str, Any]]:
    """Native OMPL RRTConnect + simplifyMax on the paper maps with exact motion checks and with
    discrete ones at each of :data:`SWEEP_RESOLUTIONS`: median times, and how many of its
    paths the independent check finds in collision and how deep. Empty without native OMPL.
    ``on_batch`` is called after each map's batch at each resolution."""
    from . import ompl_native

    if not ompl_native.available()[0]:
        return []
    problems = [(m, s, *world(m, s)) for m in PAPER_MAPS for s in range(seeds)]
    rows = []
    for res in (None, *SWEEP_RESOLUTIONS):
        recs, times, bad, deepest = [], [], 0, 0.0
        for m in PAPER_MAPS:
            mine = [p for p in problems if p[0] == m]
            recs += zip(
                mine,
                ompl_native.run_batch(
                    [p[2] for p in mine], "RRTConnect", seeds=[p[1] for p in mine],
                    time_limit=DOC_TIME_LIMIT, simplify=True, paired=True,
                    motion="exact" if res is None else "discrete", motion_resolution=res,
                ),
            )  # fmt: skip
            if on_batch is not None:
                on_batch()
        for (_, _, _, w), r in recs:
            if not r["success"]:
                continue
            times.append((r["time_solve"], r["time_simplify"], r["time_total"]))
            v = metrics.collision(metrics.polyline_pieces(r["path"]), w)
            if v.verdict != "free":
                bad += 1
                deepest = max(deepest, -v.clearance.distance)
        rows.append(
            {
                "resolution": res,
                "runs": len(recs),
                "found": len(times),
                "solve": median([t[0] for t in times]),
                "simplify": median([t[1] for t in times]),
                "total": median([t[2] for t in times]),
                "colliding": bad,
                "deepest": deepest,
            }
        )
    return rows


def sweep_section(rows: Sequence[Mapping[str, Any]], t_call: float) -> str:
    lines = [
        "| motion checks | runs | paths found | solve median | simplifyMax median | "
        "total median | M-RRT (Python call) faster by | paths in collision | deepest |",
        "|" + " --- |" * 9,
    ]
    for r in rows:
        how = "exact" if r["resolution"] is None else f"discrete, {r['resolution']:g} m"
        lines.append(
            f"| {how} | {r['runs']} | {r['found']} | {ms(r['solve'])} | {ms(r['simplify'])} | "
            f"{ms(r['total'])} | {fmt(r['total'] / t_call)}x | {r['colliding']} | "
            + (f"{r['deepest']:.2g} m |" if r["colliding"] else "- |")
        )
    return "\n".join(lines)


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


def scale_section(
    rows: Sequence[Mapping[str, Any]], figure: str, pair: Mapping[str, Any] | None = None
) -> str:
    """The scale table and its verdict: the floor is judged on ``pair`` (:func:`.scale_pair`,
    both sizes planned in turn) when given, else on the table's probes."""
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
        probes = (
            f"{fmt(by[10000]['time_per_metre'] * 1e6, 3, ' µs')} per metre of path against "
            f"{fmt(by[100]['time_per_metre'] * 1e6, 3, ' µs')} on the 100 m map: {fmt(k)}x"
        )
        if pair:
            kp = pair["ratio"]
            verdict = (
                f"Side by side ({pair['seeds']} worlds of each size, the sizes in turn; each "
                f"world planned {pair['repeats']} times with other planner seeds after one "
                "untimed plan; per size the median over worlds of each world's median time per "
                "metre) M-RRT takes "
                f"{fmt(pair['per_metre_large'] * 1e6, 3, ' µs')} per metre on the 1000 m x "
                f"1000 m world with 10,000 obstacles against "
                f"{fmt(pair['per_metre_small'] * 1e6, 3, ' µs')} on the 100 m map: {fmt(kp)}x "
                f"(floor: at most 3x, {_met(kp <= 3.0 if math.isfinite(kp) else None)}; "
                f"failed plans: {pair['failed_large']} and {pair['failed_small']}). The table's "
                f"probes, one size after the other, give {probes}."
            )
        else:
            verdict = (
                f"On the 1000 m x 1000 m world with 10,000 obstacles M-RRT takes {probes} "
                f"(floor: at most 3x, {_met(k <= 3.0 if math.isfinite(k) else None)})."
            )
        text.append(
            verdict
            + " Peak memory over an empty process, per obstacle: "
            + ", ".join(
                f"{(r['maxrss_mib'] - base) * 1024 / r['obstacles']:.2f} KiB at {r['obstacles']}"
                for r in rows[1:]
                if r["obstacles"] >= 3000
            )
            + " (smaller worlds sit within the allocator's slack)."
        )
    text += ["", f"![plan time against obstacle count]({figure})"]
    return "\n".join(text)


#: The phases of ``mrrt bench --report``, in the order they run.
PHASES = ("runs", "figures", "scale study", "OMPL anchors", "writing")


def write_doc(
    path: Path,
    *,
    jobs: int | None = None,
    seeds: int = DOC_SEEDS,
    scale: bool = True,
    quiet: bool = False,
) -> Path:
    """Run the documented protocol and write ``path`` (docs/benchmarks.md) with its figures in
    ``<path stem>/`` beside it; the raw outputs of the run go to ``out/benchmarks``. Each of
    :data:`PHASES` is announced on stderr as it begins, with a bar for its steps on a
    terminal; ``quiet`` shows nothing."""
    from . import ompl_native

    phases = Phases("mrrt bench --report", PHASES, quiet=quiet)
    phases.begin("runs", f"every planner, {seeds} seeds x {len(PAPER_MAPS + HARD_MAPS)} maps")
    records, notes = _run_protocol(jobs or 1, seeds, quiet)
    figs = path.parent / path.stem
    figs.mkdir(parents=True, exist_ok=True)
    phases.begin("figures", f"box plots in {figs}")
    pictures = write_plots(records, figs)
    rows: list[dict[str, Any]] = []
    pair = None
    if scale:
        phases.begin("scale study", f"{len(SCALE_SIZES)} sizes up to {max(SCALE_SIZES)} obstacles")
        rows, pair = _run_scale(figs, phases)
    else:
        phases.begin("scale study", "skipped")
    if ompl_native.available()[0]:
        phases.begin("OMPL anchors", "native RRTConnect at each motion-check resolution")
        bar = phases.bar((1 + len(SWEEP_RESOLUTIONS)) * len(PAPER_MAPS), "OMPL anchors")
        try:
            sweep = motion_sweep(seeds, on_batch=bar.update)
        finally:
            bar.close()
    else:
        phases.begin("OMPL anchors", "skipped (no native OMPL)")
        sweep = []
    phases.begin("writing", str(path))

    def rel(p: Path) -> str:
        return p.relative_to(path.parent).as_posix()

    parts = [
        *_head_parts(records, notes),
        *_floor_parts(records, sweep),
        *_table_parts(records),
        *_collision_parts(records),
        *_summary_parts(records, [rel(p) for p in pictures]),
    ]
    if rows:
        parts += ["## Scale", "", scale_section(rows, rel(figs / "scale.png"), pair), ""]
    parts += [DEFINITIONS, POSES_TEXT]
    path.write_text("\n".join(parts), encoding="utf-8")
    return path


def _run_protocol(jobs: int, seeds: int, quiet: bool = False) -> tuple[list[Record], list[str]]:
    """Every default planner and both OMPL backends on the paper maps and the hard families,
    first solutions, raw outputs in ``out/benchmarks``: the records and the run's notes."""
    records, _, notes = bench(
        Path("out/benchmarks"), planners=default_planners(), maps=list(PAPER_MAPS + HARD_MAPS),
        seeds=range(seeds), time_limit=DOC_TIME_LIMIT, ompl=("native", "python"),
        first_solution=True, jobs=jobs, scheduler=None, progress=None if quiet else "runs",
    )  # fmt: skip
    return records, notes


def _run_scale(figs: Path, phases: Phases) -> tuple[list[dict[str, Any]], dict[str, Any] | None]:
    """The scale study (rows per size, the first the empty-process baseline) and the
    100-against-10000 pair; draws ``figs/scale.png``. A bar of ``phases`` counts the pair's
    worlds and the probes."""
    small = [n for n in SCALE_SIZES if n not in SCALE_SEEDS]
    probes = 1 + len(small) + 2 * len(SCALE_SEEDS)
    bar = phases.bar(2 * len(SCALE_SEEDS_DEFAULT) + probes, "scale study")
    try:
        pair = scale_pair(100, 10000, SCALE_SEEDS_DEFAULT, SCALE_TIME_LIMIT, on_world=bar.update)
        rows = scale_study(small, SCALE_SEEDS_DEFAULT, SCALE_TIME_LIMIT, on_probe=bar.update)
        for n, few in SCALE_SEEDS.items():
            rows += scale_study([n], few, SCALE_TIME_LIMIT, on_probe=bar.update)[1:]
    finally:
        bar.close()
    ok = [r for r in rows[1:] if r["success"]]
    plot.scaling(
        figs / "scale.png", [r["obstacles"] for r in ok],
        {"M-RRT (default), plan time in the core": [r["time_total"] * 1e3 for r in ok],
         "the same, Python call":
             [r["time_call"] * 1e3 for r in ok]},
        xlabel="obstacles (the 100-obstacle map's density, side grown to match)",
        ylabel="median time (ms)", title="Plan time against obstacle count",
    )  # fmt: skip
    return rows, pair


def _head_parts(records: Sequence[Record], notes: Sequence[str]) -> list[str]:
    """The title, the generation note, the run's header and the planners' legend."""
    return [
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
        "## Planners",
        "",
        planners_legend(records),
        "",
    ]  # fmt: skip


def _floor_parts(records: Sequence[Record], sweep: Sequence[Mapping[str, Any]]) -> list[str]:
    """The speed floors, the comparison with exact-checking OMPL, and OMPL's motion-check
    sweep when native OMPL ran."""
    t_call = median(column(select(records, MRRT, PAPER_MAPS), "time_call"))
    return [
        "## Floors (paper maps, series1 .. series5)",
        "",
        "| floor | measured | verdict |",
        "| --- | --- | --- |",
        *[f"| {a} | {b} | {c} |" for a, b, c in floors(records)],
        "",
        FLOORS_TEXT,
        "",
        "### A stronger OMPL: exact motion checks",
        "",
        STRONGER_TEXT,
        "",
        "| comparison | measured | M-RRT faster by |",
        "| --- | --- | --- |",
        *[f"| {a} | {b} | {c} |" for a, b, c in stronger(records)],
        "",
        *(
            [
                "### OMPL's motion checks",
                "",
                MOTION_TEXT,
                "",
                sweep_section(sweep, t_call),
                "",
            ]
            if sweep
            else []
        ),
    ]  # fmt: skip


def _table_parts(records: Sequence[Record]) -> list[str]:
    """The paper maps' and the hard families' tables, and the exact reference's times."""
    vis = column(select(records, REFERENCE), "time_total")
    return [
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
    ]  # fmt: skip


def _collision_parts(records: Sequence[Record]) -> list[str]:
    """The independent collision check: our planners and exact OMPL (a collision is a
    failure), OMPL with discrete checks (reported only), and paths below the optimum."""
    bad = violations(records)
    loose = tolerated(records)
    return [
        "## Independent collision check",
        "",
        (f"{len(bad)} paths in collision:\n\n" + "\n".join(
            f"- {r['planner']} on {r['map']} seed {r['seed']}: {r['collision_detail']}"
            for r in bad))
        if bad
        else f"All {sum(r['success'] for r in records if not approximate(r['planner']))} "
        "paths found by our planners and by OMPL with exact motion checks are free of "
        "collisions.",
        "",
        (f"OMPL with discrete motion checks: {len(loose)} of "
         f"{sum(r['success'] for r in records if approximate(r['planner']))} paths in collision "
         "(its known limit, not counted as a failure):\n\n" + "\n".join(
            f"- {r['planner']} on {r['map']} seed {r['seed']}: {r['collision_detail']}"
            for r in loose))
        if loose
        else "OMPL with discrete motion checks: all "
        f"{sum(r['success'] for r in records if approximate(r['planner']))} paths free.",
        "",
        f"Paths shorter than the exact optimum (length/opt < 1 - 1e-9, which would be a bug): "
        f"{len(shorter_than_optimum(records))}.",
        "",
    ]  # fmt: skip


def _summary_parts(records: Sequence[Record], pictures: Sequence[str]) -> list[str]:
    """Every planner and family, the time ratios, and the box plots (paths relative to the
    document)."""
    return [
        "## Every planner and family",
        "",
        summary_table(records),
        "",
        "### Time ratios",
        "",
        "Median time of one planner over the median time of another, per family (above 1: the "
        "second is faster).",
        "",
        ratio_table(records, DEFAULT_PAIRS),
        "",
        *[f"![{Path(p).stem}]({p})" for p in pictures],
        "",
    ]  # fmt: skip


FLOORS_TEXT = """\
The speed floors are judged against OMPL with exact state checks and a motion resolution fine
enough for the smallest disk (`*_discrete`: OMPL's own
`DiscreteMotionValidator`, states a tenth of the world's smallest disk radius apart, 0.03 m on
the paper maps, each state checked exactly by the same grid-indexed checker). The quoted
figure for that native run, about 0.6 ms of which 0.1 ms solve and 0.5 ms simplify, is what
this validator costs at a coarser 0.2 m (the sweep below), where some of OMPL's paths still cut
a disk; the floors take the finer resolution (each row counts the OMPL paths that are free)."""


STRONGER_TEXT = """\
OMPL can also be given an exact motion validator: ours tests the whole segment against the
disks of every grid cell it crosses, with no resolution and no miss. That makes OMPL faster
than the floors' set-up (its simplification checks each motion once instead of state by
state), so M-RRT's margin over it is smaller. No floor is attached to these rows; they are here
because they are the fastest OMPL we know how to build on these maps, and the last column says
by how much M-RRT is faster all the same."""


MOTION_TEXT = """\
`ompl_*_RRTConnect` checks each straight motion exactly (the validator above);
`*_discrete` checks states a fixed distance apart along it (OMPL's default kind of motion
check, the set-up most OMPL users have). At a tenth of the smallest disk radius a motion can
cut unseen into a disk of radius r by about r/800 at most. The table below (native OMPL
RRTConnect + simplifyMax on the same paper maps and seeds, run after the benchmark) shows what
a coarser resolution buys OMPL and what it lets through, judged by the independent collision
check."""


DEFINITIONS = """## What is measured

- **time**: wall-clock seconds of one plan. Ours: `timing.total` as the core reports it (search,
  pruning and tightening, smoothing and repair); "Python call" is `mrrt.plan()` timed around: the
  core's plan plus the crossing to Python, returning a `Result` that converts nothing until
  read (its scalars come from the core's plan directly; the pieces and the pruned path on
  first read, timed separately as `time_read`; the tree, areas, parameters and corner reports
  with the whole record). The world (and the world grown by the configuration's clearance
  margin) is built once per scenario before any timing (a `Scenario` keeps it), as OMPL's
  checker is set up before it solves. OMPL: `solve()` plus `simplifyMax()` (setup excluded), in
  C++ (native) or from Python (collision checks in Python). The runs of one planner on one map
  go back to back, as in OMPL's own benchmark: ours in one loop (every seed planned, then
  measured), native OMPL in one process, OMPL from Python in one process. Medians and p95 are
  over the successful runs.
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


POSES_TEXT = """## Poses: `mrrt bench --poses`

A separate run, not part of the protocol above:

<!-- doc: synopsis -->
```text
mrrt bench --poses [--seeds N] [--time-limit S] [--maps A,B] [--real-maps A,B]
                   [--ompl native,python|none] [--out DIR]
```

On the paper maps, the hard families and the real maps (each map's seed-th far-apart query of
`mrrt bench --grids`), every world and seed gets a start and a goal heading drawn uniformly in
[-π, π) by a generator seeded with the seed and the world's name. Side by side, in one run:
M-RRT with its defaults and those headings; our RRT-Connect with `steering=dubins` when the
core has it; and OMPL's RRTConnect in its Dubins space with `simplifyMax`, native and from
pip, with the world's turning radius R_min on the same inflated disks the point anchors get
and, on a real map, its blocked cells grown by the robot radius, checked exactly. A run the
native process dies on (OMPL 1.5.2 aborts on an assertion inside its Dubins curves for some
poses) counts as no path and is listed in the summary. Every path of ours is judged
by `mrrt.bench.posecheck`, which recomputes everything from the pieces of the result record:
the heading error at both ends must be at most 1e-9 rad, the curvature at most 1/R_min + 1e-9,
the clearance to the grown disks, to the grid's cells (less the robot radius) and to the free
bounds at least the hard `clearance` (0 by default), every joint G1. A path that fails makes
the command exit with status 3. OMPL's paths are judged by their own dense poses
(`verified`). A second part plans the paper maps without headings, once plain and once with
`preferred_clearance=1.0`, and pairs the two per world and seed.

`summary.md` in `DIR` has, per family and planner, the runs, successes, paths that passed,
the largest heading error, the largest curvature x R_min, and the length and time (median,
p95); paired with OMPL on the same world, seed and headings, our length over OMPL's (median,
p95) and OMPL's time over ours (median); and the preferred-clearance table (median clearance
plain and preferred, the length cost preferred / plain - 1, median and p95). `poses.json` holds
every row; `times.png` and `length_ratio.png` draw the times and the length ratios. The
default, 5 seeds with a 2 s limit per run, took 16 minutes on 2 cores shared with other work.
"""


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m mrrt.bench.doc [FILE.md]``: the same as ``mrrt bench --report``."""
    import sys

    args = list(sys.argv[1:] if argv is None else argv)
    target = Path(args[0] if args else "docs/benchmarks.md")
    write_doc(target)
    print(f"report written  {target}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
