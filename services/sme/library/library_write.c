/* Writing the library: atomic file replacement and teaching. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "library.h"
#include "fact.h"

/* mkdir -p: 0, or -1 with errno. */
static int make_dirs(const char *dir)
{
    char buf[CDSR_LIBRARY_PATH_MAX];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST)
                return -1;
            *p = c;
            if (c == '\0')
                break;
        }
    }
    struct stat st;
    if (stat(dir, &st) != 0)
        return -1;
    if (!S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

int cdsr_library_write_entry(const cdsr_library_t *lib, const cdsr_library_entry_t *e, char *err, size_t errlen)
{
    if (make_dirs(lib->dir) != 0) {
        snprintf(err, errlen, "%s: cannot make the library directory: %s", lib->dir, strerror(errno));
        return CDSR_LIBRARY_EIO;
    }
    char path[CDSR_LIBRARY_PATH_MAX + 80], tmp[CDSR_LIBRARY_PATH_MAX + 80];
    snprintf(path, sizeof path, "%s/%s.case", lib->dir, e->name);
    snprintf(tmp, sizeof tmp, "%s/.%s.case.tmp", lib->dir, e->name);
    cdsr_case_t c;
    if (cdsr_library_entry_case(e, NULL, &c) != 0) {
        cdsr_case_clear(&c);
        snprintf(err, errlen, "%s: the entry exceeds the case bounds", path);
        return CDSR_LIBRARY_ELIMIT;
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        snprintf(err, errlen, "%s: %s", tmp, strerror(errno));
        if (fd >= 0)
            close(fd);
        cdsr_case_clear(&c);
        return CDSR_LIBRARY_EIO;
    }
    fprintf(f, "; cdsr case library entry %s (format: data/library/README.md)\n", e->name);
    fprintf(f, "; the room's case, then its taught regions:");
    for (int i = 0; i < e->nregions; i++)
        fprintf(f, " %s", e->regions[i].type);
    fprintf(f, "\n");
    int bad = cdsr_case_write(&c, f);
    cdsr_case_clear(&c);
    /* The data must be on disk before the rename makes it the file, and the
     * rename must be on disk before we say it was written. */
    if (fflush(f) != 0 || fsync(fd) != 0)
        bad = -1;
    int saved = errno;
    if (fclose(f) != 0)
        bad = -1;
    if (bad != 0) {
        snprintf(err, errlen, "%s: write failed: %s", tmp, strerror(saved ? saved : errno));
        unlink(tmp);
        return CDSR_LIBRARY_EIO;
    }
    if (rename(tmp, path) != 0) {
        snprintf(err, errlen, "rename %s -> %s: %s", tmp, path, strerror(errno));
        unlink(tmp);
        return CDSR_LIBRARY_EIO;
    }
    int dfd = open(lib->dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0 || fsync(dfd) != 0) {
        snprintf(err, errlen, "%s: fsync of the directory failed: %s", lib->dir, strerror(errno));
        if (dfd >= 0)
            close(dfd);
        return CDSR_LIBRARY_EIO;
    }
    close(dfd);
    return CDSR_LIBRARY_OK;
}

/* Fills r from the taught facts; the region entity comes from the
 * regionType fact, else from the first boundarySegment. */
/* r: a region with room for CDSR_LIBRARY_MAX_SEGMENTS. */
static int region_from_facts(cdsr_library_region_t *r, const char *type, const char *const *facts, int nfacts,
                             char *msg, size_t msglen)
{
    memset(r->entity, 0, sizeof r->entity);
    memset(r->type, 0, sizeof r->type);
    r->nsegments = 0;
    if (!cdsr_fact_name_ok(type)) {
        snprintf(msg, msglen, "region type '%s' is not a name ([A-Za-z0-9_.-], 1..63 characters)", type);
        return CDSR_LIBRARY_EBAD;
    }
    strcpy(r->type, type);
    for (int i = 0; i < nfacts; i++) {
        cdsr_fact_parts_t p;
        char why[256];
        if (cdsr_fact_split(facts[i], &p, why, sizeof why) != 0) {
            snprintf(msg, msglen, "region fact %d: %s", i + 1, why);
            return CDSR_LIBRARY_EBAD;
        }
        bool is_type = strcmp(p.functor, "regionType") == 0, is_seg = strcmp(p.functor, "boundarySegment") == 0;
        if (!is_type && !is_seg) {
            snprintf(msg, msglen, "region fact %d: %s is neither regionType nor boundarySegment", i + 1, p.functor);
            return CDSR_LIBRARY_EBAD;
        }
        if ((is_type && p.nargs != 2) || (is_seg && p.nargs != 3) || p.args[0][0] == '(' ||
            strlen(p.args[0]) >= CDSR_LIBRARY_NAME_MAX) {
            snprintf(msg, msglen, "region fact %d: expected (regionType REGION TYPE) or (boundarySegment REGION FROM TO): %s",
                     i + 1, facts[i]);
            return CDSR_LIBRARY_EBAD;
        }
        if (r->entity[0] && strcmp(r->entity, p.args[0]) != 0) {
            snprintf(msg, msglen, "region fact %d: region %s, but the facts before are about %s", i + 1, p.args[0],
                     r->entity);
            return CDSR_LIBRARY_EBAD;
        }
        strcpy(r->entity, p.args[0]);
        if (is_type && strcmp(p.args[1], type) != 0) {
            snprintf(msg, msglen, "region fact %d: regionType %s, but the region taught is %s", i + 1, p.args[1], type);
            return CDSR_LIBRARY_EBAD;
        }
        if (is_seg) {
            if (r->nsegments >= CDSR_LIBRARY_MAX_SEGMENTS) {
                snprintf(msg, msglen, "more than %d boundary segments", CDSR_LIBRARY_MAX_SEGMENTS);
                return CDSR_LIBRARY_ELIMIT;
            }
            strcpy(r->seg[r->nsegments].from, p.args[1]);
            strcpy(r->seg[r->nsegments].to, p.args[2]);
            r->nsegments++;
        }
    }
    if (!r->entity[0]) {
        snprintf(msg, msglen, "no region facts: a region needs boundarySegment facts");
        return CDSR_LIBRARY_EBAD;
    }
    return CDSR_LIBRARY_OK;
}

/* Whether every anchor entity of r is in the room. */
/* out: room's anchors, outline and facts without its region facts (a room
 * case given by a teach may carry some; the library's regions are the
 * truth). Initialised here; the caller clears it. */
static int room_without_regions(const cdsr_case_t *room, cdsr_case_t *out)
{
    cdsr_case_init(out);
    strcpy(out->room, room->room);
    out->room_polygon = room->room_polygon;
    int rc = 0;
    for (int i = 0; i < room->nanchors && rc == 0; i++)
        rc = cdsr_case_add_anchor(out, room->anchors[i].entity, room->anchors[i].function, room->anchors[i].point);
    for (int i = 0; i < room->nfacts && rc == 0; i++) {
        const char *t = room->facts[i].text;
        if (strncmp(t, "(regionType ", 12) == 0 || strncmp(t, "(boundarySegment ", 17) == 0)
            continue;
        rc = cdsr_case_add_fact(out, t, room->facts[i].has_strength, room->facts[i].strength);
    }
    return rc;
}

/* A teach's working cases (each holds a room polygon, ~4 KB), on the heap;
 * its entries borrow cases. */
typedef struct {
    cdsr_case_t roomonly, all, fit;
    cdsr_library_entry_t draft, probe, tmp;
} teach_work_t;

static bool region_fits(const cdsr_library_region_t *r, const cdsr_case_t *room, teach_work_t *w)
{
    char err[CDSR_LIBRARY_ERROR_MAX];
    cdsr_case_init(&w->fit);
    bool ok = false;
    /* Reuse the loader's checks: a case of the room plus this region. */
    w->tmp = (cdsr_library_entry_t){.room = (cdsr_case_t *)room, .nregions = 1, .regions = (cdsr_library_region_t *)r};
    if (cdsr_library_entry_case(&w->tmp, NULL, &w->fit) == 0)
        ok = cdsr_library_entry_from_case(&w->probe, "probe", &w->fit, err, sizeof err) == 0;
    if (ok)
        cdsr_library_entry_free(&w->probe);
    cdsr_case_clear(&w->fit);
    return ok;
}

static int teach(cdsr_library_t *lib, const char *name, const cdsr_case_t *room, const char *type,
                 const char *const *facts, int nfacts, char *msg, size_t msglen, teach_work_t *w)
{
    if (!cdsr_fact_name_ok(name)) {
        snprintf(msg, msglen, "room name '%s' is not a name ([A-Za-z0-9_.-], 1..63 characters)", name);
        return CDSR_LIBRARY_EBAD;
    }
    cdsr_library_region_buf_t *rb = malloc(sizeof *rb);
    if (!rb) {
        snprintf(msg, msglen, "out of memory");
        return CDSR_LIBRARY_ELIMIT;
    }
    cdsr_library_region_t *r = cdsr_library_region_buf_init(rb);
    int rc = region_from_facts(r, type, facts, nfacts, msg, msglen);
    cdsr_library_entry_t *old = NULL;
    for (int i = 0; i < lib->nentries; i++)
        if (strcmp(lib->entries[i]->name, name) == 0)
            old = lib->entries[i];
    bool replaced = old && cdsr_library_entry_region(old, type);
    if (rc == 0 && old && cdsr_library_entry_wake(old) != 0) {
        snprintf(msg, msglen, "out of memory");
        rc = CDSR_LIBRARY_ELIMIT;
    }
    if (rc == 0 && !room && !old) {
        snprintf(msg, msglen, "room %s is not in the library and no room case was given", name);
        rc = CDSR_LIBRARY_ENOROOM;
    }
    if (rc != 0) {
        free(rb);
        return rc;
    }
    /* Build the new entry as a case: the room (new or old) without region
     * facts, the old regions except the one replaced, the new region.
     * Parsing it back runs every check the loader runs. */
    cdsr_case_t *roomonly = &w->roomonly;
    if (room_without_regions(room ? room : old->room, roomonly) != 0) {
        cdsr_case_clear(roomonly);
        free(rb);
        snprintf(msg, msglen, "the room's case exceeds the case bounds");
        return CDSR_LIBRARY_ELIMIT;
    }
    cdsr_library_region_t *kept = calloc(CDSR_LIBRARY_MAX_REGIONS, sizeof *kept);
    char dropped[512] = "";
    if (!kept) {
        cdsr_case_clear(roomonly);
        free(rb);
        snprintf(msg, msglen, "out of memory");
        return CDSR_LIBRARY_ELIMIT;
    }
    int nkept = 0;
    if (old) {
        for (int i = 0; i < old->nregions; i++) {
            const cdsr_library_region_t *o = &old->regions[i];
            if (strcmp(o->type, type) == 0)
                continue;
            if (room && !region_fits(o, roomonly, w)) {
                size_t len = strlen(dropped);
                snprintf(dropped + len, sizeof dropped - len, " %s", o->type);
                continue;
            }
            kept[nkept] = *o;
            /* The new region's entity must stay unique in the room. */
            if (strcmp(kept[nkept].entity, r->entity) == 0) {
                cdsr_case_clear(roomonly);
                free(kept);
                free(rb);
                snprintf(msg, msglen, "region entity %s already names the room's %s region", o->entity, o->type);
                return CDSR_LIBRARY_EBAD;
            }
            nkept++;
        }
    }
    /* A taught region is never lost silently: a new room case that lacks
     * an old region's anchors refuses the teach, and the file stays. */
    if (dropped[0] || nkept >= CDSR_LIBRARY_MAX_REGIONS) {
        if (dropped[0])
            snprintf(msg, msglen,
                     "the new room case of %s lacks the anchors of its taught regions:%s; teach them again "
                     "without a room case, or remove them from %s first",
                     name, dropped, name);
        else
            snprintf(msg, msglen, "room %s already has %d region types", name, CDSR_LIBRARY_MAX_REGIONS);
        cdsr_case_clear(roomonly);
        free(kept);
        free(rb);
        return dropped[0] ? CDSR_LIBRARY_EBAD : CDSR_LIBRARY_ELIMIT;
    }
    /* The kept regions share the old entry's segments, the new one rb's. */
    kept[nkept++] = *r;
    w->draft = (cdsr_library_entry_t){.room = roomonly, .nregions = nkept, .regions = kept};
    cdsr_case_t *all = &w->all;
    rc = cdsr_library_entry_case(&w->draft, NULL, all);
    cdsr_case_clear(roomonly);
    free(kept);
    free(rb);
    if (rc != 0) {
        cdsr_case_clear(all);
        snprintf(msg, msglen, "the room's case exceeds the case bounds");
        return CDSR_LIBRARY_ELIMIT;
    }
    cdsr_library_entry_t *e = calloc(1, sizeof *e);
    if (!e) {
        cdsr_case_clear(all);
        snprintf(msg, msglen, "out of memory");
        return CDSR_LIBRARY_ELIMIT;
    }
    rc = cdsr_library_entry_from_case(e, name, all, msg, msglen);
    cdsr_case_clear(all);
    cdsr_library_entry_wake(e); /* awake, and the latest woken */
    if (rc == 0)
        rc = cdsr_library_write_entry(lib, e, msg, msglen);
    if (rc != 0) {
        if (e->regions)
            cdsr_library_entry_free(e);
        free(e);
        return rc;
    }
    /* Written: now the library in memory follows. */
    int at = -1;
    for (int i = 0; i < lib->nentries; i++)
        if (strcmp(lib->entries[i]->name, name) == 0)
            at = i;
    if (at >= 0) {
        cdsr_library_entry_free(lib->entries[at]);
        free(lib->entries[at]);
        lib->entries[at] = e;
    } else {
        cdsr_library_entry_t **p = lib->nentries < CDSR_LIBRARY_MAX_ENTRIES
                                       ? realloc(lib->entries, (size_t)(lib->nentries + 1) * sizeof *p)
                                       : NULL;
        if (!p) {
            cdsr_library_entry_free(e);
            free(e);
            snprintf(msg, msglen, "written, but the library is full (%d entries) or out of memory",
                     CDSR_LIBRARY_MAX_ENTRIES);
            return CDSR_LIBRARY_ELIMIT;
        }
        lib->entries = p;
        int k = lib->nentries++;
        while (k > 0 && strcmp(lib->entries[k - 1]->name, name) > 0) {
            lib->entries[k] = lib->entries[k - 1];
            k--;
        }
        lib->entries[k] = e;
    }
    cdsr_library_touch(lib);
    snprintf(msg, msglen, "%s %s region %s of %s (%d segments)", replaced ? "replaced" : "added", type,
             e->regions[e->nregions - 1].entity, name, e->regions[e->nregions - 1].nsegments);
    return CDSR_LIBRARY_OK;
}

int cdsr_library_teach(cdsr_library_t *lib, const char *name, const cdsr_case_t *room, const char *type,
                       const char *const *facts, int nfacts, char *msg, size_t msglen)
{
    teach_work_t *w = malloc(sizeof *w);
    if (!w) {
        snprintf(msg, msglen, "out of memory");
        return CDSR_LIBRARY_ELIMIT;
    }
    int rc = teach(lib, name, room, type, facts, nfacts, msg, msglen, w);
    free(w);
    return rc;
}
