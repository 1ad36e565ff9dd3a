name: thesis/fig4.24
description: |
  Posture stabilisation by a running reference (section 4.4.3, Figs 4.24-4.27: the same runs
  drawn as the xy path, x(t), y(t) and theta(t)). From (0, 0, 0) to (1 m, 1 m, pi/2) for
  k_s in {0.1, 0.3, 0.5, 0.7} with k_theta = 0.4, on the kinematic model with a 1 ms Euler
  step for 100 s, as listing A.5 (text and listing agree on k_theta = 0.4 here). The
  listing's law never switches to driving backwards, so allow_reverse is off. k_s = 0.5 and
  0.7 are outside the region k_theta > k_s > 0 (eq 4.53). Our law wraps the heading error to
  (-pi, pi]; the listing does not.
# The thesis's kinematic model has no wheel-speed limit (its figures were computed so):
# the default robot stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this
# scenario asks for none, to keep the figure's numbers.
robot: {max_wheel_speed: .inf}
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0, 1.5707963267948966]
controller: {type: posture, k_s: 0.1, k_theta: 0.4, allow_reverse: false}
simulation:
  dt: 0.001
  duration: 100.0
  integrator: euler
  stop_at_goal: false
  heading_tolerance: 0.035
sweep:
  controller.k_s: [0.1, 0.3, 0.5, 0.7]
