# A concave U whose mouth faces the start, with the goal straight behind its bottom: the
# straight line from start to goal runs into the pocket. Built by hand: a polyline of three
# walls (arms 0.45 m long, 0.8 m apart), in bounds that leave room to go round.
name: worlds/u_trap
description: |
  U-trap: a concave pocket 0.8 m wide and 0.45 m deep opening towards the start (0, 0, 0),
  the goal (1.6 m, 0) behind its bottom. Go-to-goal laws run into the pocket; a behaviour
  must leave it by its mouth and go round. Default robot (footprint radius 0.06 m), ideal
  nearest-point sensor, kinematic model with 5 ms steps and a 10 ms control sample.
start: [0.0, 0.0, 0.0]
goal: [1.6, 0.0]
controller: {type: boundary_following}
obstacles:
  - {polyline: [[0.6, 0.4], [1.05, 0.4], [1.05, -0.4], [0.6, -0.4]]}
bounds: [-0.5, -1.0, 2.1, 1.0]
sensors:
  - {type: nearest}
simulation: {dt: 0.005, control_period: 0.01, duration: 120.0, goal_tolerance: 0.02}
