/* The world-file reader: one statement a line (data/README.md). Statements
 * are checked as they are read; everything that names something defined
 * elsewhere in the file (types, group members, anchor entities, the outline
 * for doors and waypoints) is resolved after the last line, in
 * lib/world_resolve.c, so the order of statements does not matter. Each
 * deferred check keeps the line and column it came from, so its message
 * points at the right place. */
#include "world_parse_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor.h"

#define MAX_LINE 16383
#define COORD_MAX 1000.0
#define HEADING_MAX 360.0
#define SIZE_MAX_M 50.0
#define DOOR_MAX_M 20.0

/* --- messages */

/* A token as it may appear in a message: at most 40 bytes, non-printing
 * bytes shown as '?', so a message is always one readable line. */
static const char *shown(const token_t *t, char *buf)
{
    int n = t->len < 40 ? t->len : 40;
    for (int i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)t->s[i];
        buf[i] = isprint(ch) ? (char)ch : '?';
    }
    if (t->len > 40) {
        memcpy(buf + n, "...", 3);
        n += 3;
    }
    buf[n] = '\0';
    return buf;
}

__attribute__((format(printf, 4, 5))) int cdsr_world_fail_at(ctx_t *c, int line, int col, const char *fmt, ...)
{
    int k = snprintf(c->err, CDSR_WORLD_ERROR_MAX, "%s:%d:%d: ", c->name, line, col);
    if (k < 0 || k >= CDSR_WORLD_ERROR_MAX)
        return -1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err + k, CDSR_WORLD_ERROR_MAX - k, fmt, ap);
    va_end(ap);
    return -1;
}

/* The column of token i, or just past the line's last token when the line
 * ends before it (where a missing value was expected). */
static int col_of(const ctx_t *c, int i) { return i < c->ntok ? c->tok[i].col : c->end_col; }

static bool tok_is(const token_t *t, const char *word)
{
    size_t n = strlen(word);
    return (size_t)t->len == n && memcmp(t->s, word, n) == 0;
}

/* --- tokens */

static int tokenize(ctx_t *c, const char *s, int len)
{
    c->ntok = 0;
    c->end_col = 1;
    int i = 0;
    while (i < len) {
        char ch = s[i];
        if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f') {
            i++;
            continue;
        }
        if (ch == '#')
            break;
        if (c->ntok >= MAX_TOKENS)
            return fail(c, i + 1, "too many words on one line (at most %d; a polygon has at most %d vertices)",
                        MAX_TOKENS, CDSR_POLYGON_MAX);
        int start = i;
        if (ch == '(') {
            /* An anchor expression is one token, spaces and all. */
            i++;
            while (i < len && s[i] != ')' && s[i] != '(' && s[i] != '#')
                i++;
            if (i >= len || s[i] != ')')
                return fail(c, start + 1, "malformed anchor expression: expected ')' to close the '(' here");
            i++;
        } else {
            while (i < len && !isspace((unsigned char)s[i]) && s[i] != '#' && s[i] != '(')
                i++;
        }
        c->tok[c->ntok++] = (token_t){s + start, i - start, start + 1};
        c->end_col = i + 1;
    }
    return 0;
}

/* --- values */

static bool valid_name(const token_t *t)
{
    if (t->len < 1 || t->len >= CDSR_NAME_MAX || !isalpha((unsigned char)t->s[0]))
        return false;
    for (int i = 0; i < t->len; i++) {
        unsigned char ch = (unsigned char)t->s[i];
        if (!(isalnum(ch) || ch == '_' || ch == '-') || ch > 127)
            return false;
    }
    return true;
}

static int get_name(ctx_t *c, int i, const char *what, char *out)
{
    char buf[48];
    if (i >= c->ntok)
        return fail(c, col_of(c, i), "expected %s (a name) here, got the end of the line", what);
    if (!valid_name(&c->tok[i]))
        return fail(c, c->tok[i].col,
                    "expected %s: a name of letters, digits, '_' or '-' starting with a letter, at most %d "
                    "characters; got '%s'",
                    what, CDSR_NAME_MAX - 1, shown(&c->tok[i], buf));
    memcpy(out, c->tok[i].s, c->tok[i].len);
    out[c->tok[i].len] = '\0';
    return 0;
}

