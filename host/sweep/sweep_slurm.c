/* Slurm engine: job script and task list, sbatch --array, waiting on squeue and end markers, the
 * task side. */
#include "host/sweep/sweep_slurm.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "host/sweep/sweep_dir.h"
#include "host/sweep/sweep_local.h"
#include "host/sweep/sweep_overlay.h"
#include "host/util/host_error.h"
#include "host/util/decimal.h"

double sweep_slurm_case_s(const sweep_plan_t *pl)
{
    /* docs/performance.md: a backward UDDS ~20-40 us with its vehicle load; a bench sim UDDS
     * ~0.5-1 s; an hev sim UDDS ~0.3-0.5 s. */
    switch (pl->sf->command) {
    case SWEEP_CMD_ROAD:
        return 1e-4;
    case SWEEP_CMD_BENCH:
        return 1.0;
    default:
        return 0.5;
    }
}

size_t sweep_slurm_chunk(double case_s, size_t n, double task_s)
{
    if (n == 0)
        return 1;
    double c = ceil(task_s / (case_s > 0 ? case_s : 1e-6));
    size_t chunk = c >= (double)n ? n : c < 1 ? 1 : (size_t)c;
    size_t least = (n + SWEEP_SLURM_MAX_TASKS - 1) / SWEEP_SLURM_MAX_TASKS;
    return chunk < least ? least : chunk;
}

