/* Teaching through perception: a world's taught regions restated on the
 * entities cdsr-qsr perceives (qsr.h, cdsr_qsr_add_perceived_regions). */
#include "qsr.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    char name[CDSR_NAME_MAX];
    int first, n;             /* into a members list of object names */
    bool half;                /* a half of a set of rows (isa P TYPERows) */
} part_t;

typedef struct {
    part_t *parts;
    int nparts;
    const char **members;     /* pointers into the case's fact texts' copies */
    char *text;               /* the copies */
    int nmembers;
} parts_t;

static void parts_free(parts_t *p)
{
    free(p->parts);
    free(p->members);
    free(p->text);
    memset(p, 0, sizeof *p);
}

/* Whether the case says (isa G TYPERows): a half of a set of rows. */
static bool is_half(const cdsr_case_t *c, const char *g)
{
    char want[CDSR_CASE_FACT_MAX];
    int wl = snprintf(want, sizeof want, "(isa %s ", g);
    for (int i = 0; i < c->nfacts; i++) {
        const char *t = c->facts[i].text;
        if (strncmp(t, want, (size_t)wl) != 0)
            continue;
        size_t n = strlen(t);
        if (n >= 5 && strcmp(t + n - 5, "Rows)") == 0)
            return true;
    }
    return false;
}

/* The perceived case's groups (rows and blocks) with their members, from
 * its (groupMember G M) facts, which come grouped. */
static int parts_of_case(const cdsr_case_t *c, parts_t *p)
{
    memset(p, 0, sizeof *p);
    int n = 0;
    for (int i = 0; i < c->nfacts; i++)
        n += strncmp(c->facts[i].text, "(groupMember ", 13) == 0;
    p->parts = malloc((size_t)(n + 1) * sizeof *p->parts);
    p->members = malloc((size_t)(n + 1) * sizeof *p->members);
    p->text = malloc((size_t)(n + 1) * CDSR_NAME_MAX);
    if (!p->parts || !p->members || !p->text)
        return -1;
    for (int i = 0; i < c->nfacts; i++) {
        char g[CDSR_NAME_MAX], m[CDSR_NAME_MAX];
        if (sscanf(c->facts[i].text, "(groupMember %63s %63[^) ])", g, m) != 2)
            continue;
        if (p->nparts == 0 || strcmp(p->parts[p->nparts - 1].name, g) != 0) {
            part_t *q = &p->parts[p->nparts++];
            snprintf(q->name, sizeof q->name, "%s", g);
            q->first = p->nmembers;
            q->n = 0;
            q->half = is_half(c, g);
        }
        char *slot = p->text + (size_t)p->nmembers * CDSR_NAME_MAX;
        snprintf(slot, CDSR_NAME_MAX, "%s", m);
        p->members[p->nmembers++] = slot;
        p->parts[p->nparts - 1].n++;
    }
    return 0;
}

static bool has_name(const char *const *list, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(list[i], name) == 0)
            return true;
    return false;
}

static bool anchor_of(const cdsr_case_t *c, const char *entity, const char *fn, cdsr_vec2_t *p)
{
    for (int i = 0; i < c->nanchors; i++)
        if (strcmp(c->anchors[i].entity, entity) == 0 && strcmp(c->anchors[i].function, fn) == 0) {
            *p = c->anchors[i].point;
            return true;
        }
    return false;
}

static const cdsr_world_group_t *world_group(const cdsr_world_t *w, const char *name)
{
    for (int g = 0; g < w->ngroups; g++)
        if (strcmp(w->groups[g].name, name) == 0)
            return &w->groups[g];
    return NULL;
}