static bool looks_number(const token_t *t)
{
    if (t->len < 1 || t->len > 64)
        return false;
    bool digit = false;
    for (int i = 0; i < t->len; i++) {
        char ch = t->s[i];
        if (isdigit((unsigned char)ch))
            digit = true;
        else if (!(ch == '+' || ch == '-' || ch == '.' || ch == 'e' || ch == 'E'))
            return false;
    }
    return digit;
}

static bool looks_nonfinite(const token_t *t)
{
    int i = 0;
    if (i < t->len && (t->s[i] == '+' || t->s[i] == '-'))
        i++;
    return t->len - i >= 3 && (strncasecmp(t->s + i, "nan", 3) == 0 || strncasecmp(t->s + i, "inf", 3) == 0);
}

typedef enum { RANGE_CLOSED, RANGE_OPEN_LOW } range_kind_t;

static int get_number(ctx_t *c, int i, const char *what, double lo, double hi, range_kind_t kind, double *out)
{
    char buf[48];
    if (i >= c->ntok)
        return fail(c, col_of(c, i), "expected a number for %s, got the end of the line", what);
    const token_t *t = &c->tok[i];
    if (looks_nonfinite(t))
        return fail(c, t->col, "expected a finite number for %s, got '%s'", what, shown(t, buf));
    double v = 0.0;
    bool ok = false;
    if (looks_number(t)) {
        char tmp[72];
        memcpy(tmp, t->s, t->len);
        tmp[t->len] = '\0';
        char *end = NULL;
        v = strtod(tmp, &end);
        ok = end == tmp + t->len;
    }
    if (!ok)
        return fail(c, t->col, "expected a number for %s, got '%s'", what, shown(t, buf));
    if (!isfinite(v))
        return fail(c, t->col, "expected a finite number for %s, got '%s'", what, shown(t, buf));
    bool low_ok = kind == RANGE_OPEN_LOW ? v > lo : v >= lo;
    if (!low_ok || v > hi)
        return fail(c, t->col, "value out of range: %s is %g, expected it in %c%g, %g]", what, v,
                    kind == RANGE_OPEN_LOW ? '(' : '[', lo, hi);
    *out = v;
    return 0;
}

static int get_coord(ctx_t *c, int i, const char *what, double *out)
{
    return get_number(c, i, what, -COORD_MAX, COORD_MAX, RANGE_CLOSED, out);
}

static int get_heading(ctx_t *c, int i, double *radians)
{
    double deg;
    if (get_number(c, i, "HEADING (degrees)", -HEADING_MAX, HEADING_MAX, RANGE_CLOSED, &deg) != 0)
        return -1;
    *radians = cdsr_angle_wrap(deg * M_PI / 180.0);
    return 0;
}

static int no_more(ctx_t *c, int i, const char *usage)
{
    char buf[48];
    if (i < c->ntok)
        return fail(c, c->tok[i].col, "unexpected '%s': expected %s", shown(&c->tok[i], buf), usage);
    return 0;
}

/* Checks a polygon read from tokens first..; col is the first vertex's. */
static int check_polygon(ctx_t *c, const cdsr_polygon_t *p, int col, const char *what)
{
    int n = p->n;
    if (n < 3)
        return fail(c, col, "%s has %d vertices, expected at least 3", what, n);
    for (int i = 0; i < n; i++) {
        cdsr_vec2_t a = p->v[i], b = p->v[(i + 1) % n], d = p->v[(i + 2) % n];
        if (cdsr_vec2_dist(a, b) < GEOM_EPS)
            return fail(c, col, "%s repeats vertex %d, expected a simple polygon", what, (i + 1) % n + 1);
        /* Neighbouring edges folding back on each other overlap. */
        cdsr_vec2_t u = cdsr_vec2_sub(b, a), v = cdsr_vec2_sub(d, b);
        if (n > 3 && fabs(cdsr_vec2_cross(u, v)) <= GEOM_EPS * (1.0 + cdsr_vec2_dot(u, u) + cdsr_vec2_dot(v, v)) &&
            cdsr_vec2_dot(u, v) < 0.0)
            return fail(c, col, "%s is self-intersecting (edges %d and %d overlap), expected a simple polygon", what,
                        i + 1, (i + 1) % n + 1);
    }
    int ei, ej;
    if (cdsr_polygon_find_crossing(p, &ei, &ej))
        return fail(c, col, "%s is self-intersecting (edges %d and %d cross), expected a simple polygon", what,
                    ei + 1, ej + 1);
    if (cdsr_polygon_area(p) < 1e-9)
        return fail(c, col, "%s has zero area, expected a simple polygon", what);
    return 0;
}