/* Runs argv, its stdout into out (NUL-terminated, may be cut). The exit status, or -1. */
static int run_capture(char *const argv[], char *out, size_t len)
{
    int fds[2];
    if (pipe(fds) != 0)
        return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return close(fds[0]), close(fds[1]), -1;
    if (pid == 0) {
        dup2(fds[1], 1);
        close(fds[0]);
        close(fds[1]);
        execvp(argv[0], argv);
        fprintf(stderr, "hevlab: sweep: cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fds[1]);
    size_t n = 0;
    ssize_t r;
    char sink[256]; /* what does not fit in out: read into and dropped, never read from */
    // cppcheck-suppress legacyUninitvar ; read() writes sink, it is not read
    while ((r = read(fds[0], n + 1 < len ? out + n : sink,
                     n + 1 < len ? len - 1 - n : sizeof sink)) > 0 ||
           (r < 0 && errno == EINTR))
        if (r > 0 && n + 1 < len)
            n += (size_t)r;
    out[len ? n : 0] = '\0';
    close(fds[0]);
    int st;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Next free K: job-K.sh does not exist yet. */
static int next_submission(const char *sdir)
{
    for (int k = 0;; k++) {
        char p[PATH_MAX + 32];
        snprintf(p, sizeof p, "%s/job-%d.sh", sdir, k);
        if (access(p, F_OK) != 0)
            return k;
    }
}

/* The tasks' case indices as ranges "a-b c ..." per line, after a header with the sweep.ini
 * fingerprint (a task refuses a sweep.ini edited after the submission). */
static int write_tasks(const char *path, const char *fingerprint, const size_t *todo, size_t n,
                       size_t chunk, char *err, size_t err_len)
{
    char tmp[PATH_MAX + 8];
    FILE *f = sweep_overlay_create(path, tmp, sizeof tmp, err, err_len);
    if (!f)
        return -1;
    fprintf(f, "# hevlab sweep tasks: one line per array task, case indices\nfingerprint %s\n",
            fingerprint);
    for (size_t i = 0; i < n; i += chunk) {
        size_t end = i + chunk < n ? i + chunk : n;
        for (size_t j = i; j < end;) {
            size_t k = j;
            while (k + 1 < end && todo[k + 1] == todo[k] + 1)
                k++;
            if (k == j)
                fprintf(f, "%s%zu", j == i ? "" : " ", todo[j]);
            else
                fprintf(f, "%s%zu-%zu", j == i ? "" : " ", todo[j], todo[k]);
            j = k + 1;
        }
        fputc('\n', f);
    }
    return sweep_overlay_commit(f, tmp, path, err, err_len);
}

static void shell_quote(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++)
        if (*s == '\'')
            fputs("'\\''", f);
        else
            fputc(*s, f);
    fputc('\'', f);
}

int sweep_slurm_submit(const sweep_plan_t *pl, const char *dir, const size_t *todo, size_t n,
                       const sweep_slurm_opts_t *o, sweep_slurm_job_t *job, char *err,
                       size_t err_len)
{
    memset(job, 0, sizeof *job);
    char adir[PATH_MAX], sdir[PATH_MAX + 8], exe[PATH_MAX], cwd[PATH_MAX];
    if (!realpath(dir, adir) || !getcwd(cwd, sizeof cwd)) {
        snprintf(err, err_len, "%s: %s", dir, strerror(errno));
        return -1;
    }
    ssize_t el = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (el <= 0) {
        snprintf(err, err_len, "cannot find the hevlab executable (/proc/self/exe)");
        return -1;
    }
    exe[el] = '\0';
    snprintf(sdir, sizeof sdir, "%s/slurm", adir);
    if (mkdir(sdir, 0777) != 0 && errno != EEXIST) {
        snprintf(err, err_len, "%s: cannot create: %s", sdir, strerror(errno));
        return -1;
    }
    job->submission = next_submission(sdir);
    job->chunk =
        o->chunk ? o->chunk : sweep_slurm_chunk(sweep_slurm_case_s(pl), n, SWEEP_SLURM_TASK_S);
    job->tasks = (n + job->chunk - 1) / job->chunk;
    if (job->tasks > SWEEP_SLURM_MAX_TASKS) {
        snprintf(err, err_len, "sweep: %zu tasks of %zu cases: more than %d (a larger --chunk)",
                 job->tasks, job->chunk, SWEEP_SLURM_MAX_TASKS);
        return -1;
    }
    char fp[17], path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/sweep.ini", adir);
    sweep_dir_fingerprint(path, fp);
    snprintf(path, sizeof path, "%s/tasks-%d.txt", sdir, job->submission);
    if (write_tasks(path, fp, todo, n, job->chunk, err, err_len) != 0)
        return -1;
    snprintf(path, sizeof path, "%s/job-%d.sh", sdir, job->submission);
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, err_len, "%s: cannot write: %s", path, strerror(errno));
        return -1;
    }
    fprintf(f, "#!/bin/sh\n# hevlab sweep: one array task = one line of tasks-%d.txt\n",
            job->submission);
    fprintf(f, "#SBATCH --job-name=hevlab-sweep\n#SBATCH --output=%s/task-%%A_%%a.out\n", sdir);
    fprintf(f, "cd ");
    shell_quote(f, cwd);
    fprintf(f, " || exit 1\nexec ");
    shell_quote(f, exe);
    fprintf(f, " sweep task ");
    shell_quote(f, adir);
    fprintf(f, " %d \"$SLURM_ARRAY_TASK_ID\"\n", job->submission);
    if (fclose(f) != 0) {
        snprintf(err, err_len, "%s: cannot write", path);
        return -1;
    }
    chmod(path, 0755);

    char array[64], part[300], tm[300], cpus[300];
    snprintf(array, sizeof array, "--array=0-%zu", job->tasks - 1);
    char *argv[10];
    int a = 0;
    argv[a++] = "sbatch";
    argv[a++] = "--parsable";
    argv[a++] = array;
    if (o->partition)
        snprintf(part, sizeof part, "--partition=%s", o->partition), argv[a++] = part;
    if (o->time)
        snprintf(tm, sizeof tm, "--time=%s", o->time), argv[a++] = tm;
    if (o->cpus_per_task)
        snprintf(cpus, sizeof cpus, "--cpus-per-task=%s", o->cpus_per_task), argv[a++] = cpus;
    argv[a++] = path;
    argv[a] = NULL;
    char out[256];
    int rc = run_capture(argv, out, sizeof out);
    char *semi = strpbrk(out, ";\n");
    if (semi)
        *semi = '\0';
    if (rc != 0 || !out[0]) {
        snprintf(err, err_len, "sweep: sbatch failed (exit status %d); its message is above", rc);
        return -1;
    }
    snprintf(job->job_id, sizeof job->job_id, "%s", out);
    snprintf(path, sizeof path, "%s/jobs.txt", sdir);
    f = fopen(path, "a");
    if (!f ||
        fprintf(f, "%d %s %zu %zu\n", job->submission, job->job_id, job->tasks, job->chunk) < 0 ||
        fclose(f) != 0) {
        snprintf(err, err_len, "%s: cannot write", path);
        return -1;
    }
    return 0;
}

