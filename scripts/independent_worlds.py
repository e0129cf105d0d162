"""Disk worlds drawn apart from the built-in families, to judge M-RRT default on worlds it was
never tuned on: its length over the exact optimum (``visibility``) and, with ``--ompl``, that
of native OMPL RRTConnect + simplifyMax (exact checks, three seeds per world, the median).

Families: ``owalls`` (3-6 tilted walls of overlapping disks with one or two gaps 0.6-2 m
wide; walls may cross), ``ctraps`` (a C-shaped trap of disks round the start, the goal or
both, opening any way, among 10-60 disks), ``logdense`` (200-400 disks, radii log-uniform in
0.1-1.5 m), ``midedge`` (paper-style, 20-100 disks of radius 1-6 m, start and goal
mid-edge), ``rooms`` (a grid of rooms with one door per wall) and ``zigzag`` (walls from
alternate sides, so the way turns round every end). The robot's radius is 0.2 m; worlds
whose start or goal is blocked, or with no way, are left out.

    python3 scripts/independent_worlds.py ctraps,logdense 40 [--ompl]
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable

import numpy as np

import mrrt

ROBOT = 0.2
World = tuple[float, float, list[dict], tuple[float, float], tuple[float, float]]


def disk(c: tuple[float, float], r: float) -> dict:
    return {"type": "circle", "center": [float(c[0]), float(c[1])], "radius": float(r)}


def away(obs: list[dict], p: tuple[float, float], m: float = 0.6) -> list[dict]:
    """The disks that leave ``p`` free by ``m`` beyond the robot's radius."""
    return [o for o in obs if math.dist(o["center"], p) > o["radius"] + ROBOT + m]


def scenario(name: str, world: World) -> mrrt.Scenario:
    w, h, obs, s, g = world
    return mrrt.Scenario.from_dict(
        {
            "format": "mrrt-scenario/1",
            "name": name,
            "bounds": [0, 0, w, h],
            "robot": {"radius": ROBOT, "speed": 1.0, "max_angular_speed": 2.0},
            "obstacles": away(away(obs, s), g),
            "start": [float(s[0]), float(s[1])],
            "goal": [float(g[0]), float(g[1])],
        }
    )


def wall(a, b, r: float, gaps: list[tuple[float, float]]) -> list[dict]:
    """Disks of radius ``r`` along a-b, 0.8 r apart, leaving out each gap (its place as a
    fraction of the wall, its width in metres)."""
    length = math.dist(a, b)
    n = int(length / (0.8 * r)) + 1
    out = []
    for k in range(n + 1):
        t = k / n
        if any(abs(t - f) * length < w / 2 + r for f, w in gaps):
            continue
        out.append(disk((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])), r))
    return out


def owalls(rng: np.random.Generator) -> World:
    w = h = float(rng.choice([30.0, 50.0]))
    obs: list[dict] = []
    k = int(rng.integers(3, 7))
    for i in range(k):
        x = w * (i + 1) / (k + 1) + rng.uniform(-1, 1)
        dx = math.tan(rng.uniform(-0.6, 0.6)) * h / 2
        gaps = [(rng.uniform(0.1, 0.9), rng.uniform(0.6, 2.0)) for _ in range(rng.integers(1, 3))]
        obs += wall((x - dx, -1.0), (x + dx, h + 1.0), rng.uniform(0.3, 0.8), gaps)
    return w, h, obs, (1.0, rng.uniform(2, h - 2)), (w - 1.0, rng.uniform(2, h - 2))


def ctrap(c, rad: float, r: float, opening: float, span: float) -> list[dict]:
    n = int(span * rad / (0.8 * r)) + 1
    angles = [opening + math.pi - span / 2 + span * k / n for k in range(n + 1)]
    return [disk((c[0] + rad * math.cos(a), c[1] + rad * math.sin(a)), r) for a in angles]


def ctraps(rng: np.random.Generator) -> World:
    w = h = 40.0
    s = (rng.uniform(5, 10), rng.uniform(5, 35))
    g = (rng.uniform(30, 35), rng.uniform(5, 35))
    obs: list[dict] = []
    trapped = [s, g] if rng.random() < 0.5 else [s if rng.choice([0, 1]) else g]
    for p in trapped:
        opening = rng.uniform(0, 2 * math.pi)
        obs += ctrap(p, rng.uniform(2, 4), rng.uniform(0.3, 0.6), opening, rng.uniform(4.2, 5.4))
    for _ in range(rng.integers(10, 60)):
        obs.append(disk((rng.uniform(0, w), rng.uniform(0, h)), rng.uniform(0.3, 1.5)))
    obs = [o for o in obs if min(math.dist(o["center"], s), math.dist(o["center"], g)) >= 1.5]
    return w, h, obs, s, g


