/* Run control: commands under one mutex; a run thread runs the source into ring -> feed -> log. */
#include "host/panel/panel_run.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "host/util/json_out.h"
#include "host/util/make_dirs.h"
#include "host/util/decimal.h"

static const char *const state_names[] = {"idle", "running", "stopping"};

int panel_run_init(panel_run_t *r, panel_source_t *src, panel_sse_t *hub, const char *dir,
                   char *err, size_t err_len)
{
    memset(r, 0, sizeof *r);
    r->src = src;
    r->hub = hub;
    r->settings = src->defaults;
    snprintf(r->dir, sizeof r->dir, "%s", dir);
    if (make_dirs(dir, NULL, 0))
        return snprintf(err, err_len, "%s: cannot create the log directory: %s", dir,
                        strerror(errno)),
               -1;
    DIR *d = opendir(dir);
    if (!d)
        return snprintf(err, err_len, "%s: cannot read: %s", dir, strerror(errno)), -1;
    r->next_id = 1;
    for (struct dirent *e; (e = readdir(d));) {
        unsigned long long id; /* run-N.csv */
        const char *end = strncmp(e->d_name, "run-", 4)
                              ? NULL
                              : decimal_parse_whole(e->d_name + 4, UINT_MAX - 1u, &id);
        if (end && !strcmp(end, ".csv") && id >= r->next_id)
            r->next_id = (unsigned)id + 1u;
    }
    closedir(d);
    pthread_mutex_init(&r->mu, NULL);
    return 0;
}

static void settings_json(json_out_t *j, const char *key, const panel_settings_t *s)
{
    json_key_object(j, key);
    json_str(j, "config", s->config);
    json_str(j, "mode", s->mode);
    json_str(j, "cycle", s->cycle);
    json_key_array(j, "soc_window");
    json_array_num(j, s->soc_low_frac);
    json_array_num(j, s->soc_high_frac);
    json_close(j);
    json_num(j, "cs_level", s->cs_soc_frac);
    json_bool(j, "braking_model", s->braking_model);
    json_num(j, "time_scale", s->time_scale);
    json_close(j);
}

static void run_json(json_out_t *j, const char *key, const panel_run_rec_t *x)
{
    char url[64];
    json_key_object(j, key);
    json_int(j, "id", x->id);
    json_str(j, "started", x->started);
    settings_json(j, "settings", &x->settings);
    json_bool(j, "finished", x->finished);
    json_str(j, "end", x->finished ? x->end.end : "");
    json_str(j, "detail", x->error[0] ? x->error : x->end.detail);
    json_str(j, "firmware", x->end.firmware);
    json_int(j, "rows", (long long)x->rows);
    json_int(j, "dropped", (long long)x->dropped);
    snprintf(url, sizeof url, "/api/runs/%u.csv", x->id);
    json_str(j, "csv", url);
    snprintf(url, sizeof url, "/api/runs/%u.xlsx", x->id);
    json_str(j, "xlsx", url);
    json_close(j);
}

/* Caller holds mu. */
static void status_locked(panel_run_t *r, FILE *f)
{
    json_out_t j;
    json_begin(&j, f);
    json_str(&j, "source", r->src->uri);
    json_str(&j, "kind", r->src->kind == SAMPLE_HEV ? "hev" : "bench");
    json_str(&j, "state", state_names[r->state]);
    json_int(&j, "version", (long long)r->version);
    settings_json(&j, "settings", &r->settings);
    json_num(&j, "dial", r->dial);
    if (r->nruns)
        run_json(&j, "last_run", &r->runs[r->nruns - 1]);
    json_int(&j, "runs", r->nruns);
    fputc('}', f);
}

void panel_run_status_json(panel_run_t *r, FILE *f)
{
    pthread_mutex_lock(&r->mu);
    status_locked(r, f);
    pthread_mutex_unlock(&r->mu);
}

