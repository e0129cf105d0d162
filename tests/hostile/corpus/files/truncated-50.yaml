format: mrrt-scenario/1
name: hostile base
bounds: [0, 0, 20, 12]
robot: {radius: 0.2, speed: 1.0, max_angular_speed: 2.0}
obstacles:
- type: circle
  center: [10, 3]
  radius: 2.0
- type: circle
 