"""Plan many seeds in parallel threads: the core releases the GIL while it plans.

python3 examples/parallel.py
"""

import statistics
from concurrent.futures import ThreadPoolExecutor

import mrrt

scenario = mrrt.Scenario.paper_default(seed=0, map="hundred")  # Figs 17-18: 100 obstacles
with ThreadPoolExecutor(max_workers=2) as pool:
    for planner in ("mrrt", "rrt"):
        futures = [pool.submit(mrrt.plan, scenario, planner=planner, seed=s) for s in range(20)]
        results = [f.result() for f in futures]
        found = [r for r in results if r.ok]
        print(
            f"{planner:>5}: {len(found)}/20 found, mean length "
            f"{statistics.mean(r.length for r in found):.2f} m, mean search "
            f"{statistics.mean(r.timing['search'] for r in found) * 1e3:.1f} ms"
        )
