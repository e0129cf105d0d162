"""A sensor-network mission: static nodes fail, the mobile nodes repair the coverage.

python3 examples/wsn.py [OUT_DIR]
"""

import sys
from pathlib import Path

import mrrt
from mrrt import plot_wsn

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
out.mkdir(parents=True, exist_ok=True)

# The built-in map: the paper's world, 120 static nodes sensing 8 m, 5 mobile nodes, and
# 20 failures; here the failures are listed instead of drawn.
scenario = mrrt.Scenario.paper_default(0, map="wsn").to_dict()
scenario["failures"] = {"nodes": [3, 14, 15, 27, 51, 60, 77, 78, 90, 101]}

report = mrrt.wsn_mission(scenario, turn_weight=2.0, priority="index")
print(
    f"coverage {report.coverage_before:.4f} -> {report.coverage_after_failure:.4f} "
    f"-> {report.coverage_after_repair:.4f}"
)
for node in report.nodes:
    print(node["index"], "->", node["target"], f"{node['length']:.1f} m, wait {node['wait']:.2f} s")

# The joint execution, re-checked from the report alone (mrrt.timecheck, numpy coverage).
check = report.check()
print("check:", "passed" if check.ok else check.problems)

report.save(out / "wsn.json")
plot_wsn.save(out / "wsn.png", report)
print("written", out / "wsn.json", out / "wsn.png")
