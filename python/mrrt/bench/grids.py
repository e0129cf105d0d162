"""The benchmark on real maps (``mrrt bench --grids``): occupancy grids read from map files,
queries drawn far apart (or read from MovingAI ``.scen`` files), every planner's path checked
against the cells by :mod:`mrrt.timecheck` (numpy, sharing no code with the core), lengths
divided by the exact shortest path (``visibility``), and the anchor a Python user reaches for,
``pyastar2d`` (A* on the cells, 8-connected), timed beside them in the same run.

The robot radius is 0.05 cells on MovingAI maps and 0.2 m on Nav2 maps. A query's start and goal
are cell centres at least the radius from every blocked cell, at least 40 % of the diagonal of
the free space's box apart, and joined (A* on the grown cells reaches one from the other).
"""

from __future__ import annotations

import functools
import math
import os
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import api, timecheck
from .. import io as _io
from .._text import count
from ..scenario import map_info


def _example_maps() -> Path:
    """The repository's examples/maps: beside the package's source tree when it runs from a
    checkout (editable install), else under the current folder (an installed package run
    from the repository's root)."""
    beside = Path(__file__).resolve().parents[3] / "examples" / "maps"
    return beside if beside.is_dir() else Path.cwd() / "examples" / "maps"


#: The maps shipped with the repository's examples.
EXAMPLE_MAPS = _example_maps()

#: Planners run on every query: ours, with their defaults.
PLANNERS = ("mrrt", "rrt_connect")

#: Runs of each query by each planner, timed by their median (``mrrt bench --grids --reps``).
REPS = 3


@dataclass(frozen=True)
class Query:
    """One start-goal pair on a map file, with the robot radius."""

    map: str
    start: tuple[float, float]
    goal: tuple[float, float]
    radius: float


def default_maps() -> list[str]:
    """Every map file shipped under examples/maps (MovingAI, then Nav2)."""
    out = sorted(str(p) for p in (EXAMPLE_MAPS / "movingai").glob("*.map"))
    return out + sorted(str(p) for p in (EXAMPLE_MAPS / "ros").glob("*.yaml"))


def robot_radius(map_file: str) -> float:
    """0.05 cells (1 m) on a MovingAI map, 0.2 m on a Nav2 map."""
    return 0.05 if map_file.lower().endswith(".map") else 0.2


@functools.lru_cache(maxsize=4)
def _grid(map_file: str) -> tuple[np.ndarray, float, tuple[float, float]]:
    g = timecheck.static_grid({"grid": {"file": map_file}})
    assert g is not None
    return g


@functools.lru_cache(maxsize=4)
def _weights(map_file: str, radius: float) -> np.ndarray:
    """pyastar2d's weights: infinite on the cells whose centre is within ``radius`` of a
    blocked cell, 1 elsewhere."""
    cells, res, origin = _grid(map_file)
    h, w = cells.shape
    rr, cc = np.mgrid[0:h, 0:w]
    centres = np.stack(
        [origin[0] + (cc.ravel() + 0.5) * res, origin[1] + (h - 1 - rr.ravel() + 0.5) * res], axis=1
    )
    d = timecheck.cell_distance(centres, cells, res, origin, radius + res).reshape(h, w)
    return np.where(d < radius, np.inf, 1.0).astype(np.float32)


def _free_centres(cells: np.ndarray, res: float, origin, radius: float, limit: int) -> np.ndarray:
    h, w = cells.shape
    rr, cc = np.nonzero(~cells)
    if len(rr) > limit:
        keep = np.linspace(0, len(rr) - 1, limit).astype(int)
        rr, cc = rr[keep], cc[keep]
    pts = np.stack([origin[0] + (cc + 0.5) * res, origin[1] + (h - 1 - rr + 0.5) * res], axis=1)
    d = timecheck.cell_distance(pts, cells, res, origin, radius + res)
    edge = np.minimum.reduce(
        [pts[:, 0] - origin[0], origin[0] + w * res - pts[:, 0], pts[:, 1] - origin[1],
         origin[1] + h * res - pts[:, 1]]
    )  # fmt: skip
    return pts[(d > radius + 1e-6) & (edge > radius + 1e-6)]


