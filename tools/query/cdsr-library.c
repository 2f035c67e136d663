/* cdsr-library: builds a case library from world files, the way `make
 * library` ships data/library: each world's case is cdsr-qsr's extraction
 * from its true geometry (no robot, no noise) plus its taught regions. */
#include <dirent.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anchor.h"
#include "case.h"
#include "map.h"
#include "services/qsr/qsr.h"
#include "services/sme/transfer/encode_world.h"
#include "services/sme/library/library.h"
#include "world.h"

#define MAX_EXCLUDE 64
#define MAX_WORLDS 1024
#define NOTES_MAX 4096

static void usage(FILE *f)
{
    fprintf(f, "usage: cdsr-library --out DIR [--exclude NAME]... [--from-annotations | --with-annotations]\n"
               "                    WORLD...\n"
               "Writes DIR/NAME.case for each world file that has taught regions: the case of\n"
               "its true geometry (cdsr-qsr) with the regions as regionType/boundarySegment\n"
               "facts (format: data/library/README.md). NAME is the world's room name. Other\n"
               "*.case files in DIR are removed, so DIR is the library of exactly these worlds.\n"
               "\n"
               "  --out DIR        the library directory (made when missing)\n"
               "  --exclude NAME   leave out the world whose room name or file name (without\n"
               "                   .world) is NAME; repeatable\n"
               "  --quiet          no line per room\n"
               "  --from-annotations  teach each region from its annotators' drawings instead of\n"
               "                   the world's hand-written boundary: every drawing is encoded\n"
               "                   on the perceived case (services/sme/transfer/encode.h) and the encoding\n"
               "                   that agrees best with all the type's drawings is taught; a\n"
               "                   line per drawing (the IoU of its encoding) unless --quiet\n"
               "  --with-annotations  both: each region taught by its hand-written boundary and,\n"
               "                   beside it, from its drawings as above (the region entity\n"
               "                   plus \"Drawn\"): a room teaches each type twice and each\n"
               "                   teaching answers a query (services/sme/library/library.h);\n"
               "                   a type whose drawings give none keeps its hand-written\n"
               "                   teaching alone, named on stderr (not an error)\n"
               "  --no-derived     with --from- or --with-annotations: plain anchors only\n"
               "  --min-iou X      with --from- or --with-annotations: refuse encodings below X\n"
               "                   (default %.2f)\n"
               "\n"
               "A region is taught on what cdsr-qsr perceives in the room (services/qsr/qsr.h,\n"
               "cdsr_qsr_add_perceived_regions): an anchor on a world group becomes one on the\n"
               "perceived row or group of it that has the anchor. Every region whose anchors\n"
               "cannot be so expressed is named on stderr and left out (exit status 1).\n"
               "\n"
               "Exit status: 0 written; 1 a world, its case or a write failed, or a region\n"
               "cannot be taught on perceived entities (message says which); 2 bad usage.\n",
            CDSR_ENCODE_MIN_IOU);
}

static const char *stem(const char *path, char *buf, size_t n)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(buf, n, "%s", b);
    char *dot = strrchr(buf, '.');
    if (dot && strcmp(dot, ".world") == 0)
        *dot = '\0';
    return buf;
}

/* --from-annotations: the regions of w from its drawings, a line each;
 * beside (--with-annotations): added to c's own as second teachings. */
static int from_drawings(cdsr_case_t *c, const cdsr_world_t *w, const cdsr_encode_options_t *eo, bool beside,
                         bool quiet, char *notes, size_t n)
{
    static cdsr_encode_drawing_t rep[CDSR_ENCODE_WORLD_MAX_DRAWINGS];
    int nrep = 0;
    int k = beside ? cdsr_encode_world_add_teachings(c, w, eo, rep, CDSR_ENCODE_WORLD_MAX_DRAWINGS, &nrep, notes, n)
                   : cdsr_encode_world_regions(c, w, eo, rep, CDSR_ENCODE_WORLD_MAX_DRAWINGS, &nrep, notes, n);
    for (int i = 0; i < nrep && !quiet; i++)
        printf("drawing %s %s %s iou %.3f vertices %d room %d derived %d agreement %.3f%s%s\n", w->name,
               rep[i].type, rep[i].annotator, rep[i].iou, rep[i].nvertices, rep[i].nroom, rep[i].nderived,
               rep[i].agreement, rep[i].taught ? " taught" : "", rep[i].status == CDSR_ENCODE_OK ? "" : " refused");
    return k;
}

