/* `hevlab panel`: the front panel, a web page for both benches (host/panel/, docs/panel.md). */
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/panel/panel_api.h"
#include "host/panel/panel_http.h"
#include "host/panel/panel_run.h"
#include "host/panel/panel_source.h"
#include "host/panel/panel_sse.h"
#include "host/panel/panel_token.h"
#include "host/util/host_error.h"

int cmd_panel(int argc, char **argv);

static const char panel_help[] =
    "usage: hevlab panel --source SOURCE [--listen 127.0.0.1:8080] [--runs DIR] [--token T]\n"
    "                    [--allow-remote] [--time-scale X] [--www DIR] [--seconds N]\n\n"
    "Serves the front panel (live plots, power flow, run control, logs) at http://ADDRESS/.\n"
    "SOURCE: sim:hev (the small car simulated), sim:bench (the full-scale bench simulated),\n"
    "        serial:/dev/ttyACM0 (a VCU board), pty:PATH (the pseudo-terminal of hevlab hev fil "
    "--pty),\n"
    "        bus:URI (the HIL loop: not available yet).\n"
    "  --listen HOST:PORT  numeric address ([::1]:8080 for IPv6); port 0 picks a free one "
    "(printed).\n"
    "                      Only loopback unless --allow-remote; then every control request needs "
    "the\n"
    "                      token (printed, or --token T), in the X-Hevlab-Token header.\n"
    "  --token T           require this token on control requests (also on loopback)\n"
    "  --runs DIR          where the run logs go (default panel-runs): run-N.csv, run-N.xlsx\n"
    "  --time-scale X      simulated seconds per wall second at start (0.1 .. 100; the page can "
    "change it)\n"
    "  --seconds N         stop serving after N seconds (default: until Ctrl-C)\n"
    "API and events: docs/panel.md. Lab guide: docs/lab-guide.md.\n";

static volatile sig_atomic_t quit;

static void on_signal(int sig)
{
    (void)sig;
    quit = 1;
}

typedef struct {
    const char *source, *listen, *runs, *token, *www;
    double time_scale, seconds;
    bool allow_remote, have_scale;
} panel_opts_t;

static int parse_opts(int argc, char **argv, panel_opts_t *o)
{
    *o = (panel_opts_t){.listen = "127.0.0.1:8080", .runs = "panel-runs", .seconds = -1};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--allow-remote")) {
            o->allow_remote = true;
            continue;
        }
        const char **str = !strcmp(a, "--source")   ? &o->source
                           : !strcmp(a, "--listen") ? &o->listen
                           : !strcmp(a, "--runs")   ? &o->runs
                           : !strcmp(a, "--token")  ? &o->token
                           : !strcmp(a, "--www")    ? &o->www
                                                    : NULL;
        double *num = !strcmp(a, "--time-scale") ? &o->time_scale
                      : !strcmp(a, "--seconds")  ? &o->seconds
                                                 : NULL;
        if (!str && !num)
            return cli_usage_error("panel: unknown argument '%s' (hevlab panel --help)", a);
        if (!v)
            return cli_usage_error("panel: %s needs a value", a);
        i++;
        if (str)
            *str = v;
        else if (!cli_parse_double(v, num) || *num < 0)
            return cli_usage_error("panel: %s needs a number >= 0 (got '%s')", a, v);
    }
    if (!o->source)
        return cli_usage_error(
            "panel: --source is required (sim:hev, sim:bench, serial:DEV, pty:PATH)");
    if (o->time_scale != 0.0 && (o->time_scale < 0.1 || o->time_scale > 100.0))
        return cli_usage_error("panel: --time-scale must be from 0.1 to 100");
    o->have_scale = o->time_scale != 0.0;
    return 0;
}

/* HOST:PORT or [V6]:PORT into host (numeric) and port. */
static int split_listen(const char *listen, char *host, size_t host_len, unsigned *port)
{
    const char *colon = strrchr(listen, ':');
    const char *h = listen;
    size_t n = colon ? (size_t)(colon - listen) : 0;
    if (listen[0] == '[') {
        const char *close = strchr(listen, ']');
        if (!close || close[1] != ':')
            return -1;
        h = listen + 1;
        n = (size_t)(close - h);
        colon = close + 1;
    }
    char *end;
    unsigned long p = colon ? strtoul(colon + 1, &end, 10) : 0;
    if (!colon || n == 0 || n >= host_len || !colon[1] || *end || p > 65535)
        return -1;
    memcpy(host, h, n);
    host[n] = '\0';
    *port = (unsigned)p;
    return 0;
}

