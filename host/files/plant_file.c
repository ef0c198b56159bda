/* Loader of the simulated-plant sections of a bench INI file (inih). */
#include "host/files/plant_file.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "host/util/ini_file.h"

#define PF_TWO_PI 6.283185307179586

typedef enum { PK_REAL, PK_RPM, PK_INT, PK_SHAFT_MODEL, PK_LONG } pk_kind_t;

typedef struct {
    const char *section, *key;
    size_t offset; /* into the load context */
    pk_kind_t kind;
    double lo, hi;  /* allowed range (inclusive) */
} plant_key_t;

typedef struct {
    bench_plant_params_t p;
    double dm_speed_bw_hz, dyno_speed_bw_hz;
} pf_ctx_t;

#define PO(field) offsetof(pf_ctx_t, field)

static const plant_key_t plant_keys[] = {
    {"pmsm", "pole_pairs", PO(p.pmsm.pole_pairs), PK_INT, 1, 50},
    {"pmsm", "rs_ohm", PO(p.pmsm.rs_ohm), PK_REAL, 1e-6, 100},
    {"pmsm", "ld_h", PO(p.pmsm.ld_h), PK_REAL, 1e-7, 1},
    {"pmsm", "lq_h", PO(p.pmsm.lq_h), PK_REAL, 1e-7, 1},
    {"pmsm", "flux_wb", PO(p.pmsm.flux_wb), PK_REAL, 1e-4, 10},
    {"pmsm", "current_max_a", PO(p.pmsm.current_max_a), PK_REAL, 1e-3, 1e5},
    {"pmsm", "current_bw_hz", PO(p.pmsm.current_bw_hz), PK_REAL, 1, 1e5},
    {"pmsm", "modulation_max", PO(p.pmsm.modulation_max), PK_REAL, 0.01, 1},
    {"pmsm", "torque_max_nm", PO(p.pmsm.loop.torque_max_nm), PK_REAL, 1e-3, 1e5},
    {"pmsm", "power_max_w", PO(p.pmsm.loop.power_max_w), PK_REAL, 1, 1e8},
    {"pmsm", "speed_max_rpm", PO(p.pmsm.loop.speed_max_radps), PK_RPM, 1, 1e6},
    {"pmsm", "speed_bw_hz", PO(dm_speed_bw_hz), PK_REAL, 0.01, 1e3},
    {"dcm", "k_vspr", PO(p.dcm.k_vspr), PK_REAL, 1e-4, 100},
    {"dcm", "ra_ohm", PO(p.dcm.ra_ohm), PK_REAL, 1e-6, 100},
    {"dcm", "la_h", PO(p.dcm.la_h), PK_REAL, 1e-7, 10},
    {"dcm", "current_max_a", PO(p.dcm.current_max_a), PK_REAL, 1e-3, 1e5},
    {"dcm", "current_bw_hz", PO(p.dcm.current_bw_hz), PK_REAL, 1, 1e5},
    {"dcm", "link_voltage_v", PO(p.dcm.link_voltage_v), PK_REAL, 1, 1e5},
    {"dcm", "torque_max_nm", PO(p.dcm.loop.torque_max_nm), PK_REAL, 1e-3, 1e5},
    {"dcm", "power_max_w", PO(p.dcm.loop.power_max_w), PK_REAL, 1, 1e8},
    {"dcm", "speed_max_rpm", PO(p.dcm.loop.speed_max_radps), PK_RPM, 1, 1e6},
    {"dcm", "speed_bw_hz", PO(dyno_speed_bw_hz), PK_REAL, 0.01, 1e3},
    {"shaft", "model", PO(p.shaft.rigid), PK_SHAFT_MODEL, 0, 0},
    {"shaft", "stiffness_nmpr", PO(p.shaft.stiffness_nmpr), PK_REAL, 1e-3, 1e9},
    {"shaft", "damping_nmspr", PO(p.shaft.damping_nmspr), PK_REAL, 0, 1e6},
    {"inverter", "const_w", PO(p.inverter.const_w), PK_REAL, 0, 1e5},
    {"inverter", "linear_w_per_a", PO(p.inverter.linear_w_per_a), PK_REAL, 0, 1e3},
    {"inverter", "square_ohm", PO(p.inverter.square_ohm), PK_REAL, 0, 100},
    {"inverter", "standby_w", PO(p.inverter.standby_w), PK_REAL, 0, 1e5},
    {"dc_source", "voltage_v", PO(p.source.voltage_v), PK_REAL, 1, 1e5},
    {"dc_source", "voltage_max_v", PO(p.source.voltage_max_v), PK_REAL, 1, 1e5},
    {"solver", "rtol", PO(p.rtol), PK_REAL, 1e-12, 0.01},
    {"solver", "atol_current_a", PO(p.atol_current_a), PK_REAL, 1e-15, 100},
    {"solver", "atol_speed_radps", PO(p.atol_speed_radps), PK_REAL, 1e-15, 100},
    {"solver", "atol_twist_rad", PO(p.atol_twist_rad), PK_REAL, 1e-15, 1},
    {"solver", "atol_torque_nm", PO(p.atol_torque_nm), PK_REAL, 1e-15, 100},
    {"solver", "reinit_jump_nm", PO(p.reinit_jump_nm), PK_REAL, 1e-9, 1e4},
    {"solver", "max_steps", PO(p.max_steps_per_interval), PK_LONG, 10, 1e9},
};

