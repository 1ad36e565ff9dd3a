controller: {type: cartesian, k_s: 1e30, k_theta: 0.5}
