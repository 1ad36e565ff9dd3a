# The kidnapped robot (diffdrive.estimation): the filter is sure of the wrong place.
name: estimation/kidnapped-robot
description: |
  A kidnapped robot: it starts at (0.3, 0.3) facing +x, but its particle filter is sure
  (2 cm, 0.02 rad) that it stands at (1.5, 1.2) facing -x, as if it had been carried there
  unnoticed. Four range-only beacons; the filter's injected random particles (augmented
  Monte Carlo localisation) find the robot within a second or so, and the robot, driving on
  the estimate, then goes round its loop.
# Chapter 6's runs use the kinematic model without a wheel-speed limit (the default robot
# stops at the motor's top speed, 5.94 rad/s): this scenario asks for none, to keep them.
robot: {wheel_radius: 0.019, wheel_separation: 0.099, model: kinematic, ticks_per_rev: 20, max_wheel_speed: .inf}
start: [0.3, 0.3, 0.0]
goal: [0.3, 0.3]
controller:
  type: pure_pursuit
  lookahead: 0.12
  speed: 0.1
  waypoints: [[1.5, 0.3], [1.5, 1.2], [0.3, 1.2], [0.3, 0.3],
              [1.5, 0.3], [1.5, 1.2], [0.3, 1.2], [0.3, 0.3]]
simulation:
  dt: 0.001
  duration: 90.0
  control_period: 0.05
  feedback: estimate
  stop_at_goal: false
  seed: 0
  faults: {slip: 0.05}
beacons: [[0.0, 0.0], [1.8, 0.0], [1.8, 1.5], [0.0, 1.5]]
beacon_sensor: {kind: range, range_std: 0.03, dropout: 0.2}
estimator:
  type: particle
  particles: 1000
  slip: 0.05
  initial_pose: [1.5, 1.2, 3.14159]
  initial_std: [0.02, 0.02, 0.02]
