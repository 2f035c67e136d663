#include "geom.h"

#include <math.h>

cdsr_vec2_t cdsr_vec2_sub(cdsr_vec2_t a, cdsr_vec2_t b) { return (cdsr_vec2_t){a.x - b.x, a.y - b.y}; }
double cdsr_vec2_dot(cdsr_vec2_t a, cdsr_vec2_t b) { return a.x * b.x + a.y * b.y; }
double cdsr_vec2_cross(cdsr_vec2_t a, cdsr_vec2_t b) { return a.x * b.y - a.y * b.x; }
double cdsr_vec2_dist(cdsr_vec2_t a, cdsr_vec2_t b) { return hypot(a.x - b.x, a.y - b.y); }

double cdsr_angle_wrap(double a)
{
    a = fmod(a, 2.0 * M_PI);
    if (a <= -M_PI)
        a += 2.0 * M_PI;
    else if (a > M_PI)
        a -= 2.0 * M_PI;
    return a;
}

cdsr_vec2_t cdsr_pose2_to_local(cdsr_pose2_t pose, cdsr_vec2_t world)
{
    double c = cos(pose.theta), s = sin(pose.theta);
    double dx = world.x - pose.x, dy = world.y - pose.y;
    return (cdsr_vec2_t){c * dx + s * dy, -s * dx + c * dy};
}

cdsr_vec2_t cdsr_pose2_to_world(cdsr_pose2_t pose, cdsr_vec2_t local)
{
    double c = cos(pose.theta), s = sin(pose.theta);
    return (cdsr_vec2_t){pose.x + c * local.x - s * local.y, pose.y + s * local.x + c * local.y};
}

double cdsr_polygon_signed_area(const cdsr_polygon_t *p)
{
    double a = 0.0;
    for (int i = 0; i < p->n; i++) {
        const cdsr_vec2_t *u = &p->v[i], *w = &p->v[(i + 1) % p->n];
        a += u->x * w->y - w->x * u->y;
    }
    return 0.5 * a;
}

double cdsr_polygon_area(const cdsr_polygon_t *p) { return fabs(cdsr_polygon_signed_area(p)); }

cdsr_vec2_t cdsr_polygon_centroid(const cdsr_polygon_t *p)
{
    cdsr_vec2_t c = {0.0, 0.0};
    if (p->n == 0)
        return c;
    double a = cdsr_polygon_signed_area(p);
    if (fabs(a) < 1e-12) {
        for (int i = 0; i < p->n; i++) {
            c.x += p->v[i].x;
            c.y += p->v[i].y;
        }
        return (cdsr_vec2_t){c.x / p->n, c.y / p->n};
    }
    for (int i = 0; i < p->n; i++) {
        const cdsr_vec2_t *u = &p->v[i], *w = &p->v[(i + 1) % p->n];
        double k = u->x * w->y - w->x * u->y;
        c.x += (u->x + w->x) * k;
        c.y += (u->y + w->y) * k;
    }
    return (cdsr_vec2_t){c.x / (6.0 * a), c.y / (6.0 * a)};
}

void cdsr_polygon_make_ccw(cdsr_polygon_t *p)
{
    if (cdsr_polygon_signed_area(p) >= 0.0)
        return;
    for (int i = 0, j = p->n - 1; i < j; i++, j--) {
        cdsr_vec2_t t = p->v[i];
        p->v[i] = p->v[j];
        p->v[j] = t;
    }
}

bool cdsr_polygon_contains(const cdsr_polygon_t *p, cdsr_vec2_t q)
{
    bool in = false;
    for (int i = 0, j = p->n - 1; i < p->n; j = i++) {
        const cdsr_vec2_t *a = &p->v[i], *b = &p->v[j];
        if ((a->y > q.y) != (b->y > q.y) && q.x < (b->x - a->x) * (q.y - a->y) / (b->y - a->y) + a->x)
            in = !in;
    }
    return in;
}

static int orientation(cdsr_vec2_t a, cdsr_vec2_t b, cdsr_vec2_t c)
{
    double v = cdsr_vec2_cross(cdsr_vec2_sub(b, a), cdsr_vec2_sub(c, a));
    return (v > 1e-12) - (v < -1e-12);
}

static bool on_segment(cdsr_vec2_t a, cdsr_vec2_t b, cdsr_vec2_t q)
{
    return fmin(a.x, b.x) - 1e-12 <= q.x && q.x <= fmax(a.x, b.x) + 1e-12 &&
           fmin(a.y, b.y) - 1e-12 <= q.y && q.y <= fmax(a.y, b.y) + 1e-12;
}

bool cdsr_segments_intersect(cdsr_vec2_t a, cdsr_vec2_t b, cdsr_vec2_t c, cdsr_vec2_t d)
{
    int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
    int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
    if (o1 != o2 && o3 != o4)
        return true;
    return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
           (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

bool cdsr_polygon_finite(const cdsr_polygon_t *p)
{
    for (int i = 0; i < p->n; i++)
        if (!isfinite(p->v[i].x) || !isfinite(p->v[i].y))
            return false;
    return true;
}

bool cdsr_polygon_find_crossing(const cdsr_polygon_t *p, int *ei, int *ej)
{
    int n = p->n;
    for (int i = 0; i < n; i++)
        for (int j = i + 2; j < n; j++) {
            /* Edges that share a vertex touch by construction. */
            if (i == 0 && j == n - 1)
                continue;
            if (cdsr_segments_intersect(p->v[i], p->v[i + 1], p->v[j], p->v[(j + 1) % n])) {
                if (ei)
                    *ei = i;
                if (ej)
                    *ej = j;
                return true;
            }
        }
    return false;
}

bool cdsr_polygon_self_intersects(const cdsr_polygon_t *p) { return cdsr_polygon_find_crossing(p, NULL, NULL); }

void cdsr_polygon_box(cdsr_polygon_t *out, cdsr_pose2_t pose, double hx, double hy)
{
    const cdsr_vec2_t local[4] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
    out->n = 4;
    for (int i = 0; i < 4; i++)
        out->v[i] = cdsr_pose2_to_world(pose, local[i]);
}

void cdsr_polygon_transform(cdsr_polygon_t *out, const cdsr_polygon_t *local, cdsr_pose2_t pose)
{
    out->n = local->n;
    for (int i = 0; i < local->n; i++)
        out->v[i] = cdsr_pose2_to_world(pose, local->v[i]);
}

double cdsr_point_segment_dist(cdsr_vec2_t q, cdsr_vec2_t a, cdsr_vec2_t b)
{
    cdsr_vec2_t ab = cdsr_vec2_sub(b, a), aq = cdsr_vec2_sub(q, a);
    double len2 = cdsr_vec2_dot(ab, ab);
    double t = len2 > 0.0 ? cdsr_vec2_dot(aq, ab) / len2 : 0.0;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    return cdsr_vec2_dist(q, (cdsr_vec2_t){a.x + t * ab.x, a.y + t * ab.y});
}
