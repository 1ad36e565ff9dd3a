name: thesis/fig4.28
description: |
  The posture hardware run (section 4.4.4, Fig 4.28) reproduced in simulation as the thesis
  robot would have run it: from (0, 0, 0) to (1 m, 1 m) with final heading 0 (the text and
  sketch A.2 both use 0 here, unlike the simulations' pi/2). Gains of sketch A.2: k_s = 0.4 and
  a heading gain of 1 (the text says k_theta = 0.5). Firmware limits: 0.10 m/s speed cap,
  0.04 m stop radius, wheels that cannot reverse; a 100 ms control loop on odometry from
  20-tick single-channel encoders; the firmware wheel PI (Kp = 50, Ki = 5) on the dynamic
  motor model. The law is ours with those gains; sketch A.2 computes its speed from a running
  reference with cos where sin is meant, and uses R = 2 cm, L = 10 cm for odometry where the
  robot has 1.9 cm and 9.9 cm (we use the robot's values throughout). The run ends when the
  true position comes within 0.05 m of the goal: the firmware stops inside 0.04 m by its
  odometry, which is off by a centimetre or two by then.
robot:
  wheel_radius: 0.019
  wheel_separation: 0.099
  model: dynamic
  ticks_per_rev: 20
  encoder: single
  wheel_loop: {type: firmware_pi, kp: 50, ki: 5}
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0, 0.0]
controller:
  type: posture
  k_s: 0.4
  k_theta: 1.0
  allow_reverse: false
  v_max: 0.10
  stop_radius: 0.04
simulation:
  dt: 0.001
  duration: 60.0
  integrator: euler
  control_period: 0.1
  feedback: odometry
  odometry: euler
  goal_tolerance: 0.05
  stop_at_goal: true
