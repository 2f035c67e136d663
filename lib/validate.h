/* Validation of every message type a process receives, before it is used:
 * counts within their documented maxima and consistent, numbers finite and
 * in range, strings bounded. Each returns 0 when the message is usable, or
 * -1 with `why` naming the first bad field. */
#ifndef CDSR_VALIDATE_H
#define CDSR_VALIDATE_H

#include <stddef.h>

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

/* Longest string field accepted (names, types, fact arguments, messages). */
#define CDSR_VALIDATE_STRING_MAX 4096
/* Largest |coordinate| accepted, metres: far beyond any room. */
#define CDSR_VALIDATE_COORD_MAX 1.0e5

int cdsr_validate_laser(const cdsr_laser_t *m, char *why, size_t n);
int cdsr_validate_pose(const cdsr_pose_t *m, char *why, size_t n);
int cdsr_validate_detections(const cdsr_detections_t *m, char *why, size_t n);
int cdsr_validate_map(const cdsr_map_msg_t *m, char *why, size_t n);
/* A case's room outline, when it has one, is also simple (no two edges
 * touch or cross) and at most CDSR_POLYGON_MAX points (what a case holds);
 * so is a query's target case's. */
int cdsr_validate_qsr_case(const cdsr_qsr_case_t *m, char *why, size_t n);
int cdsr_validate_region_query(const cdsr_region_query_t *m, char *why, size_t n);
int cdsr_validate_region_teach(const cdsr_region_teach_t *m, char *why, size_t n);
int cdsr_validate_region_result(const cdsr_region_result_t *m, char *why, size_t n);
int cdsr_validate_sim_cmd(const cdsr_sim_cmd_t *m, char *why, size_t n);
int cdsr_validate_sim_status(const cdsr_sim_status_t *m, char *why, size_t n);
int cdsr_validate_sim_truth(const cdsr_sim_truth_t *m, char *why, size_t n);
int cdsr_validate_status(const cdsr_status_t *m, char *why, size_t n);
int cdsr_validate_ping(const cdsr_ping_t *m, char *why, size_t n);

#endif
