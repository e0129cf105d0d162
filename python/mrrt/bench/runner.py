"""The benchmark runner: planners x maps x seeds, one record per run (docs/benchmarks.md).

A run plans on a built-in map drawn with its seed (the planner gets the same seed), measures
the path with :mod:`.metrics` and returns a flat record. Runs are grouped in :class:`Task`\\ s
(one seed for our planners, all seeds of a map for an OMPL runner, which starts one process
per batch) and executed on a thread pool (the core releases the GIL while it plans), in child
processes for OMPL from Python (its collision checks are Python and hold the GIL), or on a
Dask cluster (:mod:`.cluster`).

>>> tasks = make_tasks(["mrrt_default"], ["series1"], seeds=[0], time_limit=5.0)
>>> [r["collision"] for r in run(tasks, jobs=1)]
['free']
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import pickle
import platform
import sys
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from .. import __version__ as MRRT_VERSION
from .. import api
from . import cluster, metrics, pool
from .progress import Progress, Silent

#: The five maps of the paper's Figs 19-20 (20 to 100 obstacles).
PAPER_MAPS = ("series1", "series2", "series3", "series4", "series5")
#: Our first hard families (with the paper maps, the protocol of docs/benchmarks.md).
HARD_MAPS = ("walls", "dense200", "dense400", "trap")
#: Our later hard families (docs/scenarios.md).
MORE_HARD_MAPS = ("gaps", "nested", "maze", "corridors", "walls500", "scatter")
#: What ``mrrt bench`` runs by default.
ALL_MAPS = PAPER_MAPS + HARD_MAPS + MORE_HARD_MAPS

#: The turning radii, besides the world's own, that curvature_ok is also checked at (metres).
EXTRA_TURN_RADII = (1.0, 2.0)

#: The planner the optimum comes from, when the core has it.
REFERENCE = "visibility"


def family(map_name: str) -> str:
    """``paper`` for the five paper maps, else the map's own name."""
    return "paper" if map_name in PAPER_MAPS else map_name


@dataclass(frozen=True)
class PlannerSpec:
    """One planner configuration of the benchmark: ``label`` names it in every output,
    ``backend`` is ``mrrt`` (ours), ``ompl_native`` or ``ompl_py``; ``algorithm`` the core's
    planner name or OMPL's class name; ``params`` our planner's parameters."""

    label: str
    backend: str
    algorithm: str
    params: tuple[tuple[str, Any], ...] = ()
    about: str = ""

    @property
    def ours(self) -> bool:
        return self.backend == "mrrt"


_POST = (("prune", True), ("tighten", True), ("smoothing", "optimal"), ("repair", True))

#: Our planners, by label.
OURS = {
    s.label: s
    for s in (
        PlannerSpec("rrt", "mrrt", "rrt", (), "RRT, tree path as it is"),
        PlannerSpec(
            "rrt_post", "mrrt", "rrt", _POST, "RRT + prune + tighten + optimal smoothing + repair"
        ),
        PlannerSpec(
            "mrrt_paper",
            "mrrt",
            "mrrt",
            (("preset", "paper"),),
            "M-RRT, paper preset (greedy deletion, paper smoothing)",
        ),
        PlannerSpec(
            "mrrt_default",
            "mrrt",
            "mrrt",
            (("preset", "default"),),
            "M-RRT complete, default preset (prune, tighten, escape, optimal smoothing, repair)",
        ),
        PlannerSpec(
            "rrt_connect", "mrrt", "rrt_connect", (), "RRT-Connect, default post-processing"
        ),
        PlannerSpec(
            "informed_rrt_star",
            "mrrt",
            "informed_rrt_star",
            (),
            "Informed RRT*, default post-processing",
        ),
        PlannerSpec(REFERENCE, "mrrt", REFERENCE, (), "exact shortest path (the reference)"),
    )
}

OMPL_PLANNERS = ("RRT", "RRTConnect", "RRTstar", "InformedRRTstar")
OMPL_BACKENDS = {"native": "ompl_native", "python": "ompl_py"}


#: The label suffix of OMPL with its own discrete motion checks (no suffix: exact checks).
DISCRETE = "_discrete"


