/* bench sim and hev sim cases: each in a child process through its session, figures from
 * summary.json. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "host/bench/bench_session.h"
#include "host/hev/hev_session.h"
#include "host/sweep/sweep_base.h"
#include "host/sweep/sweep_json.h"
#include "host/sweep/sweep_overlay.h"
#include "host/sweep/sweep_runner.h"
#include "host/util/host_error.h"

typedef struct {
    sweep_runner_t r;
    const sweep_plan_t *pl;
    sweep_base_t base;
    char dir[PATH_MAX];
} sim_runner_t;

/* The case's child, if one runs: a worker told to stop (SIGTERM) takes it down too. */
static volatile pid_t case_child = 0;

static void on_term(int sig)
{
    if (case_child > 0)
        kill(case_child, SIGKILL);
    signal(sig, SIG_DFL);
    raise(sig);
}

static double num_or(const sweep_case_t *c, const char *name, double dflt)
{
    double x;
    return sweep_case_number(c, name, &x) ? x : dflt;
}

static int on_off_or(const sweep_case_t *c, const char *name, int dflt)
{
    const char *v = sweep_case_value(c, name);
    return v ? !strcmp(v, "on") : dflt;
}

/* In the child: the session, its report and messages into log.txt. Returns the exit status. */
static int child_case(const sim_runner_t *sr, const sweep_case_t *c, const char *cdir,
                      const char *ini)
{
    const sweep_file_t *sf = sr->pl->sf;
    char log[PATH_MAX + 16];
    snprintf(log, sizeof log, "%s/log.txt", cdir);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
    }
    if (sf->command == SWEEP_CMD_BENCH) {
        const char *mode = sweep_case_value(c, "mode");
        bench_session_opts_t o = {
            .bench = ini,
            .cycle = c->cycle,
            .out = cdir,
            .driver = "model",
            .shaft = sweep_case_value(c, "shaft"),
            .mode = mode && !strcmp(mode, "driver") ? SUP_MODE_DRIVER : SUP_MODE_DRIVE_CYCLE,
            .brake = on_off_or(c, "brake", -1),
            .feedforward = on_off_or(c, "feedforward", 1),
            .period_ms = num_or(c, "period_ms", 10.0),
            .duration_s = num_or(c, "duration_s", 0.0),
        };
        return bench_session_run(&o);
    }
    static const char *const configs[] = {"electric", "series", "parallel", "split"};
    const char *config = sweep_case_value(c, "config");
    vcu_config_t vc = VCU_CONFIG_SERIES;
    for (int i = 0; i < 4; i++)
        if (config && !strcmp(config, configs[i]))
            vc = (vcu_config_t)i;
    hev_sim_opts_t o = {
        .config_name = config,
        .cycle = c->cycle,
        .out = cdir,
        .car = ini,
        .scale_mph = num_or(c, "scale_mph", 10.0),
        .soc0 = num_or(c, "soc0", 0.7),
        .cs_level = num_or(c, "cs_level", 0.5),
        .have_cs = sweep_case_value(c, "cs_level") != NULL,
        .trace_hz = sf->keep_traces ? 10.0 : 0.01,
        .repeat = (long)num_or(c, "repeat", 1),
        .mode = VCU_MODE_DRIVE_CYCLE,
        .no_plots = 1,
    };
    return hev_sim_session_run(&o, vc);
}

/* The last line of log.txt, without "hevlab: ". */
static void last_line(const char *cdir, char *out, size_t len)
{
    char path[PATH_MAX + 16], *text = NULL, msg[200];
    snprintf(path, sizeof path, "%s/log.txt", cdir);
    out[0] = '\0';
    if (sweep_overlay_read(path, &text, msg, sizeof msg) != 0)
        return;
    size_t n = strlen(text);
    while (n > 0 && (text[n - 1] == '\n' || text[n - 1] == '\r'))
        text[--n] = '\0';
    char *start = strrchr(text, '\n');
    start = start ? start + 1 : text;
    if (!strncmp(start, "hevlab: ", 8))
        start += 8;
    snprintf(out, len, "%s", start);
    free(text);
}

