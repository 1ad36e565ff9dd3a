# Listing A.4 (cartesian stabilisation) as its code computes, in SI units (the listing works
# in cm: the goal (100, 100) is (1 m, 1 m); its gains are per second and carry over).
# Constants of the code: K in 0.1:0.2:0.7 (k_s), kp = 0.5 (k_theta), DelT = 0.001 s for
# 100000 steps (100 s). The code updates the heading and moves along the old heading (plain
# Euler), never wraps e_theta = atan2(...) - theta, and zeroes the command only at d == 0.
name: listing/A.4
description: |
  Listing A.4 exactly: the cartesian law from (0, 0, 0) to (1 m, 1 m) for k_s in {0.1, 0.3,
  0.5, 0.7} with k_theta = 0.5, plain Euler steps of 1 ms for 100 s, the heading error left
  unwrapped and no singular radius (the code stops only at d = 0). Where the code differs from
  the text: the text says k_theta = 0.4 and writes the error wrapped (eq 4.22); the code uses
  0.5 and does not wrap, so at k_s = 0.5 and 0.7 its error leaves (-pi, pi] and the robot
  stalls on the line y = 1 m instead of converging (the angle wrap, not instability).
# The listing's code moves the robot at whatever speed its law asks for: the default robot
# stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this scenario asks for none.
robot: {max_wheel_speed: .inf}
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
controller:
  type: cartesian
  k_s: 0.1
  k_theta: 0.5
  singular_radius: 0.0
  wrap_heading_error: false
simulation: {dt: 0.001, duration: 100.0, integrator: euler, stop_at_goal: false}
sweep:
  controller.k_s: [0.1, 0.3, 0.5, 0.7]
