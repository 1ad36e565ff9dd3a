/** @file
 *  @brief MAVLink comm protocol generated from diffdrive.xml
 *  @see http://mavlink.org
 */
#pragma once
#ifndef MAVLINK_DIFFDRIVE_H
#define MAVLINK_DIFFDRIVE_H

#ifndef MAVLINK_H
    #error Wrong include order: MAVLINK_DIFFDRIVE.H MUST NOT BE DIRECTLY USED. Include mavlink.h from the same directory instead or set ALL AND EVERY defines from MAVLINK.H manually accordingly, including the #define MAVLINK_H call.
#endif

#define MAVLINK_DIFFDRIVE_XML_HASH 2301779644842404340

#ifdef __cplusplus
extern "C" {
#endif

// MESSAGE LENGTHS AND CRCS

#ifndef MAVLINK_MESSAGE_LENGTHS
#define MAVLINK_MESSAGE_LENGTHS {}
#endif

#ifndef MAVLINK_MESSAGE_CRCS
#define MAVLINK_MESSAGE_CRCS {{0, 50, 9, 9, 0, 0, 0}, {20, 214, 20, 20, 3, 2, 3}, {21, 159, 2, 2, 3, 0, 1}, {22, 220, 25, 25, 0, 0, 0}, {23, 168, 23, 23, 3, 4, 5}, {30, 39, 28, 28, 0, 0, 0}, {32, 185, 28, 28, 0, 0, 0}, {76, 152, 33, 33, 3, 30, 31}, {77, 143, 3, 10, 3, 8, 9}, {250, 49, 30, 30, 0, 0, 0}, {252, 44, 18, 18, 0, 0, 0}}
#endif

#include "../protocol.h"

#define MAVLINK_ENABLED_DIFFDRIVE

// ENUM DEFINITIONS


/** @brief The commands the firmware accepts in COMMAND_LONG (values as in common.xml). */
#ifndef HAVE_ENUM_MAV_CMD
#define HAVE_ENUM_MAV_CMD
typedef enum MAV_CMD
{
   MAV_CMD_NAV_WAYPOINT=16, /* Drive to a point: the goal, in the local frame (x north, y east of the start pose). |Hold time.| Acceptance radius.| Pass radius.| Heading at the goal (NaN: none).| Goal x (local north) [m].| Goal y (local east) [m].| Altitude.|  */
   MAV_CMD_COMPONENT_ARM_DISARM=400, /* Start (arm) or stop (disarm) driving. |0: stop, 1: start.| 0: as safety allows.| Reserved (default:0)| Reserved (default:0)| Reserved (default:0)| Reserved (default:0)| Reserved (default:0)|  */
   MAV_CMD_ENUM_END=401, /*  | */
} MAV_CMD;
#endif

/** @brief The outcome of a command (values as in common.xml). */
#ifndef HAVE_ENUM_MAV_RESULT
#define HAVE_ENUM_MAV_RESULT
typedef enum MAV_RESULT
{
   MAV_RESULT_ACCEPTED=0, /* Accepted and executed. | */
   MAV_RESULT_TEMPORARILY_REJECTED=1, /* Valid, but not now. | */
   MAV_RESULT_DENIED=2, /* Invalid parameters. | */
   MAV_RESULT_UNSUPPORTED=3, /* Unknown command. | */
   MAV_RESULT_FAILED=4, /* Executed, but failed. | */
   MAV_RESULT_ENUM_END=5, /*  | */
} MAV_RESULT;
#endif

/** @brief Parameter types (values as in common.xml); the firmware's are all REAL32. */
#ifndef HAVE_ENUM_MAV_PARAM_TYPE
#define HAVE_ENUM_MAV_PARAM_TYPE
typedef enum MAV_PARAM_TYPE
{
   MAV_PARAM_TYPE_REAL32=9, /* 32-bit floating-point. | */
   MAV_PARAM_TYPE_ENUM_END=10, /*  | */
} MAV_PARAM_TYPE;
#endif

// MAVLINK VERSION

#ifndef MAVLINK_VERSION
#define MAVLINK_VERSION 3
#endif

#if (MAVLINK_VERSION == 0)
#undef MAVLINK_VERSION
#define MAVLINK_VERSION 3
#endif

// MESSAGE DEFINITIONS
#include "./mavlink_msg_param_request_read.h"
#include "./mavlink_msg_param_request_list.h"
#include "./mavlink_msg_param_value.h"
#include "./mavlink_msg_param_set.h"
#include "./mavlink_msg_attitude.h"
#include "./mavlink_msg_local_position_ned.h"
#include "./mavlink_msg_command_long.h"
#include "./mavlink_msg_command_ack.h"
#include "./mavlink_msg_debug_vect.h"
#include "./mavlink_msg_named_value_int.h"

// base include
#include "../minimal/minimal.h"


#if MAVLINK_DIFFDRIVE_XML_HASH == MAVLINK_PRIMARY_XML_HASH
# define MAVLINK_MESSAGE_INFO {MAVLINK_MESSAGE_INFO_HEARTBEAT, MAVLINK_MESSAGE_INFO_PARAM_REQUEST_READ, MAVLINK_MESSAGE_INFO_PARAM_REQUEST_LIST, MAVLINK_MESSAGE_INFO_PARAM_VALUE, MAVLINK_MESSAGE_INFO_PARAM_SET, MAVLINK_MESSAGE_INFO_ATTITUDE, MAVLINK_MESSAGE_INFO_LOCAL_POSITION_NED, MAVLINK_MESSAGE_INFO_COMMAND_LONG, MAVLINK_MESSAGE_INFO_COMMAND_ACK, MAVLINK_MESSAGE_INFO_DEBUG_VECT, MAVLINK_MESSAGE_INFO_NAMED_VALUE_INT}
# define MAVLINK_MESSAGE_NAMES {{ "ATTITUDE", 30 }, { "COMMAND_ACK", 77 }, { "COMMAND_LONG", 76 }, { "DEBUG_VECT", 250 }, { "HEARTBEAT", 0 }, { "LOCAL_POSITION_NED", 32 }, { "NAMED_VALUE_INT", 252 }, { "PARAM_REQUEST_LIST", 21 }, { "PARAM_REQUEST_READ", 20 }, { "PARAM_SET", 23 }, { "PARAM_VALUE", 22 }}
# if MAVLINK_COMMAND_24BIT
#  include "../mavlink_get_info.h"
# endif
#endif

#ifdef __cplusplus
}
#endif // __cplusplus
#endif // MAVLINK_DIFFDRIVE_H
