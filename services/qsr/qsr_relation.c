/* The paper's eight directional relations and their strength (Eq. 1). */
#include "qsr.h"

#include <math.h>

static const char *const relation_names[CDSR_QSR_NRELATIONS] = {
    "xZeroYPlus", "xPlusYPlus", "xPlusYZero", "xPlusYMinus",
    "xZeroYMinus", "xMinusYMinus", "xMinusYZero", "xMinusYPlus",
};

const char *cdsr_qsr_relation_name(int r)
{
    return r >= 0 && r < CDSR_QSR_NRELATIONS ? relation_names[r] : NULL;
}

void cdsr_qsr_strengths(cdsr_vec2_t offset, double d_max, double s[CDSR_QSR_NRELATIONS])
{
    for (int r = 0; r < CDSR_QSR_NRELATIONS; r++)
        s[r] = 0.0;
    if (!(d_max > 0.0))
        return;
    double d = hypot(offset.x, offset.y);
    if (d == 0.0 || d >= d_max)
        return;
    double near = 1.0 - d / d_max;
    double phi = atan2(offset.y, offset.x) * (180.0 / M_PI);
    for (int r = 0; r < CDSR_QSR_NRELATIONS; r++) {
        /* Relation r's canonical vector points at 90 - 45 r degrees. */
        double canonical = 90.0 - 45.0 * r;
        if (canonical <= -180.0)
            canonical += 360.0;
        /* Both in [-180, 180], so the difference is within one turn. */
        double theta = fabs(phi - canonical);
        if (theta > 180.0)
            theta = 360.0 - theta;
        if (theta <= 90.0)
            s[r] = (1.0 - theta / 90.0) * near;
    }
}

double cdsr_qsr_strength(int r, cdsr_vec2_t offset, double d_max)
{
    if (r < 0 || r >= CDSR_QSR_NRELATIONS)
        return 0.0;
    double s[CDSR_QSR_NRELATIONS];
    cdsr_qsr_strengths(offset, d_max, s);
    return s[r];
}
