# Range-only localisation on three beacons with a particle filter (diffdrive.estimation).
name: estimation/range-only-pf
description: |
  Range-only beacons (ultrasonic or radio, as Chapter 6 suggests): three beacons, 3 cm range
  noise, a fifth of the readings lost. Pure pursuit three times round a 1.2 m by 0.9 m loop,
  driving on a particle filter (500 particles) over the wheel ticks; the wheels slip 5 % on
  average, so odometry alone drifts by decimetres.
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
              [1.5, 0.3], [1.5, 1.2], [0.3, 1.2], [0.3, 0.3],
              [1.5, 0.3], [1.5, 1.2], [0.3, 1.2], [0.3, 0.3]]
simulation:
  dt: 0.001
  duration: 130.0
  control_period: 0.05
  feedback: estimate
  stop_at_goal: false
  seed: 0
  faults: {slip: 0.05}
beacons: [[0.0, 0.0], [1.8, 0.0], [0.9, 1.5]]
beacon_sensor: {kind: range, range_std: 0.03, dropout: 0.2}
estimator: {type: particle, particles: 500, slip: 0.05}
