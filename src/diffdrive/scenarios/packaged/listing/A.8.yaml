# Listing A.8 (boundary following) as its code computes, in SI units (the listing works in
# cm). World: the four walls of the listing's four scans at 0.01 cm (x = 50, 30..70;
# y = 30, x 30..50; y = 70, x 30..50; x = 30, y 60..70). Constants of the code: K = 0.1 (k_s),
# kp = 7 (every heading gain), Ko = 0.5 (k_o), avoid below 4 cm, follow from 4 to 7 cm,
# dto = 200 cm, DelT = 0.1 s for 10000 steps (1000 s), heading first then position.
name: listing/A.8
description: |
  Listing A.8 exactly (Fig 5.9): from (0, 0, 0) to (1 m, 1 m) round the pocket of walls, with
  the listing's law (listing.boundary): avoid below 0.04 m, follow between 0.04 and 0.07 m
  with the side re-chosen every sample from the sign of the goal's bearing (towards the
  obstacle side of the tangent: into the pocket and out again), d_tau overwritten at every
  follow sample, the last command held when neither rule applies; unwrapped errors,
  semi-implicit steps of 0.1 s for 1000 s, the nearest point on the listing's 0.01 cm grid, a
  5 mm disc for the listing's point robot. Where the code differs from the text: the text
  (eq 5.11) picks the side once per boundary so as to go round, and leaves when the goal is
  nearer than on entering.
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
# The listing's code moves the robot at whatever speed its law asks for: the default robot
# stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this scenario asks for none.
robot: {radius: 0.005, max_wheel_speed: .inf}
controller: {type: listing.boundary}
obstacles:
  - {segment: [[0.5, 0.3], [0.5, 0.7]]}
  - {segment: [[0.3, 0.3], [0.5, 0.3]]}
  - {segment: [[0.3, 0.7], [0.5, 0.7]]}
  - {segment: [[0.3, 0.6], [0.3, 0.7]]}
sensors:
  - {type: nearest}
simulation:
  dt: 0.1
  duration: 1000.0
  integrator: semi_implicit
  stop_at_goal: false
  record_dt: 0.1
