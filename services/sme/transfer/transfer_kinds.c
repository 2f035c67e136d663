/* Kinds of things in the transfer (transfer_cache.h): the type library's
 * classes as facts SME can align. (isaKind Armchair1 Seating) in the base
 * and (isaKind Sofa1 Seating) in the target are identical relations over
 * the shared kind, so SME can put the armchair and the sofa in
 * correspondence where the room has no armchair: the types meet at their
 * nearest common class, SME's "minimal ascension" written as facts. */
#include "transfer_cache.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fact.h"

/* The entities the regions' boundary points are anchored on, each once,
 * into names (room for max); returns how many, or -1 when more. Read once
 * per case: a classroom has a hundred typed things to look up, and the
 * transfer counts a base's kind facts for every answer it scores. */
static int anchor_names(const cdsr_library_region_t *regions, int nregions, char (*names)[CDSR_FACT_ARG_MAX], int max)
{
    int n = 0;
    for (int r = 0; r < nregions; r++)
        for (int s = 0; s < regions[r].nsegments; s++)
            for (int k = 0; k < 2; k++) {
                char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
                if (cdsr_fact_anchor(k ? regions[r].seg[s].to : regions[r].seg[s].from, fn, ent, sizeof fn) != 0)
                    continue;
                int i = 0;
                while (i < n && strcmp(names[i], ent) != 0)
                    i++;
                if (i < n)
                    continue;
                if (n >= max)
                    return -1;
                snprintf(names[n++], CDSR_FACT_ARG_MAX, "%s", ent);
            }
    return n;
}

static bool named(char (*names)[CDSR_FACT_ARG_MAX], int n, const char *entity)
{
    for (int i = 0; i < n; i++)
        if (strcmp(names[i], entity) == 0)
            return true;
    return false;
}

/* Adds (isaKind E KIND) facts to c (add) or counts them (!add): the count
 * added, or -1 when c is full or out of memory. */
static int kind_facts(const cdsr_world_types_t *kinds, const cdsr_library_region_t *only, int nonly, cdsr_case_t *c,
                      bool add)
{
    if (!kinds)
        return 0;
    /* every region's two anchors a segment, ~16 KB: on the heap */
    int maxnames = 1;
    for (int r = 0; r < nonly; r++)
        maxnames += 2 * only[r].nsegments;
    char(*names)[CDSR_FACT_ARG_MAX] = only ? malloc((size_t)maxnames * sizeof *names) : NULL;
    int nnames = names ? anchor_names(only, nonly, names, maxnames) : 0;
    if (only && (!names || nnames < 0)) {
        free(names);
        return -1;
    }
    int n = c->nfacts, added = 0; /* the facts added are not isa facts: only the case's own are read */
    for (int i = 0; i < n; i++) {
        if (strncmp(c->facts[i].text, "(isa ", 5) != 0)
            continue;
        cdsr_fact_parts_t p;
        char err[64];
        if (cdsr_fact_split(c->facts[i].text, &p, err, sizeof err) != 0 || p.nargs != 2 || p.args[0][0] == '(')
            continue;
        const char *kind = cdsr_world_types_kind(kinds, p.args[1]);
        if (!kind || (only && !named(names, nnames, p.args[0])))
            continue;
        char fact[CDSR_CASE_FACT_MAX];
        snprintf(fact, sizeof fact, "(isaKind %s %s)", p.args[0], kind);
        if (add && cdsr_case_add_fact(c, fact, false, 1.0) != 0) {
            added = -1;
            break;
        }
        added++;
    }
    free(names);
    return added;
}

int cdsr_transfer_add_kind_facts(const cdsr_world_types_t *kinds, const cdsr_library_region_t *only, int nonly,
                                 cdsr_case_t *c)
{
    return kind_facts(kinds, only, nonly, c, true) < 0 ? -1 : 0;
}

int cdsr_transfer_count_kind_facts(const cdsr_world_types_t *kinds, const cdsr_library_region_t *only, int nonly,
                                   const cdsr_case_t *c)
{
    return kind_facts(kinds, only, nonly, (cdsr_case_t *)c, false);
}

bool cdsr_transfer_same_kind(const cdsr_world_types_t *kinds, const char *a, const char *b)
{
    const char *ka = cdsr_world_types_kind(kinds, a), *kb = cdsr_world_types_kind(kinds, b);
    return ka && kb && strcmp(a, b) != 0 && strcmp(ka, kb) == 0;
}

int cdsr_transfer_case_type(const cdsr_case_t *c, const char *entity, char *out, size_t n)
{
    size_t len = strlen(entity);
    for (int i = 0; i < c->nfacts; i++) {
        const char *t = c->facts[i].text;
        if (strncmp(t, "(isa ", 5) != 0 || strncmp(t + 5, entity, len) != 0 || t[5 + len] != ' ')
            continue;
        const char *ty = t + 6 + len, *end = strchr(ty, ')');
        if (!end || end == ty || memchr(ty, ' ', (size_t)(end - ty)) || memchr(ty, '(', (size_t)(end - ty)))
            continue;
        snprintf(out, n, "%.*s", (int)(end - ty), ty);
        return 0;
    }
    return -1;
}