static void default_www(char *buf, size_t len)
{
    snprintf(buf, len, "%s/../host/panel/www", hevlab_data_dir());
}

int cmd_panel(int argc, char **argv)
{
    if (cli_wants_help(argc, argv))
        return fputs(panel_help, stdout), EXIT_OK;
    panel_opts_t o;
    int rc = parse_opts(argc, argv, &o);
    if (rc)
        return rc;
    char host[64], err[512], www[PATH_MAX];
    unsigned port;
    if (split_listen(o.listen, host, sizeof host, &port))
        return cli_usage_error("panel: --listen needs HOST:PORT with a numeric address (got '%s')",
                               o.listen);
    bool loopback = panel_addr_is_loopback(host);
    if (!loopback && !o.allow_remote)
        return cli_usage_error(
            "panel: --listen %s is not a loopback address: add --allow-remote (control "
            "requests then need a token)",
            o.listen);
    panel_token_t token = {0};
    if (o.token && panel_token_set(&token, o.token, err, sizeof err))
        return cli_usage_error("panel: %s", err);
    if (!o.token && !loopback && panel_token_generate(&token, err, sizeof err))
        return fprintf(stderr, "hevlab: panel: %s\n", err), EXIT_FAILURE_RUN;
    panel_source_t src;
    if (panel_source_open(o.source, &src, err, sizeof err))
        return cli_usage_error("panel: %s", err);
    if (o.have_scale)
        src.defaults.time_scale = o.time_scale;
    if (!o.www)
        default_www(www, sizeof www);
    panel_sse_t *hub = malloc(sizeof *hub);
    panel_run_t *run = malloc(sizeof *run);
    if (!hub || !run || panel_sse_init(hub)) {
        free(hub), free(run), src.destroy(src.ctx);
        return fprintf(stderr, "hevlab: panel: out of memory\n"), EXIT_FAILURE_RUN;
    }
    rc = EXIT_OK;
    if (panel_run_init(run, &src, hub, o.runs, err, sizeof err)) {
        fprintf(stderr, "hevlab: panel: %s\n", err);
        rc = EXIT_BAD_INPUT;
        goto out_hub;
    }
    panel_api_t api = {.run = run, .src = &src, .token_required = token.required};
    panel_http_config_t hc = {.host = host,
                              .port = port,
                              .www = o.www ? o.www : www,
                              .hub = hub,
                              .token = &token,
                              .api = panel_api_handle,
                              .api_ctx = &api};
    panel_http_t *http = panel_http_start(&hc, err, sizeof err);
    if (!http) {
        fprintf(stderr, "hevlab: panel: %s\n", err);
        rc = EXIT_BAD_INPUT;
        goto out_run;
    }
    panel_run_publish_state(run);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
    bool v6 = strchr(host, ':') != NULL;
    printf("panel: http://%s%s%s:%u/%s%s (source %s, page %zu bytes, logs in %s/)\n", v6 ? "[" : "",
           host, v6 ? "]" : "", panel_http_port(http), token.required ? "?token=" : "",
           token.required ? token.token : "", o.source, panel_http_page_bytes(http), o.runs);
    fflush(stdout);
    struct timespec t0, now, nap = {0, 50000000L};
    clock_gettime(CLOCK_MONOTONIC, &t0);
    while (!quit) {
        nanosleep(&nap, NULL);
        clock_gettime(CLOCK_MONOTONIC, &now);
        if (o.seconds >= 0 &&
            (double)(now.tv_sec - t0.tv_sec) + 1e-9 * (double)(now.tv_nsec - t0.tv_nsec) >=
                o.seconds)
            break;
    }
    panel_run_shutdown(run); /* a run in progress stops; its log is closed whole */
    panel_sse_close(hub);
    panel_http_stop(http);
    printf("panel: stopped; %u run%s logged in %s/\n", run->nruns, run->nruns == 1 ? "" : "s",
           o.runs);
    goto out_hub;
out_run:
    panel_run_shutdown(run);
out_hub:
    panel_sse_free(hub);
    src.destroy(src.ctx);
    free(run);
    free(hub);
    return rc;
}