/* Vertices from tokens i.. up to the end or the first token that is not a
 * number-like word (stop); *next is where it stopped. */
static int get_polygon(ctx_t *c, int i, const char *what, cdsr_polygon_t *out, int *next)
{
    int first = i;
    int end = i;
    while (end < c->ntok && !tok_is(&c->tok[end], "seen") && !tok_is(&c->tok[end], "unseen"))
        end++;
    int count = end - first;
    if (count % 2 != 0)
        return fail(c, col_of(c, end), "expected X Y pairs for %s, got an odd number of values (%d)", what, count);
    if (count / 2 > CDSR_POLYGON_MAX)
        return fail(c, col_of(c, first), "%s has %d vertices, expected at most %d", what, count / 2,
                    CDSR_POLYGON_MAX);
    out->n = 0;
    for (int k = first; k < end; k += 2) {
        cdsr_vec2_t v;
        if (get_coord(c, k, "X", &v.x) != 0 || get_coord(c, k + 1, "Y", &v.y) != 0)
            return -1;
        out->v[out->n++] = v;
    }
    if (check_polygon(c, out, col_of(c, first), what) != 0)
        return -1;
    cdsr_polygon_make_ccw(out);
    *next = end;
    return 0;
}

/* --- names */

/* Where an entity name is already in use, or NULL. */
const char *cdsr_world_entity_kind(const ctx_t *c, const char *name, where_t *at)
{
    const cdsr_world_t *w = c->w;
    for (int i = 0; i < w->nobjects; i++)
        if (strcmp(w->objects[i].id, name) == 0) {
            *at = c->obj[i].at;
            return "an object";
        }
    for (int i = 0; i < w->ngroups; i++)
        if (strcmp(w->groups[i].name, name) == 0) {
            *at = c->group_at[i];
            return "a group";
        }
    for (int i = 0; i < w->nregions; i++)
        if (strcmp(w->regions[i].name, name) == 0) {
            *at = c->region_at[i];
            return "a region";
        }
    if (c->have_entity && strcmp(w->room_entity, name) == 0) {
        *at = c->entity_at;
        return "the room entity";
    }
    return NULL;
}

static int check_new_entity(ctx_t *c, int i, const char *name)
{
    where_t at;
    const char *kind = cdsr_world_entity_kind(c, name, &at);
    if (kind)
        return fail(c, c->tok[i].col, "duplicate id '%s': already %s at line %d, expected a new name", name, kind,
                    at.line);
    return 0;
}

/* --- statements */

static int st_type(ctx_t *c)
{
    const char *usage = "'type NAME DEPTH WIDTH seen|unseen'";
    cdsr_world_types_t *t = c->local;
    cdsr_world_type_t ty;
    memset(&ty, 0, sizeof ty);
    if (get_name(c, 1, "the type NAME", ty.name) != 0)
        return -1;
    for (int i = 0; i < t->ntypes; i++)
        if (strcmp(t->types[i].name, ty.name) == 0)
            return fail(c, c->tok[1].col, "duplicate type '%s': already defined at line %d", ty.name,
                        c->local_at[i].line);
    if (get_number(c, 2, "DEPTH", 0.0, SIZE_MAX_M, RANGE_OPEN_LOW, &ty.depth) != 0 ||
        get_number(c, 3, "WIDTH", 0.0, SIZE_MAX_M, RANGE_OPEN_LOW, &ty.width) != 0)
        return -1;
    if (c->ntok <= 4)
        return fail(c, col_of(c, 4), "expected 'seen' or 'unseen' after WIDTH in %s", usage);
    if (tok_is(&c->tok[4], "seen"))
        ty.laser_visible = true;
    else if (!tok_is(&c->tok[4], "unseen")) {
        char buf[48];
        return fail(c, c->tok[4].col, "expected 'seen' or 'unseen', got '%s'", shown(&c->tok[4], buf));
    }
    if (no_more(c, 5, usage) != 0)
        return -1;
    if (t->ntypes >= CDSR_WORLD_MAX_TYPES)
        return fail(c, c->tok[0].col, "too many types (at most %d)", CDSR_WORLD_MAX_TYPES);
    c->local_at[t->ntypes] = (where_t){c->line, c->tok[1].col};
    t->types[t->ntypes++] = ty;
    return 0;
}

