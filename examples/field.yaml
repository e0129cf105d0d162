format: mrrt-scenario/1
name: field
bounds: [0, 0, 40, 30]
robot: {radius: 0.2, speed: 1.0}
obstacles:
  - {type: circle, center: [8, 8], radius: 2.0}
  - {type: circle, center: [20, 6], radius: 1.5}
  - {type: circle, center: [31, 10], radius: 2.5}
  - {type: circle, center: [12, 21], radius: 2.0}
  - {type: circle, center: [24, 18], radius: 1.8}
  - {type: circle, center: [34, 24], radius: 1.5}
static_nodes:
  radius: 0.1
  sensing_radius: 4.0
  positions:
    - [3, 3]
    - [3, 9]
    - [3, 15]
    - [3, 21]
    - [3, 27]
    - [9, 3]
    - [9, 15]
    - [9, 21]
    - [9, 27]
    - [15, 3]
    - [15, 9]
    - [15, 15]
    - [15, 21]
    - [15, 27]
    - [21, 3]
    - [21, 9]
    - [21, 15]
    - [21, 21]
    - [21, 27]
    - [27, 3]
    - [27, 9]
    - [27, 15]
    - [27, 21]
    - [27, 27]
    - [33, 3]
    - [33, 15]
    - [33, 21]
    - [33, 27]
    - [39, 3]
    - [39, 9]
    - [39, 15]
    - [39, 21]
    - [39, 27]
mobile_nodes:
  radius: 0.2
  positions: [[2, 2], [38, 2], [2, 28]]
failures: {nodes: [7, 12, 20, 26]}
start: [1, 1]
goal: [39, 29]
