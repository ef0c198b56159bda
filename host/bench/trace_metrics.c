/* Speed-tracking metrics: RMS/max error, EPA +-2 mph / +-1 s envelope, SAE J2951 ratings. */
#include "host/bench/trace_metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/vehicle/road_load.h"

uint32_t epa_excursions(const double *t_s, const double *target_mps, const double *driven_mps,
                        size_t n, double *excursion_s)
{
    uint32_t runs = 0;
    bool outside_prev = false;
    double dur = 0.0;
    size_t lo = 0, hi = 0;
    for (size_t i = 0; i < n; i++) {
        while (t_s[lo] < t_s[i] - TRACE_EPA_WINDOW_S - 1e-9)
            lo++;
        while (hi + 1 < n && t_s[hi + 1] <= t_s[i] + TRACE_EPA_WINDOW_S + 1e-9)
            hi++;
        double mn = target_mps[lo], mx = target_mps[lo];
        for (size_t k = lo; k <= hi; k++) {
            mn = target_mps[k] < mn ? target_mps[k] : mn;
            mx = target_mps[k] > mx ? target_mps[k] : mx;
        }
        bool outside =
            driven_mps[i] < mn - TRACE_EPA_BAND_MPS || driven_mps[i] > mx + TRACE_EPA_BAND_MPS;
        if (outside && !outside_prev)
            runs++;
        if (outside && i + 1 < n)
            dur += t_s[i + 1] - t_s[i];
        outside_prev = outside;
    }
    *excursion_s = dur;
    return runs;
}

/* J2951's equivalent mass m_e = J_ew / r^2 */
static double j2951_me_kg(const vehicle_params_t *v)
{
    return v->inertia_wheel_kgm2 / (v->wheel_radius_m * v->wheel_radius_m);
}

/* One interval [t0, t1] of speeds s0 -> s1 into the sums (the array and the stream form). */
static void j2951_interval(const vehicle_params_t *v, double me, double t0, double t1, double s0,
                           double s1, j2951_sums_t *r)
{
    double dt = t1 - t0;
    if (!(dt > 0.0))
        return;
    double a = (s1 - s0) / dt;
    double vm = 0.5 * (s0 + s1);
    double f_road = vehicle_road_force_n(v, (float)vm);
    double f_inert = me * a;
    double p = (f_road + f_inert) * vm;
    if (p > 0.0)
        r->ce_j += p * dt;
    if (f_inert * vm > 0.0)
        r->iw_j += f_inert * vm * dt;
    r->distance_m += vm * dt;
    r->asc_mps += fabs(a) * dt;
}

static j2951_sums_t j2951_sums(const vehicle_params_t *v, const double *t, const double *s,
                               size_t n)
{
    j2951_sums_t r = {0};
    double me = j2951_me_kg(v);
    for (size_t i = 0; i + 1 < n; i++)
        j2951_interval(v, me, t[i], t[i + 1], s[i], s[i + 1], &r);
    return r;
}

static double pct(double driven, double target)
{
    return target != 0.0 ? 100.0 * (driven - target) / target : 0.0;
}

/* The ratings from the sums and the sum of squared speed errors over n samples. */
static void j2951_ratings(const j2951_sums_t *t_sums, const j2951_sums_t *d_sums, double e2,
                          size_t n, j2951_t *out)
{
    j2951_sums_t T = *t_sums, D = *d_sums;
    out->er_pct = pct(D.ce_j, T.ce_j);
    out->dr_pct = pct(D.distance_m, T.distance_m);
    out->eer_pct = (D.ce_j > 0.0 && T.ce_j > 0.0 && T.distance_m > 0.0)
                       ? 100.0 * (1.0 - (D.distance_m / D.ce_j) / (T.distance_m / T.ce_j))
                       : 0.0;
    out->ascr_pct = pct(D.asc_mps, T.asc_mps);
    out->iwr_pct = pct(D.iw_j, T.iw_j);
    out->rmsse_kmh = n ? 3.6 * sqrt(e2 / (double)n) : 0.0;
}

void j2951_compute(const vehicle_params_t *v, const double *t_s, const double *target_mps,
                   const double *driven_mps, size_t n, j2951_t *out)
{
    j2951_sums_t T = j2951_sums(v, t_s, target_mps, n);
    j2951_sums_t D = j2951_sums(v, t_s, driven_mps, n);
    double e2 = 0.0;
    for (size_t i = 0; i < n; i++)
        e2 += (driven_mps[i] - target_mps[i]) * (driven_mps[i] - target_mps[i]);
    j2951_ratings(&T, &D, e2, n, out);
}

