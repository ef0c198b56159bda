/* Speed-tracking metrics: RMS/max error, EPA +-2 mph / +-1 s envelope, SAE J2951 ratings. */
#include "host/bench/trace_metrics.h"

#include <math.h>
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
        bool outside = driven_mps[i] < mn - TRACE_EPA_BAND_MPS ||
                       driven_mps[i] > mx + TRACE_EPA_BAND_MPS;
        if (outside && !outside_prev)
            runs++;
        if (outside && i + 1 < n)
            dur += t_s[i + 1] - t_s[i];
        outside_prev = outside;
    }
    *excursion_s = dur;
    return runs;
}

typedef struct {
    double ce_j, iw_j, distance_m, asc_mps;
} j2951_sums_t;

static j2951_sums_t j2951_sums(const vehicle_params_t *v, const double *t, const double *s,
                               size_t n)
{
    j2951_sums_t r = {0};
    double me = v->inertia_wheel_kgm2 / (v->wheel_radius_m * v->wheel_radius_m);
    for (size_t i = 0; i + 1 < n; i++) {
        double dt = t[i + 1] - t[i];
        if (!(dt > 0.0))
            continue;
        double a = (s[i + 1] - s[i]) / dt;
        double vm = 0.5 * (s[i] + s[i + 1]);
        double f_road = vehicle_road_force_n(v, (float)vm);
        double f_inert = me * a;
        double p = (f_road + f_inert) * vm;
        if (p > 0.0)
            r.ce_j += p * dt;
        if (f_inert * vm > 0.0)
            r.iw_j += f_inert * vm * dt;
        r.distance_m += vm * dt;
        r.asc_mps += fabs(a) * dt;
    }
    return r;
}

static double pct(double driven, double target)
{
    return target != 0.0 ? 100.0 * (driven - target) / target : 0.0;
}

void j2951_compute(const vehicle_params_t *v, const double *t_s, const double *target_mps,
                   const double *driven_mps, size_t n, j2951_t *out)
{
    j2951_sums_t T = j2951_sums(v, t_s, target_mps, n);
    j2951_sums_t D = j2951_sums(v, t_s, driven_mps, n);
    out->er_pct = pct(D.ce_j, T.ce_j);
    out->dr_pct = pct(D.distance_m, T.distance_m);
    out->eer_pct = (D.ce_j > 0.0 && T.ce_j > 0.0 && T.distance_m > 0.0)
                       ? 100.0 * (1.0 - (D.distance_m / D.ce_j) / (T.distance_m / T.ce_j))
                       : 0.0;
    out->ascr_pct = pct(D.asc_mps, T.asc_mps);
    out->iwr_pct = pct(D.iw_j, T.iw_j);
    double e2 = 0.0;
    for (size_t i = 0; i < n; i++)
        e2 += (driven_mps[i] - target_mps[i]) * (driven_mps[i] - target_mps[i]);
    out->rmsse_kmh = n ? 3.6 * sqrt(e2 / (double)n) : 0.0;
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
