/* The evaluation's bases (protocol.h): a library of the taught rooms, each
 * its perceived case plus its taught regions restated on that case's
 * entities, passed through library files as cdsr-sme would read them. */
#include "protocol.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "services/qsr/qsr.h"
#include "services/sme/transfer/encode_world.h"

static int by_entry_name(const void *a, const void *b)
{
    const cdsr_library_entry_t *const *x = a, *const *y = b;
    return strcmp((*x)->name, (*y)->name);
}

static void note_base(cdsr_eval_room_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note_base(cdsr_eval_room_t *r, const char *fmt, ...)
{
    size_t len = strlen(r->base_notes);
    if (len + 3 >= sizeof r->base_notes) return;
    if (len) {
        strcpy(r->base_notes + len, "; ");
        len += 2;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->base_notes + len, sizeof r->base_notes - len, fmt, ap);
    va_end(ap);
}

/* The room as a target perceives it, plus its taught regions restated on
 * that case's entities (cdsr-library's rule, cdsr_qsr_add_perceived_regions),
 * so a base speaks the vocabulary of the targets: by hand, from the
 * drawings, or both (each type taught twice). */
static int base_case(cdsr_eval_room_t *r, cdsr_case_t *c, bool hand, bool drawn)
{
    if (cdsr_case_copy(c, &r->target) != 0) return -1;
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);   /* as the target case was made (source.h) */
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(r->map);
    char notes[CDSR_EVAL_ERROR_MAX], qerr[CDSR_QSR_ERROR_MAX] = "";
    int nrep = 0, n = 0;
    notes[0] = '\0';
    if (hand)
        n = cdsr_qsr_add_perceived_regions(c, &in, r->world, &opt, notes, sizeof notes, qerr);
    else
        n = cdsr_encode_world_regions(c, r->world, NULL, NULL, 0, &nrep, notes, sizeof notes);
    for (char *save = NULL, *line = notes[0] ? strtok_r(notes, "\n", &save) : NULL; line;
         line = strtok_r(NULL, "\n", &save))
        note_base(r, "left out as a base: %s", line);
    if (hand && drawn && n >= 0) {
        int k = cdsr_encode_world_add_teachings(c, r->world, NULL, NULL, 0, &nrep, notes, sizeof notes);
        for (char *save = NULL, *line = notes[0] ? strtok_r(notes, "\n", &save) : NULL; line;
             line = strtok_r(NULL, "\n", &save))
            note_base(r, "its drawings left out as a base: %s", line);
        n = k < 0 ? -1 : n + k;
    }
    return n;
}

/* Replaces lib by what it reads back from its files: cdsr-sme loads its
 * bases from a library directory, where case text keeps strengths to six
 * digits (lib/case.c), and transfers can turn on such a digit (near-equal
 * mapping scores), so the evaluation's bases go through the same text. */
static int round_trip(cdsr_library_t *lib, const char *keep, char *err, size_t errlen)
{
    char tmp[] = "/tmp/cdsr-eval-library.XXXXXX";
    const char *dir = keep ? keep : tmp;
    if (keep && mkdir(keep, 0755) != 0 && errno != EEXIST) {
        snprintf(err, errlen, "--bases-out %s: %s", keep, strerror(errno));
        return -1;
    }
    if (!keep && !mkdtemp(tmp)) {
        snprintf(err, errlen, "cannot make a temporary library directory: %s", strerror(errno));
        return -1;
    }
    snprintf(lib->dir, sizeof lib->dir, "%s", dir);
    char e[CDSR_LIBRARY_ERROR_MAX] = "";
    int rc = 0;
    for (int i = 0; i < lib->nentries && rc == 0; i++)
        if (cdsr_library_write_entry(lib, lib->entries[i], e, sizeof e) != CDSR_LIBRARY_OK) rc = -1;
    cdsr_library_t back;
    cdsr_library_init(&back);
    if (rc == 0 && cdsr_library_load(&back, dir, e, sizeof e) != CDSR_LIBRARY_OK) rc = -1;
    if (rc == 0 && back.nentries != lib->nentries) {
        snprintf(e, sizeof e, "%d rooms written, %d read back", lib->nentries, back.nentries);
        rc = -1;
    }
    for (int i = 0; i < lib->nentries && !keep; i++) {
        char path[CDSR_LIBRARY_PATH_MAX + CDSR_LIBRARY_NAME_MAX + 16];
        snprintf(path, sizeof path, "%s/%s.case", dir, lib->entries[i]->name);
        unlink(path);
    }
    if (!keep)
        rmdir(dir);
    if (rc != 0) {
        snprintf(err, errlen, "the bases through library files (%s): %s", dir, e);
        cdsr_library_free(&back);
        return -1;
    }
    cdsr_library_free(lib);
    *lib = back;
    lib->dir[0] = '\0';
    return 0;
}

int cdsr_eval_library_of_rooms(cdsr_eval_rooms_t *rooms, cdsr_library_t *lib, char *err, size_t errlen)
{
    cdsr_library_init(lib);
    bool hand = !rooms->from_drawings || rooms->with_drawings, drawn = rooms->from_drawings || rooms->with_drawings;
    for (int i = 0; i < rooms->nrooms; i++) {
        cdsr_eval_room_t *r = &rooms->rooms[i];
        r->base_notes[0] = '\0';
        if (!r->ok || r->world->nregions == 0) continue;
        if (cdsr_library_find(lib, r->world->name)) {
            snprintf(err, errlen, "%s: room name %s is used by another world too", r->path, r->world->name);
            goto fail;
        }
        if (lib->nentries >= CDSR_LIBRARY_MAX_ENTRIES) {
            snprintf(err, errlen, "more than %d taught rooms", CDSR_LIBRARY_MAX_ENTRIES);
            goto fail;
        }
        cdsr_case_t c;
        cdsr_case_init(&c);
        char e[CDSR_LIBRARY_ERROR_MAX] = "";
        int rc = -1, nregions = base_case(r, &c, hand, drawn);
        if (nregions == 0) {
            cdsr_case_clear(&c);
            continue;
        }
        cdsr_library_entry_t *entry = NULL;
        cdsr_library_entry_t **grown = NULL;
        if (nregions < 0) goto done;
        entry = calloc(1, sizeof *entry);
        grown = realloc(lib->entries, (size_t)(lib->nentries + 1) * sizeof *grown);
        if (grown) lib->entries = grown;
        if (!entry || !grown) {
            free(entry);
            snprintf(e, sizeof e, "out of memory");
            goto done;
        }
        if (cdsr_library_entry_from_case(entry, r->world->name, &c, e, sizeof e) != CDSR_LIBRARY_OK) {
            free(entry);
            goto done;
        }
        lib->entries[lib->nentries++] = entry;
        rc = 0;
    done:
        cdsr_case_clear(&c);
        if (rc != 0) {
            snprintf(err, errlen, "%s: as a base: %s", r->path, e[0] ? e : "a case bound was reached");
            goto fail;
        }
    }
    if (lib->nentries > 0) qsort(lib->entries, (size_t)lib->nentries, sizeof *lib->entries, by_entry_name);
    if (lib->nentries > 0 && round_trip(lib, rooms->bases_out, err, errlen) != 0) goto fail;
    cdsr_library_touch(lib);
    return lib->nentries;
fail:
    cdsr_library_free(lib);
    return -1;
}
