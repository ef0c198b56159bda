/* Vehicle/bench parameter files: INI through inih, a key table with units and ranges. */
#include "host/files/vehicle_file.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "host/files/cycle_file.h"
#include "host/util/ini_file.h"
#include "common/base/units.h"

typedef enum { K_FLOAT, K_RPM, K_PERCENT_GRADE, K_DEG_GRADE } key_kind_t;

typedef struct {
    const char *section;
    const char *key;
    size_t offset; /* into vehicle_params_t, a float */
    key_kind_t kind;
    float min, max; /* accepted range in the file's unit */
} key_def_t;

#define VP(field) offsetof(vehicle_params_t, field)

static const key_def_t key_table[] = {
    {"vehicle", "mass_kg", VP(mass_kg), K_FLOAT, 1.0f, 1e5f},
    {"vehicle", "wheel_radius_m", VP(wheel_radius_m), K_FLOAT, 0.01f, 5.0f},
    {"vehicle", "gear_ratio", VP(gear_ratio), K_FLOAT, 0.01f, 100.0f},
    {"vehicle", "drivetrain_eff", VP(drivetrain_eff), K_FLOAT, 0.01f, 1.0f},
    {"inertia", "wheels_kgm2", VP(wheels_inertia_kgm2), K_FLOAT, 0.0f, 1e4f},
    {"inertia", "powerplant_kgm2", VP(powerplant_inertia_kgm2), K_FLOAT, 0.0f, 1e3f},
    {"inertia", "mass_factor", VP(mass_factor_override), K_FLOAT, 1.0f, 3.0f},
    {"inertia", "vehicle_wheel_override_kgm2", VP(inertia_wheel_override_kgm2), K_FLOAT, 0.0f, 1e5f},
    {"road", "rolling_coeff", VP(road.rolling_coeff), K_FLOAT, 0.0f, 0.5f},
    {"road", "air_density_kgpm3", VP(road.air_density_kgpm3), K_FLOAT, 0.0f, 5.0f},
    {"road", "drag_area_m2", VP(road.drag_area_m2), K_FLOAT, 0.0f, 50.0f},
    {"road", "coast_a_n", VP(road.coast_a_n), K_FLOAT, 0.0f, 1e5f},
    {"road", "coast_b_nspm", VP(road.coast_b_nspm), K_FLOAT, 0.0f, 1e4f},
    {"road", "coast_c_ns2pm2", VP(road.coast_c_ns2pm2), K_FLOAT, 0.0f, 1e3f},
    {"road", "zero_speed_band_mps", VP(road.zero_speed_band_mps), K_FLOAT, 1e-4f, 2.0f},
    {"road", "gravity_mps2", VP(road.gravity_mps2), K_FLOAT, 1.0f, 30.0f},
    {"road", "grade_pct", VP(grade_rad), K_PERCENT_GRADE, -40.0f, 40.0f},
    {"road", "grade_deg", VP(grade_rad), K_DEG_GRADE, -20.0f, 20.0f},
    {"road", "headwind_mps", VP(headwind_mps), K_FLOAT, -50.0f, 50.0f},
    {"bench", "inertia_dm_kgm2", VP(inertia_dm_kgm2), K_FLOAT, 0.0f, 100.0f},
    {"bench", "inertia_dyno_kgm2", VP(inertia_dyno_kgm2), K_FLOAT, 0.0f, 100.0f},
    {"bench", "inertia_coupling_kgm2", VP(inertia_coupling_kgm2), K_FLOAT, 0.0f, 100.0f},
    {"bench", "rotor_inertia_kgm2", VP(rotor_inertia_override_kgm2), K_FLOAT, 0.0f, 300.0f},
    {"bench", "viscous_dm_nmsprad", VP(viscous_dm_nmsprad), K_FLOAT, 0.0f, 100.0f},
    {"bench", "viscous_dyno_nmsprad", VP(viscous_dyno_nmsprad), K_FLOAT, 0.0f, 100.0f},
    {"motor", "peak_power_w", VP(motor_peak_power_w), K_FLOAT, 1.0f, 1e7f},
    {"motor", "peak_torque_nm", VP(motor_peak_torque_nm), K_FLOAT, 0.01f, 1e5f},
    {"motor", "rated_power_w", VP(motor_rated_power_w), K_FLOAT, 1.0f, 1e7f},
    {"motor", "efficiency", VP(motor_eff), K_FLOAT, 0.01f, 1.0f},
    {"battery", "discharge_eff", VP(battery_discharge_eff), K_FLOAT, 0.01f, 1.0f},
    {"battery", "charge_eff", VP(battery_charge_eff), K_FLOAT, 0.01f, 1.0f},
    {"aux", "power_w", VP(aux_power_w), K_FLOAT, 0.0f, 1e6f},
    {"brake", "wheelbase_m", VP(brake.wheelbase_m), K_FLOAT, 0.1f, 20.0f},
    {"brake", "cg_height_m", VP(brake.cg_height_m), K_FLOAT, 0.0f, 5.0f},
    {"brake", "cg_to_front_m", VP(brake.cg_to_front_m), K_FLOAT, 0.01f, 20.0f},
    {"brake", "regen_limit_nm", VP(brake.regen_limit_nm), K_FLOAT, -1e5f, 0.0f},
    {"brake", "regen_cutoff_rpm", VP(brake.regen_cutoff_radps), K_RPM, 0.0f, 1e5f},
    {"brake", "regen_fade_band_rpm", VP(brake.regen_fade_band_radps), K_RPM, 0.0f, 1e5f},
};

