# Listing A.6 (switching control) as its code computes, in SI units (the listing works in cm).
# World: the wall x = 50 cm, 30 <= y <= 70 cm, scanned at 0.01 cm. Constants of the code:
# K = 0.1 (k_s), kp = 0.7 (every heading gain), Ko = 0.1 (k_o), avoid at d_o <= 10 cm, speed
# clamped to [0, 10 cm/s], DelT = 0.1 s for 40000 steps (4000 s), heading first then the
# position along the new heading (semi_implicit).
name: listing/A.6
description: |
  Listing A.6 exactly (Fig 5.4): from (0, 0, 0) to (1 m, 1 m) past the wall x = 0.5 m,
  0.3 <= y <= 0.7 m, with the listing's law (listing.switched): go to goal v = 0.1 d,
  omega = 0.7 e; avoid at or below 0.10 m with v = 0.1 d_o, omega = -0.7 (bearing of the
  obstacle - theta); unwrapped errors; speed in [0, 0.1 m/s]; semi-implicit steps of 0.1 s
  for 4000 s; the nearest point on the listing's 0.01 cm grid. The robot is a point in the
  listing (here a 5 mm disc). Where the code differs from the text: the text switches back
  at a second threshold (hysteresis); the code's second test is always true, so it switches
  at 0.10 m both ways (6 switches on this run), and it neither wraps the errors nor projects
  the speed on the heading.
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
# The listing's code moves the robot at whatever speed its law asks for: the default robot
# stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this scenario asks for none.
robot: {radius: 0.005, max_wheel_speed: .inf}
controller: {type: listing.switched}
obstacles:
  - {segment: [[0.5, 0.3], [0.5, 0.7]]}
sensors:
  - {type: nearest}
simulation:
  dt: 0.1
  duration: 4000.0
  integrator: semi_implicit
  stop_at_goal: false
  record_dt: 0.1