def ompl_spec(backend: str, algorithm: str, motion: str = "exact") -> PlannerSpec:
    """OMPL's ``algorithm`` through ``backend`` (``ompl_native``/``ompl_py``), simplifyMax on,
    checking motions ``exact``-ly (label ``ompl_native_RRTConnect``) or ``discrete``-ly
    (``ompl_native_RRTConnect_discrete``: OMPL's DiscreteMotionValidator, states a tenth of the
    smallest disk radius apart)."""
    where = "C++" if backend == "ompl_native" else "Python"
    how = (
        "exact motion checks"
        if motion == "exact"
        else "discrete motion checks a tenth of the smallest disk radius apart"
    )
    return PlannerSpec(
        f"{backend}_{algorithm}" + ("" if motion == "exact" else DISCRETE),
        backend,
        algorithm,
        (("motion", motion),),
        f"OMPL {algorithm} + simplifyMax ({where}, {how})",
    )


def default_planners() -> list[str]:
    """Our planners the core has here (``visibility`` only once it runs from Python)."""
    names = set(api.planner_names())
    return [
        k
        for k, s in OURS.items()
        if s.algorithm in names and (k != REFERENCE or optimum_available())
    ]


def spec(label: str) -> PlannerSpec:
    """The planner configuration named ``label`` (ours, or ``ompl_native_RRTConnect`` etc.)."""
    if label in OURS:
        return OURS[label]
    for backend in OMPL_BACKENDS.values():
        prefix = backend + "_"
        if not label.startswith(prefix):
            continue
        name, motion = label[len(prefix) :], "exact"
        if name.endswith(DISCRETE):
            name, motion = name[: -len(DISCRETE)], "discrete"
        if name in OMPL_PLANNERS:
            return ompl_spec(backend, name, motion)
    known = ", ".join([*OURS, "ompl_native_<P>[_discrete]", "ompl_py_<P>[_discrete]"])
    raise api.ParameterError(
        f"planners: unknown planner {label!r}; known: {known} (P: {', '.join(OMPL_PLANNERS)})"
    )


@dataclass(frozen=True)
class Task:
    """Runs of one planner on one map, one per seed."""

    planner: PlannerSpec
    map: str
    seeds: tuple[int, ...]
    time_limit: float
    #: OMPL's RRTstar and InformedRRTstar stop at their first solution instead of refining.
    first_solution: bool = True
    #: Compute every metric (False: success, times and length only, for `mrrt reproduce`).
    full_metrics: bool = True
    #: The world seed, when it is not the run's seed (``None``: world seed = planner seed).
    world_seed: int | None = None


def make_tasks(
    planners: Sequence[str],
    maps: Sequence[str],
    seeds: Sequence[int],
    time_limit: float,
    *,
    first_solution: bool = True,
    full_metrics: bool = True,
    world_seed: int | None = None,
) -> list[Task]:
    """Every planner on every map with every seed: one task per planner and map (its runs
    back to back, as OMPL's benchmark runs them)."""
    if not (isinstance(time_limit, (int, float)) and math.isfinite(time_limit) and time_limit > 0):
        raise api.ParameterError(
            f"time_limit: must be a positive number of seconds, got {time_limit!r}"
        )
    for m in maps:
        api.Scenario.paper_default(0, map=m)  # the core names the bad map
    out = []
    for label in planners:
        s = spec(label)
        if s.ours and s.algorithm not in api.planner_names():
            raise api.ParameterError(
                f"planners: {label} needs the core's {s.algorithm!r} planner, "
                "which this build lacks"
            )
        for m in maps:
            out.append(
                Task(
                    s, m, tuple(seeds), float(time_limit), first_solution, full_metrics, world_seed
                )
            )
    return out


# --- one run -------------------------------------------------------------------------------