/* Sections read by the simulated bench's loader (host/files/plant_file, exactly its sections): skipped.
 * Any other section is unknown here, so a misspelt plant section is an error, not ignored. */
static const char *const foreign_sections[] = {"pmsm", "dcm", "shaft", "inverter", "dc_source",
                                               "solver", NULL};

typedef struct {
    vehicle_params_t *v;
    float drag_coeff, frontal_area_m2;
    bool have_drag_coeff, have_frontal_area, have_drag_area, have_physical;
    unsigned coast_keys; /* bit 0 A, bit 1 B, bit 2 C */
} load_ctx_t;

static bool parse_float(const char *s, float *out)
{
    double d;
    if (!ini_parse_number(s, &d))
        return false;
    *out = (float)d;
    return isfinite(*out);
}

static bool is_foreign(const char *section)
{
    for (const char *const *f = foreign_sections; *f; f++)
        if (!strcasecmp(*f, section))
            return true;
    return false;
}

/* motor.efficiency_table = "frac:eff frac:eff ..." against |P| / rated power. */
static int parse_eff_table(ini_file_t *f, const char *value)
{
    load_ctx_t *c = f->user;
    vehicle_params_t *v = c->v;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", value);
    v->eff_table_count = 0;
    for (char *tok = strtok(buf, " \t,"); tok; tok = strtok(NULL, " \t,")) {
        char *colon = strchr(tok, ':');
        float frac, eff;
        if (!colon)
            return ini_file_fail(f, "efficiency_table entry '%s' is not frac:eff%s", tok, "");
        *colon = '\0';
        if (!parse_float(tok, &frac) || !parse_float(colon + 1, &eff))
            return ini_file_fail(f, "efficiency_table entry '%s' has a non-number%s", tok, "");
        if (v->eff_table_count >= VEHICLE_EFF_TABLE_MAX)
            return ini_file_fail(f, "efficiency_table has more than 16 points%s%s", "", "");
        v->eff_table_power_frac[v->eff_table_count] = frac;
        v->eff_table_eff[v->eff_table_count] = eff;
        v->eff_table_count++;
    }
    if (v->eff_table_count == 0)
        return ini_file_fail(f, "efficiency_table is empty%s%s", "", "");
    return 1;
}

static int handle_special(ini_file_t *f, const char *section, const char *name,
                          const char *value)
{
    load_ctx_t *c = f->user;
    vehicle_params_t *v = c->v;
    float x;
    if (!strcmp(section, "road") && !strcmp(name, "model")) {
        if (!strcmp(value, "physical"))
            v->road.model = ROAD_LOAD_PHYSICAL;
        else if (!strcmp(value, "coastdown"))
            v->road.model = ROAD_LOAD_COASTDOWN;
        else
            return ini_file_fail(f, "road.model '%s' is not physical or coastdown%s", value, "");
        return 1;
    }
    if (!strcmp(section, "brake") && !strcmp(name, "policy")) {
        if (!strcmp(value, "split"))
            v->brake.policy = BRAKE_POLICY_SPLIT;
        else if (!strcmp(value, "all-regen"))
            v->brake.policy = BRAKE_POLICY_ALL_REGEN;
        else if (!strcmp(value, "none"))
            v->brake.policy = BRAKE_POLICY_NONE;
        else
            return ini_file_fail(f, "brake.policy '%s' is not split, all-regen or none%s", value, "");
        return 1;
    }
    if (!strcmp(section, "motor") && !strcmp(name, "efficiency_table"))
        return parse_eff_table(f, value);
    if (!strcmp(section, "road") && (!strcmp(name, "drag_coeff") || !strcmp(name, "frontal_area_m2"))) {
        if (!parse_float(value, &x) || x < 0.0f || x > 50.0f)
            return ini_file_fail(f, "%s = '%s' is not a number in [0, 50]", name, value);
        if (name[0] == 'd') {
            c->drag_coeff = x;
            c->have_drag_coeff = true;
        } else {
            c->frontal_area_m2 = x;
            c->have_frontal_area = true;
        }
        return 1;
    }
    if (!strcmp(section, "battery") && !strcmp(name, "round_trip_eff")) {
        if (!parse_float(value, &x) || !(x > 0.0f) || x > 1.0f)
            return ini_file_fail(f, "round_trip_eff = '%s' is not in (0, 1]%s", value, "");
        v->battery_charge_eff = v->battery_discharge_eff = sqrtf(x);
        return 1;
    }
    return -1; /* not special */
}

