/* `hevlab sweep`: parameter studies over road, bench sim or hev sim, run locally or on Slurm. */
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/cli/cli.h"
#include "host/sweep/sweep_base.h"
#include "host/sweep/sweep_dir.h"
#include "host/sweep/sweep_local.h"
#include "host/sweep/sweep_report.h"
#include "host/sweep/sweep_slurm.h"
#include "host/sweep/sweep_status.h"
#include "host/sweep/sweep_table.h"
#include "host/util/host_error.h"

int cmd_sweep(int argc, char **argv);

static const char sweep_help[] =
    "usage: hevlab sweep run FILE --out DIR [--jobs N] [--engine local|slurm] [--retry-failed]\n"
    "                        [--partition P] [--time T] [--cpus-per-task C] [--chunk N] [--wait]\n"
    "       hevlab sweep status DIR [--json]\n"
    "       hevlab sweep report DIR [--y FIGURE] [--x PARAM] [--best N] [--max]\n\n"
    "Parameter studies (docs/sweep.md). FILE names the command (road, bench sim, hev sim), its\n"
    "base file, the cycles and the parameters to vary (list, range with a step, random or Latin\n"
    "hypercube with a seed; grid or zip). Every case has a stable id from its parameters.\n"
    "  run        runs the cases DIR has no result for (a second run resumes); DIR/results.csv\n"
    "             has one row per case, DIR/summary.json the counts and each figure's extremes\n"
    "  --jobs N   local worker processes (default: the cores)\n"
    "  --engine   local (default) or slurm: a job array (sbatch --array), each task a chunk of\n"
    "             cases (--chunk N, default sized to ~120 s of work: Slurm costs ~1.4 s per "
    "task);\n"
    "             --partition, --time, --cpus-per-task go to sbatch; --wait waits for the job\n"
    "  --retry-failed  runs the failed cases again too\n"
    "  status     done / running / failed / missing from DIR's outputs (refreshes the table)\n"
    "  report     the best cases by a figure (smallest first; --max: largest), and with --x a\n"
    "             PNG of the figure against a varied parameter (gnuplot)\n"
    "Exit status: 0 every case ok; 1 some case failed or is missing; 2 bad input.\n";

static volatile sig_atomic_t stop_flag = 0;

static void on_signal(int sig)
{
    (void)sig;
    stop_flag = 1;
}

typedef struct {
    const char *file, *out, *engine, *partition, *time, *cpus;
    long jobs;
    size_t chunk;
    bool retry_failed, wait;
} run_opts_t;

static int parse_count(const char *opt, const char *v, long lo, long hi, long *out)
{
    double d;
    if (!v || !cli_parse_double(v, &d) || d < (double)lo || d > (double)hi || d != (double)(long)d)
        return cli_usage_error("sweep run: %s takes a whole number %ld..%ld, not '%s'", opt, lo, hi,
                               v ? v : "nothing");
    *out = (long)d;
    return 0;
}

static int parse_run(int argc, char **argv, run_opts_t *o)
{
    *o = (run_opts_t){.engine = "local"};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        long n;
        if (!strcmp(a, "--retry-failed")) {
            o->retry_failed = true;
        } else if (!strcmp(a, "--wait")) {
            o->wait = true;
        } else if (a[0] == '-' && a[1] == '-') {
            static const char *const valued[] = {"--out",       "--jobs", "--engine",
                                                 "--partition", "--time", "--cpus-per-task",
                                                 "--chunk",     NULL};
            bool known = false;
            for (const char *const *k = valued; *k; k++)
                known = known || !strcmp(a, *k);
            if (!known)
                return cli_usage_error("sweep run: unknown option '%s' (hevlab sweep --help)", a);
            if (!v)
                return cli_usage_error("sweep run: option '%s' needs a value", a);
            i++;
            if (!strcmp(a, "--out"))
                o->out = v;
            else if (!strcmp(a, "--engine"))
                o->engine = v;
            else if (!strcmp(a, "--partition"))
                o->partition = v;
            else if (!strcmp(a, "--time"))
                o->time = v;
            else if (!strcmp(a, "--cpus-per-task"))
                o->cpus = v;
            else if (!strcmp(a, "--jobs")) {
                if (parse_count(a, v, 1, 256, &o->jobs))
                    return EXIT_BAD_INPUT;
            } else if (parse_count(a, v, 1, 100000000, &n)) {
                return EXIT_BAD_INPUT;
            } else {
                o->chunk = (size_t)n;
            }
        } else if (!o->file) {
            o->file = a;
        } else {
            return cli_usage_error("sweep run: unexpected argument '%s'", a);
        }
    }
    if (!o->file)
        return cli_usage_error("sweep run: a sweep FILE is required");
    if (!o->out)
        return cli_usage_error("sweep run: --out DIR is required");
    if (strcmp(o->engine, "local") && strcmp(o->engine, "slurm"))
        return cli_usage_error("sweep run: --engine takes local or slurm, not '%s'", o->engine);
    bool slurm = !strcmp(o->engine, "slurm");
    if (!slurm && (o->partition || o->time || o->cpus || o->chunk || o->wait))
        return cli_usage_error(
            "sweep run: --partition, --time, --cpus-per-task, --chunk and --wait "
            "are for --engine slurm");
    if (slurm && o->jobs)
        return cli_usage_error("sweep run: --jobs is for --engine local (Slurm: --cpus-per-task)");
    return 0;
}

