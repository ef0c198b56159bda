/* The small-car session: outputs of `hev sim` and `hev fil`, and the set-up of `hev sim`. */
#include "host/hev/hev_session.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/base/units.h"
#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/files/hev_car_file.h"
#include "host/files/hev_dial_file.h"
#include "host/hev/hev_plots.h"
#include "host/hev/hev_trace.h"
#include "host/util/host_error.h"
#include "host/util/make_dirs.h"

static void print_text(const char *config, const hev_run_summary_t *s, const char *dir)
{
    printf(
        "hev sim %s: %.0f s, %.0f m, SOC %.3f -> %.3f (min %.3f, max %.3f), engine on %.0f s "
        "(%ld starts), fuel %.2f g, speed error rms %.4f m/s, %.0fx real time\nwrote %s/trace.csv, "
        "%s/summary.json\n",
        config, s->duration_s, s->distance_m, s->soc_start, s->soc_end, s->soc_min, s->soc_max,
        s->engine_on_s, s->engine_starts, s->fuel_g, s->speed_error_rms_mps, s->realtime_ratio, dir,
        dir);
}

int hev_session_prepare_out(const char *tool, const char *dir)
{
    static const char *const outputs[] = {"trace.csv",
                                          "summary.json",
                                          "plot_a_speed.png",
                                          "plot_b_component_speeds.png",
                                          "plot_c_currents.png",
                                          "plot_d_soc.png",
                                          NULL};
    char buf[1024];
    if (make_dirs(dir, buf, sizeof buf) != 0) { /* parents too, as bench sim does */
        fprintf(stderr, "hevlab: %s: cannot create directory: %s\n", buf, strerror(errno));
        return EXIT_BAD_INPUT;
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "hevlab: %s: %s: --out is not a directory\n", tool, dir);
        return EXIT_BAD_INPUT;
    }
    for (const char *const *o = outputs; *o; o++) {
        char path[1200];
        snprintf(path, sizeof path, "%s/%s", dir, *o);
        if (unlink(path) != 0 && errno != ENOENT) {
            fprintf(stderr, "hevlab: %s: cannot replace: %s\n", path, strerror(errno));
            return EXIT_BAD_INPUT;
        }
    }
    return 0;
}

