#include "encode_world.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fact.h"
#include "overlap.h"
#include "services/sme/library/library.h"

static void note(char *notes, size_t n, const char *type, const char *why)
{
    size_t len = strlen(notes);
    if (len < n)
        snprintf(notes + len, n - len, "%s%s: %s", len ? "\n" : "", type, why);
}

static double iou(const cdsr_polygon_t *a, const cdsr_polygon_t *b)
{
    double inter = 0;
    if (cdsr_overlap_area(a, b, &inter) != CDSR_OVERLAP_OK)
        return 0;
    double uni = cdsr_polygon_area(a) + cdsr_polygon_area(b) - inter;
    return uni > 0 ? inter / uni : 0;
}

/* The region of one type: its drawings' encodings, the best agreeing one
 * added to c. Returns 1 added, 0 none could be, -1 a bound. */
static int one_type(cdsr_case_t *c, const cdsr_world_t *w, const cdsr_world_region_t *region,
                    const cdsr_encode_options_t *opt, cdsr_encode_drawing_t *report, int max, int *nreport,
                    char *notes, size_t noteslen)
{
    int idx[CDSR_WORLD_MAX_ANNOTATIONS], nd = 0;
    for (int a = 0; a < w->nannotations; a++)
        if (strcmp(w->annotations[a].region_type, region->type) == 0)
            idx[nd++] = a;
    if (nd == 0) {
        note(notes, noteslen, region->type, "no annotator drew it");
        return 0;
    }
    cdsr_encode_result_t *enc = malloc(sizeof *enc * (size_t)nd);
    int *rep = malloc(sizeof *rep * (size_t)nd);
    if (!enc || !rep) {
        free(enc);
        free(rep);
        note(notes, noteslen, region->type, "out of memory");
        return -1;
    }
    int best = -1;
    double best_agree = -1;
    char msg[CDSR_ENCODE_MSG_MAX], why[CDSR_ENCODE_MSG_MAX + 80] = "";
    for (int k = 0; k < nd; k++) {
        const cdsr_world_annotation_t *an = &w->annotations[idx[k]];
        int st = cdsr_encode_polygon(c, &an->polygon, opt, &enc[k], msg, sizeof msg);
        double agree = 0;
        if (st == CDSR_ENCODE_OK) {
            for (int j = 0; j < nd; j++)
                agree += iou(&enc[k].polygon, &w->annotations[idx[j]].polygon);
            agree /= nd;
            if (agree > best_agree) {
                best_agree = agree;
                best = k;
            }
        } else {
            snprintf(why, sizeof why, "%s: %s", an->annotator, msg);
        }
        rep[k] = -1;
        if (*nreport < max) {
            cdsr_encode_drawing_t *d = &report[*nreport];
            memset(d, 0, sizeof *d);
            snprintf(d->type, sizeof d->type, "%s", region->type);
            snprintf(d->annotator, sizeof d->annotator, "%s", an->annotator);
            d->status = st;
            d->iou = enc[k].iou;
            d->agreement = agree;
            d->nvertices = enc[k].n;
            d->nroom = enc[k].nroom;
            d->nderived = enc[k].nderived;
            rep[k] = (*nreport)++;
        }
    }
    int rc = 0;
    if (best < 0) {
        note(notes, noteslen, region->type, why);
    } else {
        if (rep[best] >= 0)
            report[rep[best]].taught = true;
        char facts[CDSR_ENCODE_MAX_VERTICES][CDSR_CASE_FACT_MAX], type[CDSR_CASE_FACT_MAX], entity[160];
        snprintf(entity, sizeof entity, "%s%s", region->name, opt->entity_suffix ? opt->entity_suffix : "");
        snprintf(type, sizeof type, "(regionType %s %s)", entity, region->type);
        int n = cdsr_encode_facts(&enc[best], entity, facts);
        rc = n > 0 && cdsr_case_add_fact(c, type, false, 0) == 0 ? 1 : -1;
        for (int i = 0; i < n && rc == 1; i++)
            if (cdsr_case_add_fact(c, facts[i], false, 0) != 0)
                rc = -1;
        if (rc < 0)
            note(notes, noteslen, region->type, "a region fact exceeds the case's bounds");
    }
    free(enc);
    free(rep);
    return rc;
}

int cdsr_encode_world_regions(cdsr_case_t *c, const cdsr_world_t *w, const cdsr_encode_options_t *opt,
                              cdsr_encode_drawing_t *report, int max, int *nreport, char *notes, size_t noteslen)
{
    cdsr_encode_options_t def;
    if (!opt) {
        cdsr_encode_defaults(&def);
        opt = &def;
    }
    *nreport = 0;
    if (noteslen)
        notes[0] = '\0';
    int added = 0;
    for (int r = 0; r < w->nregions; r++) {
        int k = one_type(c, w, &w->regions[r], opt, report, max, nreport, notes, noteslen);
        if (k < 0)
            return -1;
        added += k;
    }
    return added;
}

int cdsr_encode_world_add_teachings(cdsr_case_t *c, const cdsr_world_t *w, const cdsr_encode_options_t *opt,
                                    cdsr_encode_drawing_t *report, int max, int *nreport, char *notes,
                                    size_t noteslen)
{
    cdsr_encode_options_t o;
    if (opt)
        o = *opt;
    else
        cdsr_encode_defaults(&o);
    if (!o.entity_suffix)
        o.entity_suffix = CDSR_LIBRARY_DRAWN_SUFFIX;
    cdsr_case_t d;
    cdsr_case_init(&d);
    int k = 0;
    for (int i = 0; i < c->nfacts && k == 0; i++) {
        const cdsr_case_fact_t *f = &c->facts[i];
        if (!cdsr_fact_is_region(f->text) && cdsr_case_add_fact(&d, f->text, f->has_strength, f->strength) != 0)
            k = -1;
    }
    for (int i = 0; i < c->nanchors && k == 0; i++)
        if (cdsr_case_add_anchor(&d, c->anchors[i].entity, c->anchors[i].function, c->anchors[i].point) != 0)
            k = -1;
    snprintf(d.room, sizeof d.room, "%s", c->room);
    d.room_polygon = c->room_polygon;
    if (k == 0)
        k = cdsr_encode_world_regions(&d, w, &o, report, max, nreport, notes, noteslen);
    else
        snprintf(notes, noteslen, "the room's case exceeds the case bounds");
    for (int i = 0; i < d.nfacts && k > 0; i++)
        if (cdsr_fact_is_region(d.facts[i].text) && cdsr_case_add_fact(c, d.facts[i].text, false, 0) != 0) {
            snprintf(notes, noteslen, "a region fact exceeds the case's bounds");
            k = -1;
        }
    cdsr_case_clear(&d);
    return k;
}
