# An L-shaped corridor 0.4 m wide, east then north, closed behind the start. Built by hand
# from two polylines (outer and inner wall) and a short wall closing the start end. The
# straight line from start to goal cuts across the inner corner.
name: worlds/corridor
description: |
  Corridor: 0.4 m wide, running east from the start (0, 0, 0) and turning north to the goal
  (0.8 m, 1.0 m); the line to the goal cuts the inner corner. Default robot, ideal
  nearest-point sensor, kinematic model with 5 ms steps and a 10 ms control sample.
start: [0.0, 0.0, 0.0]
goal: [0.8, 1.0]
controller: {type: boundary_following}
obstacles:
  - {polyline: [[-0.2, 0.2], [-0.2, -0.2], [1.0, -0.2], [1.0, 1.3]]}
  - {polyline: [[-0.2, 0.2], [0.6, 0.2], [0.6, 1.3]]}
sensors:
  - {type: nearest}
simulation: {dt: 0.005, control_period: 0.01, duration: 120.0, goal_tolerance: 0.02}
