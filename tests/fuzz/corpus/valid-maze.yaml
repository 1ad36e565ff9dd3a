# A small maze: a 2 m x 2 m room (the bounds) with two walls that make an S-shaped way, one
# wall rising from the floor on the left, one hanging from the ceiling on the right, each
# leaving a 0.6 m gap. Built by hand.
name: worlds/maze
description: |
  Maze: a 2 m square room with two walls leaving 0.6 m gaps at opposite ends, so the way from
  (0.25 m, 0.25 m) to (1.7 m, 1.7 m) is an S. Default robot, ideal nearest-point sensor,
  kinematic model with 5 ms steps and a 10 ms control sample.
start: [0.25, 0.25, 0.0]
goal: [1.7, 1.7]
controller: {type: boundary_following}
obstacles:
  - {segment: [[0.7, 0.0], [0.7, 1.4]]}
  - {segment: [[1.3, 2.0], [1.3, 0.6]]}
bounds: [0.0, 0.0, 2.0, 2.0]
sensors:
  - {type: nearest}
simulation: {dt: 0.005, control_period: 0.01, duration: 300.0, goal_tolerance: 0.02}