/* `class KIND TYPE ...`: each TYPE, defined above in the same file, is of
 * KIND (one kind a type). */
static int st_class(ctx_t *c)
{
    const char *usage = "'class KIND TYPE ...'";
    cdsr_world_types_t *t = c->local;
    char kind[CDSR_NAME_MAX], name[CDSR_NAME_MAX];
    if (get_name(c, 1, "the class KIND", kind) != 0)
        return -1;
    if (c->ntok <= 2)
        return fail(c, col_of(c, 2), "expected at least one TYPE after KIND in %s", usage);
    for (int i = 2; i < c->ntok; i++) {
        if (get_name(c, i, "a TYPE", name) != 0)
            return -1;
        cdsr_world_type_t *ty = NULL;
        for (int k = 0; k < t->ntypes && !ty; k++)
            if (strcmp(t->types[k].name, name) == 0)
                ty = &t->types[k];
        if (!ty)
            return fail(c, c->tok[i].col, "class %s: unknown type '%s' (define it with 'type' above)", kind, name);
        if (ty->kind[0])
            return fail(c, c->tok[i].col, "type '%s' is already of class %s", name, ty->kind);
        snprintf(ty->kind, sizeof ty->kind, "%s", kind);
    }
    return 0;
}

static int st_single_name(ctx_t *c, const char *what, char *out, bool *have, where_t *at, const char *keyword)
{
    if (*have)
        return fail(c, c->tok[0].col, "duplicate '%s' statement: already given at line %d", keyword, at->line);
    if (get_name(c, 1, what, out) != 0)
        return -1;
    char usage[64];
    snprintf(usage, sizeof usage, "'%s NAME'", keyword);
    if (no_more(c, 2, usage) != 0)
        return -1;
    *have = true;
    *at = (where_t){c->line, c->tok[1].col};
    return 0;
}

static int st_entity(ctx_t *c)
{
    char name[CDSR_NAME_MAX];
    if (c->have_entity)
        return fail(c, c->tok[0].col, "duplicate 'entity' statement: already given at line %d", c->entity_at.line);
    if (get_name(c, 1, "the room's entity NAME", name) != 0 || no_more(c, 2, "'entity NAME'") != 0)
        return -1;
    if (check_new_entity(c, 1, name) != 0)
        return -1;
    strcpy(c->w->room_entity, name);
    c->have_entity = true;
    c->entity_at = (where_t){c->line, c->tok[1].col};
    return 0;
}

static int st_outline(ctx_t *c)
{
    if (c->have_outline)
        return fail(c, c->tok[0].col, "duplicate 'outline' statement: already given at line %d",
                    c->outline_at.line);
    int next;
    if (get_polygon(c, 1, "the outline", &c->w->outline, &next) != 0)
        return -1;
    if (no_more(c, next, "'outline X1 Y1 X2 Y2 ...'") != 0)
        return -1;
    c->have_outline = true;
    c->outline_at = (where_t){c->line, c->tok[0].col};
    return 0;
}

static int st_door(ctx_t *c)
{
    door_t d;
    if (get_coord(c, 1, "X", &d.x) != 0 || get_coord(c, 2, "Y", &d.y) != 0 ||
        get_number(c, 3, "WIDTH", 0.0, DOOR_MAX_M, RANGE_OPEN_LOW, &d.width) != 0 ||
        no_more(c, 4, "'door X Y WIDTH'") != 0)
        return -1;
    if (c->ndoors >= MAX_DOORS)
        return fail(c, c->tok[0].col, "too many doors (at most %d)", MAX_DOORS);
    d.at = (where_t){c->line, c->tok[1].col};
    c->doors[c->ndoors++] = d;
    return 0;
}

