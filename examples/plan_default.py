"""Plan on the paper's default world with M-RRT and with RRT, and compare.

    python3 examples/plan_default.py [FIG_DIR]

With FIG_DIR, draws one picture per planner there (FIG_DIR/mrrt.png, FIG_DIR/rrt.png).
"""

import sys
from pathlib import Path

import mrrt

scenario = mrrt.Scenario.paper_default(seed=0)
print(scenario)
for planner in ("mrrt", "rrt"):
    result = mrrt.plan(scenario, planner=planner, seed=0)
    print(
        f"{planner:>5}: {result.status}, length {result.length:.2f} m, "
        f"{result.stats['tree_nodes']} tree nodes, {result.timing['total'] * 1e3:.1f} ms, "
        f"curvature ok: {result.curvature_ok}"
    )
    if len(sys.argv) > 1:
        from mrrt import plot

        path = Path(sys.argv[1]) / f"{planner}.png"
        plot.save(path, scenario, result)
        print(f"       drawn to {path}")
