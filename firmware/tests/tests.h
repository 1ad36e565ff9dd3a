/* Every host test case; test_main.c runs them in this order. */
#ifndef DDC_TESTS_H
#define DDC_TESTS_H

#define DDC_TEST_CASES(X)                                                                  \
    X(test_wrap_edges)                                                                     \
    X(test_wrap_vectors)                                                                   \
    X(test_sinc)                                                                           \
    X(test_odometry_straight_and_rotation)                                                 \
    X(test_odometry_quarter_circle)                                                        \
    X(test_odometry_vectors)                                                               \
    X(test_wheel_pi_velocity_form)                                                         \
    X(test_wheel_pi_antiwindup)                                                            \
    X(test_wheel_pi_unsigned)                                                              \
    X(test_wheel_ticks_per_sample)                                                         \
    X(test_limiter)                                                                        \
    X(test_limiter_unlimited)                                                              \
    X(test_cartesian_branches)                                                             \
    X(test_cartesian_vectors)                                                              \
    X(test_wheel_pi_vectors)                                                               \
    X(test_posture_vectors)                                                                \
    X(test_path_vectors)                                                                   \
    X(test_wheel_map_roundtrip)                                                            \
    X(test_drive_unsigned_clamps_reverse)                                                  \
    X(test_ir_flags)                                                                       \
    X(test_ir_vectors)                                                                     \
    X(test_reading_points)                                                                 \
    X(test_avoid_guard_and_limits)                                                         \
    X(test_avoid_hold_turn)                                                                \
    X(test_avoid_memory)                                                                   \
    X(test_avoid_point_guards)                                                             \
    X(test_switching_modes)                                                                \
    X(test_switching_too_close_and_none)                                                   \
    X(test_switching_held_turn)                                                            \
    X(test_switching_vectors)                                                              \
    X(test_boundary_follow_and_leave)                                                      \
    X(test_boundary_direction_fixed_and_bug2)                                              \
    X(test_boundary_held_turn)                                                             \
    X(test_boundary_vectors)                                                               \
    X(test_drive_zero_command_no_creep)                                                    \
    X(test_drive_turn_in_place_reverses)                                                   \
    X(test_drive_reachable)                                                                \
    X(test_ir_forward_reading)                                                             \
    X(test_arrival_latch_and_release)                                                      \
    X(test_arrival_final_turn)                                                             \
    X(test_arrival_gives_up_after_max_turns)                                                             \
    X(test_supervisor_signs_counts)                                                        \
    X(test_supervisor_no_stall_while_reversing)                                                        \
    X(test_supervisor_encoder_glitch)                                                      \
    X(test_supervisor_stall_stops_motors)                                                  \
    X(test_supervisor_range_faults)                                                        \
    X(test_supervisor_blocked)                                                             \
    X(test_link_store_blank_and_roundtrip)                                                 \
    X(test_link_store_corrupt_gives_defaults)                                              \
    X(test_link_commands)                                                                  \
    X(test_link_bad_input)                                                                 \
    X(test_link_params)                                                                    \
    X(test_link_telemetry_frames)

#define DDC_DECLARE_TEST(name) void name(void);
DDC_TEST_CASES(DDC_DECLARE_TEST)

#endif /* DDC_TESTS_H */