static bool queued(const char *job_id, bool *ok)
{
    char out[4096];
    char *argv[] = {"squeue", "-h", "-j", (char *)job_id, "-o", "%i", NULL};
    int rc = run_capture(argv, out, sizeof out);
    *ok = rc == 0;
    return rc == 0 && out[strspn(out, " \n")] != '\0';
}

static size_t markers(const char *dir, const sweep_slurm_job_t *job)
{
    size_t n = 0;
    for (size_t t = 0; t < job->tasks; t++) {
        char p[PATH_MAX + 64];
        snprintf(p, sizeof p, "%s/slurm/end-%d-%zu", dir, job->submission, t);
        n += access(p, F_OK) == 0;
    }
    return n;
}

int sweep_slurm_wait(const char *dir, const sweep_slurm_job_t *job, char *err, size_t err_len)
{
    int absent = 0;
    while (markers(dir, job) < job->tasks) {
        bool ok;
        absent = queued(job->job_id, &ok) ? 0 : absent + 1;
        if (!ok) {
            snprintf(err, err_len, "sweep: squeue failed while waiting for job %s", job->job_id);
            return -1;
        }
        if (absent >= 6)
            break; /* 3 s without the job: a task died before its marker */
        nanosleep(&(struct timespec){0, 500 * 1000 * 1000}, NULL);
    }
    return 0;
}

/* Line task + 2 of tasks-K.txt (after the comment and the fingerprint) into case indices.
 * 0; -1 without the line (or out of memory); -2 for a bad line, said on stderr. */
static int task_cases(const char *path, long task, char fp[17], size_t **todo, size_t *n)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char *line = NULL;
    size_t cap = 0;
    long ln = 0;
    int rc = -1;
    fp[0] = '\0';
    while (getline(&line, &cap, f) > 0) {
        if (ln == 1)
            sscanf(line, "fingerprint %16s", fp);
        if (ln++ != task + 2)
            continue;
        size_t count = 0, cap_t = 64;
        bool bad = false;
        size_t *t = malloc(cap_t * sizeof *t);
        for (char *s = strtok(line, " \n"); t && s; s = strtok(NULL, " \n")) {
            unsigned long long a, b; /* N or N-M, case indices (their bound is checked later) */
            const char *end = decimal_parse_whole(s, SWEEP_MAX_CASES, &a);
            b = a;
            if (end && *end == '-')
                end = decimal_parse_whole(end + 1, SWEEP_MAX_CASES, &b);
            if (!end || *end || b < a) {
                fprintf(stderr, "hevlab: sweep task: %s:%ld: '%.40s' is not a case or range\n",
                        path, ln, s);
                free(t);
                t = NULL;
                bad = true;
                break;
            }
            for (size_t i = (size_t)a; t && i <= (size_t)b; i++) {
                if (count == cap_t) {
                    size_t *nt = realloc(t, (cap_t *= 2) * sizeof *t);
                    if (!nt)
                        free(t);
                    t = nt;
                }
                if (t)
                    t[count++] = i;
            }
        }
        *todo = t;
        *n = count;
        rc = t ? 0 : bad ? -2 : -1;
        break;
    }
    free(line);
    fclose(f);
    return rc;
}

/* SLURM_CPUS_PER_TASK: 1 when unset or not a count */
static int cpus_per_task(const char *v)
{
    unsigned long long n;
    const char *end = v ? decimal_parse_whole(v, 4096, &n) : NULL;
    return end && !*end && n > 0 ? (int)n : 1;
}

