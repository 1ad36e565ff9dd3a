name: team/corridor
description: |
  Ten robots cross a corridor 1.2 m wide and 4.4 m long, five each way in five lanes, with reciprocal
  avoidance (ORCA) and a ring of eight ultrasonic sensors each (which see the walls and the
  other robots). Kinematic model, 10 ms steps, 50 ms control sample; contacts stop both
  robots.
simulation:
  dt: 0.01
  control_period: 0.05
  duration: 90.0
  goal_tolerance: 0.05
  on_collision: stop
bounds: [-2.2, -0.6, 2.2, 0.6]
controller: {type: orca, d: 0.03, u_max: 0.1, k_goal: 0.5, tau: 3.0, margin: 0.005, stop_radius: 0.01}
sensors:
  - {type: ring, count: 8, sensor: {type: ultrasonic, max_range: 1.0}}
robots:
  - {name: east0, start: [-1.90, -0.40, 0.0], goal: [1.90, -0.40]}
  - {name: east1, start: [-1.90, -0.20, 0.0], goal: [1.90, -0.20]}
  - {name: east2, start: [-1.90, 0.00, 0.0], goal: [1.90, 0.00]}
  - {name: east3, start: [-1.90, 0.20, 0.0], goal: [1.90, 0.20]}
  - {name: east4, start: [-1.90, 0.40, 0.0], goal: [1.90, 0.40]}
  - {name: west0, start: [1.90, -0.40, 3.1416], goal: [-1.90, -0.40]}
  - {name: west1, start: [1.90, -0.20, 3.1416], goal: [-1.90, -0.20]}
  - {name: west2, start: [1.90, 0.00, 3.1416], goal: [-1.90, 0.00]}
  - {name: west3, start: [1.90, 0.20, 3.1416], goal: [-1.90, 0.20]}
  - {name: west4, start: [1.90, 0.40, 3.1416], goal: [-1.90, 0.40]}