void panel_run_list_json(panel_run_t *r, FILE *f)
{
    pthread_mutex_lock(&r->mu);
    json_out_t j;
    json_begin(&j, f);
    json_key_array(&j, "runs");
    for (unsigned i = 0; i < r->nruns; i++)
        run_json(&j, NULL, &r->runs[i]);
    json_close(&j);
    fputc('}', f);
    pthread_mutex_unlock(&r->mu);
}

bool panel_run_log_path(panel_run_t *r, unsigned id, char *path, size_t len)
{
    bool found = false;
    pthread_mutex_lock(&r->mu);
    for (unsigned i = 0; i < r->nruns; i++)
        if (r->runs[i].id == id) {
            snprintf(path, len, "%s", r->runs[i].csv);
            found = true;
        }
    pthread_mutex_unlock(&r->mu);
    return found;
}

static void publish_locked(panel_run_t *r)
{
    r->version++;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return;
    status_locked(r, f);
    if (fclose(f) == 0)
        panel_sse_publish(r->hub, "state", buf);
    free(buf);
}

void panel_run_publish_state(panel_run_t *r)
{
    pthread_mutex_lock(&r->mu);
    publish_locked(r);
    pthread_mutex_unlock(&r->mu);
}

/* The run thread: the source runs to its end; then the pipeline drains and closes. */
static void *run_main(void *arg)
{
    panel_run_t *r = arg;
    panel_run_rec_t *x = &r->runs[r->nruns - 1];
    sample_sink_t ring = sink_thread_bind(&r->ring);
    char err[256] = "", close_err[256] = "";
    int rc = r->src->run(r->src->ctx, &x->settings, &ring, &r->stop, &x->end, err, sizeof err);
    if (rc)
        snprintf(x->end.end, sizeof x->end.end, "error");
    if (ring.close(ring.ctx, close_err, sizeof close_err) &&
        !rc) /* drains the ring, closes the log */
        snprintf(err, sizeof err, "%s", close_err), rc = -1;
    FILE *f = fopen(x->csv, "a"); /* how the run ended, after the last row */
    if (f) {
        fprintf(f, "# end: %s\n# detail: %s\n# firmware: %s\n", x->end.end,
                rc ? err : x->end.detail, x->end.firmware);
        fclose(f);
    }
    pthread_mutex_lock(&r->mu);
    if (rc)
        snprintf(x->error, sizeof x->error, "%s", err);
    x->rows = r->log.rows;
    x->dropped = sink_thread_dropped(&r->ring);
    x->finished = true;
    sink_thread_free(&r->ring);
    r->state = PANEL_IDLE;
    publish_locked(r);
    pthread_mutex_unlock(&r->mu);
    return NULL;
}