static int on_ini_key(ini_file_t *f, const char *section, const char *name, const char *value)
{
    load_ctx_t *c = f->user;
    if (is_foreign(section))
        return 1;
    if (!*section)
        return ini_file_fail(f, "key '%s' before any [section]%s", name, "");
    int special = handle_special(f, section, name, value);
    if (special >= 0)
        return special;
    bool section_known = false;
    for (size_t i = 0; i < sizeof key_table / sizeof key_table[0]; i++) {
        const key_def_t *k = &key_table[i];
        if (strcmp(k->section, section))
            continue;
        section_known = true;
        if (strcmp(k->key, name))
            continue;
        float x;
        if (!parse_float(value, &x))
            return ini_file_fail(f, "%s = '%s' is not a number", name, value);
        if (x < k->min || x > k->max) {
            char range[64];
            snprintf(range, sizeof range, "%g .. %g", (double)k->min, (double)k->max);
            return ini_file_fail(f, "%s is outside its range %s", name, range);
        }
        float *dst = (float *)((char *)c->v + k->offset);
        switch (k->kind) {
        case K_RPM: *dst = radps_from_rpm(x); break;
        case K_PERCENT_GRADE: *dst = atanf(x / 100.0f); break;
        case K_DEG_GRADE: *dst = x * UNITS_PI_F / 180.0f; break;
        default: *dst = x; break;
        }
        if (!strcmp(section, "inertia") && strncmp(name, "vehicle_wheel", 13) && strcmp(name, "mass_factor"))
            c->v->explicit_inertia = true;
        if (!strcmp(name, "drag_area_m2"))
            c->have_drag_area = true;
        if (!strncmp(name, "coast_", 6))
            c->coast_keys |= name[6] == 'a' ? 1u : name[6] == 'b' ? 2u : 4u;
        if (!strcmp(name, "rolling_coeff"))
            c->have_physical = true;
        return 1;
    }
    if (!section_known && strcmp(section, "road") && strcmp(section, "brake") &&
        strcmp(section, "motor") && strcmp(section, "battery"))
        return ini_file_fail(f, "unknown section [%s]%s", section, "");
    return ini_file_fail(f, "unknown key '%s' in [%s]", name, section);
}

static const char *finalize_message(core_err_t e)
{
    switch (e) {
    case CORE_ERR_ORDER: return "motor efficiency_table fractions must increase";
    case CORE_ERR_PARAM: return "parameters are inconsistent (check ranges: efficiencies in (0,1], "
                                "cg_to_front_m < wheelbase_m, positive mass, radius, ratio)";
    default: return "invalid parameters";
    }
}

int vehicle_load(const char *path_or_name, vehicle_params_t *out, char *err, size_t err_len)
{
    char path[PATH_MAX];
    ini_file_resolve(path_or_name, "vehicles", path, sizeof path);
    vehicle_defaults(out);
    load_ctx_t c = {.v = out};
    if (ini_file_read(path, on_ini_key, &c, err, err_len) != 0)
        return -1;
    if (c.have_drag_coeff != c.have_frontal_area) {
        snprintf(err, err_len, "%s: road.drag_coeff and road.frontal_area_m2 go together", path);
        return -1;
    }
    if (c.have_drag_coeff) {
        if (c.have_drag_area) {
            snprintf(err, err_len, "%s: give road.drag_area_m2 or drag_coeff with frontal_area_m2, "
                                   "not both", path);
            return -1;
        }
        out->road.drag_area_m2 = c.drag_coeff * c.frontal_area_m2;
    }
    if (out->road.model == ROAD_LOAD_COASTDOWN && c.coast_keys != 7u) {
        snprintf(err, err_len, "%s: road.model = coastdown needs coast_a_n, coast_b_nspm, coast_c_ns2pm2",
                 path);
        return -1;
    }
    core_err_t e = vehicle_finalize(out);
    if (e != CORE_OK) {
        snprintf(err, err_len, "%s: %s", path, finalize_message(e));
        return -1;
    }
    return 0;
}
