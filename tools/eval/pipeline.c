/* sim -> SLAM in one process (source.h says in which order, and why). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "services/sim/sim.h"
#include "services/slam/slam.h"
#include "source.h"

void cdsr_eval_pipeline_options_default(cdsr_eval_pipeline_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->seed = 1;
    o->max_ticks = 400000;
    o->laser_sigma = o->laser_dropout = o->odom_noise = -1;
}

static void detection_of(const cdsr_sim_detection_t *in, cdsr_slam_detection_t *out)
{
    memset(out, 0, sizeof *out);
    out->id = in->id;
    memcpy(out->object_id, in->object_id, sizeof out->object_id);
    memcpy(out->type, in->type, sizeof out->type);
    out->pose = in->pose;
    out->footprint.n = in->nfootprint;
    for (int i = 0; i < in->nfootprint && i < CDSR_POLYGON_MAX; i++) out->footprint.v[i] = in->footprint[i];
}

int cdsr_eval_pipeline_map(const cdsr_world_t *world, const cdsr_eval_pipeline_options_t *o, cdsr_map_t *map,
                           cdsr_eval_pipeline_stats_t *stats, char *err, size_t errlen)
{
    cdsr_eval_pipeline_stats_t st;
    memset(&st, 0, sizeof st);
    st.world_objects = world->nobjects;
    memset(map, 0, sizeof *map);
    if (world->nwaypoints == 0) {
        snprintf(err, errlen, "%s: no tour (waypoints) to drive", world->path);
        return -1;
    }
    cdsr_sim_options_t so;
    cdsr_sim_options_default(&so);
    so.seed = o->seed;
    if (o->laser_sigma >= 0)
        so.laser_sigma = o->laser_sigma;
    if (o->laser_dropout >= 0)
        so.laser_dropout = o->laser_dropout;
    if (o->odom_noise >= 0) {
        so.odom_rr *= o->odom_noise;
        so.odom_rt *= o->odom_noise;
        so.odom_tt *= o->odom_noise;
        so.odom_tr *= o->odom_noise;
    }
    char e[CDSR_SIM_ERROR_MAX] = "";
    cdsr_sim_t *sim = NULL;
    if (cdsr_sim_create(world, &so, &sim, e, sizeof e) != 0) {
        snprintf(err, errlen, "%s: sim: %s", world->path, e);
        return -1;
    }
    cdsr_slam_t *slam = cdsr_slam_new(o->slam_params, (cdsr_pose2_t){0, 0, 0}, e, sizeof e);
    cdsr_sim_frame_t *frame = cdsr_sim_frame_new();
    cdsr_slam_detection_t *dets = malloc(CDSR_SIM_MAX_DETECTIONS * sizeof *dets);
    int rc = -1;
    if (!slam || !frame || !dets) {
        snprintf(err, errlen, "%s: slam: %s", world->path, slam ? "out of memory" : e);
        goto done;
    }
    cdsr_sim_start(sim);
    double last_report = -1;
    while (cdsr_sim_tick(sim, frame)) {
        if (++st.ticks > o->max_ticks) {
            snprintf(err, errlen, "%s: the tour did not end within %lld ticks", world->path, (long long)o->max_ticks);
            goto done;
        }
        cdsr_slam_scan_t scan = {frame->utime, frame->nranges, frame->ranges, frame->rad0, frame->radstep,
                                 frame->range_max};
        if (o->on_scan) o->on_scan(o->user, &scan, frame->odom, frame->truth);
        if (cdsr_slam_process(slam, &scan, frame->odom, e, sizeof e) != 0) {
            snprintf(err, errlen, "%s: slam at tick %lld: %s", world->path, (long long)st.ticks, e);
            goto done;
        }
        int ndets = frame->has_detections ? frame->ndetections : 0;
        for (int i = 0; i < ndets; i++) detection_of(&frame->detections[i], &dets[i]);
        if (o->on_frame) o->on_frame(o->user, frame->utime, frame->truth, frame->odom, cdsr_slam_pose(slam), dets, ndets);
        if (ndets > 0) {
            if (cdsr_slam_detections(slam, dets, frame->ndetections, e, sizeof e) != 0) {
                snprintf(err, errlen, "%s: slam detections at tick %lld: %s", world->path, (long long)st.ticks, e);
                goto done;
            }
            st.detections += frame->ndetections;
        }
        if (o->until_us > 0 && frame->utime >= o->until_us) break;
        double p = cdsr_sim_progress(sim);
        if (o->progress && p - last_report >= 0.02) {
            o->progress(o->user, p);
            last_report = p;
        }
    }
    if (o->until_us <= 0 && cdsr_sim_state(sim) != CDSR_SIM_DONE) {
        snprintf(err, errlen, "%s: the simulator stopped before the tour's end", world->path);
        goto done;
    }
    if (cdsr_slam_export(slam, map) != 0) {
        snprintf(err, errlen, "%s: the SLAM map exceeds a map bound (lib/map.h)", world->path);
        goto done;
    }
    st.nsegments = map->nsegments;
    st.nobjects = map->nobjects;
    st.sim_seconds = (double)cdsr_sim_utime(sim) / 1e6;
    if (o->progress) o->progress(o->user, 1.0);
    rc = 0;
done:
    if (stats) *stats = st;
    free(dets);
    cdsr_sim_frame_free(frame);
    cdsr_slam_free(slam);
    cdsr_sim_free(sim);
    return rc;
}