int sweep_slurm_task(const char *dir, int submission, long task)
{
    char err[800], path[PATH_MAX + 64], fp[17], now[17];
    sweep_file_t *sf = malloc(sizeof *sf);
    sweep_plan_t pl;
    if (!sf || sweep_dir_open(dir, sf, &pl, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: sweep task: %s\n", sf ? err : "out of memory");
        free(sf);
        return EXIT_BAD_INPUT;
    }
    snprintf(path, sizeof path, "%s/slurm/tasks-%d.txt", dir, submission);
    size_t *todo = NULL, n = 0;
    int rc = EXIT_OK;
    int got = task_cases(path, task, fp, &todo, &n);
    if (got == -1)
        fprintf(stderr, "hevlab: sweep task: %s: no line for task %ld\n", path, task);
    if (got != 0)
        rc = EXIT_BAD_INPUT;
    snprintf(path, sizeof path, "%s/sweep.ini", dir);
    sweep_dir_fingerprint(path, now);
    if (rc == EXIT_OK && strcmp(fp, now)) {
        fprintf(stderr, "hevlab: sweep task: %s changed after the submission\n", path);
        rc = EXIT_BAD_INPUT;
    }
    for (size_t i = 0; rc == EXIT_OK && i < n; i++)
        if (todo[i] >= pl.count) {
            fprintf(stderr, "hevlab: sweep task: case %zu is beyond the sweep's %zu\n", todo[i],
                    pl.count);
            rc = EXIT_BAD_INPUT;
        }
    if (rc == EXIT_OK) {
        const char *cpus = getenv("SLURM_CPUS_PER_TASK"), *job = getenv("SLURM_ARRAY_JOB_ID");
        char writer[128];
        snprintf(writer, sizeof writer, "slurm-%s-%d-%ld", job ? job : "x", submission, task);
        sweep_local_opts_t o = {.pl = &pl,
                                .dir = dir,
                                .todo = todo,
                                .todo_count = n,
                                .jobs = cpus_per_task(cpus),
                                .writer = writer};
        sweep_local_result_t res;
        if (sweep_local_run(&o, &res, err, sizeof err) != 0) {
            fprintf(stderr, "hevlab: %s\n", err);
            rc = EXIT_FAILURE_RUN;
        } else {
            printf("task %ld: %zu cases, %zu failed\n", task, res.done, res.failed);
            snprintf(path, sizeof path, "%s/slurm/end-%d-%ld", dir, submission, task);
            FILE *f = fopen(path, "w");
            if (f) {
                fprintf(f, "%zu %zu\n", res.done, res.failed);
                fclose(f);
            }
        }
    }
    free(todo);
    sweep_dir_close(sf, &pl);
    free(sf);
    return rc;
}

/* A line of jobs.txt, "K JOBID TASKS CHUNK" as sweep_slurm_submit appends it. */
static bool job_line(const char *line, sweep_slurm_job_t *job)
{
    unsigned long long k, tasks, chunk;
    const char *s = decimal_parse_whole(line, INT_MAX, &k);
    if (!s || *s != ' ')
        return false;
    size_t id_len = strcspn(++s, " \n");
    if (id_len == 0 || id_len >= sizeof job->job_id || s[id_len] != ' ')
        return false;
    memcpy(job->job_id, s, id_len);
    job->job_id[id_len] = '\0';
    s = decimal_parse_whole(s + id_len + 1, SWEEP_MAX_CASES, &tasks);
    if (!s || *s != ' ')
        return false;
    s = decimal_parse_whole(s + 1, SWEEP_MAX_CASES, &chunk);
    if (!s || (*s && *s != '\n'))
        return false;
    job->submission = (int)k;
    job->tasks = (size_t)tasks;
    job->chunk = (size_t)chunk;
    return true;
}

bool sweep_slurm_active(const char *dir)
{
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/slurm/jobs.txt", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return false;
    char line[256];
    bool active = false;
    while (!active && fgets(line, sizeof line, f)) {
        sweep_slurm_job_t job = {0};
        bool ok;
        /* a job whose tasks all wrote their end marker is done, even while squeue still shows
         * it completing */
        if (job_line(line, &job) && markers(dir, &job) < job.tasks)
            active = queued(job.job_id, &ok);
    }
    fclose(f);
    return active;
}
