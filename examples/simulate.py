"""Drive among moving obstacles with M-RRT and with RRT replanning, and re-check each run.

    python3 examples/simulate.py [OUT_DIR]

With OUT_DIR, writes each run's log and a short GIF there (OUT_DIR/mrrt.json, mrrt.gif, ...).
"""

import sys
from pathlib import Path

import mrrt

scenario = mrrt.dynamic_scenario("series1", n_moving=10, max_speed=1.0, seed=2)
for planner in ("mrrt", "rrt"):
    log = mrrt.simulate(scenario, planner=planner, seed=0)
    st = log.stats()
    print(
        f"{planner:>5}: {log.outcome}, time to goal {st['time_to_goal']:.1f} s, "
        f"driven {st['driven_length']:.1f} m, {int(st['replans'])} replans, "
        f"latency median {st['latency_median'] * 1e3:.2f} ms; "
        f"independent check: {log.check(scenario).verdict()}"
    )
    if len(sys.argv) > 1:
        from mrrt import animate

        out = Path(sys.argv[1])
        log.save(out / f"{planner}.json")
        animate.animate(out / f"{planner}.gif", log, max_frames=60)
        print(f"       written to {out / planner}.json and .gif")
