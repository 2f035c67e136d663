#include "library.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "fact.h"

/* Generations are unique across libraries and frees, so a cache keyed by
 * one never mistakes a new library for an old one. */
static long next_generation(void)
{
    static long g;
    return ++g;
}

void cdsr_library_init(cdsr_library_t *lib)
{
    memset(lib, 0, sizeof *lib);
    lib->generation = next_generation();
}

void cdsr_library_entry_free(cdsr_library_entry_t *e)
{
    if (e->room)
        cdsr_case_clear(e->room);
    free(e->room);
    e->room = NULL;
    cdsr_case_pack_free(e->packed);
    free(e->packed_segs);
    e->packed = NULL;
    e->packed_segs = NULL;
    e->asleep = false;
    free(e->regions);
    free(e->segs);
    e->regions = NULL;
    e->segs = NULL;
    e->nregions = 0;
}

cdsr_library_region_t *cdsr_library_region_buf_init(cdsr_library_region_buf_t *b)
{
    memset(&b->r, 0, sizeof b->r);
    b->r.seg = b->seg;
    return &b->r;
}

void cdsr_library_region_copy(cdsr_library_region_t *dst, const cdsr_library_region_t *src)
{
    if (dst == src)
        return;
    memcpy(dst->entity, src->entity, sizeof dst->entity);
    memcpy(dst->type, src->type, sizeof dst->type);
    dst->nsegments = src->nsegments;
    memmove(dst->seg, src->seg, (size_t)src->nsegments * sizeof *dst->seg);
}

static int segment_count(const cdsr_library_entry_t *e)
{
    int n = 0;
    for (int i = 0; i < e->nregions; i++)
        n += e->regions[i].nsegments;
    return n;
}

size_t cdsr_library_entry_bytes(const cdsr_library_entry_t *e)
{
    if (e->asleep)
        return 0;
    return sizeof *e->room + cdsr_case_bytes(e->room) + (e->segs ? (size_t)segment_count(e) * sizeof *e->segs : 0);
}

/* A sleeping entry's segments: their texts, "from\0to\0" each in order,
 * deflated (zlib: about 40 a room, 2 KB of text in about 0.3, for the
 * 10 KB of their structs). */
struct cdsr_library_segs_pack {
    size_t raw_bytes, zbytes;
    unsigned char data[];
};

/* NULL out of memory. */
static cdsr_library_segs_pack_t *pack_segments(const cdsr_library_entry_t *e)
{
    size_t bytes = 1;
    for (int i = 0; i < e->nregions; i++)
        for (int k = 0; k < e->regions[i].nsegments; k++)
            bytes += strlen(e->regions[i].seg[k].from) + strlen(e->regions[i].seg[k].to) + 2;
    char *text = malloc(bytes), *at = text;
    uLongf zbytes = compressBound(bytes);
    cdsr_library_segs_pack_t *p = text ? malloc(sizeof *p + zbytes) : NULL;
    if (!p) {
        free(text);
        return NULL;
    }
    for (int i = 0; i < e->nregions; i++)
        for (int k = 0; k < e->regions[i].nsegments; k++) {
            at = stpcpy(at, e->regions[i].seg[k].from) + 1;
            at = stpcpy(at, e->regions[i].seg[k].to) + 1;
        }
    *at = '\0';
    int rc = compress2(p->data, &zbytes, (const Bytef *)text, bytes, Z_DEFAULT_COMPRESSION);
    free(text);
    if (rc != Z_OK) {
        free(p);
        return NULL;
    }
    cdsr_library_segs_pack_t *cut = realloc(p, sizeof *p + zbytes);
    p = cut ? cut : p;
    p->raw_bytes = bytes;
    p->zbytes = zbytes;
    return p;
}

