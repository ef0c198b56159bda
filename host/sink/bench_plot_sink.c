/* Bench plots from a decimated in-memory series, drawn by gnuplot from inline data blocks. */
#include "host/sink/bench_plot_sink.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/sink/plot.h"

#define J_PER_WH 3600.0

int bench_plot_sink_open(bench_plot_sink_t *p, const char *dir, const char *title,
                         size_t expected_samples)
{
    memset(p, 0, sizeof *p);
    snprintf(p->dir, sizeof p->dir, "%s", dir);
    snprintf(p->title, sizeof p->title, "%s", title);
    p->every = expected_samples > BENCH_PLOT_POINTS ? expected_samples / BENCH_PLOT_POINTS : 1;
    p->cap = expected_samples / p->every + 8;
    p->pts = malloc(p->cap * sizeof *p->pts);
    return p->pts ? 0 : -1;
}

static int plot_put(void *ctx, const sample_t *x)
{
    bench_plot_sink_t *p = ctx;
    if (x->kind != SAMPLE_BENCH)
        return 0;
    const bench_sample_t *r = &x->u.bench;
    p->last = *r;
    p->have_last = true;
    if (p->seen++ % p->every || p->n == p->cap)
        return 0;
    const supervisor_sample_t *s = &r->sup;
    p->pts[p->n++] = (bench_plot_point_t){.t_s = s->t_s,
                                          .speed_ref_mps = s->speed_ref_mps,
                                          .speed_mps = (float)r->speed_mps,
                                          .dm_nm = s->dm_torque_nm,
                                          .dyno_nm = s->dyno_torque_nm,
                                          .regen_nm = s->regen_torque_nm,
                                          .front_nm = s->friction_front_wheel_nm,
                                          .rear_nm = s->friction_rear_wheel_nm};
    return 0;
}

/* One figure appended to the script: its data block $Dn of (t, a, b, c) and its plot line. */
static int figure(const bench_plot_sink_t *p, char *script, size_t len, int off, int n,
                  const char *file, const char *ylabel, const char *plot_cmd)
{
    off += snprintf(script + off, len - (size_t)off,
                    "set output '%s/%s'\nset grid\nset title '%s'\nset xlabel 'time (s)'\n"
                    "set ylabel '%s'\n$D%d << EOD\n",
                    p->dir, file, p->title, ylabel, n);
    for (size_t i = 0; i < p->n && off > 0 && (size_t)off < len; i++) {
        const bench_plot_point_t *q = &p->pts[i];
        double v[3] = {q->speed_ref_mps, q->speed_mps, 0.0};
        if (n == 2)
            v[0] = q->dm_nm, v[1] = q->dyno_nm;
        else if (n == 3)
            v[0] = q->regen_nm, v[1] = -q->front_nm, v[2] = -q->rear_nm;
        off += snprintf(script + off, len - (size_t)off, "%.3f %.4g %.4g %.4g\n", (double)q->t_s,
                        v[0], v[1], v[2]);
    }
    if (off > 0 && (size_t)off < len)
        off += snprintf(script + off, len - (size_t)off, "EOD\nplot %s\n", plot_cmd);
    return off;
}

/* All four figures in one gnuplot run (one process start instead of four). */
static int plot_close(void *ctx, char *err, size_t err_len)
{
    bench_plot_sink_t *p = ctx;
    (void)err;
    (void)err_len;
    size_t len = 4096 + 3 * (p->n * 48 + 1024);
    char *script = p->have_last ? malloc(len) : NULL;
    if (script) {
        int off = snprintf(script, len, "%sset termoption noenhanced\n", plot_png_terminal());
        off = figure(p, script, len, off, 1, "speed.png", "speed (m/s)",
                     "$D1 using 1:2 with lines lw 2 title 'reference', "
                     "$D1 using 1:3 with lines title 'actual (DM)'");
        off = figure(p, script, len, off, 2, "torque.png", "torque (N m)",
                     "$D2 using 1:2 with lines title 'DM actual', "
                     "$D2 using 1:3 with lines title 'dyno actual (+ = resisting)'");
        off = figure(p, script, len, off, 3, "braking.png", "torque (N m)",
                     "$D3 using 1:2 with lines title 'regen (DM, motor shaft)', "
                     "$D3 using 1:3 with lines title 'front friction (wheel, shown negative)', "
                     "$D3 using 1:4 with lines title 'rear friction (wheel, shown negative)'");
        const bench_plant_outputs_t *m = &p->last.meter;
        double consumed = m->dc_positive_j / J_PER_WH, recovered = m->dc_negative_j / J_PER_WH;
        if (off > 0 && (size_t)off < len)
            off += snprintf(script + off, len - (size_t)off,
                            "set output '%s/energy.png'\nunset grid\nset grid ytics\n"
                            "set title '%s: energy'\nunset xlabel\nset ylabel 'Wh'\n"
                            "set style fill solid 0.6\nset boxwidth 0.6\nset xtics ('consumed' 0, "
                            "'recovered' 1, 'net' 2, 'lost to friction' 3)\nset xrange [-0.5:3.5]\n"
                            "$E << EOD\n0 %.3f\n1 %.3f\n2 %.3f\n3 %.3f\nEOD\n"
                            "plot $E using 1:2 with boxes notitle, "
                            "$E using 1:2:(sprintf('%%.1f', $2)) with labels offset 0,1 notitle\n",
                            p->dir, p->title, consumed, recovered, consumed + recovered,
                            -p->last.friction_j / J_PER_WH);
        char e[200];
        if (off <= 0 || (size_t)off >= len)
            fprintf(stderr, "hevlab: bench sim: plots skipped: script too long\n");
        else if (plot_run(script, e, sizeof e))
            fprintf(stderr, "hevlab: bench sim: plots skipped: %s\n", e);
        free(script);
    }
    free(p->pts);
    p->pts = NULL;
    return 0;
}

sample_sink_t bench_plot_sink_bind(bench_plot_sink_t *p)
{
    return (sample_sink_t){.ctx = p, .name = "plots", .put = plot_put, .close = plot_close};
}
