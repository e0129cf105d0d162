"""OMPL's anchors on the paper's five maps (Figs 19-20: 20 to 100 obstacles): median times of
native and Python OMPL over seeds, world seed = planner seed, as in
crates/mrrt-core/examples/plan_paper_maps.rs.

    python3 bench/ompl/paper_maps.py [--seeds 20] [--planner RRTConnect] [--no-simplify]
                                     [--out results.json]

Needs OMPL (either or both runners; a missing one is reported and left out). Prints one row per
map and runner: successes, median wall-clock solve / simplify / total milliseconds, median
thread-CPU solve / simplify milliseconds (what a busy machine does not inflate), median length.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
from pathlib import Path
from typing import Any

import mrrt
from mrrt.bench import ompl_native, ompl_py

MAPS = [f"series{i}" for i in range(1, 6)]


def machine() -> dict[str, Any]:
    cpu = platform.processor() or "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "mrrt": mrrt.__version__,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds 0..N-1 (default 20)")
    ap.add_argument("--planner", default="RRTConnect", choices=ompl_native.PLANNERS)
    ap.add_argument("--no-simplify", action="store_true", help="skip simplifyMax")
    ap.add_argument("--time-limit", type=float, default=10.0, help="seconds per run")
    ap.add_argument("--out", type=Path, help="write every record and the machine as JSON")
    args = ap.parse_args(argv)

    runners = []
    for name, module in (("native", ompl_native), ("python", ompl_py)):
        ok, why = module.available()
        print(f"{name}: {why}", file=sys.stderr)
        if ok:
            runners.append((name, module))
    if not runners:
        return 1

    records: list[dict[str, Any]] = []
    print(
        f"{'map':<8} {'runner':<7} {'ok':>5} {'solve_ms':>9} {'simplify_ms':>11} "
        f"{'total_ms':>9} {'cpu_solve':>9} {'cpu_simpl':>9} {'length':>8}"
    )
    for m in MAPS:
        worlds = [mrrt.Scenario.paper_default(seed=s, map=m) for s in range(args.seeds)]
        for name, module in runners:
            rows = []
            for seed, w in enumerate(worlds):
                (r,) = module.run_batch(
                    [w], args.planner, [seed], args.time_limit, not args.no_simplify
                )
                rows.append({**r, "map": m, "world_seed": seed})
            records.extend(rows)
            ok = [r for r in rows if r["success"]]

            def med(key: str, ok: list[dict[str, Any]] = ok) -> float:
                return statistics.median(r[key] for r in ok) if ok else float("nan")

            print(
                f"{m:<8} {name:<7} {len(ok):>2}/{len(rows):<2} {med('time_solve') * 1e3:>9.3f} "
                f"{med('time_simplify') * 1e3:>11.3f} {med('time_total') * 1e3:>9.3f} "
                f"{med('cpu_solve') * 1e3:>9.3f} {med('cpu_simplify') * 1e3:>9.3f} "
                f"{med('length'):>8.2f}"
            )
    if args.out:
        doc = {"machine": machine(), "planner": args.planner, "records": records}
        args.out.write_text(json.dumps(doc, indent=1, allow_nan=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