static int unpack_segments(cdsr_library_entry_t *e)
{
    const cdsr_library_segs_pack_t *p = e->packed_segs;
    cdsr_library_segment_t *segs = malloc(((size_t)segment_count(e) + 1) * sizeof *segs);
    char *text = malloc(p->raw_bytes);
    uLongf n = p->raw_bytes;
    if (!segs || !text || uncompress((Bytef *)text, &n, p->data, p->zbytes) != Z_OK || n != p->raw_bytes) {
        free(segs);
        free(text);
        return -1;
    }
    const char *at = text;
    for (int i = 0, k = 0; i < e->nregions; i++) {
        e->regions[i].seg = segs + k;
        for (int j = 0; j < e->regions[i].nsegments; j++, k++) {
            strcpy(segs[k].from, at);
            at += strlen(at) + 1;
            strcpy(segs[k].to, at);
            at += strlen(at) + 1;
        }
    }
    free(text);
    e->segs = segs;
    return 0;
}

/* The clock of wakes: atomic, as readers on several threads may wake
 * the same awake entries (only rest, between requests, puts to sleep). */
static long wake_clock(void)
{
    static long clock;
    return __atomic_add_fetch(&clock, 1, __ATOMIC_RELAXED);
}

int cdsr_library_entry_wake(cdsr_library_entry_t *e)
{
    if (e->asleep) {
        cdsr_case_t *room = malloc(sizeof *room);
        if (!room || cdsr_case_unpack(e->packed, room) != 0) {
            free(room);
            return -1;
        }
        if (e->packed_segs && unpack_segments(e) != 0) {
            cdsr_case_clear(room);
            free(room);
            return -1;
        }
        e->room = room;
        e->asleep = false;
    }
    __atomic_store_n(&e->woken, wake_clock(), __ATOMIC_RELAXED);
    return 0;
}

/* Sleeping keeps the regions' names; their segments sleep too when the
 * entry owns them (an entry put together by hand keeps its own). */
static int entry_sleep(cdsr_library_entry_t *e)
{
    if (!e->packed && !(e->packed = cdsr_case_pack(e->room)))
        return -1;
    if (e->segs && !e->packed_segs && !(e->packed_segs = pack_segments(e)))
        return -1;
    if (e->segs) {
        free(e->segs);
        e->segs = NULL;
        for (int i = 0; i < e->nregions; i++)
            e->regions[i].seg = NULL;
    }
    cdsr_case_clear(e->room);
    free(e->room);
    e->room = NULL;
    e->asleep = true;
    return 0;
}

void cdsr_library_rest(const cdsr_library_t *lib)
{
    if (lib->awake_budget == 0)
        return;
    size_t awake = 0;
    for (int i = 0; i < lib->nentries; i++)
        awake += cdsr_library_entry_bytes(lib->entries[i]);
    while (awake > lib->awake_budget) {
        cdsr_library_entry_t *oldest = NULL;
        for (int i = 0; i < lib->nentries; i++) {
            cdsr_library_entry_t *e = lib->entries[i];
            if (!e->asleep && (!oldest || e->woken < oldest->woken))
                oldest = e;
        }
        size_t bytes = oldest ? cdsr_library_entry_bytes(oldest) : 0;
        if (!oldest || entry_sleep(oldest) != 0)
            return;
        awake -= bytes;
    }
}

void cdsr_library_free(cdsr_library_t *lib)
{
    for (int i = 0; i < lib->nentries; i++) {
        cdsr_library_entry_free(lib->entries[i]);
        free(lib->entries[i]);
    }
    free(lib->entries);
    cdsr_library_init(lib);
}

/* The length of name without a copy's suffix. */
static size_t room_stem_len(const char *name)
{
    size_t n = strlen(name);
    static const char mirror[] = "-mirror";
    size_t m = sizeof mirror - 1;
    if (n > m && strcmp(name + n - m, mirror) == 0) return n - m;
    size_t d = n;
    while (d > 0 && name[d - 1] >= '0' && name[d - 1] <= '9') d--;
    if (d < n && d > 4 && strncmp(name + d - 4, "-rot", 4) == 0) return d - 4;
    return n;
}