def draw_queries(map_file: str, n: int, seed: int) -> list[Query]:
    """``n`` queries on ``map_file`` drawn with ``seed``, far apart (see the module doc). The
    map is read and checked by the core first, so that a bad map file is reported by field."""
    map_info(map_file)
    cells, res, origin = _grid(map_file)
    radius = robot_radius(map_file)
    free = _free_centres(cells, res, origin, radius, 20_000)
    if len(free) < 2:
        return []
    diag = float(np.hypot(*(free.max(axis=0) - free.min(axis=0))))
    rng = np.random.default_rng(seed)
    out: list[Query] = []
    for _ in range(200 * n):
        if len(out) == n:
            break
        a, b = free[rng.choice(len(free), 2, replace=False)]
        start, goal = (float(a[0]), float(a[1])), (float(b[0]), float(b[1]))
        # Far apart, and joined: A* on the grown cells finds a way (a query in a closed room
        # tells nothing of a planner's speed or its paths).
        if np.linalg.norm(a - b) >= 0.4 * diag and _joined(map_file, radius, start, goal):
            out.append(Query(map_file, start, goal, radius))
    return out


#: The fields of a line of a MovingAI ``.scen`` file.
SCEN_FIELDS = ("bucket", "map", "width", "height", "start_x", "start_y", "goal_x", "goal_y")
SCEN_FIELDS += ("optimal",)


def read_scen(path: str, map_dir: str | None = None) -> list[Query]:
    """The queries of a MovingAI ``.scen`` file (``version 1``, then ``bucket map width height
    start_x start_y goal_x goal_y optimal`` per line, cells counted from the top-left): each
    start and goal the centre of its cell in mrrt's frame (y up). The map is looked up beside
    the file, or in ``map_dir``. Every line is checked as it is read (its numbers, the map's
    size, start and goal free for the robot), and a problem names the file and the line."""
    try:
        lines = _io.read_text(path).splitlines()
    except _io.DocumentError as e:
        raise api.ScenarioError(str(e)) from None
    out = []
    base = Path(map_dir) if map_dir else Path(path).parent
    for k, line in enumerate(lines):
        parts = line.split()
        if not parts or parts[0] == "version":
            continue
        where = f"{_io.shown(path)}: line {k + 1}"
        if len(parts) != len(SCEN_FIELDS):
            raise api.ScenarioError(
                f"{where}: a .scen line has 9 fields (bucket map width height start_x start_y "
                f"goal_x goal_y optimal), got {len(parts)}"
            )
        fields = dict(zip(SCEN_FIELDS, parts))
        cell = {}
        for name in SCEN_FIELDS[2:8]:
            try:
                cell[name] = int(fields[name], 10)
            except ValueError:
                raise api.ScenarioError(
                    f"{where}: {name}: must be a whole number of cells, got {fields[name]!r}"
                ) from None
        try:
            optimal = float(fields["optimal"])
        except ValueError:
            optimal = math.nan
        if not math.isfinite(optimal) or optimal < 0:
            raise api.ScenarioError(
                f"{where}: optimal: must be a length >= 0, got {fields['optimal']!r}"
            )
        m = str(base / fields["map"])
        try:
            info = map_info(m)
        except api.ScenarioError as e:
            raise api.ScenarioError(f"{where}: map: {e}") from None
        if (cell["width"], cell["height"]) != (info["width"], info["height"]):
            raise api.ScenarioError(
                f"{where}: width, height: {cell['width']} x {cell['height']}, but "
                f"{fields['map']} is {info['width']} x {info['height']} cells"
            )
        height = cell["height"]
        start = (cell["start_x"] + 0.5, height - cell["start_y"] - 0.5)
        goal = (cell["goal_x"] + 0.5, height - cell["goal_y"] - 0.5)
        query = Query(m, start, goal, robot_radius(m))
        try:
            api.Scenario.from_map(m, start=start, goal=goal, robot_radius=query.radius)
        except api.ScenarioError as e:
            raise api.ScenarioError(f"{where}: {e}") from None
        out.append(query)
    return out


