/* cdsr-score: precision and recall of one region polygon against the
 * annotations of a world file, as the evaluation computes them (exact
 * intersection areas). The demo pipes each cdsr-query answer through it. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "overlap.h"
#include "world.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: cdsr-score WORLD REGION_TYPE < POLYGON\n"
               "POLYGON on stdin: a cdsr-query --json answer (its \"polygon\" field), or\n"
               "plain numbers x1 y1 x2 y2 ... . Prints, for each annotator of REGION_TYPE\n"
               "in WORLD, `ANNOTATOR p P r R`, then `mean p P r R`.\n"
               "exit codes: 0 scored, 1 no polygon or no annotation of that type,\n"
               "            2 bad usage or an unreadable world\n");
}

/* Reads every number after `"polygon":` (or the whole text) as x, y pairs. */
static int read_polygon(const char *text, cdsr_polygon_t *p)
{
    const char *s = strstr(text, "\"polygon\"");
    const char *end = s ? strchr(s, ']') : NULL;
    if (s) {
        /* the array of pairs closes with "]]" */
        end = strstr(s, "]]");
        if (!end)
            end = s + strlen(s);
    } else {
        s = text;
        end = text + strlen(text);
    }
    double v[2 * CDSR_POLYGON_MAX];
    int n = 0;
    while (s < end && n < 2 * CDSR_POLYGON_MAX) {
        if (isdigit((unsigned char)*s) || ((*s == '-' || *s == '.') && isdigit((unsigned char)s[1]))) {
            char *after = NULL;
            v[n++] = strtod(s, &after);
            s = after;
        } else {
            s++;
        }
    }
    p->n = n / 2;
    for (int i = 0; i < p->n; i++)
        p->v[i] = (cdsr_vec2_t){v[2 * i], v[2 * i + 1]};
    return p->n >= 3 ? 0 : -1;
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        usage(stdout);
        return 0;
    }
    if (argc != 3) {
        usage(stderr);
        return 2;
    }
    cdsr_world_t *w = NULL;
    char err[CDSR_WORLD_ERROR_MAX];
    if (cdsr_world_load(argv[1], &w, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "cdsr-score: %s\n", err);
        return 2;
    }
    static char text[1 << 20];
    size_t len = fread(text, 1, sizeof text - 1, stdin);
    text[len] = '\0';
    static cdsr_polygon_t found;
    if (read_polygon(text, &found) != 0) {
        fprintf(stderr, "cdsr-score: no polygon of 3 or more points on stdin\n");
        cdsr_world_free(w);
        return 1;
    }
    double area_found = cdsr_polygon_area(&found), sum_p = 0, sum_r = 0;
    int n = 0;
    for (int i = 0; i < w->nannotations; i++) {
        const cdsr_world_annotation_t *a = &w->annotations[i];
        if (strcmp(a->region_type, argv[2]) != 0)
            continue;
        double inter = 0;
        if (cdsr_overlap_area(&found, &a->polygon, &inter) != CDSR_OVERLAP_OK) {
            fprintf(stderr, "cdsr-score: the polygon is not simple\n");
            cdsr_world_free(w);
            return 1;
        }
        double p = area_found > 0 ? inter / area_found : 0, r = inter / cdsr_polygon_area(&a->polygon);
        printf("%s p %.2f r %.2f\n", a->annotator, p, r);
        sum_p += p;
        sum_r += r;
        n++;
    }
    cdsr_world_free(w);
    if (n == 0) {
        fprintf(stderr, "cdsr-score: %s has no annotation of %s\n", argv[1], argv[2]);
        return 1;
    }
    printf("mean p %.2f r %.2f\n", sum_p / n, sum_r / n);
    return 0;
}