static void sim_run(sweep_runner_t *r, const sweep_case_t *c, sweep_result_t *res)
{
    sim_runner_t *sr = (sim_runner_t *)r;
    const sweep_file_t *sf = sr->pl->sf;
    sweep_result_clear(res);
    char cdir[PATH_MAX], ini[PATH_MAX + 16], msg[600];
    snprintf(cdir, sizeof cdir, "%s/cases/%s", sr->dir, c->id);
    if (mkdir(cdir, 0777) != 0 && errno != EEXIST) {
        sweep_result_fail(res, "%s: cannot create: %s", cdir, strerror(errno));
        return;
    }
    snprintf(ini, sizeof ini, "%s/%s", cdir,
             sf->command == SWEEP_CMD_BENCH ? "bench.ini" : "car.ini");
    char *text = sweep_base_apply(&sr->base, c);
    if (!text || sweep_overlay_write(ini, text, msg, sizeof msg) != 0) {
        sweep_result_fail(res, "%s", text ? msg : "out of memory");
        free(text);
        return;
    }
    free(text);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        sweep_result_fail(res, "cannot fork: %s", strerror(errno));
        return;
    }
    if (pid == 0) {
        signal(SIGTERM, SIG_DFL);
        signal(SIGINT, SIG_DFL);
        _exit(child_case(sr, c, cdir, ini));
    }
    case_child = pid;
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    case_child = 0;
    if (!sf->keep_traces) {
        char trace[PATH_MAX + 16];
        snprintf(trace, sizeof trace, "%s/trace.csv", cdir);
        unlink(trace);
    }
    if (WIFSIGNALED(st)) {
        sweep_result_fail(res, "%s stopped by signal %d", sweep_command_name(sf->command),
                          WTERMSIG(st));
        return;
    }
    if (WEXITSTATUS(st) != EXIT_OK) {
        last_line(cdir, msg, sizeof msg);
        sweep_result_fail(res, "%s", msg[0] ? msg : "failed (no message)");
        return;
    }
    char path[PATH_MAX + 16], *json = NULL;
    snprintf(path, sizeof path, "%s/summary.json", cdir);
    if (sweep_overlay_read(path, &json, msg, sizeof msg) != 0) {
        sweep_result_fail(res, "%s", msg);
        return;
    }
    static const char *const timings[] = {"wall_s", "realtime_ratio", NULL};
    if (sweep_json_figures(json, timings, res, msg, sizeof msg) != 0)
        sweep_result_fail(res, "%s: %s", path, msg);
    free(json);
}

static void sim_close(sweep_runner_t *r)
{
    sim_runner_t *sr = (sim_runner_t *)r;
    sweep_base_close(&sr->base);
    free(sr);
}

sweep_runner_t *sweep_sim_open(const sweep_plan_t *pl, const char *dir, char *err, size_t err_len)
{
    sim_runner_t *sr = calloc(1, sizeof *sr);
    if (!sr) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    sr->pl = pl;
    snprintf(sr->dir, sizeof sr->dir, "%s", dir);
    char cases[PATH_MAX + 8];
    snprintf(cases, sizeof cases, "%s/cases", dir);
    if (mkdir(cases, 0777) != 0 && errno != EEXIST) {
        snprintf(err, err_len, "%s: cannot create: %s", cases, strerror(errno));
        free(sr);
        return NULL;
    }
    if (sweep_base_open(&sr->base, pl->sf, err, err_len) != 0) {
        free(sr);
        return NULL;
    }
    signal(SIGTERM, on_term);
    sr->r = (sweep_runner_t){.run = sim_run, .close = sim_close, .long_cases = true};
    return &sr->r;
}
