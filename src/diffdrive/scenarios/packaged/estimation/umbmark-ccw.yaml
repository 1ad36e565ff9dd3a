# One UMBmark run (ccw) for 'diffdrive calibrate' (diffdrive.estimation.umbmark).
name: estimation/umbmark-ccw
description: |
  UMBmark (ccw): a 1 m square driven on odometry with the path controller, on a robot whose
  right wheel is 3 % larger than its left (diameter ratio 1.0305, mean unchanged) and whose
  effective wheel separation is 2 % wider than the odometry's. Run it and its mirror
  (umbmark-cw, umbmark-ccw), then 'diffdrive calibrate' the two trajectory.csv files to
  recover both errors (--side 1). Fine quadrature encoders (2000 ticks per revolution).
# Chapter 6's runs use the kinematic model without a wheel-speed limit (the default robot
# stops at the motor's top speed, 5.94 rad/s): this scenario asks for none, to keep them.
robot: {wheel_radius: 0.019, wheel_separation: 0.099, model: kinematic, ticks_per_rev: 2000, encoder: quadrature, max_wheel_speed: .inf}
start: [0.0, 0.0, 0.0]
goal: [0.0, 0.0]
controller:
  type: path
  waypoints: [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
  lookahead: 0.1
  k_s: 0.2
  k_theta: 1.0
simulation:
  dt: 0.001
  duration: 60.0
  control_period: 0.01
  feedback: odometry
  stop_at_goal: false
  faults: {wheel_radius_error: [-0.015, 0.015], wheel_separation_error: 0.02}