void speed_metrics_compute(const vehicle_params_t *v, const double *t_s, const double *target_mps,
                           const double *driven_mps, size_t n, speed_metrics_t *out)
{
    memset(out, 0, sizeof *out);
    if (n < 3)
        return;
    double e2 = 0.0, emax = 0.0;
    for (size_t i = 0; i < n; i++) {
        double e = driven_mps[i] - target_mps[i];
        e2 += e * e;
        emax = fabs(e) > emax ? fabs(e) : emax;
    }
    out->speed_error_rms_mps = sqrt(e2 / (double)n);
    out->speed_error_max_mps = emax;
    out->epa_excursions = epa_excursions(t_s, target_mps, driven_mps, n, &out->epa_excursion_s);
    j2951_compute(v, t_s, target_mps, driven_mps, n, &out->j2951);
}

/* ---- the stream form ---- */

void speed_stream_init(speed_stream_t *s, const vehicle_params_t *v)
{
    memset(s, 0, sizeof *s);
    s->vehicle = v;
}

static const speed_point_t *at(const speed_stream_t *s, size_t k)
{
    return &s->buf[k - s->base];
}

/* Judges sample i = s->next against its window; count = the samples that exist (n at the end). */
static void judge_next(speed_stream_t *s, size_t count)
{
    size_t i = s->next;
    double t_i = at(s, i)->t_s;
    while (at(s, s->lo)->t_s < t_i - TRACE_EPA_WINDOW_S - 1e-9)
        s->lo++;
    while (s->hi + 1 < count && at(s, s->hi + 1)->t_s <= t_i + TRACE_EPA_WINDOW_S + 1e-9)
        s->hi++;
    double mn = at(s, s->lo)->target_mps, mx = mn;
    for (size_t k = s->lo; k <= s->hi; k++) {
        double x = at(s, k)->target_mps;
        mn = x < mn ? x : mn;
        mx = x > mx ? x : mx;
    }
    double d = at(s, i)->driven_mps;
    bool outside = d < mn - TRACE_EPA_BAND_MPS || d > mx + TRACE_EPA_BAND_MPS;
    if (outside && !s->outside_prev)
        s->runs++;
    if (outside && i + 1 < count)
        s->excursion_s += at(s, i + 1)->t_s - t_i;
    s->outside_prev = outside;
    s->next++;
}

/* Room for one more sample: drop the ones before the window, grow only when the window is full. */
static int make_room(speed_stream_t *s)
{
    if (s->len < s->cap)
        return 0;
    size_t drop = s->lo - s->base;
    if (drop > 0) {
        memmove(s->buf, s->buf + drop, (s->len - drop) * sizeof *s->buf);
        s->base += drop;
        s->len -= drop;
        return 0;
    }
    size_t cap = s->cap ? 2 * s->cap : 512;
    speed_point_t *b = realloc(s->buf, cap * sizeof *b);
    if (!b)
        return -1;
    s->buf = b;
    s->cap = cap;
    return 0;
}

int speed_stream_add(speed_stream_t *s, double t_s, double target_mps, double driven_mps)
{
    if (s->oom)
        return -1;
    if (make_room(s)) {
        s->oom = true;
        return -1;
    }
    speed_point_t p = {t_s, target_mps, driven_mps};
    s->buf[s->len++] = p;
    double e = driven_mps - target_mps;
    s->e2 += e * e;
    s->emax = fabs(e) > s->emax ? fabs(e) : s->emax;
    if (s->n > 0) {
        double me = j2951_me_kg(s->vehicle);
        j2951_interval(s->vehicle, me, s->prev.t_s, t_s, s->prev.target_mps, target_mps,
                       &s->target);
        j2951_interval(s->vehicle, me, s->prev.t_s, t_s, s->prev.driven_mps, driven_mps,
                       &s->driven);
    }
    s->prev = p;
    s->n++;
    /* a sample beyond the window of the next one to judge completes that window */
    while (s->next + 1 < s->n && t_s > at(s, s->next)->t_s + TRACE_EPA_WINDOW_S + 1e-9)
        judge_next(s, s->n);
    return 0;
}

void speed_stream_finish(speed_stream_t *s, speed_metrics_t *out)
{
    memset(out, 0, sizeof *out);
    if (s->n < 3 || s->oom)
        return;
    while (s->next < s->n)
        judge_next(s, s->n);
    out->speed_error_rms_mps = sqrt(s->e2 / (double)s->n);
    out->speed_error_max_mps = s->emax;
    out->epa_excursions = s->runs;
    out->epa_excursion_s = s->excursion_s;
    j2951_ratings(&s->target, &s->driven, s->e2, s->n, &out->j2951);
}

void speed_stream_free(speed_stream_t *s)
{
    free(s->buf);
    s->buf = NULL;
    s->cap = s->len = 0;
}