@dataclass(frozen=True)
class _Line:
    """A straight piece of a polyline, as :func:`_valid` reads pieces."""

    points: tuple[tuple[float, float], tuple[float, float]]
    kind: str = "line"


def _lines(path: Sequence[Sequence[float]]) -> list[_Line]:
    return [_Line(((a[0], a[1]), (b[0], b[1]))) for a, b in zip(path[:-1], path[1:])]


def _valid(pieces: Sequence[Any], grid, radius: float, bounds: Sequence[float]) -> bool:
    cells, res, origin = grid
    pts = []
    step = res * 0.05
    for piece in pieces:
        p = np.asarray(piece.points, dtype=float)
        if piece.kind == "arc":
            cx, cy, r, a0, a1 = piece.arc
            a = np.linspace(a0, a1, max(2, math.ceil(abs(a1 - a0) * r / step) + 1))
            pts.append(np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)]))
            continue
        poly = float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        t = np.linspace(0.0, 1.0, max(2, math.ceil(poly / step) + 1))[:, None]
        if piece.kind == "line":
            pts.append(p[0] + t * (p[1] - p[0]))
        else:
            pts.append((1 - t) ** 2 * p[0] + 2 * (1 - t) * t * p[1] + t**2 * p[2])
    xy = np.concatenate(pts)
    d = timecheck.cell_distance(xy, cells, res, origin, radius + res)
    x0, y0, x1, y1 = bounds
    inside = (
        (xy[:, 0] >= x0 + radius - 1e-9).all()
        and (xy[:, 0] <= x1 - radius + 1e-9).all()
        and (xy[:, 1] >= y0 + radius - 1e-9).all()
        and (xy[:, 1] <= y1 - radius + 1e-9).all()
    )
    return bool(inside and d.min() >= radius - 1e-9)


def _joined(map_file: str, radius: float, start, goal) -> bool:
    """Whether A* on the grown cells joins ``start`` and ``goal`` (``True`` without
    pyastar2d: the exact planner then tells, and a query without a path is left out of the
    ratios)."""
    try:
        import pyastar2d  # noqa: F401
    except ImportError:
        return True
    return _astar(map_file, radius, start, goal) is not None