def machine() -> dict[str, Any]:
    """Where the benchmark ran: ``machine`` (host name), ``platform``, ``cpu`` model, ``cores``."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {
        "machine": platform.node(),
        "platform": platform.platform(),
        "cpu": cpu,
        "cores": os.cpu_count() or 1,
        "python": platform.python_version(),
        "mrrt_version": MRRT_VERSION,
    }


_WORLDS: dict[tuple[str, int], tuple[api.Scenario, metrics.DiskWorld]] = {}


def world(map_name: str, seed: int) -> tuple[api.Scenario, metrics.DiskWorld]:
    """The built-in map drawn with ``seed`` and its inflated disks (kept for reuse)."""
    key = (map_name, seed)
    if key not in _WORLDS:
        s = api.Scenario.paper_default(seed, map=map_name)
        # Built once here, outside any timing, as OMPL's checker is built before it solves:
        # every planner then plans in the same built world.
        s._compiled()
        _WORLDS[key] = (s, metrics.DiskWorld.from_info(s.world_info()))
        if len(_WORLDS) > 256:
            _WORLDS.pop(next(iter(_WORLDS)))
    return _WORLDS[key]


def _base(task: Task, seed: int) -> dict[str, Any]:
    s = task.planner
    return {
        "planner": s.label,
        "backend": s.backend,
        "algorithm": s.algorithm,
        "map": task.map,
        "family": family(task.map),
        "seed": seed,
        "world_seed": seed if task.world_seed is None else task.world_seed,
        "time_limit": task.time_limit,
    }


def _path_metrics(rec: dict[str, Any], pieces: list[dict[str, Any]], w: metrics.DiskWorld) -> None:
    v = metrics.collision(pieces, w)
    rec["collision"] = v.verdict
    rec["collision_detail"] = v.detail
    rec["clearance"] = v.clearance.distance if pieces else math.nan
    rec["smoothness"] = metrics.smoothness(pieces) if pieces else math.nan


def _run_ours_all(task: Task) -> list[dict[str, Any]]:
    """Every seed of the task planned back to back (as OMPL's runs are, one process per map),
    then measured: the metrics' work never sits between two timed plans."""
    s = task.planner
    params = dict(s.params)
    declared = {p["name"] for p in api.param_specs(s.algorithm)}
    if "time_limit" in declared:
        params["time_limit"] = task.time_limit
    worlds = {
        seed: world(task.map, seed if task.world_seed is None else task.world_seed)
        for seed in task.seeds
    }
    # Set-up outside the timing, as OMPL's: the world grown by this configuration's margin.
    for scenario, _ in worlds.values():
        scenario._compiled().prepare(s.algorithm, params)
    planned = []
    for seed in task.seeds:
        scenario = worlds[seed][0]
        t0 = time.perf_counter()
        result = api.plan(scenario, planner=s.algorithm, seed=seed, **params)
        t1 = time.perf_counter()
        # What a caller reads next: the path (a Result converts it from the core when read).
        _ = (result.pieces, result.pruned_path)
        planned.append((seed, result, t1 - t0, time.perf_counter() - t1))
    return [
        _measure_ours(task, seed, *worlds[seed], result, called, read)
        for seed, result, called, read in planned
    ]


def _measure_ours(
    task: Task,
    seed: int,
    scenario: api.Scenario,
    w: metrics.DiskWorld,
    result: api.Result,
    called: float,
    read: float,
) -> dict[str, Any]:
    rec = _base(task, seed)
    d = result.to_dict()
    t = result.timing
    stats = result.stats
    rec.update(
        success=result.ok,
        status=result.status,
        time_total=t["total"],
        time_call=called,
        time_read=read,
        time_search=t["search"],
        time_post=t["prune"] + t["smooth"],
        time_prune=t["prune"],
        time_smooth=t["smooth"],
        cpu_search=math.nan,
        cpu_post=math.nan,
        length=result.length if result.ok else math.inf,
        raw_length=metrics.length(metrics.polyline_pieces(result.raw_path))
        if result.ok
        else math.inf,
        vertices=len(result.pruned_path) if result.ok else 0,
        rounds=int(stats.get("rounds", 0)),
        widenings=max(0, int(stats.get("rounds", 0)) - 1),
        graph_states=int(stats.get("tree_nodes", 0)),
        iterations=int(stats.get("iterations", 0)),
        max_curvature=result.max_curvature if result.ok else math.inf,
        min_turn_radius=result.min_turn_radius,
        curvature_ok=bool(result.curvature_ok) if result.ok else False,
        ompl_version="",
    )
    if not task.full_metrics:
        return rec
    pieces = d["pieces"] if result.ok else []
    _path_metrics(rec, pieces, w)
    smoothing = result.params.get("smoothing", "none")
    for r_min in EXTRA_TURN_RADII:
        key = f"curvature_ok_r{r_min:g}"
        if not result.ok:
            rec[key] = False
        elif smoothing == "none":
            # Nothing to smooth again: the path as it is (sharp corners: unbounded curvature).
            rec[key] = result.max_curvature <= 1.0 / r_min
        else:
            # The same polyline smoothed again with another R_min (same mode, same repair).
            again = api.smooth(
                scenario,
                result.pruned_path,
                smoothing=smoothing,
                repair=bool(result.params.get("repair", False)),
                min_turn_radius=r_min,
            )
            rec[key] = bool(again.curvature_ok)
    return rec


def _run_ompl(task: Task) -> list[dict[str, Any]]:
    from . import ompl_native, ompl_py

    s = task.planner
    runner = ompl_native if s.backend == "ompl_native" else ompl_py
    scenarios = {
        x: world(task.map, x if task.world_seed is None else task.world_seed) for x in task.seeds
    }
    out = []
    # One batch for the map, each seed on its own world: one process, runs back to back.
    raws = runner.run_batch(
        [scenarios[seed][0] for seed in task.seeds],
        s.algorithm,
        seeds=list(task.seeds),
        time_limit=task.time_limit,
        simplify=True,
        first_solution=task.first_solution,
        paired=True,
        motion=dict(s.params).get("motion", "exact"),
    )
    for seed, raw in zip(task.seeds, raws):
        scenario, w = scenarios[seed]
        rec = _base(task, seed)
        ok = bool(raw["success"])
        path = raw["path"] if ok else []
        kappa = metrics.polyline_max_curvature(path) if ok else math.inf
        rec.update(
            success=ok,
            status=raw["status"],
            time_total=raw["time_total"],
            time_call=math.nan,
            time_read=math.nan,
            time_search=raw["time_solve"],
            time_post=raw["time_simplify"],
            time_prune=math.nan,
            time_smooth=math.nan,
            cpu_search=raw["cpu_solve"],
            cpu_post=raw["cpu_simplify"],
            length=raw["length"] if ok else math.inf,
            raw_length=math.nan,
            vertices=raw["n_vertices"] if ok else 0,
            rounds=1,
            widenings=0,
            graph_states=raw["tree_states"],
            iterations=-1,
            max_curvature=kappa,
            min_turn_radius=float(scenario.world_info()["min_turn_radius"]),
            curvature_ok=ok and kappa == 0.0,
            ompl_version=raw["ompl_version"],
        )
        if task.full_metrics:
            _path_metrics(rec, metrics.polyline_pieces(path) if ok else [], w)
            for r_min in EXTRA_TURN_RADII:
                rec[f"curvature_ok_r{r_min:g}"] = rec["curvature_ok"]
        out.append(rec)
    return out


def run_task(task: Task) -> list[dict[str, Any]]:
    """The records of one task (module level, so Dask can ship it)."""
    if task.planner.ours:
        return _run_ours_all(task)
    return _run_ompl(task)


def run_in_process(tasks: Sequence[Task]) -> list[list[dict[str, Any]]]:
    """:func:`run_task` of every task, one after the other, in a fresh Python process (OMPL
    from Python holds the GIL in its collision checks, so threads would take turns). The tasks
    and their records cross as pickles on the child's stdin and stdout: a process of our own,
    not a ``multiprocessing`` pool, so the caller's ``__main__`` is never imported again."""
    code = (
        "import sys; from mrrt.bench.runner import _child; "
        "_child(sys.stdin.buffer, sys.stdout.buffer)"
    )
    status, out, err = pool.run_child([sys.executable, "-c", code], pickle.dumps(list(tasks)))
    if status != 0:
        raise RuntimeError(
            f"benchmark worker failed (exit {status}): " + err.decode(errors="replace").strip()
        )
    return pickle.loads(out)


def _child(stdin: Any, stdout: Any) -> None:
    stdout.write(pickle.dumps([run_task(t) for t in pickle.loads(stdin.read())]))
    stdout.flush()


# --- many runs -----------------------------------------------------------------------------


def _pool_map(
    executor: cf.Executor,
    fn: Callable[[Task], list[dict[str, Any]]],
    tasks: Sequence[Task],
    bar: Progress,
) -> list[list[dict[str, Any]]]:
    futures = {executor.submit(fn, t): i for i, t in enumerate(tasks)}
    out: list[list[dict[str, Any]]] = [[] for _ in tasks]
    # Stopped (Ctrl-C, the wall-clock limit), `pool.threads` cancels the runs not yet started.
    for fut in cf.as_completed(futures):
        out[futures[fut]] = fut.result()
        bar.update(len(tasks[futures[fut]].seeds))
    return out


def run(
    tasks: Sequence[Task],
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: str | None = "bench",
) -> list[dict[str, Any]]:
    """Run every task and return the records in task order, each with the machine's
    description, then the length ratios to the optimum (:func:`add_ratios`).

    Locally (``scheduler=None``) our planners and OMPL in C++ run on ``jobs`` threads (default:
    every core), OMPL from Python in ``jobs`` processes, one phase after the other so the
    backends do not slow each other down; with ``scheduler`` (a Dask scheduler address) every
    task goes to that cluster.
    """
    jobs = jobs or os.cpu_count() or 1
    total = sum(len(t.seeds) for t in tasks)
    bar = Progress(total, progress or "", stream=None if progress else Silent())
    try:
        if scheduler is not None:
            groups = cluster.run_tasks(
                tasks, run_task, scheduler, on_done=lambda t: bar.update(len(t.seeds))
            )
        else:
            groups = [[] for _ in tasks]
            threaded = [i for i, t in enumerate(tasks) if t.planner.backend != "ompl_py"]
            python = [i for i, t in enumerate(tasks) if t.planner.backend == "ompl_py"]
            with pool.threads(jobs) as threads:
                for i, g in zip(
                    threaded, _pool_map(threads, run_task, [tasks[i] for i in threaded], bar)
                ):
                    groups[i] = g
            # One child process per core, each with its share of the tasks.
            chunks = [python[k::jobs] for k in range(jobs) if python[k::jobs]]
            with pool.threads(jobs) as threads:
                futures = {threads.submit(run_in_process, [tasks[i] for i in c]): c for c in chunks}
                for fut in cf.as_completed(futures):
                    for i, g in zip(futures[fut], fut.result()):
                        groups[i] = g
                        bar.update(len(tasks[i].seeds))
    finally:
        bar.close()
    host = machine()
    records = [{**r, **host} for g in groups for r in g]
    add_ratios(records)
    return records


def add_ratios(records: Iterable[dict[str, Any]]) -> None:
    """Set ``optimum`` (the reference planner's length on the same world) and ``length_ratio``
    (length / optimum) on every record; ``nan`` when no reference ran on that world."""
    records = list(records)
    best = {
        (r["map"], r["world_seed"]): r["length"]
        for r in records
        if r["planner"] == REFERENCE and r["success"]
    }
    for r in records:
        opt = best.get((r["map"], r["world_seed"]), math.nan)
        r["optimum"] = opt
        r["length_ratio"] = r["length"] / opt if r["success"] and opt > 0 else math.nan


def approximate(label: str) -> bool:
    """Whether the planner ``label`` checks motions approximately (OMPL's discrete motion
    checks), so a path of it in collision is OMPL's known limit, not a bug."""
    return dict(spec(label).params).get("motion") == "discrete"


def violations(records: Iterable[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    """The runs whose path the independent check found in collision, of the planners that claim
    exact collision checking (ours, and OMPL with exact motion checks): each is a bug."""
    return [
        r for r in records if r.get("collision") == "collision" and not approximate(r["planner"])
    ]


def tolerated(records: Iterable[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    """The runs in collision of the planners that check motions approximately (reported, not
    counted as failures)."""
    return [r for r in records if r.get("collision") == "collision" and approximate(r["planner"])]


_OPTIMUM: list[tuple[bool, str]] = []


def optimum_status() -> tuple[bool, str]:
    """Whether the exact reference planner can be used here, and if not why: the core must
    have it and the Python API must read its result (arcs included). Probed once."""
    if not _OPTIMUM:
        if REFERENCE not in api.planner_names():
            _OPTIMUM.append((False, f"this build of the core has no {REFERENCE!r} planner"))
        else:
            try:
                # A disk on the straight line: the answer wraps it with an arc.
                probe = api.Scenario(
                    bounds=[0, 0, 10, 10], start=[1, 5], goal=[9, 5],
                    obstacles=[{"type": "circle", "center": [5, 5], "radius": 1.0}],
                )  # fmt: skip
                api.plan(probe, planner=REFERENCE, seed=0)
                _OPTIMUM.append((True, ""))
            except (api.ScenarioError, api.ParameterError, RuntimeError) as e:
                _OPTIMUM.append((False, f"{REFERENCE!r} does not run from Python here ({e})"))
    return _OPTIMUM[0]


def optimum_available() -> bool:
    """Whether the exact reference planner can be used (:func:`optimum_status`)."""
    return optimum_status()[0]


def seed_range(seeds: Sequence[int]) -> str:
    """``0..19`` for consecutive seeds, else the list."""
    if seeds and list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}"
    return ", ".join(map(str, seeds))


def describe(records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The facts an output file states about its records: machine, versions, seeds."""
    first = records[0] if records else machine()
    versions = sorted({str(r["ompl_version"]) for r in records if r.get("ompl_version")})
    return {
        "machine": first.get("machine"),
        "platform": first.get("platform"),
        "cpu": first.get("cpu"),
        "cores": first.get("cores"),
        "python": first.get("python"),
        "mrrt_version": first.get("mrrt_version", MRRT_VERSION),
        "ompl_versions": versions,
        "seeds": sorted({int(r["seed"]) for r in records}),
        "numpy": np.__version__,
    }