/* Loads the parameters, the cycle and the dial into cfg; exit status on failure. */
static int sim_setup(const hev_sim_opts_t *o, vcu_config_t config, hev_run_config_t *cfg,
                     cycle_data_t *cyc, hev_dial_t *dial, int *have_cycle, int *have_dial)
{
    char err[700];
    hev_run_defaults(cfg, config);
    if (o->car && hev_car_file_load(o->car, &cfg->car, &cfg->vcu, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
    hev_run_sync_drivetrain(cfg);
    cfg->vcu.mode = (vcu_mode_t)o->mode;
    cfg->soc0_frac = o->soc0;
    cfg->vcu_soc0_exact = o->vcu_exact;
    if (o->have_window) {
        cfg->vcu.thermostat.soc_low_ppm = (int32_t)lround(o->soc_lo * 1e6);
        cfg->vcu.thermostat.soc_high_ppm = (int32_t)lround(o->soc_hi * 1e6);
    }
    if (o->have_cs)
        cfg->vcu.split.cs_soc_ppm = (int32_t)lround(o->cs_level * 1e6);
    if (o->cycle) {
        if (cycle_load(o->cycle, cyc, err, sizeof err) != 0)
            return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
        *have_cycle = 1;
        if (o->repeat > 1 && cyc->speed_mps[0] != cyc->speed_mps[cyc->count - 1])
            /* Back to back, the pass's last sample would be replaced by the next pass's first. */
            return cli_usage_error("hev sim: %s: --repeat needs a cycle that ends at its starting "
                                   "speed (%g m/s at the end, %g m/s at the start)",
                                   o->cycle, (double)cyc->speed_mps[cyc->count - 1],
                                   (double)cyc->speed_mps[0]);
        if (o->scale_mph > 0 &&
            drive_cycle_scale_to_max(&cyc->cycle, mps_from_mph((float)o->scale_mph)) != CORE_OK)
            return cli_usage_error("hev sim: cycle '%s' cannot be scaled (all speeds zero?)",
                                   o->cycle);
        cyc->cycle.repeat_count = (uint16_t)o->repeat;
        cfg->cycle = &cyc->cycle;
    }
    if (o->dial) {
        if (hev_dial_load(o->dial, dial, err, sizeof err) != 0)
            return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
        *have_dial = 1;
        cfg->dial = &dial->trace;
    }
    return vcu_validate(&cfg->vcu) == CORE_OK
               ? 0
               : cli_usage_error("hev sim: the VCU parameters are inconsistent "
                                 "(check the SOC window and the strategy sections)");
}

/* The trace sink with the session's stop flag in front: the run ends after the step in which
 * the flag was seen. */
typedef struct {
    sample_sink_t *sink;
    const volatile sig_atomic_t *stop;
    bool interrupted;
    double t_s; /* of the last step */
} session_feed_t;

static int feed_step(void *ctx, const hev_run_sample_t *x)
{
    session_feed_t *fd = ctx;
    fd->t_s = x->t_s;
    int rc = sink_put_hev(fd->sink, x);
    if (rc == 0 && fd->stop && *fd->stop) {
        fd->interrupted = true;
        return 1;
    }
    return rc;
}

static int write_summary(const hev_session_t *s, FILE *f, const hev_run_summary_t *sum,
                         bool interrupted)
{
    json_out_t j;
    json_begin(&j, f);
    hev_summary_fields(&j, s->config_name, s->cycle_name, s->out, sum);
    if (s->stop)
        json_bool(&j, "interrupted", interrupted);
    if (s->summary_extra)
        s->summary_extra(s->ctx, &j);
    json_end(&j);
    return ferror(f) ? -1 : 0;
}

int hev_session_run(const hev_session_t *s)
{
    char path[1200], err[700];
    snprintf(path, sizeof path, "%s/trace.csv", s->out);
    hev_trace_t t;
    if (hev_trace_open(&t, path, s->trace_hz) != 0)
        return fprintf(stderr, "hevlab: %s: cannot write: %s\n", path, strerror(errno)),
               EXIT_BAD_INPUT;
    hev_run_summary_t sum;
    sample_sink_t sink = hev_trace_sink_bind(&t);
    session_feed_t feed = {.sink = &sink, .stop = s->stop};
    int rc = s->run(s->run_ctx, feed_step, &feed, &sum, err, sizeof err);
    if (rc == 0 && s->stop && *s->stop)
        feed.interrupted = true; /* also when the runner saw the flag before any step */
    char close_err[64];
    if (sink.close(sink.ctx, close_err, sizeof close_err) != 0 && rc == 0) {
        rc = -1;
        snprintf(err, sizeof err, "%s: write failed", path);
    }
    if (rc != 0) {
        remove(path); /* a partial trace without a summary is not a result */
        return fprintf(stderr, "hevlab: %s: %s\n", s->tool, err), EXIT_FAILURE_RUN;
    }
    snprintf(path, sizeof path, "%s/summary.json", s->out);
    FILE *f = fopen(path, "w");
    if (!f)
        return fprintf(stderr, "hevlab: %s: cannot write: %s\n", path, strerror(errno)),
               EXIT_FAILURE_RUN;
    int wrc = write_summary(s, f, &sum, feed.interrupted);
    if (fclose(f) != 0 || wrc != 0) {
        remove(path);
        return fprintf(stderr, "hevlab: %s: write failed: %s\n", path, strerror(errno)),
               EXIT_FAILURE_RUN;
    }
    if (s->plots && hev_plots_write(s->out, s->title, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: %s: plots: %s\n", s->tool, err), EXIT_FAILURE_RUN;
    if (s->json)
        write_summary(s, stdout, &sum, feed.interrupted);
    else if (s->print_text)
        s->print_text(s->ctx, &sum, s->out);
    if (fflush(stdout) != 0 || ferror(stdout))
        return fprintf(stderr, "hevlab: %s: writing to stdout failed: %s\n", s->tool,
                       strerror(errno)),
               EXIT_FAILURE_RUN;
    if (feed.interrupted)
        return fprintf(stderr,
                       "hevlab: %s: interrupted at t = %.2f s (trace and summary kept up to "
                       "there)\n",
                       s->tool, feed.t_s),
               EXIT_FAILURE_RUN;
    return EXIT_OK;
}

typedef struct {
    hev_run_config_t *cfg;
} hev_sim_runner_t;

static int run_host_loop(void *ctx, hev_run_sample_fn on_sample, void *sample_ctx,
                         hev_run_summary_t *sum, char *err, size_t err_len)
{
    hev_sim_runner_t *r = ctx;
    return hev_run(r->cfg, on_sample, sample_ctx, sum, err, err_len);
}

static void sim_print_text(void *ctx, const hev_run_summary_t *s, const char *dir)
{
    print_text(ctx, s, dir);
}

int hev_sim_session_run(const hev_sim_opts_t *o, vcu_config_t config)
{
    int rc = hev_session_prepare_out("hev sim", o->out);
    if (rc)
        return rc;
    hev_run_config_t cfg;
    cycle_data_t cyc;
    hev_dial_t dial;
    int have_cycle = 0, have_dial = 0;
    rc = sim_setup(o, config, &cfg, &cyc, &dial, &have_cycle, &have_dial);
    if (rc == 0) {
        const char *cycle_name = have_cycle ? cyc.name : "dial";
        char title[200];
        snprintf(title, sizeof title, "%s, %s", o->config_name, cycle_name);
        hev_sim_runner_t runner = {.cfg = &cfg};
        hev_session_t s = {.tool = "hev sim",
                           .out = o->out,
                           .config_name = o->config_name,
                           .cycle_name = cycle_name,
                           .title = title,
                           .trace_hz = o->trace_hz,
                           .plots = !o->no_plots,
                           .json = o->json != 0,
                           .run = run_host_loop,
                           .run_ctx = &runner,
                           .print_text = sim_print_text,
                           .ctx = (void *)o->config_name,
                           .stop = o->stop};
        rc = hev_session_run(&s);
    }
    if (have_cycle)
        cycle_free(&cyc);
    if (have_dial)
        hev_dial_free(&dial);
    return rc;
}
