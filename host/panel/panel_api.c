/* Routes of /api/: status, source, runs, a run's CSV and workbook, commands. */
#include "host/panel/panel_api.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "host/panel/panel_signals.h"
#include "host/panel/panel_xlsx.h"
#include "host/util/json_out.h"

typedef void (*route_fn)(panel_api_t *a, const panel_request_t *req, panel_reply_t *out);

/* A JSON body written by fill into out (200). */
static void reply_json(panel_reply_t *out, void (*fill)(panel_api_t *a, FILE *f), panel_api_t *a)
{
    char *body = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&body, &len);
    if (!f)
        return panel_reply_error(out, 500, "out of memory");
    fill(a, f);
    fputc('\n', f);
    if (fclose(f)) {
        free(body);
        return panel_reply_error(out, 500, "out of memory");
    }
    out->status = 200;
    out->content_type = "application/json";
    out->body = body;
    out->body_len = len;
}

static void fill_status(panel_api_t *a, FILE *f)
{
    panel_run_status_json(a->run, f);
}

static void fill_runs(panel_api_t *a, FILE *f)
{
    panel_run_list_json(a->run, f);
}

static void names(json_out_t *j, const char *key, const char *const *list)
{
    json_key_array(j, key);
    for (int i = 0; list && list[i]; i++)
        json_str(j, NULL, list[i]);
    json_close(j);
}

static void fill_source(panel_api_t *a, FILE *f)
{
    const panel_source_caps_t *c = &a->src->caps;
    json_out_t j;
    json_begin(&j, f);
    json_str(&j, "source", a->src->uri);
    json_str(&j, "kind", a->src->kind == SAMPLE_HEV ? "hev" : "bench");
    json_bool(&j, "token_required", a->token_required);
    names(&j, "configs", c->configs);
    names(&j, "modes", c->modes);
    names(&j, "cycles", c->cycles);
    json_key_object(&j, "settings_apply");
    json_bool(&j, "soc_window", c->soc_window);
    json_bool(&j, "cs_level", c->cs_level);
    json_bool(&j, "braking_model", c->braking_model);
    json_bool(&j, "time_scale", c->time_scale);
    json_close(&j);
    json_key_object(&j, "dial");
    json_str(&j, "label", c->dial_label);
    json_num(&j, "min", c->dial_min);
    json_num(&j, "max", c->dial_max);
    json_num(&j, "full_scale", c->dial_full_scale);
    json_str(&j, "unit", c->dial_unit);
    json_close(&j);
    size_t n;
    const panel_signal_t *t = panel_signals(a->src->kind, &n);
    json_key_array(&j, "signals");
    for (size_t i = 0; i < n; i++)
        json_str(&j, NULL, t[i].name);
    json_close(&j);
    fputc('}', f);
}

static void get_status(panel_api_t *a, const panel_request_t *req, panel_reply_t *out)
{
    (void)req;
    reply_json(out, fill_status, a);
}

static void get_source(panel_api_t *a, const panel_request_t *req, panel_reply_t *out)
{
    (void)req;
    reply_json(out, fill_source, a);
}

static void get_runs(panel_api_t *a, const panel_request_t *req, panel_reply_t *out)
{
    (void)req;
    reply_json(out, fill_runs, a);
}

/* /api/runs/N.csv or /api/runs/N.xlsx */
static void get_run_file(panel_api_t *a, const panel_request_t *req, panel_reply_t *out)
{
    const char *name = req->path + strlen("/api/runs/");
    char *dot = NULL;
    errno = 0;
    unsigned long id = name[0] >= '0' && name[0] <= '9' ? strtoul(name, &dot, 10) : 0;
    const char *ext = dot && *dot == '.' ? dot + 1 : "";
    if (!dot || errno || id > 1000000000ul || (strcmp(ext, "csv") && strcmp(ext, "xlsx")))
        return panel_reply_error(out, 404, "no such log: %.80s (runs/N.csv or runs/N.xlsx)",
                                 req->path);
    char csv[PATH_MAX], path[PATH_MAX + 8], err[300];
    if (!panel_run_log_path(a->run, (unsigned)id, csv, sizeof csv))
        return panel_reply_error(out, 404, "no run %lu in this session (GET /api/runs)", id);
    bool xlsx = !strcmp(ext, "xlsx");
    snprintf(path, sizeof path, "%s", csv);
    if (xlsx) {
        snprintf(path, sizeof path, "%.*s.xlsx", (int)(strlen(csv) - 4), csv);
        if (panel_xlsx_from_csv(csv, path, err, sizeof err))
            return panel_reply_error(out, 500, "%s", err);
    }
    out->fd = open(path, O_RDONLY | O_CLOEXEC);
    if (out->fd < 0)
        return panel_reply_error(out, 500, "%s: cannot open: %s", path, strerror(errno));
    out->status = 200;
    out->content_type = xlsx ? "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"
                             : "text/csv; charset=utf-8";
    const char *base = strrchr(path, '/');
    snprintf(out->attachment, sizeof out->attachment, "%s", base ? base + 1 : path);
}

static void post_command(panel_api_t *a, const panel_request_t *req, panel_reply_t *out)
{
    panel_command_t c;
    char err[300];
    if (panel_command_parse(req->body, req->body_len, &c, err, sizeof err))
        return panel_reply_error(out, 400, "%s", err);
    int status = panel_run_command(a->run, &c, err, sizeof err);
    if (status != 200)
        return panel_reply_error(out, status, "%s", err);
    reply_json(out, fill_status, a);
}

static const struct {
    const char *method, *path;
    bool prefix;
    route_fn fn;
} routes[] = {
    {"GET", "/api/status", false, get_status},     {"GET", "/api/source", false, get_source},
    {"GET", "/api/runs", false, get_runs},         {"GET", "/api/runs/", true, get_run_file},
    {"POST", "/api/command", false, post_command},
};

void panel_api_handle(void *ctx, const panel_request_t *req, panel_reply_t *out)
{
    panel_api_t *a = ctx;
    bool path_known = false;
    for (size_t i = 0; i < sizeof routes / sizeof routes[0]; i++) {
        bool match = routes[i].prefix ? !strncmp(req->path, routes[i].path, strlen(routes[i].path))
                                      : !strcmp(req->path, routes[i].path);
        if (!match)
            continue;
        path_known = true;
        if (!strcmp(req->method, routes[i].method) ||
            (!strcmp(req->method, "HEAD") && !strcmp(routes[i].method, "GET")))
            return routes[i].fn(a, req, out);
    }
    if (path_known || !strcmp(req->path, "/api/events"))
        return panel_reply_error(out, 405, "%s is not allowed on %.100s", req->method, req->path);
    panel_reply_error(
        out, 404,
        "no such endpoint: %.100s (GET /api/status, /api/source, /api/runs, /api/events; "
        "POST /api/command)",
        req->path);
}
