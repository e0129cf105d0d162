# A 30 m x 20 m yard crossed by two walls of overlapping disks with a gap at opposite ends,
# so the robot weaves from the bottom left to the top right. Sensor nodes stand in the open
# (they are obstacles too) and another mobile node waits beside the second wall.
# Plan on it: mrrt plan examples/world.yaml (docs/scenario-format.md describes every field).
format: mrrt-scenario/1
name: chicane
bounds: [0, 0, 30, 20]
robot: {radius: 0.2, speed: 1.0, max_angular_speed: 2.0}
obstacles:
  # first wall, x = 10, open at the top
  - {type: circle, center: [10, 1.0], radius: 1.2}
  - {type: circle, center: [10, 3.0], radius: 1.2}
  - {type: circle, center: [10, 5.0], radius: 1.2}
  - {type: circle, center: [10, 7.0], radius: 1.2}
  - {type: circle, center: [10, 9.0], radius: 1.2}
  - {type: circle, center: [10, 11.0], radius: 1.2}
  - {type: circle, center: [10, 13.0], radius: 1.2}
  # second wall, x = 20, open at the bottom
  - {type: circle, center: [20, 7.0], radius: 1.2}
  - {type: circle, center: [20, 9.0], radius: 1.2}
  - {type: circle, center: [20, 11.0], radius: 1.2}
  - {type: circle, center: [20, 13.0], radius: 1.2}
  - {type: circle, center: [20, 15.0], radius: 1.2}
  - {type: circle, center: [20, 17.0], radius: 1.2}
  - {type: circle, center: [20, 19.0], radius: 1.2}
  # loose boulders
  - {type: circle, center: [4.5, 12.0], radius: 1.8}
  - {type: circle, center: [15.0, 9.5], radius: 1.5}
  - {type: circle, center: [25.5, 6.0], radius: 1.6}
static_nodes:
  radius: 0.1
  positions: [[3, 6], [6, 17], [14, 3], [15, 16], [24, 2], [27, 13], [16.5, 5.0]]
mobile_nodes:
  radius: 0.2
  positions: [[22, 4]]
start: [2, 2]
goal: [28, 18]
