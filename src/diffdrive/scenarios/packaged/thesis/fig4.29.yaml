name: thesis/fig4.29
description: |
  Path tracking (section 4.5.2, Fig 4.29): the 1 m x 1 m square as a sequence of cartesian
  goals, the next corner taken once the robot is within the 0.10 m look-ahead of the current
  one, k_s = 0.2, k_theta = 1 (the thesis gives no listing for this figure). The robot starts
  at the corner (0, 0) facing +x, goes round anticlockwise and ends on the start corner; the
  goal is that corner reached heading down (-pi/2, within 0.3 rad), which tells the end of
  the lap from the start.
# The thesis's kinematic model has no wheel-speed limit (its figures were computed so):
# the default robot stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this
# scenario asks for none, to keep the figure's numbers.
robot: {max_wheel_speed: .inf}
start: [0.0, 0.0, 0.0]
goal: [0.0, 0.0, -1.5707963267948966]
controller:
  type: path
  waypoints: [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
  lookahead: 0.10
  k_s: 0.2
  k_theta: 1.0
simulation:
  dt: 0.001
  duration: 120.0
  integrator: euler
  heading_tolerance: 0.3