bool cdsr_library_same_room(const char *a, const char *b)
{
    size_t na = room_stem_len(a), nb = room_stem_len(b);
    return na == nb && strncmp(a, b, na) == 0;
}

const cdsr_library_entry_t *cdsr_library_find(const cdsr_library_t *lib, const char *name)
{
    for (int i = 0; i < lib->nentries; i++)
        if (strcmp(lib->entries[i]->name, name) == 0)
            return lib->entries[i];
    return NULL;
}

const cdsr_library_region_t *cdsr_library_entry_region(const cdsr_library_entry_t *e, const char *type)
{
    for (int i = 0; i < e->nregions; i++)
        if (strcmp(e->regions[i].type, type) == 0)
            return &e->regions[i];
    return NULL;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(const char *const *)a, *(const char *const *)b); }

bool cdsr_library_region_drawn(const cdsr_library_region_t *r)
{
    size_t n = strlen(r->entity), k = strlen(CDSR_LIBRARY_DRAWN_SUFFIX);
    return n > k && strcmp(r->entity + n - k, CDSR_LIBRARY_DRAWN_SUFFIX) == 0;
}

int cdsr_library_entry_teachings(const cdsr_library_entry_t *e, const char *type, const cdsr_library_region_t **out,
                                 int max)
{
    int n = 0;
    for (int i = 0; i < e->nregions; i++)
        if (strcmp(e->regions[i].type, type) == 0) {
            if (n < max)
                out[n] = &e->regions[i];
            n++;
        }
    return n;
}

int cdsr_library_types(const cdsr_library_t *lib, const char **types, int max)
{
    int n = 0, cap = 0;
    const char **all = NULL;
    for (int i = 0; i < lib->nentries; i++)
        for (int j = 0; j < lib->entries[i]->nregions; j++) {
            if (n == cap) {
                cap = cap ? 2 * cap : 64;
                const char **p = realloc(all, (size_t)cap * sizeof *all);
                if (!p) {
                    free(all);
                    return 0;
                }
                all = p;
            }
            all[n++] = lib->entries[i]->regions[j].type;
        }
    if (n > 0)
        qsort(all, (size_t)n, sizeof *all, cmp_str);
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (i > 0 && strcmp(all[i], all[i - 1]) == 0)
            continue;
        if (k < max)
            types[k] = all[i];
        k++;
    }
    free(all);
    return k;
}

/* Whether the room case has entity: in its anchor table, or as a symbol of
 * one of its facts (a hand-written case may have no anchors). */
static bool case_has_entity(const cdsr_case_t *c, const char *entity)
{
    if (strcmp(c->room, entity) == 0)
        return true;
    for (int i = 0; i < c->nanchors; i++)
        if (strcmp(c->anchors[i].entity, entity) == 0)
            return true;
    size_t n = strlen(entity);
    for (int i = 0; i < c->nfacts; i++) {
        const char *t = c->facts[i].text;
        for (const char *p = strstr(t, entity); p; p = strstr(p + 1, entity)) {
            char before = p > t ? p[-1] : ' ', after = p[n];
            if ((before == ' ' || before == '(') && (after == ' ' || after == ')'))
                return true;
        }
    }
    return false;
}

