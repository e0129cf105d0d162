format: mrrt-scenario/1
name: hostile base
bounds: [0, 0, 20, 12]
robot: {radius: 0.2, speed: 1.0, max_angular_speed: 2.0}
obstacles:
- type: circle
  center: [10, 3]
  radius: 2.0
- type: circle
  center: [10, 9]
  radius: 1.5
static_nodes:
  radius: 0.1
  positions:
  - [4, 2]
  - [15, 9]
  sensing_radius: 3.0
mobile_nodes:
  radius: 0.2
  positions:
  - [16, 4]
start: [-.inf, 5]
goal: [18, 6]
