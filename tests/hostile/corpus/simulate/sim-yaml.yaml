format: mrrt-scenario/1
name: hostile crossing
bounds: [0, 0, 30, 12]
robot: {radius: 0.2, speed: 1.0, max_angular_speed: 1.0}
obstacles:
- type: circle
  center: [8, 4.5]
  radius: 2.5
moving_obstacles:
- center: [15, 1.45]
  radius: 1.0
  velocity: [0, 0.35]
- radius: 0.5
  waypoints:
  - [20, 9]
  - [25, 9]
  - [25, 11]
  speed: 0.5
start: [2, 6]
goal: [28, 6]
