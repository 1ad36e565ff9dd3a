name: thesis/fig4.16
description: |
  Cartesian stabilisation (section 4.3.3, Figs 4.16-4.19): from (0, 0, 0) to (1 m, 1 m) for
  k_s in {0.1, 0.3, 0.5, 0.7}. The text says k_theta = 0.4; listing A.4 uses 0.5, which this
  scenario follows. The thesis claims convergence only where k_theta > k_s > 0.
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
controller: {type: cartesian, k_s: 0.1, k_theta: 0.5}
simulation: {dt: 0.001, duration: 100.0, integrator: euler, stop_at_goal: false}
sweep:
  controller.k_s: [0.1, 0.3, 0.5, 0.7]
