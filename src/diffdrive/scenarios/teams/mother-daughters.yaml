name: team/mother-daughters
description: |
  Mother and daughters: the mother drives to (2 m, 0) with the cartesian law (capped at
  6 cm/s); two daughters hold a wedge behind her with the l-psi formation law (distance
  0.35 m, bearings +-2.5 rad in her frame), starting out of place. Their goals are their
  slots when she arrives heading 0: (2 - 0.35 cos 0.64 - 0.05, +-0.35 sin 0.64). Kinematic
  model, 10 ms steps, 50 ms control sample.
simulation:
  dt: 0.01
  control_period: 0.05
  duration: 50.0
  goal_tolerance: 0.03
  stop_at_goal: false
  on_collision: stop
robots:
  - name: mother
    start: [0.0, 0.0, 0.0]
    goal: [2.0, 0.0]
    controller: {type: cartesian, k_s: 0.4, k_theta: 0.5, v_max: 0.06}
  - name: port
    start: [-0.5, 0.45, 0.0]
    goal: [1.6696, 0.2095]
    leader: mother
    controller: {type: formation, l_d: 0.35, psi_d: 2.5, d: 0.05, k_l: 0.5, k_psi: 0.5}
  - name: starboard
    start: [-0.4, -0.1, 0.3]
    goal: [1.6696, -0.2095]
    leader: mother
    controller: {type: formation, l_d: 0.35, psi_d: -2.5, d: 0.05, k_l: 0.5, k_psi: 0.5}
