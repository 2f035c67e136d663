/* Shared between the files of cdsr_slam; not part of its interface. */
#ifndef CDSR_SLAM_INTERNAL_H
#define CDSR_SLAM_INTERNAL_H

#include "slam.h"

/* 0 when the scan is within bounds and its numbers are usable, else -1
 * with a message. */
int cdsr_slam_scan_check(const cdsr_slam_scan_t *scan, char *err, size_t errlen);

#endif
