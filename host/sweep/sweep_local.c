/* Local engine: forked workers, a shared counter hands out chunks, each case recorded as it ends.
 */
#include "host/sweep/sweep_local.h"

#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "host/sweep/sweep_progress.h"
#include "host/sweep/sweep_record.h"
#include "host/sweep/sweep_runner.h"

#define MAX_WORKERS 256

typedef struct {
    size_t next; /* the next todo position to hand out */
    size_t done; /* recorded */
    size_t failed;
} shared_t;

static size_t chunk_of(const sweep_local_opts_t *o, bool long_cases)
{
    if (long_cases)
        return 1;
    size_t c = o->todo_count / ((size_t)o->jobs * 16);
    return c < 1 ? 1 : c > 256 ? 256 : c;
}

/* A worker: its runner, its record file, chunks until none is left. Exit 0, or 1 if it could
 * not start. */
static int worker(const sweep_local_opts_t *o, shared_t *sh, int k)
{
    signal(SIGINT, SIG_IGN); /* the parent stops the workers (SIGTERM) */
    char err[600], name[200];
    sweep_runner_t *r = sweep_runner_open(o->pl, o->dir, err, sizeof err);
    snprintf(name, sizeof name, "%s-w%d", o->writer, k);
    int fd = r ? sweep_record_open(o->dir, name, err, sizeof err) : -1;
    if (!r || fd < 0) {
        fprintf(stderr, "hevlab: sweep: %s\n", err);
        return 1;
    }
    size_t chunk = chunk_of(o, r->long_cases);
    static sweep_result_t res; /* large: off the stack */
    sweep_case_t c;
    for (;;) {
        size_t i = __atomic_fetch_add(&sh->next, chunk, __ATOMIC_RELAXED);
        if (i >= o->todo_count)
            break;
        size_t end = i + chunk < o->todo_count ? i + chunk : o->todo_count;
        for (; i < end; i++) {
            sweep_case_get(o->pl, o->todo[i], &c);
            if (r->long_cases)
                sweep_record_start(fd, c.id);
            double t0 = sweep_progress_now_s();
            r->run(r, &c, &res);
            res.seconds = sweep_progress_now_s() - t0;
            if (sweep_record_put(fd, c.id, &res) != 0) {
                fprintf(stderr, "hevlab: sweep: %s: cannot write its record\n", name);
                return 1;
            }
            __atomic_fetch_add(&sh->done, 1, __ATOMIC_RELAXED);
            if (!res.ok)
                __atomic_fetch_add(&sh->failed, 1, __ATOMIC_RELAXED);
        }
    }
    close(fd);
    r->close(r);
    return 0;
}

static pid_t spawn(const sweep_local_opts_t *o, shared_t *sh, int k)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0)
        _exit(worker(o, sh, k));
    return pid;
}

int sweep_local_run(const sweep_local_opts_t *o, sweep_local_result_t *out, char *err,
                    size_t err_len)
{
    memset(out, 0, sizeof *out);
    if (o->todo_count == 0)
        return 0;
    int jobs = o->jobs < 1 ? 1 : o->jobs > MAX_WORKERS ? MAX_WORKERS : o->jobs;
    if ((size_t)jobs > o->todo_count)
        jobs = (int)o->todo_count;
    shared_t *sh =
        mmap(NULL, sizeof *sh, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (sh == MAP_FAILED) {
        snprintf(err, err_len, "sweep: cannot map shared memory: %s", strerror(errno));
        return -1;
    }
    memset(sh, 0, sizeof *sh);
    pid_t pid[MAX_WORKERS];
    int running = 0, respawns = 0, next_k = jobs;
    for (int k = 0; k < jobs; k++) {
        pid[k] = spawn(o, sh, k);
        if (pid[k] > 0)
            running++;
    }
    if (running == 0) {
        munmap(sh, sizeof *sh);
        snprintf(err, err_len, "sweep: cannot fork a worker: %s", strerror(errno));
        return -1;
    }
    sweep_progress_t bar;
    sweep_progress_init(&bar, stderr, o->todo_count);
    if (!o->progress)
        bar.on = false;
    bool stopping = false, start_failed = false;
    while (running > 0) {
        if (o->stop && *o->stop && !stopping) {
            stopping = true;
            for (int k = 0; k < jobs; k++)
                if (pid[k] > 0)
                    kill(pid[k], SIGTERM);
        }
        int st;
        pid_t w = waitpid(-1, &st, WNOHANG);
        if (w <= 0) {
            sweep_progress_show(&bar, __atomic_load_n(&sh->done, __ATOMIC_RELAXED),
                                __atomic_load_n(&sh->failed, __ATOMIC_RELAXED));
            nanosleep(&(struct timespec){0, 50 * 1000 * 1000}, NULL);
            continue;
        }
        for (int k = 0; k < jobs; k++) {
            if (pid[k] != w)
                continue;
            pid[k] = 0;
            running--;
            if (WIFEXITED(st) && WEXITSTATUS(st) != 0)
                start_failed = true;
            bool died = WIFSIGNALED(st) && !stopping;
            if (died && respawns < 2 * jobs &&
                __atomic_load_n(&sh->next, __ATOMIC_RELAXED) < o->todo_count) {
                respawns++;
                pid[k] = spawn(o, sh, next_k++);
                running += pid[k] > 0;
            } else if (died) {
                out->stopped = true;
            }
        }
    }
    sweep_progress_show(&bar, sh->done, sh->failed);
    sweep_progress_end(&bar);
    out->done = sh->done;
    out->failed = sh->failed;
    out->stopped = out->stopped || stopping || (start_failed && sh->done < o->todo_count);
    munmap(sh, sizeof *sh);
    if (start_failed && out->done == 0) {
        snprintf(err, err_len, "sweep: the workers could not start (see above)");
        return -1;
    }
    return 0;
}
