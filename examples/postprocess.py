"""Post-processing on its own: prune, tighten and smooth any free polyline.

python3 examples/postprocess.py
"""

import mrrt

scenario = mrrt.Scenario.paper_default(seed=3)

# The plain RRT path, unprocessed: many nodes, sharp corners.
raw = mrrt.plan(scenario, planner="rrt", seed=1).raw_path

pruned = mrrt.prune(scenario, raw)  # greedy node deletion (§3.4)
tight = mrrt.tighten(scenario, pruned)  # pull toward the locally shortest path
for name, smoothing in (("paper (§3.5 min-angle priority)", "paper"), ("optimal cuts", "optimal")):
    s = mrrt.smooth(scenario, tight, smoothing=smoothing)
    print(f"{name:>32}: {s.length:.3f} m, curvature ok: {s.curvature_ok}")
print(f"{len(raw)} raw nodes -> {len(pruned)} after pruning -> {len(tight)} after tightening")