static void note(char *notes, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void note(char *notes, size_t len, const char *fmt, ...)
{
    size_t used = strlen(notes);
    if (used + 2 >= len)
        return;
    if (used > 0)
        notes[used++] = '\n', notes[used] = '\0';
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(notes + used, len - used, fmt, ap);
    va_end(ap);
}

/* The expression (FN E) on perceived entities into out, or false with why.
 * named is the case with the world's groups as given, for their anchors. */
static bool restate(const char *expr, const cdsr_world_t *w, const cdsr_case_t *perceived, const parts_t *parts,
                    const cdsr_case_t *named, double tolerance, char *out, size_t outlen, char *why, size_t whylen)
{
    char fn[CDSR_NAME_MAX], e[CDSR_NAME_MAX];
    cdsr_vec2_t p;
    if (sscanf(expr, "(%63s %63[^) ])", fn, e) != 2) {
        snprintf(why, whylen, "%s is not (FUNCTION ENTITY)", expr);
        return false;
    }
    const cdsr_world_group_t *wg = world_group(w, e);
    if (!wg) {
        /* The room or an object: perceived as itself, when it was. */
        if (!anchor_of(perceived, e, fn, &p)) {
            snprintf(why, whylen, "%s: %s is not in the perceived case", expr, e);
            return false;
        }
        snprintf(out, outlen, "%s", expr);
        return true;
    }
    /* The group's members the map has are those its named case lists. */
    const char *members[CDSR_WORLD_MAX_GROUP_MEMBERS];
    int nm = 0;
    char want[CDSR_CASE_FACT_MAX];
    int wl = snprintf(want, sizeof want, "(groupMember %s ", e);
    for (int i = 0; i < named->nfacts && nm < CDSR_WORLD_MAX_GROUP_MEMBERS; i++)
        if (strncmp(named->facts[i].text, want, (size_t)wl) == 0)
            members[nm++] = named->facts[i].text + wl;
    char ids[CDSR_WORLD_MAX_GROUP_MEMBERS][CDSR_NAME_MAX];
    const char *idp[CDSR_WORLD_MAX_GROUP_MEMBERS];
    for (int k = 0; k < nm; k++) {
        snprintf(ids[k], sizeof ids[k], "%s", members[k]);
        char *close = strchr(ids[k], ')');
        if (close)
            *close = '\0';
        idp[k] = ids[k];
    }
    if (nm < 2 || !anchor_of(named, e, fn, &p)) {
        snprintf(why, whylen, "%s: fewer than 2 of group %s's members are in the map", expr, e);
        return false;
    }
    /* The perceived parts inside the group; together they must be all of it. */
    bool covered[CDSR_WORLD_MAX_GROUP_MEMBERS] = {false};
    int best = -1;
    double best_d = 0.0;
    for (int g = 0; g < parts->nparts; g++) {
        const part_t *q = &parts->parts[g];
        bool inside = q->n <= nm;
        for (int k = 0; k < q->n && inside; k++)
            inside = has_name(idp, nm, parts->members[q->first + k]);
        if (!inside)
            continue;
        for (int k = 0; k < nm; k++)
            covered[k] |= has_name(parts->members + q->first, q->n, idp[k]);
        cdsr_vec2_t a;
        if (!anchor_of(perceived, q->name, fn, &a))
            continue;
        double d = cdsr_vec2_dist(a, p);
        /* Nearest; among equals the part with the most members (the group
         * itself when it is perceived whole), and of those a half of a set
         * of rows before a row with the same members: the half says where
         * in the room's rows it lies, which a target's rows can match
         * whatever their number. */
        const part_t *b = best >= 0 ? &parts->parts[best] : NULL;
        bool more = b && (q->n > b->n || (q->n == b->n && q->half && !b->half));
        if (!b || d < best_d - 1e-9 || (d < best_d + 1e-9 && more)) {
            best = g;
            best_d = d;
        }
    }
    bool all = true;
    for (int k = 0; k < nm; k++)
        all &= covered[k];
    if (all && best >= 0 && best_d <= tolerance) {
        snprintf(out, outlen, "(%.60s %.60s)", fn, parts->parts[best].name);
        return true;
    }
    /* No rows or blocks make the group (the front islands of a room of
     * islands, the front ends of a U's arms): its members are perceived
     * one by one, and the anchor lies on one of them. */
    int obj = -1;
    double obj_d = 0.0;
    for (int k = 0; k < nm; k++) {
        cdsr_vec2_t a;
        if (!anchor_of(perceived, idp[k], fn, &a))
            continue;
        double d = cdsr_vec2_dist(a, p);
        if (obj < 0 || d < obj_d - 1e-9) {
            obj = k;
            obj_d = d;
        }
    }
    if (obj < 0 || obj_d > tolerance) {
        snprintf(why, whylen, "%s: no perceived part or member of group %s has that anchor (nearest %.3f m away)",
                 expr, e, obj < 0 ? -1.0 : obj_d);
        return false;
    }
    snprintf(out, outlen, "(%.60s %.60s)", fn, idp[obj]);
    return true;
}

int cdsr_qsr_add_perceived_regions(cdsr_case_t *c, const cdsr_qsr_input_t *in, const cdsr_world_t *world,
                                   const cdsr_qsr_options_t *opt, char *notes, size_t noteslen, char *err)
{
    if (noteslen > 0)
        notes[0] = '\0';
    if (world->nregions == 0)
        return 0;
    cdsr_qsr_options_t nopt = *opt;
    nopt.names = world;
    nopt.add_world_groups = true;
    cdsr_case_t named;
    cdsr_case_init(&named);
    parts_t parts;
    if (cdsr_qsr_extract_input(in, &nopt, &named, NULL, err) != 0)
        return -1;
    if (parts_of_case(c, &parts) != 0) {
        parts_free(&parts);
        cdsr_case_clear(&named);
        snprintf(err, CDSR_QSR_ERROR_MAX, "teach: out of memory for the case's groups");
        return -1;
    }
    int added = 0, rc = 0;
    for (int r = 0; r < world->nregions && rc == 0; r++) {
        const cdsr_world_region_t *reg = &world->regions[r];
        char from[CDSR_WORLD_MAX_BOUNDARY][CDSR_CASE_FACT_MAX / 2], to[CDSR_WORLD_MAX_BOUNDARY][CDSR_CASE_FACT_MAX / 2];
        char why[512] = "";
        bool ok = true;
        for (int b = 0; b < reg->nboundary && ok; b++)
            ok = restate(reg->boundary[b].anchor_from, world, c, &parts, &named, CDSR_QSR_TEACH_TOLERANCE, from[b],
                         sizeof from[b], why, sizeof why) &&
                 restate(reg->boundary[b].anchor_to, world, c, &parts, &named, CDSR_QSR_TEACH_TOLERANCE, to[b],
                         sizeof to[b], why, sizeof why);
        if (!ok) {
            note(notes, noteslen, "%s %s: %s", reg->name, reg->type, why);
            continue;
        }
        char text[CDSR_CASE_FACT_MAX];
        int len = snprintf(text, sizeof text, "(regionType %s %s)", reg->name, reg->type);
        rc = len < (int)sizeof text && cdsr_case_add_fact(c, text, false, 0) == 0 ? 0 : -1;
        for (int b = 0; b < reg->nboundary && rc == 0; b++) {
            len = snprintf(text, sizeof text, "(boundarySegment %s %s %s)", reg->name, from[b], to[b]);
            rc = len < (int)sizeof text && cdsr_case_add_fact(c, text, false, 0) == 0 ? 0 : -1;
        }
        if (rc != 0)
            snprintf(err, CDSR_QSR_ERROR_MAX, "region %s: its facts do not fit the case", reg->name);
        else
            added++;
    }
    parts_free(&parts);
    cdsr_case_clear(&named);
    return rc == 0 ? added : -1;
}