def logdense(rng: np.random.Generator) -> World:
    w = h = 50.0
    n = int(rng.integers(200, 401))
    lo, hi = math.log(0.1), math.log(1.5)
    obs = [
        disk((rng.uniform(0, w), rng.uniform(0, h)), math.exp(rng.uniform(lo, hi)))
        for _ in range(n)
    ]
    return w, h, obs, (1.0, 1.0), (w - 1, h - 1)


def midedge(rng: np.random.Generator) -> World:
    w = h = 100.0
    n = int(rng.integers(20, 101))
    obs = [disk((rng.uniform(5, 95), rng.uniform(5, 95)), rng.uniform(1, 6)) for _ in range(n)]
    if rng.random() < 0.5:
        return w, h, obs, (1.0, 50.0), (99.0, 50.0)
    return w, h, obs, (50.0, 1.0), (50.0, 99.0)


def rooms(rng: np.random.Generator) -> World:
    w = h = 40.0
    n = int(rng.integers(3, 5))
    obs: list[dict] = []
    for i in range(1, n):
        x, y = w * i / n, h * i / n
        obs += wall((x, 0), (x, h), 0.4, [(rng.uniform(0.05, 0.95), rng.uniform(0.8, 1.6))])
        doors = [(rng.uniform(0.05, 0.95), rng.uniform(0.8, 1.6)) for _ in range(n)]
        obs += wall((0, y), (w, y), 0.4, doors)
    s = (rng.uniform(1, w / n - 1), rng.uniform(1, h / n - 1))
    g = (w - rng.uniform(1, w / n - 1), h - rng.uniform(1, h / n - 1))
    return w, h, obs, s, g


def zigzag(rng: np.random.Generator) -> World:
    w, h = 40.0, 30.0
    obs: list[dict] = []
    k = int(rng.integers(3, 6))
    for i in range(k):
        x, gap = w * (i + 1) / (k + 1), rng.uniform(1.0, 3.0)
        ends = ((x, -1), (x, h - gap)) if i % 2 == 0 else ((x, gap), (x, h + 1))
        obs += wall(*ends, rng.uniform(0.3, 0.7), [])
    for _ in range(rng.integers(0, 30)):
        obs.append(disk((rng.uniform(0, w), rng.uniform(0, h)), rng.uniform(0.2, 0.8)))
    return w, h, obs, (1.0, rng.uniform(1, h - 1)), (w - 1, rng.uniform(1, h - 1))


FAMILIES: dict[str, Callable[[np.random.Generator], World]] = {
    "owalls": owalls,
    "ctraps": ctraps,
    "logdense": logdense,
    "midedge": midedge,
    "rooms": rooms,
    "zigzag": zigzag,
}


def quantiles(a: np.ndarray) -> str:
    return f"median {np.median(a):.4f} p95 {np.quantile(a, 0.95):.4f} worst {a.max():.4f}"


def main(argv: list[str]) -> int:
    names = argv[0].split(",") if argv else list(FAMILIES)
    n = int(argv[1]) if len(argv) > 1 else 40
    with_ompl = "--ompl" in argv
    if with_ompl:
        from mrrt.bench import ompl_native
    for name in names:
        worlds, optimum, ours, times, worst = [], [], [], [], []
        for seed in range(n):
            try:
                s = scenario(f"{name}{seed}", FAMILIES[name](np.random.default_rng(1000 + seed)))
            except mrrt.ScenarioError:
                continue
            v = mrrt.plan(s, planner="visibility")
            if not v.ok:
                continue
            t = time.perf_counter()
            m = mrrt.plan(s, planner="mrrt", seed=seed)
            times.append(time.perf_counter() - t)
            worlds.append(s)
            optimum.append(v.length)
            ours.append(m.length if m.ok else math.inf)
            worst.append((ours[-1] / v.length, seed))
        ratio = np.array(ours) / np.array(optimum)
        failed = int(np.isinf(ratio).sum())
        line = f"{name:9} {len(ratio)} worlds, {failed} without a plan; M-RRT default "
        line += quantiles(ratio[np.isfinite(ratio)])
        line += f" (worst seeds {[s for _, s in sorted(worst, reverse=True)[:3]]});"
        line += f" first plan {1e3 * np.median(times):.2f} ms"
        if with_ompl:
            runs = ompl_native.run_batch(
                worlds, "RRTConnect", seeds=[0, 1, 2], time_limit=1.0, simplify=True
            )
            by_world: dict[int, list[float]] = {}
            for r in runs:
                by_world.setdefault(r["problem"], []).append(
                    r["length"] if r["success"] else math.inf
                )
            theirs = np.array([np.median(by_world[i]) for i in range(len(worlds))])
            theirs = theirs / np.array(optimum)
            line += f"; OMPL {quantiles(theirs[np.isfinite(theirs)])}"
        print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