/* --with-annotations: the drawings' teachings beside the hand-written
 * ones. A type whose drawings give none keeps its hand-written teaching:
 * said on stderr, not an error (notes cleared). -1 on a case bound. */
static int beside_drawings(cdsr_case_t *c, const cdsr_world_t *w, const cdsr_encode_options_t *eo, bool quiet,
                           const char *path, char *notes, size_t n)
{
    int k = from_drawings(c, w, eo, true, quiet, notes, n);
    if (k < 0)
        return -1;
    for (char *line = notes[0] ? strtok(notes, "\n") : NULL; line; line = strtok(NULL, "\n"))
        fprintf(stderr, "cdsr-library: %s: no teaching from the drawings beside the hand-written one: region %s\n",
                path, line);
    notes[0] = '\0';
    return k;
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    const char *exclude[MAX_EXCLUDE];
    int nexclude = 0;
    bool quiet = false, from_annotations = false, with_annotations = false;
    cdsr_encode_options_t eo;
    cdsr_encode_defaults(&eo);
    static const struct option longopts[] = {{"out", required_argument, NULL, 'o'},
                                             {"exclude", required_argument, NULL, 'x'},
                                             {"quiet", no_argument, NULL, 'q'},
                                             {"from-annotations", no_argument, NULL, 'a'},
                                             {"with-annotations", no_argument, NULL, 'w'},
                                             {"no-derived", no_argument, NULL, 'D'},
                                             {"min-iou", required_argument, NULL, 'm'},
                                             {"help", no_argument, NULL, 'h'},
                                             {NULL, 0, NULL, 0}};
    int o;
    while ((o = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        switch (o) {
        case 'o': out = optarg; break;
        case 'x':
            if (nexclude >= MAX_EXCLUDE) {
                fprintf(stderr, "cdsr-library: more than %d --exclude\n", MAX_EXCLUDE);
                return 2;
            }
            exclude[nexclude++] = optarg;
            break;
        case 'q': quiet = true; break;
        case 'a': from_annotations = true; break;
        case 'w': with_annotations = true; break;
        case 'D': eo.derived = false; break;
        case 'm': {
            char *end;
            eo.min_iou = strtod(optarg, &end);
            if (*end || !(eo.min_iou >= 0 && eo.min_iou <= 1)) {
                fprintf(stderr, "cdsr-library: --min-iou %s: expected a number in [0, 1]\n", optarg);
                return 2;
            }
            break;
        }
        case 'h': usage(stdout); return 0;
        default: usage(stderr); return 2;
        }
    }
    if (!out || optind >= argc) {
        usage(stderr);
        return 2;
    }
    if (from_annotations && with_annotations) {
        fprintf(stderr, "cdsr-library: --from-annotations and --with-annotations: give one\n");
        return 2;
    }
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    snprintf(lib.dir, sizeof lib.dir, "%s", out);
    /* 68 KB: not on the stack */
    char (*written)[CDSR_LIBRARY_NAME_MAX] = calloc(MAX_WORLDS, sizeof *written), *notes = malloc(NOTES_MAX);
    int nwritten = 0, status = 0, unexpressed = 0;
    cdsr_map_t *map = cdsr_map_new();
    if (!map || !written || !notes) {
        fprintf(stderr, "cdsr-library: out of memory\n");
        cdsr_map_free(map);
        free(written);
        free(notes);
        return 1;
    }
    for (int i = optind; i < argc && status == 0; i++) {
        char werr[CDSR_WORLD_ERROR_MAX], sbuf[256];
        cdsr_world_t *w = NULL;
        if (cdsr_world_load(argv[i], &w, werr) != CDSR_WORLD_OK) {
            fprintf(stderr, "cdsr-library: %s\n", werr);
            status = 1;
            break;
        }
        bool skip = false;
        for (int k = 0; k < nexclude; k++)
            skip |= strcmp(exclude[k], w->name) == 0 || strcmp(exclude[k], stem(argv[i], sbuf, sizeof sbuf)) == 0;
        if (skip || w->nregions == 0) {
            if (!quiet)
                printf("%-32s %s\n", w->name, skip ? "excluded" : "no taught regions: left out");
            cdsr_world_free(w);
            continue;
        }
        char err[CDSR_LIBRARY_ERROR_MAX];
        cdsr_case_t c;
        cdsr_case_init(&c);
        /* The room as the robot perceives it (cdsr-qsr without --world):
         * nothing of the world but its geometry; the regions are restated
         * on that case. */
        cdsr_qsr_options_t qo;
        cdsr_qsr_options_default(&qo);
        cdsr_qsr_report_t rep;
        cdsr_qsr_input_t in;
        if (cdsr_map_from_world(map, w) != 0) {
            fprintf(stderr, "cdsr-library: %s: the world exceeds a map bound\n", argv[i]);
            status = 1;
        } else if ((in = cdsr_qsr_input_of_map(map)), cdsr_qsr_extract(map, &qo, &c, &rep, err) != 0 ||
                   (!from_annotations &&
                    cdsr_qsr_add_perceived_regions(&c, &in, w, &qo, notes, NOTES_MAX, err) < 0)) {
            fprintf(stderr, "cdsr-library: %s: %s\n", argv[i], err);
            status = 1;
        } else if (from_annotations && from_drawings(&c, w, &eo, false, quiet, notes, NOTES_MAX) < 0) {
            fprintf(stderr, "cdsr-library: %s: %s\n", argv[i], notes);
            status = 1;
        } else if (with_annotations && !notes[0] && beside_drawings(&c, w, &eo, quiet, argv[i], notes, NOTES_MAX) < 0) {
            fprintf(stderr, "cdsr-library: %s: %s\n", argv[i], notes);
            status = 1;
        } else if (notes[0]) {
            /* Every unexpressible region, not only the first. */
            for (char *line = strtok(notes, "\n"); line; line = strtok(NULL, "\n"))
                fprintf(stderr, "cdsr-library: %s: cannot be taught on perceived entities: region %s\n", argv[i],
                        line);
            unexpressed = 1;
        } else {
            cdsr_library_entry_t e;
            if (cdsr_library_entry_from_case(&e, w->name, &c, err, sizeof err) != 0 ||
                cdsr_library_write_entry(&lib, &e, err, sizeof err) != 0) {
                fprintf(stderr, "cdsr-library: %s: %s\n", argv[i], err);
                status = 1;
            } else {
                if (!quiet)
                    printf("%-32s %4d facts %4d anchors %2d regions\n", e.name, e.room->nfacts, e.room->nanchors,
                           e.nregions);
                if (nwritten < MAX_WORLDS)
                    snprintf(written[nwritten++], CDSR_LIBRARY_NAME_MAX, "%s", e.name);
                cdsr_library_entry_free(&e);
            }
        }
        cdsr_case_clear(&c);
        cdsr_world_free(w);
    }
    cdsr_map_free(map);
    free(notes);
    if (status == 0)
        status = unexpressed;
    if (status != 0) {
        free(written);
        return status;
    }
    /* Rebuilt whole: a room no longer among the worlds leaves the library. */
    DIR *d = opendir(out);
    struct dirent *de;
    while (d && (de = readdir(d)) != NULL) {
        size_t n = strlen(de->d_name);
        if (n <= 5 || strcmp(de->d_name + n - 5, ".case") != 0 || de->d_name[0] == '.')
            continue;
        bool keep = false;
        for (int k = 0; k < nwritten; k++)
            keep |= strlen(written[k]) == n - 5 && strncmp(written[k], de->d_name, n - 5) == 0;
        if (!keep) {
            char path[CDSR_LIBRARY_PATH_MAX + 300];
            snprintf(path, sizeof path, "%s/%s", out, de->d_name);
            unlink(path);
            if (!quiet)
                printf("removed %s\n", path);
        }
    }
    if (d)
        closedir(d);
    free(written);
    if (!quiet)
        printf("%d rooms in %s\n", nwritten, out);
    return 0;
}
