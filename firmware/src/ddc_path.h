/* Waypoint path tracking as a sequence of cartesian goals (thesis 4.5, Fig 4.29).
 *
 * The cartesian law drives to the current waypoint; once the robot is closer than
 * lookahead to it, the next one becomes the goal (waypoints are passed in order only). The
 * last waypoint is stabilised like a cartesian goal, with the law's stop radius.
 * This is diffdrive.controllers.path.path_command.
 */
#ifndef DDC_PATH_H
#define DDC_PATH_H

#include "ddc_cartesian.h"
#include "ddc_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    ddc_cartesian_config_t law;   /* gains and limits towards each waypoint */
    float lookahead;              /* [m], > law.stop_radius (thesis: 0.10) */
    const ddc_point_t *waypoints; /* the path [m], at least one point, caller-owned */
    uint8_t count;                /* number of waypoints, >= 1 */
} ddc_path_config_t;

typedef struct {
    uint8_t index; /* current waypoint */
} ddc_path_t;

void ddc_path_reset(ddc_path_t *state);

/* Command for pose; returns the index of the waypoint being driven to. */
uint8_t ddc_path_step(const ddc_path_config_t *config, ddc_path_t *state, const ddc_pose_t *pose,
                      ddc_twist_t *command);

#ifdef __cplusplus
}
#endif

#endif /* DDC_PATH_H */