def _astar(
    map_file: str, radius: float, start, goal, reps: int = 1
) -> tuple[float, list[float]] | None:
    """pyastar2d on the cells whose centre is within ``radius`` of a blocked cell (grown by
    the robot): (length in metres through cell centres, the seconds of each of ``reps`` runs
    in a row), or ``None`` without a path or without pyastar2d."""
    try:
        import pyastar2d
    except ImportError:
        return None
    cells, res, origin = _grid(map_file)
    h = cells.shape[0]
    weights = _weights(map_file, radius)

    def cell(p):
        return (h - 1 - int((p[1] - origin[1]) // res), int((p[0] - origin[0]) // res))

    seconds = []
    for _ in range(reps):
        t0 = time.perf_counter()
        path = pyastar2d.astar_path(weights, cell(start), cell(goal), allow_diagonal=True)
        seconds.append(time.perf_counter() - t0)
    if path is None:
        return None
    steps = np.linalg.norm(np.diff(path.astype(float), axis=0), axis=1)
    return float(steps.sum() * res), seconds


def run_query(q: Query, time_limit: float, ompl: bool = False, reps: int = REPS) -> dict[str, Any]:
    """One query: every planner, the exact path, pyastar2d and, with ``ompl``, native OMPL;
    lengths, times, validity. Each planner runs the query ``reps`` times in a row (the same
    seed: the same path); ``{name}_s`` is the median of those runs' times and
    ``{name}_first_s`` the first run's, whose caches are cold."""
    s = api.Scenario.from_map(q.map, start=q.start, goal=q.goal, robot_radius=q.radius)
    grid = _grid(q.map)
    rec: dict[str, Any] = {"map": os.path.basename(q.map), "start": q.start, "goal": q.goal}

    def times(key: str, seconds: Sequence[float]) -> None:
        rec[f"{key}_s"] = float(np.median(seconds)) if len(seconds) else math.nan
        rec[f"{key}_first_s"] = seconds[0] if len(seconds) else math.nan

    runs = [api.plan(s, planner="visibility", time_limit=time_limit) for _ in range(reps)]
    v = runs[0]
    rec["optimum"] = v.length if v.ok else math.nan
    times("visibility", [r.timing["total"] for r in runs])
    rec["visibility_valid"] = (not v.ok) or _valid(v.pieces, grid, q.radius, s.bounds)
    for name in PLANNERS:
        # Set-up outside the timing, as pyastar2d's grown weights are: the map's index, its
        # blocked components, the guide's raster and its landmarks, built once per map and
        # configuration. Its time is recorded apart.
        compiled = s._compiled()
        t0 = time.perf_counter()
        compiled.prepare(name, {"time_limit": time_limit})
        rec[f"{name}_setup_s"] = time.perf_counter() - t0
        runs = [api.plan(s, planner=name, seed=0, time_limit=time_limit) for _ in range(reps)]
        r = runs[0]
        rec[f"{name}_ok"] = r.ok
        rec[f"{name}_length"] = r.length if r.ok else math.nan
        times(name, [x.timing["total"] for x in runs])
        rec[f"{name}_valid"] = (not r.ok) or _valid(r.pieces, grid, q.radius, s.bounds)
        rec[f"{name}_curvature_ok"] = r.curvature_ok
        rec[f"{name}_repeatable"] = all(x.length == r.length or not x.ok for x in runs)
    a = _astar(q.map, q.radius, q.start, q.goal, reps)
    rec["astar_length"] = a[0] if a else math.nan
    times("astar", a[1] if a else [])
    rec["ompl_ok"], rec["ompl_length"], rec["ompl_valid"] = False, math.nan, True
    times("ompl", [])
    if ompl:
        from . import ompl_native

        # Native OMPL RRTConnect + simplifyMax, its motions checked exactly against the same
        # grown cells (native/cell_grid.h); solve() and simplifyMax() timed, set-up not.
        runs = ompl_native.run_batch([s], "RRTConnect", [0] * reps, time_limit, simplify=True)
        o = runs[0]
        rec["ompl_ok"] = bool(o["success"])
        if o["success"]:
            rec["ompl_length"] = float(o["length"])
            times("ompl", [float(x["time_total"]) for x in runs if x["success"]])
            rec["ompl_valid"] = _valid(_lines(o["path"]), grid, q.radius, s.bounds)
    return rec


def run(
    queries: Iterable[Query], time_limit: float = 10.0, reps: int = REPS
) -> list[dict[str, Any]]:
    """Every query (:func:`run_query`, each planner ``reps`` times), with native OMPL when it
    is installed."""
    from . import ompl_native

    ompl, _ = ompl_native.available()
    return [run_query(q, time_limit, ompl, reps) for q in queries]


def _med(xs: Iterable[float]) -> float:
    a = np.array([x for x in xs if math.isfinite(x)])
    return float(np.median(a)) if len(a) else math.nan


def _p95(xs: Iterable[float]) -> float:
    a = np.array([x for x in xs if math.isfinite(x)])
    return float(np.percentile(a, 95)) if len(a) else math.nan


def table(records: Sequence[dict[str, Any]]) -> str:
    """A markdown table per map: validity, length over the optimum, median times."""
    head = (
        "| map | queries | valid | M-RRT found | M-RRT / optimum median, p95 | "
        "RRT-Connect / optimum median, p95 | M-RRT ms | RRT-Connect ms | visibility ms | "
        "pyastar2d ms | pyastar2d / optimum median | OMPL RRTConnect / optimum median, p95 | "
        "OMPL ms | OMPL ms / M-RRT ms |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    )
    rows = [head]
    by_map: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        by_map.setdefault(r["map"], []).append(r)
    for name, rs in [*by_map.items(), ("all", list(records))]:
        valid = sum(
            all(r[f"{p}_valid"] for p in PLANNERS) and r["visibility_valid"] and r["ompl_valid"]
            for r in rs
        )
        found = sum(r["mrrt_ok"] for r in rs)

        def ratio(key: str, rs=rs) -> list[float]:
            return [r[key] / r["optimum"] for r in rs]

        m, c, a = ratio("mrrt_length"), ratio("rrt_connect_length"), ratio("astar_length")
        o = ratio("ompl_length")
        ours, theirs = _med(r["mrrt_s"] for r in rs), _med(r["ompl_s"] for r in rs)
        rows.append(
            f"| {name} | {len(rs)} | {valid}/{len(rs)} | {found}/{len(rs)} | "
            f"{_med(m):.4f}, {_p95(m):.4f} | {_med(c):.4f}, {_p95(c):.4f} | "
            f"{1e3 * _med(r['mrrt_s'] for r in rs):.2f} | "
            f"{1e3 * _med(r['rrt_connect_s'] for r in rs):.2f} | "
            f"{1e3 * _med(r['visibility_s'] for r in rs):.2f} | "
            f"{1e3 * _med(r['astar_s'] for r in rs):.2f} | {_med(a):.4f} | "
            f"{_med(o):.4f}, {_p95(o):.4f} | {1e3 * theirs:.2f} | {theirs / ours:.1f} |"
        )
    return "\n".join(rows)


def first_runs(records: Sequence[dict[str, Any]]) -> str:
    """The medians over all queries of each planner's first run alone (cold caches)."""

    def ms(key: str) -> float:
        return 1e3 * _med(r[f"{key}_first_s"] for r in records)

    ours, theirs = ms("mrrt"), ms("ompl")
    setup = [r["mrrt_setup_s"] for r in records if "mrrt_setup_s" in r]
    return (
        f"First runs alone (caches cold), medians over all queries: M-RRT {ours:.2f} ms, "
        f"RRT-Connect {ms('rrt_connect'):.2f} ms, visibility {ms('visibility'):.2f} ms, "
        f"pyastar2d {ms('astar'):.2f} ms, OMPL {theirs:.2f} ms (OMPL / M-RRT "
        f"{theirs / ours:.1f}).\n\n"
        f"M-RRT's set-up, outside its timing (once per map and robot radius: the map's grown "
        f"world, its blocked components, the guide's raster and the raster's landmarks): median "
        f"{1e3 * _med(setup):.2f} ms, largest {1e3 * max(setup, default=math.nan):.2f} ms."
    )


def summary(records: Sequence[dict[str, Any]]) -> str:
    invalid = [r for r in records if not (r["mrrt_valid"] and r["rrt_connect_valid"])]
    return (
        f"{count(len(records), 'query')} on {count(len({r['map'] for r in records}), 'map')}; "
        f"{len(invalid)} with an invalid path\n\n" + table(records) + "\n\n" + first_runs(records)
    )


def report(records: Sequence[dict[str, Any]], maps: Sequence[str], queries: int, reps: int) -> str:
    """The document ``mrrt bench --grids --report FILE.md`` writes."""
    import platform

    names = ", ".join(os.path.basename(m) for m in maps)
    return (
        "# Real maps: M-RRT against the exact shortest path, OMPL and pyastar2d\n\n"
        "Generated by `mrrt bench --grids --report` (python/mrrt/bench/grids.py); do not edit.\n\n"
        f"Maps: {names}; {queries} far-apart queries per map (joined, at least 40 % of the free "
        "space's diagonal apart), robot radius 0.05 cells (MovingAI) or 0.2 m (Nav2). "
        "Every path is checked against the cells by `mrrt.timecheck` (numpy); lengths are "
        "divided by the exact shortest path (`visibility`; `nan` where it ran out of time). "
        "pyastar2d runs 8-connected A* on the cells grown by the robot radius; its length is "
        "through cell centres. OMPL is native RRTConnect + simplifyMax (seed 0), every motion "
        "checked exactly against the same grown cells; its times are solve() + simplifyMax(). "
        "Every planner's set-up (indexes, grown weights) is outside its timing. "
        f"Each planner runs each query {count(reps, 'time')} in a row (the same seed, so the "
        "same path; pyastar2d and OMPL too); a query's time is the median of its runs, and "
        "the table gives the median over queries, on "
        f"{platform.machine()} with {os.cpu_count()} cores.\n\n"
        + table(records)
        + "\n\n"
        + first_runs(records)
        + "\n"
    )
