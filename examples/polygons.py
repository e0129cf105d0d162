"""Plan among polygon obstacles with holes: the example floor (GeoJSON), and a room drawn
with shapely beside a disk; M-RRT against the exact shortest path.

    python3 examples/polygons.py [FIG_DIR]

With FIG_DIR, draws the floor's plan there (FIG_DIR/floor.png).
"""

import sys
from pathlib import Path

from shapely.geometry import Polygon, box

import mrrt

floor = Path(__file__).resolve().parent / "maps" / "polygons" / "floor.geojson"
scenario = mrrt.Scenario.from_polygons(floor, start=[2, 2], goal=[27, 17], robot_radius=0.25)
best = mrrt.plan(scenario, planner="visibility")
for planner in ("mrrt", "rrt_connect"):
    result = mrrt.plan(scenario, planner=planner, seed=0)
    print(
        f"{planner:>11}: {result.status}, length {result.length:.2f} m "
        f"({result.length / best.length:.3f} of the shortest, {best.length:.2f} m), "
        f"{result.timing['total'] * 1e3:.0f} ms"
    )
    if planner == "mrrt" and len(sys.argv) > 1:
        from mrrt import plot

        path = Path(sys.argv[1]) / "floor.png"
        plot.save(path, scenario, result)
        print(f"             drawn to {path}")

# A room (a shell with a hole) with a door cut in its south wall, and a disk inside.
walls = Polygon([(0, 0), (10, 0), (10, 8), (0, 8)], [[(1, 1), (1, 7), (9, 7), (9, 1)]])
walls = walls.difference(box(4.5, -1, 5.5, 2))
room = mrrt.Scenario.from_polygons(
    walls, start=[3, 4], goal=[5, -0.5], robot_radius=0.2, disks=[[5, 3, 0.8]]
)
result = mrrt.plan(room, seed=1)
print(f"       room: {result.status}, length {result.length:.2f} m, bounds {room.bounds}")
