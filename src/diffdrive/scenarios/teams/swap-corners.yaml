name: team/swap-corners
description: |
  Four robots swap corners through the middle of a 2.4 m square room, each with reciprocal
  avoidance (ORCA on the point 3 cm ahead of its axle, 10 cm/s, horizon 3 s). Kinematic
  model, 10 ms steps, 50 ms control sample; a contact between robots stops both.
simulation:
  dt: 0.01
  control_period: 0.05
  duration: 60.0
  goal_tolerance: 0.05
  on_collision: stop
bounds: [-1.2, -1.2, 1.2, 1.2]
controller: {type: orca, d: 0.03, u_max: 0.1, k_goal: 0.5, tau: 3.0, margin: 0.005, stop_radius: 0.01}
robots:
  - {name: south-west, start: [-0.8, -0.8, 0.7854], goal: [0.8, 0.8]}
  - {name: south-east, start: [0.8, -0.8, 2.3562], goal: [-0.8, 0.8]}
  - {name: north-east, start: [0.8, 0.8, -2.3562], goal: [-0.8, -0.8]}
  - {name: north-west, start: [-0.8, 0.8, -0.7854], goal: [0.8, -0.8]}