/* Checks a region against its room: names, segment count, anchors. */
static int check_region(const cdsr_library_region_t *r, const cdsr_case_t *room, char *err, size_t errlen)
{
    if (!cdsr_fact_name_ok(r->type)) {
        snprintf(err, errlen, "region type '%s' is not a name ([A-Za-z0-9_.-], 1..63 characters)", r->type);
        return CDSR_LIBRARY_EBAD;
    }
    if (!cdsr_fact_name_ok(r->entity)) {
        snprintf(err, errlen, "region entity '%s' is not a name", r->entity);
        return CDSR_LIBRARY_EBAD;
    }
    if (r->nsegments < 2) {
        snprintf(err, errlen, "region %s (%s) has %d boundarySegment facts: at least 2 are needed for an area",
                 r->entity, r->type, r->nsegments);
        return CDSR_LIBRARY_EBAD;
    }
    for (int i = 0; i < r->nsegments; i++) {
        const char *ends[2] = {r->seg[i].from, r->seg[i].to};
        for (int k = 0; k < 2; k++) {
            char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
            if (cdsr_fact_anchor(ends[k], fn, ent, sizeof fn) != 0) {
                snprintf(err, errlen,
                         "region %s segment %d: '%s' is not an anchor expression (FUNCTION ENTITY) with a function "
                         "{X,Y}{Max,Min,Mid}{Y,X}{Most,Fewest}Fn",
                         r->entity, i + 1, ends[k]);
                return CDSR_LIBRARY_EBAD;
            }
            if (!case_has_entity(room, ent)) {
                snprintf(err, errlen, "region %s segment %d: anchor entity %s is not in the room's case", r->entity,
                         i + 1, ent);
                return CDSR_LIBRARY_EBAD;
            }
        }
    }
    return CDSR_LIBRARY_OK;
}

static cdsr_library_region_t *find_region_by_entity(cdsr_library_entry_t *e, const char *entity)
{
    for (int i = 0; i < e->nregions; i++)
        if (strcmp(e->regions[i].entity, entity) == 0)
            return &e->regions[i];
    return NULL;
}

/* Room for the regions c's regionType facts name (at most
 * CDSR_LIBRARY_MAX_REGIONS; more are refused below), and no more: a
 * library keeps a thousand rooms as long as it runs. */
static int alloc_regions(cdsr_library_entry_t *e, const cdsr_case_t *c)
{
    int n = 0;
    for (int i = 0; i < c->nfacts && n < CDSR_LIBRARY_MAX_REGIONS; i++)
        if (cdsr_fact_functor_is(c->facts[i].text, "regionType"))
            n++;
    if (n < 1)
        n = 1;
    if (!e->regions)
        e->regions = malloc((size_t)n * sizeof *e->regions);
    e->regions_cap = n;
    return e->regions ? 0 : -1;
}

/* The regions counted their segments: one block for them all, each
 * region's seg its part, the counts back to 0 for the filling pass. */
static int place_segments(cdsr_library_entry_t *e)
{
    int total = 0;
    for (int i = 0; i < e->nregions; i++)
        total += e->regions[i].nsegments;
    e->segs = malloc(((size_t)total + 1) * sizeof *e->segs);
    if (!e->segs)
        return -1;
    for (int i = 0, at = 0; i < e->nregions; i++) {
        e->regions[i].seg = e->segs + at;
        at += e->regions[i].nsegments;
        e->regions[i].nsegments = 0;
    }
    return 0;
}

/* Where fact i is: its line in the file it was read from, else its index. */
static const char *fact_at(const cdsr_case_fact_t *f, int i, char at[32])
{
    if (f->line > 0)
        snprintf(at, 32, "line %d", f->line);
    else
        snprintf(at, 32, "fact %d", i + 1);
    return at;
}

