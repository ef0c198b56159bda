/* Loader of the simulated-plant sections of a bench INI file: a typed key table
 * (host/util/ini_file). */
#include "host/files/plant_file.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>

#include "host/util/ini_file.h"

#define PF_TWO_PI 6.283185307179586

typedef struct {
    bench_plant_params_t p;
    double dm_speed_bw_hz, dyno_speed_bw_hz;
} pf_ctx_t;

static void store_rpm(void *dst, double rpm)
{
    *(sunrealtype *)dst = rpm * PF_TWO_PI / 60.0;
}

static const ini_name_t shaft_models[] = {{"torsional", 0}, {"rigid", 1}, {NULL, 0}};

#define PO(field) offsetof(pf_ctx_t, field)
/* {section, key, field of pf_ctx_t, min, max}: a double / an rpm stored in rad/s / a whole number
 */
#define R(sec, k, field, lo, hi)                                                                   \
    {                                                                                              \
        .section = (sec), .key = (k), .type = INI_DOUBLE, .offset = PO(field), .min = (lo),        \
        .max = (hi)                                                                                \
    }
#define RPM(sec, k, field, lo, hi)                                                                 \
    {                                                                                              \
        .section = (sec), .key = (k), .type = INI_DOUBLE, .offset = PO(field), .min = (lo),        \
        .max = (hi), .store = store_rpm                                                            \
    }
#define W(sec, k, type_, field, lo, hi)                                                            \
    {                                                                                              \
        .section = (sec), .key = (k), .type = (type_), .offset = PO(field), .min = (lo),           \
        .max = (hi)                                                                                \
    }

static const ini_key_t plant_keys[] = {
    W("pmsm", "pole_pairs", INI_INT, p.pmsm.pole_pairs, 1, 50),
    R("pmsm", "rs_ohm", p.pmsm.rs_ohm, 1e-6, 100),
    R("pmsm", "ld_h", p.pmsm.ld_h, 1e-7, 1),
    R("pmsm", "lq_h", p.pmsm.lq_h, 1e-7, 1),
    R("pmsm", "flux_wb", p.pmsm.flux_wb, 1e-4, 10),
    R("pmsm", "current_max_a", p.pmsm.current_max_a, 1e-3, 1e5),
    R("pmsm", "current_bw_hz", p.pmsm.current_bw_hz, 1, 1e5),
    R("pmsm", "modulation_max", p.pmsm.modulation_max, 0.01, 1),
    R("pmsm", "torque_max_nm", p.pmsm.loop.torque_max_nm, 1e-3, 1e5),
    R("pmsm", "power_max_w", p.pmsm.loop.power_max_w, 1, 1e8),
    RPM("pmsm", "speed_max_rpm", p.pmsm.loop.speed_max_radps, 1, 1e6),
    R("pmsm", "speed_bw_hz", dm_speed_bw_hz, 0.01, 1e3),
    R("dcm", "k_vspr", p.dcm.k_vspr, 1e-4, 100),
    R("dcm", "ra_ohm", p.dcm.ra_ohm, 1e-6, 100),
    R("dcm", "la_h", p.dcm.la_h, 1e-7, 10),
    R("dcm", "current_max_a", p.dcm.current_max_a, 1e-3, 1e5),
    R("dcm", "current_bw_hz", p.dcm.current_bw_hz, 1, 1e5),
    R("dcm", "link_voltage_v", p.dcm.link_voltage_v, 1, 1e5),
    R("dcm", "torque_max_nm", p.dcm.loop.torque_max_nm, 1e-3, 1e5),
    R("dcm", "power_max_w", p.dcm.loop.power_max_w, 1, 1e8),
    RPM("dcm", "speed_max_rpm", p.dcm.loop.speed_max_radps, 1, 1e6),
    R("dcm", "speed_bw_hz", dyno_speed_bw_hz, 0.01, 1e3),
    {"shaft", "model", INI_BOOL, PO(p.shaft.rigid), .names = shaft_models},
    R("shaft", "stiffness_nmpr", p.shaft.stiffness_nmpr, 1e-3, 1e9),
    R("shaft", "damping_nmspr", p.shaft.damping_nmspr, 0, 1e6),
    R("inverter", "const_w", p.inverter.const_w, 0, 1e5),
    R("inverter", "linear_w_per_a", p.inverter.linear_w_per_a, 0, 1e3),
    R("inverter", "square_ohm", p.inverter.square_ohm, 0, 100),
    R("inverter", "standby_w", p.inverter.standby_w, 0, 1e5),
    R("dc_source", "voltage_v", p.source.voltage_v, 1, 1e5),
    R("dc_source", "voltage_max_v", p.source.voltage_max_v, 1, 1e5),
    R("solver", "rtol", p.rtol, 1e-12, 0.01),
    R("solver", "atol_current_a", p.atol_current_a, 1e-15, 100),
    R("solver", "atol_speed_radps", p.atol_speed_radps, 1e-15, 100),
    R("solver", "atol_twist_rad", p.atol_twist_rad, 1e-15, 1),
    R("solver", "atol_torque_nm", p.atol_torque_nm, 1e-15, 100),
    R("solver", "reinit_jump_nm", p.reinit_jump_nm, 1e-9, 1e4),
    W("solver", "max_steps", INI_LONG, p.max_steps_per_interval, 10, 1e9),
};

/* The sections of plant_keys, and [hil] (host/files/hil_limits_file) and the CANopen ones
 * (host/files/canopen_file): the vehicle loader skips them. */
const char *const plant_file_sections[] = {
    "pmsm", "dcm",     "shaft",      "inverter",     "dc_source",      "solver",
    "hil",  "canopen", "canopen.dm", "canopen.dyno", "canopen.source", NULL};

/* This loader's wording (the shell suites check parts of it); the rest is the default. */
static void plant_message(const ini_issue_t *is, char *msg, size_t len)
{
    const ini_key_t *k = is->key;
    char names[96];
    switch (is->problem) {
    case INI_NOT_NUMBER:
        snprintf(msg, len, "'%s' is not a number (key %s)", is->value, k->key);
        break;
    case INI_OUT_OF_RANGE:
        snprintf(msg, len, "%s out of range [%g, %g] (got %s)", k->key, k->min, k->max, is->value);
        break;
    case INI_NOT_WHOLE:
        snprintf(msg, len, "%s must be an integer (got %s)", k->key, is->value);
        break;
    case INI_BAD_NAME:
        ini_table_names(k, names, sizeof names);
        snprintf(msg, len, "[%s] %s must be %s, not '%s'", k->section, k->key, names, is->value);
        break;
    default:
        ini_table_message(is, msg, len);
        break;
    }
}

/* Case does not matter here; sections that are not the plant's are the vehicle loader's. */
static const ini_table_t plant_table = {
    .keys = plant_keys,
    .count = sizeof plant_keys / sizeof plant_keys[0],
    .nocase = true,
    .skip_unknown_sections = true,
    .message = plant_message,
};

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
        snprintf(err, err_len,
                 "bench: rotor inertias must be positive (inertia_dm_kgm2, "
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
    if (ini_table_read(path, &plant_table, &c, NULL, err, err_len) != 0)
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
