#include "hull.h"

#include <stdlib.h>
#include <string.h>

static int cmp_xy(const void *pa, const void *pb)
{
    const cdsr_vec2_t *a = pa, *b = pb;
    if (a->x != b->x)
        return a->x < b->x ? -1 : 1;
    return (a->y > b->y) - (a->y < b->y);
}

static double turn(cdsr_vec2_t o, cdsr_vec2_t a, cdsr_vec2_t b)
{
    return cdsr_vec2_cross(cdsr_vec2_sub(a, o), cdsr_vec2_sub(b, o));
}

int cdsr_convex_hull(const cdsr_vec2_t *pts, int n, cdsr_vec2_t *out)
{
    if (n <= 0)
        return 0;
    /* sorted points, then the chain (at most n + 1 long) */
    cdsr_vec2_t *s = malloc((2 * (size_t)n + 1) * sizeof *s);
    if (!s)
        return -1;
    memcpy(s, pts, (size_t)n * sizeof *s);
    qsort(s, (size_t)n, sizeof *s, cmp_xy);
    cdsr_vec2_t *h = s + n;
    int k = 0;
    /* Monotone chain: lower hull left to right, upper hull right to left;
     * a turn that is not strictly left pops, so collinear points go. */
    for (int i = 0; i < n; i++) {
        while (k >= 2 && turn(h[k - 2], h[k - 1], s[i]) <= 0)
            k--;
        h[k++] = s[i];
    }
    for (int i = n - 2, lo = k + 1; i >= 0; i--) {
        while (k >= lo && turn(h[k - 2], h[k - 1], s[i]) <= 0)
            k--;
        h[k++] = s[i];
    }
    /* the chain ends where it began */
    int m = k > 1 ? k - 1 : k;
    if (m == 2 && h[0].x == h[1].x && h[0].y == h[1].y)
        m = 1;
    memcpy(out, h, (size_t)m * sizeof *out);
    free(s);
    return m;
}