static const char *const plant_sections[] = {"pmsm", "dcm", "shaft", "inverter", "dc_source",
                                             "solver", NULL};

static bool is_plant_section(const char *s)
{
    for (const char *const *p = plant_sections; *p; p++)
        if (!strcasecmp(*p, s))
            return true;
    return false;
}

static int set_value(ini_file_t *f, const plant_key_t *k, const char *value)
{
    pf_ctx_t *c = f->user;
    char *base = (char *)c;
    if (k->kind == PK_SHAFT_MODEL) {
        bool *rigid = (bool *)(base + k->offset);
        if (!strcasecmp(value, "rigid"))
            *rigid = true;
        else if (!strcasecmp(value, "torsional"))
            *rigid = false;
        else
            return ini_file_fail(f, "[shaft] model must be torsional or rigid, not '%s'%s", value,
                           "");
        return 1;
    }
    double v;
    if (!ini_parse_number(value, &v))
        return ini_file_fail(f, "'%s' is not a number (key %s)", value, k->key);
    if (v < k->lo || v > k->hi) {
        char range[96];
        snprintf(range, sizeof range, "%s out of range [%g, %g]", k->key, k->lo, k->hi);
        return ini_file_fail(f, "%s (got %s)", range, value);
    }
    switch (k->kind) {
    case PK_INT:
        if (v != floor(v))
            return ini_file_fail(f, "%s must be an integer (got %s)", k->key, value);
        *(int *)(base + k->offset) = (int)v;
        break;
    case PK_LONG:
        if (v != floor(v))
            return ini_file_fail(f, "%s must be an integer (got %s)", k->key, value);
        *(long *)(base + k->offset) = (long)v;
        break;
    case PK_RPM:
        *(sunrealtype *)(base + k->offset) = v * PF_TWO_PI / 60.0;
        break;
    default:
        *(double *)(base + k->offset) = v;
        break;
    }
    return 1;
}

static int on_key(ini_file_t *f, const char *section, const char *name, const char *value)
{
    if (!is_plant_section(section))
        return 1; /* vehicle sections belong to host/files/vehicle_file */
    for (size_t i = 0; i < sizeof plant_keys / sizeof plant_keys[0]; i++) {
        const plant_key_t *k = &plant_keys[i];
        if (!strcasecmp(k->section, section) && !strcasecmp(k->key, name))
            return set_value(f, k, value);
    }
    return ini_file_fail(f, "unknown key '%s' in [%s]", name, section);
}

int plant_params_from_vehicle(bench_plant_params_t *p, const vehicle_params_t *v, char *err,
                              size_t err_len)
{
    double jdm = v->inertia_dm_kgm2, jdy = v->inertia_dyno_kgm2, jc = v->inertia_coupling_kgm2;
    if (v->rotor_inertia_override_kgm2 > 0.0f) {
        double s = v->rotor_inertia_override_kgm2 / 0.038;
        jdm = 0.016 * s;
        jdy = 0.019 * s;
        jc = 0.003 * s;
    }
    p->shaft.inertia_dm_kgm2 = jdm + 0.5 * jc;
    p->shaft.inertia_dyno_kgm2 = jdy + 0.5 * jc;
    p->shaft.viscous_dm_nmspr = v->viscous_dm_nmsprad;
    p->shaft.viscous_dyno_nmspr = v->viscous_dyno_nmsprad;
    if (!(p->shaft.inertia_dm_kgm2 > 0.0) || !(p->shaft.inertia_dyno_kgm2 > 0.0)) {
        snprintf(err, err_len, "bench: rotor inertias must be positive (inertia_dm_kgm2, "
                               "inertia_dyno_kgm2 or rotor_inertia_kgm2)");
        return -1;
    }
    return 0;
}

int plant_file_load(const char *path_or_name, const vehicle_params_t *v, bench_plant_params_t *out,
                    char *err, size_t err_len)
{
    char path[PATH_MAX];
    ini_file_resolve(path_or_name, "vehicles", path, sizeof path);
    pf_ctx_t c;
    memset(&c, 0, sizeof c);
    bench_plant_defaults(&c.p);
    c.dm_speed_bw_hz = c.p.pmsm.loop.bandwidth_hz;
    c.dyno_speed_bw_hz = c.p.dcm.loop.bandwidth_hz;
    if (plant_params_from_vehicle(&c.p, v, err, err_len))
        return -1;
    if (ini_file_read(path, on_key, &c, err, err_len) != 0)
        return -1;
    double j = shaft_total_inertia_kgm2(&c.p.shaft);
    speed_loop_tune(&c.p.pmsm.loop, j, c.dm_speed_bw_hz);
    speed_loop_tune(&c.p.dcm.loop, j, c.dyno_speed_bw_hz);
    char verr[200];
    if (bench_plant_validate(&c.p, verr, sizeof verr)) {
        snprintf(err, err_len, "%s: %s", path, verr);
        return -1;
    }
    *out = c.p;
    return 0;
}
