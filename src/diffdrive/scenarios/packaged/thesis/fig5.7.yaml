# Built from thesis section 5.2.2 and listing A.7, in SI units (the thesis works in cm).
# World: the wall x = 50 cm, 30 <= y <= 70 cm, as Fig 5.4. Constants from the listing:
# 0.1 on the goal distance (k_s), 0.1 on the obstacle term (k_o), kp = 1 on both headings,
# beta = 0.2 /cm as the blending rate (gamma = 20 /m; the text says 0.5), speed capped at
# 20 cm/s, 600 steps of 0.1 s (60 s).
name: thesis/fig5.7
description: |
  Blended control (section 5.2, Fig 5.7): from (0, 0, 0) towards (1 m, 1 m) past the wall
  x = 0.5 m, 0.3 <= y <= 0.7 m, with sigma(d_o) = 1 - exp(-gamma d_o). Listing A.7's
  constants: k_s = k_o = 0.1, k_theta = k_theta_o = 1, gamma = 0.2 /cm = 20 /m (the text says
  0.5 /cm), speed at most 0.2 m/s, 60 s. A 2 cm disc robot (the listing's is a point) with the
  ideal nearest-point sensor, no approach guard (the thesis has none); kinematic model, Euler steps of 10 ms (the listing's 0.1 s).
  Listing A.7 squares d_o in the speed; we use the distance, as eq 5.9 does.
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
# The thesis's kinematic model has no wheel-speed limit (its figures were computed so):
# the default robot stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this
# scenario asks for none, to keep the figure's numbers.
robot: {radius: 0.02, max_wheel_speed: .inf}
controller:
  type: blending
  k_s: 0.1
  k_theta: 1.0
  k_o: 0.1
  k_theta_o: 1.0
  gamma: 20.0
  guard_distance: 0.0
  v_max: 0.2
obstacles:
  - {segment: [[0.5, 0.3], [0.5, 0.7]]}
sensors:
  - {type: nearest}
simulation: {dt: 0.01, duration: 60.0, integrator: euler, goal_tolerance: 0.01}