static int st_wall(ctx_t *c)
{
    cdsr_segment_t s;
    if (get_coord(c, 1, "X0", &s.a.x) != 0 || get_coord(c, 2, "Y0", &s.a.y) != 0 ||
        get_coord(c, 3, "X1", &s.b.x) != 0 || get_coord(c, 4, "Y1", &s.b.y) != 0 ||
        no_more(c, 5, "'wall X0 Y0 X1 Y1'") != 0)
        return -1;
    if (cdsr_vec2_dist(s.a, s.b) < GEOM_EPS)
        return fail(c, c->tok[1].col, "the wall has zero length, expected two different end points");
    if (c->nextra >= CDSR_WORLD_MAX_WALLS)
        return fail(c, c->tok[0].col, "too many walls (at most %d)", CDSR_WORLD_MAX_WALLS);
    c->extra_at[c->nextra] = (where_t){c->line, c->tok[1].col};
    c->extra[c->nextra++] = s;
    return 0;
}

static int st_object(ctx_t *c)
{
    const char *usage = "'object ID TYPE X Y HEADING [size DEPTH WIDTH | poly X1 Y1 ...] [seen|unseen]'";
    cdsr_world_t *w = c->w;
    if (w->nobjects >= CDSR_WORLD_MAX_OBJECTS)
        return fail(c, c->tok[0].col, "too many objects (at most %d)", CDSR_WORLD_MAX_OBJECTS);
    cdsr_world_object_t *o = &w->objects[w->nobjects];
    object_extra_t *x = &c->obj[w->nobjects];
    memset(o, 0, sizeof *o);
    memset(x, 0, sizeof *x);
    x->seen = -1;
    if (get_name(c, 1, "the object ID", o->id) != 0 || check_new_entity(c, 1, o->id) != 0 ||
        get_name(c, 2, "the object's TYPE", o->type) != 0 || get_coord(c, 3, "X", &o->pose.x) != 0 ||
        get_coord(c, 4, "Y", &o->pose.y) != 0 || get_heading(c, 5, &o->pose.theta) != 0)
        return -1;
    int i = 6;
    if (i < c->ntok && tok_is(&c->tok[i], "size")) {
        x->kind = FOOT_SIZE;
        if (get_number(c, i + 1, "DEPTH", 0.0, SIZE_MAX_M, RANGE_OPEN_LOW, &x->depth) != 0 ||
            get_number(c, i + 2, "WIDTH", 0.0, SIZE_MAX_M, RANGE_OPEN_LOW, &x->width) != 0)
            return -1;
        i += 3;
    } else if (i < c->ntok && tok_is(&c->tok[i], "poly")) {
        x->kind = FOOT_POLY;
        cdsr_polygon_t local;
        if (get_polygon(c, i + 1, "the object's polygon", &local, &i) != 0)
            return -1;
        cdsr_polygon_transform(&o->footprint, &local, o->pose);
        cdsr_polygon_make_ccw(&o->footprint);
    }
    if (i < c->ntok && (tok_is(&c->tok[i], "seen") || tok_is(&c->tok[i], "unseen"))) {
        x->seen = tok_is(&c->tok[i], "seen");
        i++;
    }
    if (no_more(c, i, usage) != 0)
        return -1;
    x->at = (where_t){c->line, c->tok[1].col};
    x->type_at = (where_t){c->line, c->tok[2].col};
    w->nobjects++;
    return 0;
}

