"""Build a scenario in code, plan on it, and follow the smoothed path.

python3 examples/custom_scenario.py
"""

import numpy as np

import mrrt

# A corridor of disks between two sensor fields; the robot turns no tighter than 0.8 m.
scenario = mrrt.Scenario(
    name="corridor",
    bounds=[0, 0, 30, 15],
    robot={"radius": 0.25, "speed": 0.8, "max_angular_speed": 1.0},  # R_min = v / U_max
    obstacles=[
        {"type": "circle", "center": [x, y], "radius": 1.2}
        for x, y in [(10, 2), (10, 5), (10, 8), (20, 7), (20, 10), (20, 13)]
    ],
    static_nodes={
        "radius": 0.1,
        "positions": np.random.default_rng(1).uniform(0, 15, (20, 2)) * [2, 1],
    },
    start=[2, 2],
    goal=[28, 13],
)
print(scenario.world_info()["rho"], "coverage density (Eq. 1)")

result = mrrt.plan(scenario, planner="mrrt", seed=7, smoothing="optimal")
print(result)
print("pieces:", [p.kind for p in result.pieces])

# 50 points evenly spaced along the smoothed path, e.g. as waypoints for a controller.
waypoints = result.sample(50)
spacing = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
print(f"waypoints every {spacing.mean():.3f} m, from {waypoints[0]} to {waypoints[-1]}")
