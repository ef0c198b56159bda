/* Progress bar of a sweep: one redrawn line on a terminal, nothing on a file or pipe. */
#include "host/sweep/sweep_progress.h"

#include <time.h>
#include <unistd.h>

double sweep_progress_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void sweep_progress_init(sweep_progress_t *p, FILE *f, size_t total)
{
    *p = (sweep_progress_t){
        .f = f, .on = isatty(fileno(f)) == 1, .t0_s = sweep_progress_now_s(), .total = total};
}

void sweep_progress_show(sweep_progress_t *p, size_t done, size_t failed)
{
    if (!p->on || p->total == 0)
        return;
    double t = sweep_progress_now_s() - p->t0_s;
    int pct = (int)(100.0 * (double)done / (double)p->total);
    char bar[31];
    for (int i = 0; i < 30; i++)
        bar[i] = i < pct * 30 / 100 ? '#' : '.';
    bar[30] = '\0';
    double eta = done > 0 ? t * (double)(p->total - done) / (double)done : 0.0;
    fprintf(p->f, "\rsweep [%s] %3d%% %zu/%zu cases, %zu failed, %.0f s, ETA %.0f s ", bar, pct,
            done, p->total, failed, t, eta);
    fflush(p->f);
    p->shown = true;
}

void sweep_progress_end(sweep_progress_t *p)
{
    if (p->shown)
        fputc('\n', p->f);
    p->shown = false;
}
