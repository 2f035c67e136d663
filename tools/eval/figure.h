/* One picture per problem instance, like the paper's Figure 4: the base
 * room above, with the region taught there (its anchors in the base's own
 * case, and under the pipeline source the base's map); the target room below, with the
 * annotators' polygons, the manually encoded region and the region
 * transferred from the chosen base; under the pipeline source also the map
 * SLAM built. Drawn by tools/render (cdsr_render_world). */
#ifndef CDSR_EVAL_FIGURE_H
#define CDSR_EVAL_FIGURE_H

#include <stddef.h>

#include "protocol.h"
#include "source.h"

/* Writes DIR/ROOM-TYPE.png (DIR must exist) and its path into path.
 * Returns 0, or -1 with err. */
int cdsr_eval_figure(const cdsr_eval_instance_view_t *v, cdsr_eval_source_t source, const char *dir, char *path,
                     size_t pathlen, char *err, size_t errlen);

#endif
