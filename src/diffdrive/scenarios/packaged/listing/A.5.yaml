# Listing A.5 (posture stabilisation by a running reference) as its code computes, in SI
# units (the listing works in cm: the goal (100, 100, pi/2) is (1 m, 1 m, pi/2)).
# Constants of the code: K in 0.1:0.2:0.7 (k_s), kp = 0.4 (k_theta), DelT = 0.001 s for
# 100000 steps (100 s). Plain Euler along the old heading; at d == 0 the code turns onto the
# goal heading in place, which the posture law's singular branch does at singular_radius 0.
name: listing/A.5
description: |
  Listing A.5 exactly: the running-reference posture law from (0, 0, 0) to (1 m, 1 m, pi/2)
  for k_s in {0.1, 0.3, 0.5, 0.7} with k_theta = 0.4, plain Euler steps of 1 ms for 100 s,
  forwards only and no singular radius (the code switches to its final turn only at d = 0).
  The code takes the pointing angle of the running reference with atan2 (so in (-pi, pi]) and
  subtracts the heading without wrapping; on these runs the difference never leaves
  (-pi, pi], so the wrapped law computes the same path (the test checks it within 5 mm).
  Where the code differs from the text: the posture sketch writes cos where sin is meant in
  y_t; the code uses sin.
# The listing's code moves the robot at whatever speed its law asks for: the default robot
# stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this scenario asks for none.
robot: {max_wheel_speed: .inf}
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0, 1.5707963267948966]
controller:
  type: posture
  k_s: 0.1
  k_theta: 0.4
  allow_reverse: false
  singular_radius: 0.0
simulation: {dt: 0.001, duration: 100.0, integrator: euler, stop_at_goal: false}
sweep:
  controller.k_s: [0.1, 0.3, 0.5, 0.7]
