# Built from thesis section 5.3.2 and listing A.8, in SI units (the thesis works in cm).
# The world is reconstructed from listing A.8's four nearest-point search loops, each of
# which scans one wall point by point (in cm):
#   1. xo = 50,  yo from 30 to 70  -> the wall x = 0.5 m, 0.3 <= y <= 0.7 m (Fig 5.4's wall)
#   2. yo = 30,  xo from 30 to 50  -> the wall y = 0.3 m, 0.3 <= x <= 0.5 m
#   3. yo = 70,  xo from 30 to 50  -> the wall y = 0.7 m, 0.3 <= x <= 0.5 m
#   4. xo = 30,  yo from 60 to 70  -> the wall x = 0.3 m, 0.6 <= y <= 0.7 m
# The listing then keeps the nearest of the four points. Together they make a box open on
# its left below y = 0.6 m: a concave pocket opening towards -x, whose lower wall the line
# from the start to the goal meets at its left corner (0.3 m, 0.3 m).
# Constants from the listing: K = 0.1 (k_s), kp = 7 (every heading gain), Ko = 0.5 (k_o),
# guard distances 4 and 7 cm, time step 0.1 s for 10000 steps.
name: thesis/fig5.9-ccw
description: |
  Fig 5.9's world with eq 5.11's choice of side (direction: auto), which goes round the
  pocket counter-clockwise, under it; thesis/fig5.9 takes the thesis's route into the pocket.
  Boundary following (section 5.3, Fig 5.9): from (0, 0, 0) to (1 m, 1 m) round the four walls
  of listing A.8 (x = 0.5 m for 0.3 <= y <= 0.7 m; y = 0.3 m and y = 0.7 m for
  0.3 <= x <= 0.5 m; x = 0.3 m for 0.6 <= y <= 0.7 m), a pocket open towards -x.
  Listing A.8's constants: k_s = 0.1, k_theta = k_theta_o = 7, k_o = 0.5, avoid below 0.04 m,
  follow between 0.04 and 0.07 m. A 2 cm disc robot (the listing's is a point) with the ideal
  nearest-point sensor, no approach guard; kinematic model, Euler steps of 10 ms. Beyond the
  listing: the direction is chosen once per boundary (the text's rule; the listing re-decides
  every step), d_tau is the goal distance on entering (the listing overwrites it at every
  follow step), leaving also needs the way to the goal clear, and a distance-keeping term
  (k_d) holds the robot in the middle of the band.
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
# The thesis's kinematic model has no wheel-speed limit (its figures were computed so):
# the default robot stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this
# scenario asks for none, as thesis/fig5.9 does.
robot: {radius: 0.02, max_wheel_speed: .inf}
controller:
  type: boundary_following
  k_s: 0.1
  k_theta: 7.0
  k_o: 0.5
  k_theta_o: 7.0
  d_avoid: 0.04
  d_follow: 0.07
  k_d: 10.0
  guard_distance: 0.0
  v_max: 0.1
obstacles:
  - {segment: [[0.5, 0.3], [0.5, 0.7]]}
  - {segment: [[0.3, 0.3], [0.5, 0.3]]}
  - {segment: [[0.3, 0.7], [0.5, 0.7]]}
  - {segment: [[0.3, 0.6], [0.3, 0.7]]}
sensors:
  - {type: nearest}
simulation: {dt: 0.01, duration: 200.0, integrator: euler, goal_tolerance: 0.01}
