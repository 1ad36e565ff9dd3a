# Built from thesis section 5.1.1 and listing A.6, in SI units (the thesis works in cm).
# World: the single wall x = 50 cm, 30 <= y <= 70 cm (the listing's search loop over yo).
# Constants from the listing: K = 0.1 (k_s), kp = 0.7 (k_theta, also the avoid turn gain),
# Ko = 0.1 (k_o), thresholds 10 and 12 cm, speed capped at 10 cm/s, time step 0.1 s.
name: thesis/fig5.4
description: |
  Switching control (section 5.1, Fig 5.4): from (0, 0, 0) to (1 m, 1 m) past the wall
  x = 0.5 m, 0.3 <= y <= 0.7 m, with listing A.6's constants: k_s = 0.1, k_theta = k_theta_o =
  0.7, k_o = 0.1, switch to avoid below 0.10 m and back above 0.12 m (the listing names both
  thresholds but only its first is ever used), speed capped at 0.1 m/s. The listings treat the
  robot as a point; here it is a 2 cm disc so that a touch still counts, seen by the ideal
  nearest-point sensor, without the approach guard (the thesis has none). Kinematic model,
  Euler steps of 10 ms (the listing steps 0.1 s). Differences from the listing: our heading
  errors are wrapped, go to goal projects its speed on the heading (cos e), and the avoid
  turn rate is largest head-on rather than zero (see diffdrive.behaviours.laws).
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
# The thesis's kinematic model has no wheel-speed limit (its figures were computed so):
# the default robot stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this
# scenario asks for none, to keep the figure's numbers.
robot: {radius: 0.02, max_wheel_speed: .inf}
controller:
  type: switching
  k_s: 0.1
  k_theta: 0.7
  k_o: 0.1
  k_theta_o: 0.7
  d_avoid: 0.10
  d_clear: 0.12
  guard_distance: 0.0
  v_max: 0.1
obstacles:
  - {segment: [[0.5, 0.3], [0.5, 0.7]]}
sensors:
  - {type: nearest}
simulation: {dt: 0.01, duration: 150.0, integrator: euler, goal_tolerance: 0.01}