static int st_group(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    if (w->ngroups >= CDSR_WORLD_MAX_GROUPS)
        return fail(c, c->tok[0].col, "too many groups (at most %d)", CDSR_WORLD_MAX_GROUPS);
    int gi = w->ngroups;
    cdsr_world_group_t *g = &w->groups[gi];
    memset(g, 0, sizeof *g);
    if (get_name(c, 1, "the group NAME", g->name) != 0 || check_new_entity(c, 1, g->name) != 0 ||
        get_name(c, 2, "the group's member TYPE", g->type) != 0)
        return -1;
    if (c->ntok <= 3)
        return fail(c, col_of(c, 3), "expected at least one member ID in 'group NAME TYPE ID ID ...'");
    if (c->ntok - 3 > CDSR_WORLD_MAX_GROUP_MEMBERS)
        return fail(c, c->tok[3 + CDSR_WORLD_MAX_GROUP_MEMBERS].col, "too many group members (at most %d)",
                    CDSR_WORLD_MAX_GROUP_MEMBERS);
    for (int i = 3; i < c->ntok; i++) {
        int m = i - 3;
        if (get_name(c, i, "a member ID", c->member_name[gi][m]) != 0)
            return -1;
        for (int k = 0; k < m; k++)
            if (strcmp(c->member_name[gi][k], c->member_name[gi][m]) == 0)
                return fail(c, c->tok[i].col, "group '%s' lists '%s' twice, expected each member once", g->name,
                            c->member_name[gi][m]);
        c->member_at[gi][m] = (where_t){c->line, c->tok[i].col};
    }
    g->nmembers = c->ntok - 3;
    c->group_at[gi] = (where_t){c->line, c->tok[1].col};
    w->ngroups++;
    return 0;
}

static int st_start(ctx_t *c)
{
    cdsr_pose2_t p;
    if (c->have_start)
        return fail(c, c->tok[0].col, "duplicate 'start' statement: already given at line %d", c->start_at.line);
    if (get_coord(c, 1, "X", &p.x) != 0 || get_coord(c, 2, "Y", &p.y) != 0 || get_heading(c, 3, &p.theta) != 0 ||
        no_more(c, 4, "'start X Y HEADING'") != 0)
        return -1;
    c->w->tour_start = p;
    c->have_start = true;
    c->start_at = (where_t){c->line, c->tok[1].col};
    return 0;
}

static int st_waypoint(ctx_t *c)
{
    cdsr_vec2_t p;
    if (get_coord(c, 1, "X", &p.x) != 0 || get_coord(c, 2, "Y", &p.y) != 0 || no_more(c, 3, "'waypoint X Y'") != 0)
        return -1;
    cdsr_world_t *w = c->w;
    if (w->nwaypoints >= CDSR_WORLD_MAX_WAYPOINTS)
        return fail(c, c->tok[0].col, "too many waypoints (at most %d)", CDSR_WORLD_MAX_WAYPOINTS);
    c->waypoint_at[w->nwaypoints] = (where_t){c->line, c->tok[1].col};
    w->waypoints[w->nwaypoints++] = p;
    return 0;
}

static int st_region(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    if (w->nregions >= CDSR_WORLD_MAX_REGIONS)
        return fail(c, c->tok[0].col, "too many regions (at most %d)", CDSR_WORLD_MAX_REGIONS);
    cdsr_world_region_t *r = &w->regions[w->nregions];
    memset(r, 0, sizeof *r);
    if (get_name(c, 1, "the region NAME", r->name) != 0 || check_new_entity(c, 1, r->name) != 0 ||
        get_name(c, 2, "the region TYPE", r->type) != 0 || no_more(c, 3, "'region NAME TYPE'") != 0)
        return -1;
    for (int i = 0; i < w->nregions; i++)
        if (strcmp(w->regions[i].type, r->type) == 0)
            return fail(c, c->tok[2].col, "region type '%s' is already taught at line %d, expected one region a type",
                        r->type, c->region_at[i].line);
    c->region_at[w->nregions] = (where_t){c->line, c->tok[1].col};
    c->current_region = w->nregions++;
    return 0;
}