static long cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? n : 1;
}

/* Loads the file, lays out and checks its cases against the base file (exit status 2 on bad
 * input), prepares DIR, reads what DIR already has. */
static int prepare(const run_opts_t *o, sweep_file_t *sf, sweep_plan_t *pl, sweep_records_t *rs,
                   size_t **todo, size_t *n)
{
    char err[1000];
    memset(rs, 0, sizeof *rs);
    memset(pl, 0, sizeof *pl);
    if (sweep_file_load(o->file, sf, err, sizeof err) != 0 ||
        sweep_plan_make(pl, sf, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
    sweep_base_t b;
    if (sweep_base_open(&b, sf, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
    int rc = sweep_base_validate(&b, pl, err, sizeof err);
    sweep_base_close(&b);
    if (rc != 0)
        return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
    if (sweep_status_local_active(o->out) || sweep_slurm_active(o->out)) {
        fprintf(stderr, "hevlab: sweep: %s: a run of it is still active (hevlab sweep status %s)\n",
                o->out, o->out);
        return EXIT_FAILURE_RUN;
    }
    if (sweep_dir_prepare(o->out, o->file, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
    if (sweep_records_read(rs, o->out, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: %s\n", err), EXIT_FAILURE_RUN;
    if (sweep_dir_todo(pl, rs, o->retry_failed, todo, n) != 0)
        return fprintf(stderr, "hevlab: sweep: out of memory\n"), EXIT_FAILURE_RUN;
    return EXIT_OK;
}

static int run_local(const run_opts_t *o, const sweep_plan_t *pl, const size_t *todo, size_t n)
{
    char err[800], pidfile[PATH_MAX + 16], writer[64];
    snprintf(pidfile, sizeof pidfile, "%s/local.pid", o->out);
    FILE *f = fopen(pidfile, "w");
    if (f) {
        fprintf(f, "%ld\n", (long)getpid());
        fclose(f);
    }
    snprintf(writer, sizeof writer, "local-%ld", (long)getpid());
    struct sigaction sa = {.sa_handler = on_signal};
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sweep_local_opts_t lo = {.pl = pl,
                             .dir = o->out,
                             .todo = todo,
                             .todo_count = n,
                             .jobs = o->jobs ? (int)o->jobs : (int)cores(),
                             .writer = writer,
                             .progress = true,
                             .stop = &stop_flag};
    sweep_local_result_t res;
    int rc = sweep_local_run(&lo, &res, err, sizeof err);
    unlink(pidfile);
    if (rc != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return EXIT_FAILURE_RUN;
    }
    if (res.stopped)
        fprintf(stderr, "hevlab: sweep: stopped after %zu of %zu cases; run it again to resume\n",
                res.done, n);
    return EXIT_OK;
}

static int run_slurm(const run_opts_t *o, const sweep_plan_t *pl, const size_t *todo, size_t n)
{
    char err[800];
    sweep_slurm_opts_t so = {
        .partition = o->partition, .time = o->time, .cpus_per_task = o->cpus, .chunk = o->chunk};
    sweep_slurm_job_t job;
    if (sweep_slurm_submit(pl, o->out, todo, n, &so, &job, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return EXIT_FAILURE_RUN;
    }
    printf("submitted job %s: %zu tasks of up to %zu cases (%s/slurm/job-%d.sh)\n", job.job_id,
           job.tasks, job.chunk, o->out, job.submission);
    fflush(stdout);
    if (o->wait && sweep_slurm_wait(o->out, &job, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return EXIT_FAILURE_RUN;
    }
    return EXIT_OK;
}

static int sweep_run(int argc, char **argv)
{
    run_opts_t o;
    int rc = parse_run(argc, argv, &o);
    if (rc)
        return rc;
    sweep_file_t *sf = calloc(1, sizeof *sf);
    if (!sf)
        return EXIT_FAILURE_RUN;
    sweep_plan_t pl;
    sweep_records_t rs;
    size_t *todo = NULL, n = 0;
    rc = prepare(&o, sf, &pl, &rs, &todo, &n);
    sweep_records_free(&rs);
    bool slurm = !strcmp(o.engine, "slurm");
    if (rc == EXIT_OK && n > 0)
        rc = slurm ? run_slurm(&o, &pl, todo, n) : run_local(&o, &pl, todo, n);
    if (rc == EXIT_OK && (!slurm || o.wait || n == 0)) {
        char err[800];
        sweep_counts_t c;
        if (sweep_records_read(&rs, o.out, err, sizeof err) != 0 ||
            sweep_table_write(&pl, &rs, o.out, &c, err, sizeof err) != 0) {
            fprintf(stderr, "hevlab: %s\n", err);
            rc = EXIT_FAILURE_RUN;
        } else {
            printf("sweep %s: %zu cases: %zu ok, %zu failed, %zu missing (ran %zu now) -> "
                   "%s/results.csv\n",
                   o.file, c.cases, c.ok, c.failed, c.missing, n, o.out);
            if (c.failed)
                fprintf(stderr, "hevlab: sweep: %zu cases failed (hevlab sweep status %s)\n",
                        c.failed, o.out);
            rc = c.ok == c.cases ? EXIT_OK : EXIT_FAILURE_RUN;
        }
        sweep_records_free(&rs);
    } else if (rc == EXIT_OK) {
        printf("follow it with: hevlab sweep status %s\n", o.out);
    }
    free(todo);
    sweep_plan_free(&pl);
    sweep_file_free(sf);
    free(sf);
    return rc;
}

static int sweep_status_cmd(int argc, char **argv)
{
    const char *dir = NULL;
    bool json = false;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json"))
            json = true;
        else if (!dir && argv[i][0] != '-')
            dir = argv[i];
        else
            return cli_usage_error("sweep status: unexpected argument '%s'", argv[i]);
    }
    if (!dir)
        return cli_usage_error("sweep status: a sweep DIR is required");
    return sweep_status_run(dir, json);
}

static int sweep_report_cmd(int argc, char **argv)
{
    sweep_report_opts_t o = {.best = 5};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        long n;
        if (!strcmp(a, "--max"))
            o.maximise = true;
        else if ((!strcmp(a, "--x") || !strcmp(a, "--y") || !strcmp(a, "--best")) && !v)
            return cli_usage_error("sweep report: option '%s' needs a value", a);
        else if (!strcmp(a, "--x"))
            o.x = argv[++i];
        else if (!strcmp(a, "--y"))
            o.y = argv[++i];
        else if (!strcmp(a, "--best")) {
            if (parse_count(a, argv[++i], 1, 1000000, &n))
                return EXIT_BAD_INPUT;
            o.best = (size_t)n;
        } else if (!o.dir && a[0] != '-')
            o.dir = a;
        else
            return cli_usage_error("sweep report: unexpected argument '%s'", a);
    }
    if (!o.dir)
        return cli_usage_error("sweep report: a sweep DIR is required");
    return sweep_report_run(&o);
}

/* The array task of the Slurm engine (the job script runs it): sweep task DIR K T. */
static int sweep_task_cmd(int argc, char **argv)
{
    double k, t;
    if (argc != 4 || !cli_parse_double(argv[2], &k) || !cli_parse_double(argv[3], &t) || k < 0 ||
        t < 0)
        return cli_usage_error(
            "sweep task: usage: hevlab sweep task DIR SUBMISSION TASK (job scripts run it)");
    return sweep_slurm_task(argv[1], (int)k, (long)t);
}

static const cli_command_t sweep_subcommands[] = {
    {"run", "run the missing cases of a sweep file into DIR (local or slurm)", sweep_run},
    {"status", "done / running / failed / missing of a sweep DIR", sweep_status_cmd},
    {"report", "best cases by a figure; a figure against a parameter (PNG)", sweep_report_cmd},
    {"task", "one Slurm array task (run by the job script)", sweep_task_cmd},
    {0, 0, 0},
};

int cmd_sweep(int argc, char **argv)
{
    if (cli_wants_help(argc, argv) &&
        (argc < 3 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        fputs(sweep_help, stdout);
        return EXIT_OK;
    }
    if (argc < 2)
        return cli_usage_error("sweep: no subcommand given (hevlab sweep --help)");
    for (const cli_command_t *c = sweep_subcommands; c->name; c++)
        if (!strcmp(argv[1], c->name)) {
            if (cli_wants_help(argc, argv))
                return fputs(sweep_help, stdout), EXIT_OK;
            return c->run(argc - 1, argv + 1);
        }
    return cli_usage_error("sweep: unknown subcommand '%s' (hevlab sweep --help)", argv[1]);
}