int cdsr_library_entry_from_case(cdsr_library_entry_t *e, const char *name, const cdsr_case_t *c, char *err,
                                 size_t errlen)
{
    memset(e, 0, sizeof *e);
    if (!cdsr_fact_name_ok(name)) {
        snprintf(err, errlen, "library entry name '%s' is not a name ([A-Za-z0-9_.-], 1..63 characters)", name);
        return CDSR_LIBRARY_EBAD;
    }
    strcpy(e->name, name);
    e->version = next_generation();
    if ((e->room = malloc(sizeof *e->room)))
        cdsr_case_init(e->room);
    if (!e->room || alloc_regions(e, c) != 0) {
        cdsr_library_entry_free(e);
        snprintf(err, errlen, "out of memory");
        return CDSR_LIBRARY_ELIMIT;
    }
    strcpy(e->room->room, c->room);
    e->room->room_polygon = c->room_polygon;
    int rc = CDSR_LIBRARY_OK;
    for (int i = 0; i < c->nanchors && rc == 0; i++)
        if (cdsr_case_add_anchor(e->room, c->anchors[i].entity, c->anchors[i].function, c->anchors[i].point) != 0) {
            snprintf(err, errlen, "anchor %d: too many anchors", i + 1);
            rc = CDSR_LIBRARY_ELIMIT;
        }
    /* Passes: the room's facts; regionType facts name the regions; the
     * boundarySegment facts (anywhere in the case) are counted for each
     * region, so that one block holds every region's segments, exactly;
     * then added to theirs in order. */
    for (int pass = 0; pass < 4 && rc == 0; pass++) {
        if (pass == 3 && place_segments(e) != 0) {
            snprintf(err, errlen, "out of memory");
            rc = CDSR_LIBRARY_ELIMIT;
            break;
        }
        for (int i = 0; i < c->nfacts && rc == 0; i++) {
            const cdsr_case_fact_t *f = &c->facts[i];
            bool region_fact = cdsr_fact_is_region(f->text);
            cdsr_fact_parts_t parts;
            char why[256], at[32];
            if (pass == 0 && region_fact)
                continue;
            if (pass > 0 && !region_fact)
                continue;
            if (region_fact && cdsr_fact_split(f->text, &parts, why, sizeof why) != 0) {
                snprintf(err, errlen, "%s: %s", fact_at(f, i, at), why);
                rc = CDSR_LIBRARY_EBAD;
                break;
            }
            if (pass == 0) {
                if (cdsr_case_add_fact(e->room, f->text, f->has_strength, f->strength) != 0) {
                    snprintf(err, errlen, "%s: too many facts", fact_at(f, i, at));
                    rc = CDSR_LIBRARY_ELIMIT;
                }
            } else if (pass == 1 && strcmp(parts.functor, "regionType") == 0) {
                if (parts.nargs != 2 || parts.args[0][0] == '(' || parts.args[1][0] == '(') {
                    snprintf(err, errlen, "%s: expected (regionType REGION TYPE): %s", fact_at(f, i, at), f->text);
                    rc = CDSR_LIBRARY_EBAD;
                } else if (find_region_by_entity(e, parts.args[0])) {
                    snprintf(err, errlen, "%s: a second region %s", fact_at(f, i, at), parts.args[0]);
                    rc = CDSR_LIBRARY_EBAD;
                } else if (e->nregions >= CDSR_LIBRARY_MAX_REGIONS || e->nregions >= e->regions_cap) {
                    snprintf(err, errlen, "%s: more than %d regions", fact_at(f, i, at), CDSR_LIBRARY_MAX_REGIONS);
                    rc = CDSR_LIBRARY_ELIMIT;
                } else if (strlen(parts.args[0]) >= CDSR_LIBRARY_NAME_MAX ||
                           strlen(parts.args[1]) >= CDSR_LIBRARY_NAME_MAX) {
                    snprintf(err, errlen, "%s: region name or type longer than %d characters", fact_at(f, i, at),
                             CDSR_LIBRARY_NAME_MAX - 1);
                    rc = CDSR_LIBRARY_EBAD;
                } else {
                    cdsr_library_region_t *r = &e->regions[e->nregions++];
                    r->nsegments = 0;
                    r->seg = NULL;
                    strcpy(r->entity, parts.args[0]);
                    strcpy(r->type, parts.args[1]);
                }
            } else if (pass >= 2 && strcmp(parts.functor, "boundarySegment") == 0) {
                cdsr_library_region_t *r = parts.nargs == 3 ? find_region_by_entity(e, parts.args[0]) : NULL;
                if (parts.nargs != 3) {
                    snprintf(err, errlen, "%s: expected (boundarySegment REGION FROM TO): %s", fact_at(f, i, at), f->text);
                    rc = CDSR_LIBRARY_EBAD;
                } else if (!r) {
                    snprintf(err, errlen, "%s: region %s has no regionType fact", fact_at(f, i, at), parts.args[0]);
                    rc = CDSR_LIBRARY_EBAD;
                } else if (r->nsegments >= CDSR_LIBRARY_MAX_SEGMENTS) {
                    snprintf(err, errlen, "%s: region %s has more than %d boundary segments", fact_at(f, i, at), r->entity,
                             CDSR_LIBRARY_MAX_SEGMENTS);
                    rc = CDSR_LIBRARY_ELIMIT;
                } else if (pass == 2) {
                    r->nsegments++;
                } else {
                    /* cdsr_fact_split bounds each argument by CDSR_FACT_ARG_MAX. */
                    strcpy(r->seg[r->nsegments].from, parts.args[1]);
                    strcpy(r->seg[r->nsegments].to, parts.args[2]);
                    r->nsegments++;
                }
            }
        }
    }
    for (int i = 0; i < e->nregions && rc == 0; i++)
        rc = check_region(&e->regions[i], e->room, err, errlen);
    if (rc != 0)
        cdsr_library_entry_free(e);
    else
        cdsr_case_compact(e->room); /* a library keeps its rooms as long as it runs */
    return rc;
}

