name: thesis/fig4.16
description: |
  Cartesian stabilisation (section 4.3.3, Figs 4.16-4.19: the same runs drawn as the xy path,
  x(t), y(t) and theta(t)). From (0, 0, 0) to (1 m, 1 m) for k_s in {0.1, 0.3, 0.5, 0.7}, on
  the kinematic model with a 1 ms Euler step for 100 s, as listing A.4. The text says
  k_theta = 0.4; listing A.4 uses 0.5, which this scenario follows, so k_s = 0.5 sits on the
  boundary k_theta = k_s and k_s = 0.7 is outside the region k_theta > k_s > 0 (eq 4.33).
  Our law wraps the heading error to (-pi, pi]; the listing does not, and at k_s = 0.5 and 0.7
  its error leaves (-pi, pi] (near t = 12.1 s and 6.8 s) so that its robot stalls on the line
  y = 1 m: the angle wrap, not instability, is why the thesis's runs at those gains do not
  converge. listing/A.4 runs the listing's unwrapped law (these runs depart from it by up to
  1.0, 9.7 and 82 mm at k_s = 0.3, 0.5, 0.7).
# The thesis's kinematic model has no wheel-speed limit (its figures were computed so):
# the default robot stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this
# scenario asks for none, to keep the figure's numbers.
robot: {max_wheel_speed: .inf}
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
controller: {type: cartesian, k_s: 0.1, k_theta: 0.5}
simulation: {dt: 0.001, duration: 100.0, integrator: euler, stop_at_goal: false}
sweep:
  controller.k_s: [0.1, 0.3, 0.5, 0.7]
