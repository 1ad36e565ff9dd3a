name: thesis/fig4.20
description: |
  The cartesian hardware run (section 4.3.4, Fig 4.20) reproduced in simulation as the thesis
  robot would have run it: from (0, 0, 0) to (1 m, 1 m) with k_s = 0.4, k_theta = 0.5 (the
  gains the text gives; sketch A.1's heading PI uses 0.7), the firmware's 0.10 m/s speed cap
  and 0.04 m stop radius, a 100 ms control loop on odometry from 20-tick single-channel
  encoders, and the firmware wheel PI (Kp = 50, Ki = 5 on ticks per sample, unsigned PWM) on
  the dynamic motor model. The law is ours (v = k_s d cos(e_theta)); sketch A.1 drives at
  k_s d without the cosine. The run ends when the true position comes within 0.05 m of the
  goal: the firmware stops inside 0.04 m by its odometry, which is off by a centimetre or two
  by then.
robot:
  wheel_radius: 0.019
  wheel_separation: 0.099
  model: dynamic
  ticks_per_rev: 20
  encoder: single
  wheel_loop: {type: firmware_pi, kp: 50, ki: 5}
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
controller: {type: cartesian, k_s: 0.4, k_theta: 0.5, v_max: 0.10, stop_radius: 0.04}
simulation:
  dt: 0.001
  duration: 60.0
  integrator: euler
  control_period: 0.1
  feedback: odometry
  odometry: euler
  goal_tolerance: 0.05
  stop_at_goal: true