static void iso_now(char *buf, size_t len)
{
    time_t now = time(NULL);
    struct tm tm;
    gmtime_r(&now, &tm);
    strftime(buf, len, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* Caller holds mu; state idle. */
static int start_locked(panel_run_t *r, char *err, size_t err_len)
{
    if (r->thread_joinable) {
        pthread_join(r->thread, NULL);
        r->thread_joinable = false;
    }
    if (r->nruns == PANEL_RUNS_MAX)
        return snprintf(err, err_len, "this session has had %u runs: restart the panel",
                        PANEL_RUNS_MAX),
               409;
    panel_run_rec_t *x = &r->runs[r->nruns];
    memset(x, 0, sizeof *x);
    x->id = r->next_id;
    x->settings = r->settings;
    iso_now(x->started, sizeof x->started);
    snprintf(x->csv, sizeof x->csv, "%s/run-%04u.csv", r->dir, x->id);
    const panel_settings_t *s = &r->settings;
    char window[64], params[160];
    snprintf(window, sizeof window, "%.3f .. %.3f", s->soc_low_frac, s->soc_high_frac);
    snprintf(params, sizeof params, "soc_window=%s cs_level=%.3f braking_model=%s time_scale=%g",
             window, s->cs_soc_frac, s->braking_model ? "on" : "off", s->time_scale);
    panel_log_meta_t meta[] = {
        {"source", r->src->uri},
        {"configuration", s->config},
        {"mode", s->mode},
        {"cycle", !strcmp(s->mode, "driver") ? "none (driver dial)" : s->cycle},
        {"parameters", params},
        {"started", x->started},
        {"firmware", r->src->kind == SAMPLE_HEV && strncmp(r->src->uri, "sim:", 4)
                         ? "the board's (see the end lines)"
                         : "host simulation"},
    };
    if (panel_log_open(&r->log, x->csv, r->src->kind, meta, sizeof meta / sizeof meta[0], err,
                       err_len))
        return 500;
    panel_feed_init(&r->feed, r->hub, panel_log_bind(&r->log), x->id, &r->ring.ring.dropped);
    r->feed_sink = panel_feed_bind(&r->feed);
    if (sink_thread_start(&r->ring, PANEL_RING_SAMPLES, &r->feed_sink, err, err_len)) {
        r->feed_sink.close(r->feed_sink.ctx, err, err_len);
        return 500;
    }
    r->stop = 0;
    r->dial = 0.0;
    r->nruns++;
    r->next_id++;
    r->state = PANEL_RUNNING;
    int rc = pthread_create(&r->thread, NULL, run_main, r);
    if (rc) {
        r->nruns--;
        r->state = PANEL_IDLE;
        snprintf(err, err_len, "cannot start the run thread: %s", strerror(rc));
        char scratch[256];
        sample_sink_t ring = sink_thread_bind(&r->ring);
        ring.close(ring.ctx, scratch, sizeof scratch);
        sink_thread_free(&r->ring);
        return 500;
    }
    r->thread_joinable = true;
    return 200;
}

static int command_locked(panel_run_t *r, const panel_command_t *c, char *err, size_t err_len)
{
    switch (c->kind) {
    case PANEL_CMD_CONFIGURE:
    case PANEL_CMD_START: {
        if (r->state != PANEL_IDLE)
            return snprintf(err, err_len, "a run is in progress: stop it first"), 409;
        panel_settings_t s = r->settings;
        panel_settings_apply(&s, c);
        if (r->src->check(r->src->ctx, &s, err, err_len))
            return 400;
        r->settings = s;
        return c->kind == PANEL_CMD_START ? start_locked(r, err, err_len) : 200;
    }
    case PANEL_CMD_STOP:
        if (r->state != PANEL_RUNNING)
            return snprintf(err, err_len, "no run in progress"), 409;
        r->stop = 1;
        r->state = PANEL_STOPPING;
        return 200;
    case PANEL_CMD_DIAL:
        if (r->state != PANEL_RUNNING || strcmp(r->settings.mode, "driver"))
            return snprintf(err, err_len, "the dial works in a driver-mode run only"), 409;
        if (c->dial < r->src->caps.dial_min || c->dial > r->src->caps.dial_max)
            return snprintf(err, err_len, "'value' must be from %g to %g for this source",
                            r->src->caps.dial_min, r->src->caps.dial_max),
                   400;
        r->dial = c->dial;
        r->src->dial(r->src->ctx, c->dial);
        return 200;
    }
    return snprintf(err, err_len, "unknown command"), 400;
}

int panel_run_command(panel_run_t *r, const panel_command_t *c, char *err, size_t err_len)
{
    pthread_mutex_lock(&r->mu);
    int status = command_locked(r, c, err, err_len);
    if (status == 200 && c->kind != PANEL_CMD_DIAL)
        publish_locked(r);
    pthread_mutex_unlock(&r->mu);
    return status;
}

void panel_run_shutdown(panel_run_t *r)
{
    pthread_mutex_lock(&r->mu);
    if (r->state == PANEL_RUNNING) {
        r->stop = 1;
        r->state = PANEL_STOPPING;
    }
    bool join = r->thread_joinable;
    r->thread_joinable = false;
    pthread_mutex_unlock(&r->mu);
    if (join)
        pthread_join(r->thread, NULL);
    pthread_mutex_destroy(&r->mu);
}