/* "(  XMaxYMostFn   Desk1 )" -> "(XMaxYMostFn Desk1)", checking its parts. */
static int get_anchor(ctx_t *c, int i, char *out)
{
    char buf[48];
    const char *expect = "expected (FUNCTION ENTITY), FUNCTION one of {X,Y}{Max,Min,Mid}{Y,X}{Most,Fewest}Fn";
    if (i >= c->ntok)
        return fail(c, col_of(c, i), "malformed anchor expression: %s, got the end of the line", expect);
    const token_t *t = &c->tok[i];
    if (t->s[0] != '(')
        return fail(c, t->col, "malformed anchor expression '%s': %s", shown(t, buf), expect);
    /* The tokenizer guarantees the closing ')' is the last byte. */
    token_t part[3];
    int nparts = 0;
    int k = 1;
    while (k < t->len - 1) {
        if (isspace((unsigned char)t->s[k])) {
            k++;
            continue;
        }
        int start = k;
        while (k < t->len - 1 && !isspace((unsigned char)t->s[k]))
            k++;
        if (nparts == 3)
            break;
        part[nparts++] = (token_t){t->s + start, k - start, t->col + start};
    }
    if (nparts != 2)
        return fail(c, t->col, "malformed anchor expression '%s': %s", shown(t, buf), expect);
    char fn[32];
    if (part[0].len >= (int)sizeof fn)
        return fail(c, part[0].col, "malformed anchor expression '%s': %s", shown(t, buf), expect);
    memcpy(fn, part[0].s, part[0].len);
    fn[part[0].len] = '\0';
    if (cdsr_anchor_parse(fn, NULL) < 0) {
        char buf2[48];
        return fail(c, part[0].col, "malformed anchor expression '%s': unknown function '%s', %s", shown(t, buf),
                    shown(&part[0], buf2), expect);
    }
    if (!valid_name(&part[1]))
        return fail(c, part[1].col, "malformed anchor expression '%s': expected an entity name after %s",
                    shown(t, buf), fn);
    snprintf(out, CDSR_EXPR_MAX, "(%s %.*s)", fn, part[1].len, part[1].s);
    return 0;
}

static int st_boundary(ctx_t *c)
{
    if (c->current_region < 0)
        return fail(c, c->tok[0].col, "boundary before region: expected a 'region NAME TYPE' statement first");
    cdsr_world_region_t *r = &c->w->regions[c->current_region];
    if (r->nboundary >= CDSR_WORLD_MAX_BOUNDARY)
        return fail(c, c->tok[0].col, "too many boundary segments in region '%s' (at most %d)", r->name,
                    CDSR_WORLD_MAX_BOUNDARY);
    cdsr_world_boundary_t *b = &r->boundary[r->nboundary];
    if (get_anchor(c, 1, b->anchor_from) != 0 || get_anchor(c, 2, b->anchor_to) != 0 ||
        no_more(c, 3, "'boundary (ANCHOR) (ANCHOR)'") != 0)
        return -1;
    c->boundary_at[c->current_region][r->nboundary][0] = (where_t){c->line, c->tok[1].col};
    c->boundary_at[c->current_region][r->nboundary][1] = (where_t){c->line, c->tok[2].col};
    r->nboundary++;
    return 0;
}

static int st_annotation(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    if (w->nannotations >= CDSR_WORLD_MAX_ANNOTATIONS)
        return fail(c, c->tok[0].col, "too many annotations (at most %d)", CDSR_WORLD_MAX_ANNOTATIONS);
    cdsr_world_annotation_t *a = &w->annotations[w->nannotations];
    memset(a, 0, sizeof *a);
    if (get_name(c, 1, "the annotation's REGION_TYPE", a->region_type) != 0 ||
        get_name(c, 2, "the ANNOTATOR", a->annotator) != 0)
        return -1;
    for (int i = 0; i < w->nannotations; i++)
        if (strcmp(w->annotations[i].region_type, a->region_type) == 0 &&
            strcmp(w->annotations[i].annotator, a->annotator) == 0)
            return fail(c, c->tok[2].col, "duplicate annotation of %s by %s: already at line %d", a->region_type,
                        a->annotator, c->annotation_at[i].line);
    int next;
    if (get_polygon(c, 3, "the annotation", &a->polygon, &next) != 0 ||
        no_more(c, next, "'annotation REGION_TYPE ANNOTATOR X1 Y1 X2 Y2 ...'") != 0)
        return -1;
    c->annotation_at[w->nannotations++] = (where_t){c->line, c->tok[1].col};
    return 0;
}

