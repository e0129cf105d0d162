"""The scale study of docs/benchmarks.md: M-RRT on the 100-obstacle map's density grown to
hundreds of thousands of obstacles (``scaled<N>`` worlds), each size in a process of its own
so that its peak memory is its own.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .. import api
from . import metrics


def _scenario(name: str, seed: int) -> api.Scenario:
    """The world of one run, built for it alone (not kept: the peak memory is one world's)."""
    s = api.Scenario.paper_default(seed, map=name)
    s._compiled()
    return s


def _plan(scenario: api.Scenario, seed: int, time_limit: float) -> tuple[api.Result, float]:
    """One default M-RRT plan and the seconds its Python call took."""
    t0 = time.perf_counter()
    result = api.plan(scenario, planner="mrrt", seed=seed, preset="default", time_limit=time_limit)
    return result, time.perf_counter() - t0


def scale_probe(obstacles: int, seeds: Sequence[int], time_limit: float) -> dict[str, Any]:
    """M-RRT (default preset) on ``scaled<obstacles>`` worlds, one per seed: the median plan
    time, length and time per metre, the collision verdicts, and this process's peak resident
    memory while it builds worlds and plans (:func:`peak_rss_mib`, which sees the core's
    allocations too). One untimed plan on the first world comes first, so no run pays for the
    process's first call. Each world is built for its run and dropped after it, so the peak is
    one world's; the independent check's own arrays come after the peak is read."""
    name = f"scaled{obstacles}"
    warm = _scenario(name, seeds[0])
    _plan(warm, seeds[0], time_limit)
    del warm
    recs, paths = [], []
    for seed in seeds:
        scenario = _scenario(name, seed)
        scenario._compiled().prepare("mrrt", {"preset": "default", "time_limit": time_limit})
        result, called = _plan(scenario, seed, time_limit)
        side = scenario.bounds[2] - scenario.bounds[0]
        paths.append(result.to_dict()["pieces"] if result.ok else [])
        recs.append(
            {
                "success": result.ok,
                "time_total": result.timing["total"],
                "time_call": called,
                "length": result.length,
            }
        )
        del scenario, result
    peak = peak_rss_mib()
    for seed, rec, pieces in zip(seeds, recs, paths):
        w = metrics.DiskWorld.from_info(_scenario(name, seed).world_info())
        rec["collision"] = metrics.collision(pieces, w).verdict
    ok = [r for r in recs if r["success"]]

    def med(key: str) -> float:
        return float(np.median([r[key] for r in ok])) if ok else math.nan

    return {
        "obstacles": obstacles,
        "side": side,
        "runs": len(recs),
        "success": len(ok),
        "time_total": med("time_total"),
        "time_call": med("time_call"),
        "length": med("length"),
        "time_per_metre": float(np.median([r["time_total"] / r["length"] for r in ok]))
        if ok
        else math.nan,
        "collisions": sum(r["collision"] == "collision" for r in recs),
        "maxrss_mib": peak,
    }


def peak_rss_mib() -> float:
    """This process's peak resident memory, MiB: ``VmHWM`` of /proc/self/status, where Linux
    has it, else ``getrusage`` maxrss. (maxrss would not do in a child process on Linux: exec
    carries the parent's peak over into it, so every probe would read at least the peak of
    the process that started it.)"""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def scale_study(
    sizes: Sequence[int],
    seeds: Sequence[int],
    time_limit: float,
    on_probe: Callable[[], None] | None = None,
) -> list[dict[str, Any]]:
    """:func:`scale_probe` for every size, each in a fresh process (so each peak memory is its
    own), plus a probe with no world at all (``obstacles`` 0: the interpreter and mrrt);
    ``on_probe`` is called after each probe."""
    out = []
    for n in [0, *sizes]:
        code = (
            "import json; "
            + (
                "from mrrt.bench.scale import scale_probe; "
                f"r = scale_probe({int(n)}, {list(map(int, seeds))}, {float(time_limit)!r}); "
                if n
                else "from mrrt.bench.scale import peak_rss_mib; "
                "r = {'obstacles': 0, 'maxrss_mib': peak_rss_mib()}; "
            )
            + "print(json.dumps(r))"
        )
        done = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=False
        )
        if done.returncode != 0:
            raise RuntimeError(f"scale probe {n} failed: {done.stderr.strip()}")
        out.append(json.loads(done.stdout.strip().splitlines()[-1]))
        if on_probe is not None:
            on_probe()
    return out


def scale_pair(
    small: int,
    large: int,
    seeds: Sequence[int],
    time_limit: float,
    repeats: int = 5,
    on_world: Callable[[], None] | None = None,
) -> dict[str, Any]:
    """The scale floor's ratio measured side by side: for each seed, the ``scaled<small>``
    world planned ``repeats`` times (other planner seeds, the same world), then the
    ``scaled<large>`` one, each after one untimed plan of its own: each size is timed with its
    own world in the caches, as a robot replanning on its map is, and the two sizes are
    seconds apart, so a slow stretch of this shared machine falls on both alike (one probe per
    size, minutes apart, cannot promise that). Per size: the median over worlds of each
    world's median plan time (in the core) per metre of its path; ``ratio`` is large over
    small. ``on_world`` is called after each world's plans."""
    per: dict[int, list[float]] = {small: [], large: []}
    failed = {small: 0, large: 0}
    for seed in seeds:
        for n in (small, large):
            sc = _scenario(f"scaled{n}", seed)
            sc._compiled().prepare("mrrt", {"preset": "default", "time_limit": time_limit})
            _plan(sc, 10**6 + seed, time_limit)  # untimed: its world into the caches
            # Other planner seeds on the same world: a plan repeated with one seed would replay
            # one control flow, which the branch predictors learn for a short plan only.
            runs = [_plan(sc, 1000 * seed + k, time_limit)[0] for k in range(max(1, repeats))]
            if all(r.ok for r in runs):
                per[n].append(float(np.median([r.timing["total"] / r.length for r in runs])))
            else:
                failed[n] += 1
            del sc, runs
            if on_world is not None:
                on_world()

    def med(n: int) -> float:
        return float(np.median(per[n])) if per[n] else math.nan

    return {
        "small": small,
        "large": large,
        "seeds": len(seeds),
        "repeats": max(1, repeats),
        "failed_small": failed[small],
        "failed_large": failed[large],
        "per_metre_small": med(small),
        "per_metre_large": med(large),
        "ratio": med(large) / med(small),
    }
