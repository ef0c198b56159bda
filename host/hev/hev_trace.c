/* trace.csv and summary.json of the small car's runs, shared by `hev sim` and `hev fil`. */
#include "host/hev/hev_trace.h"

#include <errno.h>
#include <math.h>

int hev_trace_open(hev_trace_t *t, const char *path, double rows_per_s)
{
    t->f = fopen(path, "w");
    t->n = 0;
    t->every = rows_per_s > 0.0 ? lround(100.0 / rows_per_s) : 1;
    if (t->every < 1)
        t->every = 1;
    if (!t->f)
        return -1;
    row_writer_init(&t->writer, t->f);
    row_writer_printf(
        &t->writer, "%s",
        "t_s,ref_speed_mps,speed_mps,motor_rpm,engine_rpm,generator_rpm,motor_current_a,"
        "generator_current_a,battery_current_a,soc,soc_true,pack_voltage_v,engine_state,"
        "engine_firing,throttle,generator_duty,phase,flags\n");
    if (row_writer_flush(&t->writer)) {
        errno = t->writer.err_no;
        fclose(t->f);
        t->f = NULL;
        return -1;
    }
    return 0;
}

int hev_trace_row(void *ctx, const hev_run_sample_t *s)
{
    hev_trace_t *t = ctx;
    if (t->n++ % t->every)
        return 0;
    return row_writer_printf(
        &t->writer,
        "%.2f,%.4f,%.4f,%.0f,%.0f,%.0f,%.3f,%.3f,%.3f,%.5f,%.5f,%.3f,%d,%d,%.3f,%.3f,%d,%u\n",
        s->t_s, s->ref_mps, s->speed_mps, s->motor_rpm, s->engine_rpm, s->generator_rpm, s->motor_a,
        s->generator_a, s->battery_a, s->soc_vcu, s->soc_true, s->pack_v, s->engine_state,
        s->engine_firing, s->throttle, s->generator_duty, s->phase, s->flags);
}

int hev_trace_close(hev_trace_t *t)
{
    int bad = row_writer_flush(&t->writer) != 0 || ferror(t->f);
    return (fclose(t->f) != 0 || bad) ? -1 : 0;
}

static int trace_put(void *ctx, const sample_t *s)
{
    return s->kind == SAMPLE_HEV ? hev_trace_row(ctx, &s->u.hev) : 0;
}

static int trace_close(void *ctx, char *err, size_t err_len)
{
    if (hev_trace_close(ctx)) {
        snprintf(err, err_len, "trace.csv: write failed");
        return -1;
    }
    return 0;
}

sample_sink_t hev_trace_sink_bind(hev_trace_t *t)
{
    return (sample_sink_t){.ctx = t, .name = "trace.csv", .put = trace_put, .close = trace_close};
}

void hev_summary_fields(json_out_t *j, const char *config, const char *cycle, const char *dir,
                        const hev_run_summary_t *s)
{
    json_str(j, "config", config);
    json_str(j, "cycle", cycle);
    json_str(j, "out", dir);
    json_num(j, "duration_s", s->duration_s);
    json_num(j, "distance_m", s->distance_m);
    json_num(j, "soc_start", s->soc_start);
    json_num(j, "soc_end", s->soc_end);
    json_num(j, "soc_min", s->soc_min);
    json_num(j, "soc_max", s->soc_max);
    json_num(j, "true_soc_start", s->true_soc_start);
    json_num(j, "true_soc_end", s->true_soc_end);
    json_num(j, "true_soc_min", s->true_soc_min);
    json_num(j, "true_soc_max", s->true_soc_max);
    json_num(j, "engine_on_s", s->engine_on_s);
    json_int(j, "engine_starts", s->engine_starts);
    json_num(j, "fuel_g", s->fuel_g);
    json_num(j, "speed_error_rms_mps", s->speed_error_rms_mps);
    json_num(j, "speed_error_max_mps", s->speed_error_max_mps);
    json_num(j, "speed_error_cycle_rms_mps", s->speed_error_cycle_rms_mps);
    json_num(j, "speed_error_cycle_max_mps", s->speed_error_cycle_max_mps);
    json_key_object(j, "energy_j");
    json_num(j, "battery_net_into_pack", s->battery_j);
    json_num(j, "motor_drive_input", s->motor_j);
    json_num(j, "generator_to_bus", s->generator_j);
    json_num(j, "engine_shaft", s->engine_j);
    json_num(j, "dyno_load", s->dyno_j);
    json_num(j, "rolling_friction", s->rolling_j);
    json_num(j, "starter", s->starter_j);
    json_close(j);
    json_int(j, "flags_seen", s->flags_seen);
    json_num(j, "wall_s", s->wall_s);
    json_num(j, "realtime_ratio", s->realtime_ratio);
    json_int(j, "solver_steps", s->solver_steps);
    json_int(j, "solver_reinits", s->solver_reinits);
}
