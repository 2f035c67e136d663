/* The doubled-wall check of walls.h. */
#include "walls.h"

#include <math.h>

int cdsr_slam_wall_doubled(const cdsr_slam_segment_t *a, const cdsr_slam_segment_t *b, double max_dist,
                           double max_angle, double min_overlap)
{
    if (a->rho == b->rho && a->alpha == b->alpha)
        return 0; /* pieces of one landmark: one wall with a gap, not two */
    double da = fabs(cdsr_angle_wrap(a->alpha - b->alpha));
    if (da > M_PI / 2)
        da = M_PI - da;
    if (da > max_angle)
        return 0;
    double c = cos(a->alpha), s = sin(a->alpha);
    if (fabs(b->seg.a.x * c + b->seg.a.y * s - a->rho) > max_dist ||
        fabs(b->seg.b.x * c + b->seg.b.y * s - a->rho) > max_dist)
        return 0;
    double u0 = -a->seg.a.x * s + a->seg.a.y * c, u1 = -a->seg.b.x * s + a->seg.b.y * c;
    double v0 = -b->seg.a.x * s + b->seg.a.y * c, v1 = -b->seg.b.x * s + b->seg.b.y * c;
    double overlap = fmin(fmax(u0, u1), fmax(v0, v1)) - fmax(fmin(u0, u1), fmin(v0, v1));
    return overlap > min_overlap;
}

int cdsr_slam_walls_doubled(const cdsr_slam_segment_t *segs, int n, double max_dist, double max_angle,
                            double min_overlap, int *pairs, int max_out)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            /* Either may be the reference line: the test is not symmetric
             * in the distances of the ends. */
            if (!cdsr_slam_wall_doubled(&segs[i], &segs[j], max_dist, max_angle, min_overlap) &&
                !cdsr_slam_wall_doubled(&segs[j], &segs[i], max_dist, max_angle, min_overlap))
                continue;
            if (pairs && k < max_out) {
                pairs[2 * k] = i;
                pairs[2 * k + 1] = j;
            }
            k++;
        }
    return k;
}
