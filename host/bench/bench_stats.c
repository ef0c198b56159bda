/* Bench run statistics from the sample stream (what summary.json reports). */
#include "host/bench/bench_stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define J_PER_WH 3600.0

void bench_stats_init(bench_stats_t *b, const vehicle_params_t *v, double dm_peak_nm)
{
    memset(b, 0, sizeof *b);
    b->vehicle = v;
    b->dm_peak_nm = dm_peak_nm;
    b->r.max_dm = b->r.max_dyno = -1e30;
    b->r.min_dm = b->r.min_dyno = 1e30;
    b->r.min_speed_mps = 1e30;
    speed_stream_init(&b->speed, v);
}

static int stats_put(void *ctx, const sample_t *x)
{
    bench_stats_t *b = ctx;
    if (x->kind != SAMPLE_BENCH || b->oom)
        return b->oom ? -1 : 0;
    const bench_sample_t *row = &x->u.bench;
    const supervisor_sample_t *s = &row->sup;
    if (speed_stream_add(&b->speed, s->t_s, s->speed_ref_mps, row->speed_mps)) {
        b->oom = true;
        return -1;
    }
    bench_results_t *r = &b->r;
    r->max_dm = fmax(r->max_dm, s->dm_torque_nm);
    r->min_dm = fmin(r->min_dm, s->dm_torque_nm);
    r->max_dyno = fmax(r->max_dyno, s->dyno_torque_nm);
    r->min_dyno = fmin(r->min_dyno, s->dyno_torque_nm);
    r->min_speed_mps = fmin(r->min_speed_mps, row->speed_mps);
    /* a saturated sample counts until the next one */
    if (b->have_prev && b->prev_saturated)
        r->dm_saturated_s += s->t_s - b->prev_t_s;
    b->prev_saturated = fabs(s->dm_torque_nm) >= b->dm_peak_nm - 0.01;
    b->prev_t_s = s->t_s;
    b->have_prev = true;
    b->last = *row;
    return 0;
}

sample_sink_t bench_stats_bind(bench_stats_t *b)
{
    return (sample_sink_t){.ctx = b, .name = "statistics", .put = stats_put, .close = NULL};
}

int bench_stats_finish(bench_stats_t *b)
{
    if (b->oom)
        return -1;
    bench_results_t *r = &b->r;
    const bench_plant_outputs_t *f = &b->last.meter;
    r->consumed_wh = f->dc_positive_j / J_PER_WH;
    r->recovered_wh = f->dc_negative_j / J_PER_WH;
    r->net_wh = r->consumed_wh + r->recovered_wh;
    r->friction_wh = -b->last.friction_j / J_PER_WH;
    speed_stream_finish(&b->speed, &r->speed);
    r->dyno_wh = f->dyno_absorbed_j / J_PER_WH;
    r->pmsm_cu_wh = f->pmsm_copper_j / J_PER_WH;
    r->inverter_wh = f->inverter_j / J_PER_WH;
    r->viscous_wh = f->viscous_j / J_PER_WH;
    r->damping_wh = f->damping_j / J_PER_WH;
    r->stored_wh = f->stored_j / J_PER_WH;
    r->residual_wh = r->net_wh - (r->dyno_wh + r->pmsm_cu_wh + r->inverter_wh + r->viscous_wh +
                                  r->damping_wh + r->stored_wh);
    r->residual_pct = r->consumed_wh > 0.0 ? 100.0 * r->residual_wh / r->consumed_wh : 0.0;
    return 0;
}

void bench_stats_free(bench_stats_t *b)
{
    speed_stream_free(&b->speed);
}