static int add_region_facts(const cdsr_library_region_t *r, cdsr_case_t *out)
{
    char buf[CDSR_CASE_FACT_MAX];
    snprintf(buf, sizeof buf, "(regionType %s %s)", r->entity, r->type);
    if (cdsr_case_add_fact(out, buf, false, 0) != 0)
        return -1;
    for (int i = 0; i < r->nsegments; i++) {
        int n = snprintf(buf, sizeof buf, "(boundarySegment %s %s %s)", r->entity, r->seg[i].from, r->seg[i].to);
        if (n < 0 || (size_t)n >= sizeof buf || cdsr_case_add_fact(out, buf, false, 0) != 0)
            return -1;
    }
    return 0;
}

int cdsr_library_entry_case(const cdsr_library_entry_t *e, const cdsr_library_region_t *region, cdsr_case_t *out)
{
    cdsr_case_init(out);
    if (e->asleep)
        return -1; /* a reader that did not wake it: never a case without its facts */
    const cdsr_case_t *room = e->room;
    strcpy(out->room, room->room);
    out->room_polygon = room->room_polygon;
    for (int i = 0; i < room->nanchors; i++)
        if (cdsr_case_add_anchor(out, room->anchors[i].entity, room->anchors[i].function, room->anchors[i].point) != 0)
            return -1;
    for (int i = 0; i < room->nfacts; i++)
        if (cdsr_case_add_fact(out, room->facts[i].text, room->facts[i].has_strength, room->facts[i].strength) != 0)
            return -1;
    for (int i = 0; i < e->nregions; i++)
        if ((!region || region == &e->regions[i]) && add_region_facts(&e->regions[i], out) != 0)
            return -1;
    return 0;
}

static int by_name(const void *a, const void *b)
{
    const cdsr_library_entry_t *const *x = a, *const *y = b;
    return strcmp((*x)->name, (*y)->name);
}

static int insert_entry(cdsr_library_t *lib, cdsr_library_entry_t *e)
{
    if (lib->nentries >= CDSR_LIBRARY_MAX_ENTRIES)
        return -1;
    cdsr_library_entry_t **p = realloc(lib->entries, (size_t)(lib->nentries + 1) * sizeof *p);
    if (!p)
        return -1;
    lib->entries = p;
    lib->entries[lib->nentries++] = e;
    lib->generation = next_generation();
    qsort(lib->entries, (size_t)lib->nentries, sizeof *lib->entries, by_name);
    return 0;
}

