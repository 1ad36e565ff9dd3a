name: "a\0b"
controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}
simulation: {duration: 5}
