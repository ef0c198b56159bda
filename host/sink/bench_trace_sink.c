/* trace.csv of a simulated-bench run: header with units in the names, '#' comment first. */
#include "host/sink/bench_trace_sink.h"

#include <errno.h>
#include <string.h>

#define J_PER_WH 3600.0

int bench_trace_sink_open(bench_trace_sink_t *t, const char *path, const char *title, char *err,
                          size_t err_len)
{
    memset(t, 0, sizeof *t);
    snprintf(t->path, sizeof t->path, "%s", path);
    t->f = fopen(path, "w");
    if (!t->f) {
        snprintf(err, err_len, "%s: cannot write (%s)", path, strerror(errno));
        return -1;
    }
    row_writer_init(&t->writer, t->f);
    row_writer_printf(&t->writer,
                      "# hevlab bench sim trace: %s. Dyno torques: positive = resisting the DM. "
                      "Friction torques at the wheels. Energies since the start.\n",
                      title);
    row_writer_printf(
        &t->writer, "%s",
        "time_s,speed_ref_mps,speed_mps,vehicle_speed_mps,omega_ref_radps,omega_dm_radps,"
        "omega_dyno_radps,dm_torque_ref_nm,dm_torque_nm,dyno_torque_ref_nm,dyno_torque_nm,"
        "regen_torque_nm,friction_front_wheel_nm,friction_rear_wheel_nm,friction_motor_nm,"
        "shaft_torque_nm,iq_a,ia_a,dc_voltage_v,dc_current_a,dc_power_w,consumed_wh,"
        "recovered_wh,net_wh,friction_wh,dc_power_mean_w\n");
    /* the header is on disk before the first row: a run killed early leaves a valid (empty) trace
     */
    if (row_writer_flush(&t->writer)) {
        snprintf(err, err_len, "%s: cannot write (%s)", path, strerror(t->writer.err_no));
        fclose(t->f);
        t->f = NULL;
        return -1;
    }
    return 0;
}

static int trace_put(void *ctx, const sample_t *x)
{
    bench_trace_sink_t *t = ctx;
    if (t->failed || x->kind != SAMPLE_BENCH)
        return t->failed ? -1 : 0;
    const bench_sample_t *r = &x->u.bench;
    const supervisor_sample_t *s = &r->sup;
    const bench_plant_outputs_t *p = &r->meter;
    /* dc_power_w is the meter's value at the row's instant (just after a new command);
     * dc_power_mean_w the mean since the previous row from the integrated DC energy, so the
     * trace integrates to the ledger's net energy */
    double mean_w = p->dc_power_w;
    if (t->have_prev) {
        const bench_plant_outputs_t *q = &t->prev.meter;
        double dt_s = (double)s->t_s - (double)t->prev.sup.t_s;
        if (dt_s > 0.0)
            mean_w =
                ((p->dc_positive_j + p->dc_negative_j) - (q->dc_positive_j + q->dc_negative_j)) /
                dt_s;
    }
    int n = row_writer_printf(
        &t->writer,
        "%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
        "%.4f,%.3f,%.3f,%.2f,%.4f,%.2f,%.5f,%.5f,%.5f,%.5f,%.3f\n",
        (double)s->t_s, (double)s->speed_ref_mps, r->speed_mps, (double)s->vehicle_speed_mps,
        (double)s->omega_ref_radps, (double)s->omega_dm_radps, (double)s->omega_dyno_radps,
        (double)s->dm_torque_ref_nm, (double)s->dm_torque_nm, (double)s->dyno_torque_ref_nm,
        (double)s->dyno_torque_nm, (double)s->regen_torque_nm, (double)s->friction_front_wheel_nm,
        (double)s->friction_rear_wheel_nm, (double)s->friction_motor_nm, p->shaft_torque_nm,
        p->iq_a, p->ia_a, p->dc_voltage_v, p->dc_current_a, p->dc_power_w,
        p->dc_positive_j / J_PER_WH, p->dc_negative_j / J_PER_WH,
        (p->dc_positive_j + p->dc_negative_j) / J_PER_WH, -r->friction_j / J_PER_WH, mean_w);
    if (n < 0) {
        t->failed = true;
        t->err_no = t->writer.err_no;
        return -1;
    }
    t->prev = *r;
    t->have_prev = true;
    t->rows++;
    return 0;
}

static int trace_close(void *ctx, char *err, size_t err_len)
{
    bench_trace_sink_t *t = ctx;
    if (!t->f)
        return 0;
    if (!t->failed && row_writer_flush(&t->writer)) {
        t->failed = true;
        t->err_no = t->writer.err_no;
    }
    int rc = fclose(t->f);
    t->f = NULL;
    if (t->failed || rc) {
        snprintf(err, err_len, "%s: write failed (%s)", t->path,
                 strerror(t->failed ? t->err_no : errno));
        return -1;
    }
    return 0;
}

sample_sink_t bench_trace_sink_bind(bench_trace_sink_t *t)
{
    return (sample_sink_t){.ctx = t, .name = "trace.csv", .put = trace_put, .close = trace_close};
}