void cdsr_library_touch(cdsr_library_t *lib) { lib->generation = next_generation(); }

int cdsr_library_load(cdsr_library_t *lib, const char *dir, char *err, size_t errlen)
{
    size_t budget = lib->awake_budget;
    cdsr_library_free(lib);
    lib->awake_budget = budget;
    if (strlen(dir) >= sizeof lib->dir - CDSR_LIBRARY_NAME_MAX - 16) {
        snprintf(err, errlen, "library directory path too long");
        return CDSR_LIBRARY_EBAD;
    }
    strcpy(lib->dir, dir);
    DIR *d = opendir(dir);
    if (!d) {
        if (errno == ENOENT)
            return CDSR_LIBRARY_OK;
        snprintf(err, errlen, "%s: %s", dir, strerror(errno));
        return CDSR_LIBRARY_EIO;
    }
    int rc = CDSR_LIBRARY_OK;
    struct dirent *de;
    while (rc == 0 && (de = readdir(d)) != NULL) {
        const char *fn = de->d_name;
        size_t n = strlen(fn);
        char path[CDSR_LIBRARY_PATH_MAX + 300];
        snprintf(path, sizeof path, "%s/%s", dir, fn);
        if (fn[0] == '.') {
            /* A write interrupted before its rename. */
            if (n > 4 && strcmp(fn + n - 4, ".tmp") == 0)
                unlink(path);
            continue;
        }
        if (n <= 5 || strcmp(fn + n - 5, ".case") != 0)
            continue;
        char name[CDSR_LIBRARY_NAME_MAX];
        if (n - 5 >= sizeof name) {
            snprintf(err, errlen, "%s: file name too long for a library entry", path);
            rc = CDSR_LIBRARY_EBAD;
            break;
        }
        memcpy(name, fn, n - 5);
        name[n - 5] = '\0';
        cdsr_case_t c;
        cdsr_case_init(&c);
        char why[CDSR_CASE_ERROR_MAX];
        if (cdsr_case_load(&c, path, why) != 0) {
            snprintf(err, errlen, "%s", why);
            rc = CDSR_LIBRARY_EBAD;
        } else {
            cdsr_library_entry_t *e = calloc(1, sizeof *e);
            char why2[CDSR_LIBRARY_ERROR_MAX];
            int r = e ? cdsr_library_entry_from_case(e, name, &c, why2, sizeof why2) : CDSR_LIBRARY_ELIMIT;
            if (r == 0 && e->nregions == 0) {
                /* A torn or emptied file is not a taught room. */
                snprintf(why2, sizeof why2, "no taught region (%d facts): not a library entry", c.nfacts);
                cdsr_library_entry_free(e);
                r = CDSR_LIBRARY_EBAD;
            }
            if (r != 0) {
                snprintf(err, errlen, "%s: %s", path, e ? why2 : "out of memory");
                free(e);
                rc = r;
            } else if (insert_entry(lib, e) != 0) {
                snprintf(err, errlen, "%s: more than %d library entries", path, CDSR_LIBRARY_MAX_ENTRIES);
                cdsr_library_entry_free(e);
                free(e);
                rc = CDSR_LIBRARY_ELIMIT;
            } else {
                /* Loaded awake: the rooms beyond the budget sleep as they come,
                 * never all unpacked at once. */
                cdsr_library_entry_wake(e);
                cdsr_library_rest(lib);
            }
        }
        cdsr_case_clear(&c);
    }
    closedir(d);
    if (rc != 0) {
        char keep[CDSR_LIBRARY_PATH_MAX];
        strcpy(keep, lib->dir);
        cdsr_library_free(lib);
        strcpy(lib->dir, keep);
        lib->awake_budget = budget;
    }
    return rc;
}
