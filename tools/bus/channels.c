#include "channels.h"

#include <string.h>

#include "cdsr_detections_t.h"
#include "cdsr_laser_t.h"
#include "cdsr_map_msg_t.h"
#include "cdsr_ping_t.h"
#include "cdsr_pose_t.h"
#include "cdsr_qsr_case_t.h"
#include "cdsr_region_query_t.h"
#include "cdsr_region_result_t.h"
#include "cdsr_region_teach_t.h"
#include "cdsr_sim_cmd_t.h"
#include "cdsr_sim_status_t.h"
#include "cdsr_sim_truth_t.h"
#include "cdsr_status_t.h"
#include "cdsr_wire_schema.h"

/* One check and one utime function for each type, by the same recipe; a
 * message is decoded only after lib/wire.h's check passed. */
#define TYPE_FUNCTIONS(T)                                                          \
    static int decode_##T(const void *data, int size)                              \
    {                                                                              \
        char why[CDSR_WIRE_WHY_MAX];                                               \
        return size < 0 ? -1 : cdsr_wire_check(&cdsr_wire_cdsr_##T, data, (size_t)size, why, sizeof why); \
    }                                                                              \
    static int64_t utime_##T(const void *data, int size)                           \
    {                                                                              \
        cdsr_##T m;                                                                \
        char why[CDSR_WIRE_WHY_MAX];                                               \
        if (size < 0 || cdsr_wire_decode(&cdsr_wire_cdsr_##T, data, (size_t)size, &m, why, sizeof why) != 0) \
            return -1;                                                             \
        int64_t t = m.utime;                                                       \
        cdsr_wire_cleanup(&cdsr_wire_cdsr_##T, &m);                                \
        return t;                                                                  \
    }

TYPE_FUNCTIONS(detections_t)
TYPE_FUNCTIONS(laser_t)
TYPE_FUNCTIONS(map_msg_t)
TYPE_FUNCTIONS(ping_t)
TYPE_FUNCTIONS(pose_t)
TYPE_FUNCTIONS(qsr_case_t)
TYPE_FUNCTIONS(region_query_t)
TYPE_FUNCTIONS(region_result_t)
TYPE_FUNCTIONS(region_teach_t)
TYPE_FUNCTIONS(sim_cmd_t)
TYPE_FUNCTIONS(sim_status_t)
TYPE_FUNCTIONS(sim_truth_t)
TYPE_FUNCTIONS(status_t)

const cdsr_channel_t cdsr_channels[] = {
    {"LASER", "cdsr.laser_t", decode_laser_t, utime_laser_t},
    {"ODOMETRY", "cdsr.pose_t", decode_pose_t, utime_pose_t},
    {"DETECTIONS", "cdsr.detections_t", decode_detections_t, utime_detections_t},
    {"SIM_TRUTH", "cdsr.sim_truth_t", decode_sim_truth_t, utime_sim_truth_t},
    {"SIM_STATUS", "cdsr.sim_status_t", decode_sim_status_t, utime_sim_status_t},
    {"SIM_CMD", "cdsr.sim_cmd_t", decode_sim_cmd_t, utime_sim_cmd_t},
    {"MAP", "cdsr.map_msg_t", decode_map_msg_t, utime_map_msg_t},
    {"POSE", "cdsr.pose_t", decode_pose_t, utime_pose_t},
    {"QSR_CASE", "cdsr.qsr_case_t", decode_qsr_case_t, utime_qsr_case_t},
    {"REGION_QUERY", "cdsr.region_query_t", decode_region_query_t, utime_region_query_t},
    {"REGION_TEACH", "cdsr.region_teach_t", decode_region_teach_t, utime_region_teach_t},
    {"REGION_RESULT", "cdsr.region_result_t", decode_region_result_t, utime_region_result_t},
    {"CDSR_STATUS", "cdsr.status_t", decode_status_t, utime_status_t},
    {"PING", "cdsr.ping_t", decode_ping_t, utime_ping_t},
    {"PONG", "cdsr.ping_t", decode_ping_t, utime_ping_t},
};
const size_t cdsr_nchannels = sizeof cdsr_channels / sizeof cdsr_channels[0];

const cdsr_channel_t *cdsr_channel_find(const char *channel)
{
    for (size_t i = 0; i < cdsr_nchannels; i++)
        if (strcmp(cdsr_channels[i].channel, channel) == 0)
            return &cdsr_channels[i];
    return NULL;
}
