# The thesis's cartesian run (Fig 4.20's gains): from the origin facing +x to (1 m, 1 m).
name: go-to-point
description: |
  Go to a point (section 4.3): the cartesian law with the gains of the thesis's hardware run
  (k_s = 0.4, k_theta = 0.5), from the origin facing +x to (1 m, 1 m), kinematic model.
robot:
  wheel_radius: 0.019       # m
  wheel_separation: 0.099   # m
  model: kinematic
  ticks_per_rev: 20
start: [0.0, 0.0, 0.0]      # x [m], y [m], theta [rad]
goal: [1.0, 1.0]            # [x, y] or [x, y, theta]
controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}
simulation: {dt: 0.001, duration: 100.0, integrator: euler, seed: 0}
obstacles: []
