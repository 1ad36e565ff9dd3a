# Listing A.7 (blending) as its code computes, in SI units (the listing works in cm).
# World: the wall x = 50 cm, 30 <= y <= 70 cm, scanned at 0.01 cm. Constants of the code:
# 0.1 on the goal distance (k_s), 0.1 /(cm s) on the squared obstacle distance (10 /(m s)),
# kp = 1 on both headings, beta = 0.2 /cm (gamma = 20 /m), speed capped at 20 cm/s,
# DelT = 0.1 s for 600 steps (60 s), heading first then position (semi_implicit).
name: listing/A.7
description: |
  Listing A.7 exactly (Fig 5.7): from (0, 0, 0) towards (1 m, 1 m) past the wall x = 0.5 m,
  0.3 <= y <= 0.7 m, with the listing's law (listing.blending): sigma = 1 - exp(-20 d_o),
  v = min(0.2, 0.1 sigma d - 10 (1 - sigma) d_o^2), omega = sigma e - (1 - sigma) e_o with
  unwrapped errors, semi-implicit steps of 0.1 s for 60 s, the nearest point on the listing's
  0.01 cm grid, a 5 mm disc for the listing's point robot. Where the code differs from the
  text: the text's gamma is 0.5 /cm (the code 0.2 /cm) and eq 5.9 takes the obstacle distance
  where the code squares it.
start: [0.0, 0.0, 0.0]
goal: [1.0, 1.0]
# The listing's code moves the robot at whatever speed its law asks for: the default robot
# stops at the motor's top speed (5.94 rad/s, 0.113 m/s), so this scenario asks for none.
robot: {radius: 0.005, max_wheel_speed: .inf}
controller: {type: listing.blending}
obstacles:
  - {segment: [[0.5, 0.3], [0.5, 0.7]]}
sensors:
  - {type: nearest}
simulation:
  dt: 0.1
  duration: 60.0
  integrator: semi_implicit
  stop_at_goal: false
  record_dt: 0.1