static int statement(ctx_t *c)
{
    const token_t *k = &c->tok[0];
    char buf[48];
    if (c->types_only) {
        if (tok_is(k, "class"))
            return st_class(c);
        if (!tok_is(k, "type"))
            return fail(c, k->col,
                        "unexpected '%s': a type library holds only 'type NAME DEPTH WIDTH seen|unseen' and "
                        "'class KIND TYPE ...'",
                        shown(k, buf));
        return st_type(c);
    }
    cdsr_world_t *w = c->w;
    if (!c->have_room) {
        if (!tok_is(k, "room"))
            return fail(c, k->col, "expected 'room NAME' as the first statement, got '%s'", shown(k, buf));
        return st_single_name(c, "the room NAME", w->name, &c->have_room, &c->room_at, "room");
    }
    if (tok_is(k, "room"))
        return fail(c, k->col, "duplicate 'room' statement: already given at line %d (one room a file)",
                    c->room_at.line);
    if (tok_is(k, "kind"))
        return st_single_name(c, "the room's KIND", w->kind, &c->have_kind, &c->kind_at, "kind");
    if (tok_is(k, "entity"))
        return st_entity(c);
    if (tok_is(k, "outline"))
        return st_outline(c);
    if (tok_is(k, "door"))
        return st_door(c);
    if (tok_is(k, "wall"))
        return st_wall(c);
    if (tok_is(k, "type"))
        return st_type(c);
    if (tok_is(k, "object"))
        return st_object(c);
    if (tok_is(k, "group"))
        return st_group(c);
    if (tok_is(k, "start"))
        return st_start(c);
    if (tok_is(k, "waypoint"))
        return st_waypoint(c);
    if (tok_is(k, "region"))
        return st_region(c);
    if (tok_is(k, "boundary"))
        return st_boundary(c);
    if (tok_is(k, "annotation"))
        return st_annotation(c);
    return fail(c, k->col,
                "unknown statement '%s': expected room, kind, entity, outline, door, wall, type, object, group, "
                "start, waypoint, region, boundary or annotation",
                shown(k, buf));
}

/* Splits text into lines and feeds each statement. */
static int run(ctx_t *c, const char *text)
{
    const char *p = text;
    c->line = 0;
    while (*p) {
        c->line++;
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        if (len > MAX_LINE)
            return fail(c, MAX_LINE + 1, "line is longer than %d characters", MAX_LINE);
        if (tokenize(c, p, (int)len) != 0)
            return -1;
        if (c->ntok > 0 && statement(c) != 0)
            return -1;
        if (!nl)
            break;
        p = nl + 1;
    }
    return c->types_only ? 0 : cdsr_world_resolve(c);
}

cdsr_world_status_t cdsr_world_parse_with_types(const char *text, const char *name, const cdsr_world_types_t *types,
                                                cdsr_world_t **out, char *err)
{
    *out = NULL;
    err[0] = '\0';
    ctx_t *c = calloc(1, sizeof *c);
    cdsr_world_t *w = calloc(1, sizeof *w);
    cdsr_world_types_t *local = calloc(1, sizeof *local);
    if (!c || !w || !local) {
        free(c);
        free(w);
        free(local);
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s: out of memory", name);
        return CDSR_WORLD_ERR_IO;
    }
    c->name = name;
    c->err = err;
    c->w = w;
    c->lib = types;
    c->local = local;
    c->current_region = -1;
    snprintf(w->path, sizeof w->path, "%s", name);
    int rc = run(c, text);
    free(c);
    free(local);
    if (rc != 0) {
        free(w);
        return CDSR_WORLD_ERR_SYNTAX;
    }
    *out = w;
    return CDSR_WORLD_OK;
}

cdsr_world_status_t cdsr_world_types_parse(const char *text, const char *name, cdsr_world_types_t *out, char *err)
{
    err[0] = '\0';
    memset(out, 0, sizeof *out);
    ctx_t *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s: out of memory", name);
        return CDSR_WORLD_ERR_IO;
    }
    c->name = name;
    c->err = err;
    c->types_only = true;
    c->local = out;
    int rc = run(c, text);
    free(c);
    if (rc != 0) {
        memset(out, 0, sizeof *out);
        return CDSR_WORLD_ERR_SYNTAX;
    }
    return CDSR_WORLD_OK;
}
