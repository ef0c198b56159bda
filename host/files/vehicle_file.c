/* Vehicle/bench parameter files: INI through inih, declared as a typed key table
 * (host/util/ini_file). */
#include "host/files/vehicle_file.h"

#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "common/base/units.h"
#include "host/files/motor_map_csv.h"
#include "host/files/plant_file.h"
#include "host/util/ini_file.h"

/* What the table fills: the parameters and the two numbers that make drag_area_m2. */
typedef struct {
    vehicle_params_t v;
    float drag_coeff, frontal_area_m2;
    float max_regen, regen_a, regen_b; /* FASTSim's logistic regen share (read, then checked) */
} load_ctx_t;

/* Keys whose presence vehicle_load checks after the file (ini_key_t.mark). */
enum {
    M_EXPLICIT_INERTIA = 1u << 0, /* [inertia] wheels/powerplant: the inertias are given */
    M_DRAG_AREA = 1u << 1,
    M_DRAG_COEFF = 1u << 2,
    M_FRONTAL_AREA = 1u << 3,
    M_COAST_A = 1u << 4,
    M_COAST_B = 1u << 5,
    M_COAST_C = 1u << 6,
    M_MAX_REGEN = 1u << 7,
    M_REGEN_AB = 1u << 8,
    M_SHARE_TABLE = 1u << 9,
};
#define M_COAST_ALL (M_COAST_A | M_COAST_B | M_COAST_C)

_Static_assert(sizeof(road_load_model_t) == sizeof(int), "INI_ENUM stores an int");
_Static_assert(sizeof(brake_policy_t) == sizeof(int), "INI_ENUM stores an int");
_Static_assert(sizeof(drivetrain_law_t) == sizeof(int), "INI_ENUM stores an int");
_Static_assert(sizeof(vehicle_eff_axis_t) == sizeof(int), "INI_ENUM stores an int");

static void store_rpm(void *dst, double rpm)
{
    *(float *)dst = radps_from_rpm((float)rpm);
}

static void store_grade_pct(void *dst, double pct)
{
    *(float *)dst = atanf((float)pct / 100.0f);
}

static void store_grade_deg(void *dst, double deg)
{
    *(float *)dst = (float)deg * UNITS_PI_F / 180.0f;
}

static int parse_eff_table(ini_file_t *f, const ini_key_t *k, void *base, const char *value);
static int parse_round_trip(ini_file_t *f, const ini_key_t *k, void *base, const char *value);
static int parse_eff_map(ini_file_t *f, const ini_key_t *k, void *base, const char *value);
static int parse_share_table(ini_file_t *f, const ini_key_t *k, void *base, const char *value);

static const ini_name_t road_models[] = {
    {"physical", ROAD_LOAD_PHYSICAL}, {"coastdown", ROAD_LOAD_COASTDOWN}, {NULL, 0}};
static const ini_name_t brake_policies[] = {{"split", BRAKE_POLICY_SPLIT},
                                            {"all-regen", BRAKE_POLICY_ALL_REGEN},
                                            {"none", BRAKE_POLICY_NONE},
                                            {"regen-share", BRAKE_POLICY_REGEN_SHARE},
                                            {NULL, 0}};
static const ini_name_t drivetrain_laws[] = {
    {"physical", DRIVETRAIN_LAW_PHYSICAL}, {"source", DRIVETRAIN_LAW_SOURCE}, {NULL, 0}};
static const ini_name_t eff_axes[] = {
    {"shaft", VEHICLE_EFF_AXIS_SHAFT}, {"output", VEHICLE_EFF_AXIS_OUTPUT}, {NULL, 0}};

#define VO(field) offsetof(load_ctx_t, v.field)
/* a float key of vehicle_params_t */
#define F(sec, k, field, lo, hi)                                                                   \
    {                                                                                              \
        .section = (sec), .key = (k), .type = INI_FLOAT, .offset = VO(field), .min = (lo),         \
        .max = (hi)                                                                                \
    }
/* the same with a loader mark / a unit conversion */
#define FM(sec, k, field, lo, hi, m)                                                               \
    {                                                                                              \
        .section = (sec), .key = (k), .type = INI_FLOAT, .offset = VO(field), .min = (lo),         \
        .max = (hi), .mark = (m)                                                                   \
    }
#define FS(sec, k, field, lo, hi, fn)                                                              \
    {                                                                                              \
        .section = (sec), .key = (k), .type = INI_FLOAT, .offset = VO(field), .min = (lo),         \
        .max = (hi), .store = (fn)                                                                 \
    }

static const ini_key_t vehicle_keys[] = {
    F("vehicle", "mass_kg", mass_kg, 1.0, 1e5),
    F("vehicle", "wheel_radius_m", wheel_radius_m, 0.01, 5.0),
    F("vehicle", "gear_ratio", gear_ratio, 0.01, 100.0),
    F("vehicle", "drivetrain_eff", drivetrain_eff, 0.01, 1.0),
    {"vehicle", "drivetrain_law", INI_ENUM, VO(drivetrain_law), .names = drivetrain_laws},
    FM("inertia", "wheels_kgm2", wheels_inertia_kgm2, 0.0, 1e4, M_EXPLICIT_INERTIA),
    FM("inertia", "powerplant_kgm2", powerplant_inertia_kgm2, 0.0, 1e3, M_EXPLICIT_INERTIA),
    F("inertia", "mass_factor", mass_factor_override, 1.0, 3.0),
    F("inertia", "vehicle_wheel_override_kgm2", inertia_wheel_override_kgm2, 0.0, 1e5),
    {"road", "model", INI_ENUM, VO(road.model), .names = road_models},
    F("road", "rolling_coeff", road.rolling_coeff, 0.0, 0.5),
    F("road", "air_density_kgpm3", road.air_density_kgpm3, 0.0, 5.0),
    FM("road", "drag_area_m2", road.drag_area_m2, 0.0, 50.0, M_DRAG_AREA),
    {"road", "drag_coeff", INI_FLOAT, offsetof(load_ctx_t, drag_coeff), 0.0, 50.0,
     .mark = M_DRAG_COEFF},
    {"road", "frontal_area_m2", INI_FLOAT, offsetof(load_ctx_t, frontal_area_m2), 0.0, 50.0,
     .mark = M_FRONTAL_AREA},
    FM("road", "coast_a_n", road.coast_a_n, 0.0, 1e5, M_COAST_A),
    FM("road", "coast_b_nspm", road.coast_b_nspm, 0.0, 1e4, M_COAST_B),
    FM("road", "coast_c_ns2pm2", road.coast_c_ns2pm2, 0.0, 1e3, M_COAST_C),
    F("road", "zero_speed_band_mps", road.zero_speed_band_mps, 1e-4, 2.0),
    F("road", "gravity_mps2", road.gravity_mps2, 1.0, 30.0),
    FS("road", "grade_pct", grade_rad, -40.0, 40.0, store_grade_pct),
    FS("road", "grade_deg", grade_rad, -20.0, 20.0, store_grade_deg),
    F("road", "headwind_mps", headwind_mps, -50.0, 50.0),
    F("bench", "inertia_dm_kgm2", inertia_dm_kgm2, 0.0, 100.0),
    F("bench", "inertia_dyno_kgm2", inertia_dyno_kgm2, 0.0, 100.0),
    F("bench", "inertia_coupling_kgm2", inertia_coupling_kgm2, 0.0, 100.0),
    F("bench", "rotor_inertia_kgm2", rotor_inertia_override_kgm2, 0.0, 300.0),
    F("bench", "viscous_dm_nmsprad", viscous_dm_nmsprad, 0.0, 100.0),
    F("bench", "viscous_dyno_nmsprad", viscous_dyno_nmsprad, 0.0, 100.0),
    F("motor", "peak_power_w", motor_peak_power_w, 1.0, 1e7),
    F("motor", "peak_torque_nm", motor_peak_torque_nm, 0.01, 1e5),
    F("motor", "rated_power_w", motor_rated_power_w, 1.0, 1e7),
    F("motor", "efficiency", motor_eff, 0.01, 1.0),
    {"motor", "efficiency_table", INI_CUSTOM, 0, .parse = parse_eff_table},
    {"motor", "efficiency_table_axis", INI_ENUM, VO(eff_table_axis), .names = eff_axes},
    {"motor", "efficiency_map", INI_CUSTOM, 0, .parse = parse_eff_map},
    F("battery", "discharge_eff", battery_discharge_eff, 0.01, 1.0),
    F("battery", "charge_eff", battery_charge_eff, 0.01, 1.0),
    {"battery", "round_trip_eff", INI_CUSTOM, 0, .parse = parse_round_trip},
    F("aux", "power_w", aux_power_w, 0.0, 1e6),
    F("brake", "wheelbase_m", brake.wheelbase_m, 0.1, 20.0),
    F("brake", "cg_height_m", brake.cg_height_m, 0.0, 5.0),
    F("brake", "cg_to_front_m", brake.cg_to_front_m, 0.01, 20.0),
    F("brake", "regen_limit_nm", brake.regen_limit_nm, -1e5, 0.0),
    FS("brake", "regen_cutoff_rpm", brake.regen_cutoff_radps, 0.0, 1e5, store_rpm),
    FS("brake", "regen_fade_band_rpm", brake.regen_fade_band_radps, 0.0, 1e5, store_rpm),
    {"brake", "policy", INI_ENUM, VO(brake.policy), .names = brake_policies},
    {"brake", "regen_share_table", INI_CUSTOM, 0, .parse = parse_share_table,
     .mark = M_SHARE_TABLE},
    {"brake", "max_regen", INI_FLOAT, offsetof(load_ctx_t, max_regen), 0.0, 1.0,
     .mark = M_MAX_REGEN},
    {"brake", "regen_a", INI_FLOAT, offsetof(load_ctx_t, regen_a), 0.0, 1e6, .mark = M_REGEN_AB},
    {"brake", "regen_b", INI_FLOAT, offsetof(load_ctx_t, regen_b), 0.0, 100.0, .mark = M_REGEN_AB},
};

static bool parse_float(const char *s, float *out)
{
    double d;
    if (!ini_parse_number(s, &d))
        return false;
    *out = (float)d;
    return isfinite(*out);
}

/* motor.efficiency_table = "frac:eff frac:eff ..." against |P| / rated power. */
static int parse_eff_table(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    (void)k;
    vehicle_params_t *v = &((load_ctx_t *)base)->v;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", value);
    v->eff_table_count = 0;
    for (char *tok = strtok(buf, " \t,"); tok; tok = strtok(NULL, " \t,")) {
        char *colon = strchr(tok, ':');
        float frac, eff;
        if (!colon)
            return ini_file_fail(f, "efficiency_table entry '%s' is not frac:eff", tok);
        *colon = '\0';
        if (!parse_float(tok, &frac) || !parse_float(colon + 1, &eff))
            return ini_file_fail(f, "efficiency_table entry '%s' has a non-number", tok);
        if (v->eff_table_count >= VEHICLE_EFF_TABLE_MAX)
            return ini_file_fail(f, "efficiency_table has more than 16 points");
        v->eff_table_power_frac[v->eff_table_count] = frac;
        v->eff_table_eff[v->eff_table_count] = eff;
        v->eff_table_count++;
    }
    if (v->eff_table_count == 0)
        return ini_file_fail(f, "efficiency_table is empty");
    return 1;
}

/* motor.efficiency_map = FILE.csv (relative to the vehicle file's folder): a speed x torque grid.
 */
static int parse_eff_map(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    (void)k;
    vehicle_params_t *v = &((load_ctx_t *)base)->v;
    char path[PATH_MAX];
    const char *slash = strrchr(f->path, '/');
    if (value[0] == '/' || !slash)
        snprintf(path, sizeof path, "%s", value);
    else
        snprintf(path, sizeof path, "%.*s/%s", (int)(slash - f->path), f->path, value);
    char err[400];
    if (motor_map_csv_load(path, &v->motor_map, err, sizeof err) != 0)
        return ini_file_fail(f, "efficiency_map: %s", err);
    return 1;
}

/* brake.regen_share_table = "speed_mps:share ..." (increasing speeds, shares in [0, 1]). */
static int parse_share_table(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    (void)k;
    regen_share_t *sh = &((load_ctx_t *)base)->v.brake.share;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", value);
    sh->count = 0;
    for (char *tok = strtok(buf, " \t,"); tok; tok = strtok(NULL, " \t,")) {
        char *colon = strchr(tok, ':');
        float mps, share;
        if (!colon)
            return ini_file_fail(f, "regen_share_table entry '%s' is not speed_mps:share", tok);
        *colon = '\0';
        if (!parse_float(tok, &mps) || !parse_float(colon + 1, &share))
            return ini_file_fail(f, "regen_share_table entry '%s' has a non-number", tok);
        if (sh->count >= BRAKE_SHARE_TABLE_MAX)
            return ini_file_fail(f, "regen_share_table has more than %d points",
                                 BRAKE_SHARE_TABLE_MAX);
        if (!(share >= 0.0f) || !(share <= 1.0f) || !(mps >= 0.0f))
            return ini_file_fail(
                f, "regen_share_table entry '%s:%s' needs speed >= 0 and share in [0, 1]", tok,
                colon + 1);
        if (sh->count > 0 && !(mps > sh->speed_mps[sh->count - 1]))
            return ini_file_fail(f, "regen_share_table speeds must increase");
        sh->speed_mps[sh->count] = mps;
        sh->share[sh->count] = share;
        sh->count++;
    }
    if (sh->count == 0)
        return ini_file_fail(f, "regen_share_table is empty");
    sh->mode = REGEN_SHARE_TABLE;
    return 1;
}

/* battery.round_trip_eff in (0, 1]: both efficiencies its square root. */
static int parse_round_trip(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    (void)k;
    vehicle_params_t *v = &((load_ctx_t *)base)->v;
    float x;
    if (!parse_float(value, &x) || !(x > 0.0f) || x > 1.0f)
        return ini_file_fail(f, "round_trip_eff = '%s' is not in (0, 1]", value);
    v->battery_charge_eff = v->battery_discharge_eff = sqrtf(x);
    return 1;
}

/* The default wording, but drag_coeff and frontal_area_m2 say their range in both cases. */
static void vehicle_message(const ini_issue_t *is, char *msg, size_t len)
{
    const ini_key_t *k = is->key;
    bool drag_part = k && (k->mark & (M_DRAG_COEFF | M_FRONTAL_AREA));
    if (drag_part && (is->problem == INI_NOT_NUMBER || is->problem == INI_OUT_OF_RANGE))
        snprintf(msg, len, "%s = '%s' is not a number in [%g, %g]", is->name, is->value, k->min,
                 k->max);
    else
        ini_table_message(is, msg, len);
}

static const ini_table_t vehicle_table = {
    .keys = vehicle_keys,
    .count = sizeof vehicle_keys / sizeof vehicle_keys[0],
    .skip_sections = plant_file_sections, /* the simulated bench's: host/files/plant_file */
    .message = vehicle_message,
};

static const char *finalize_message(core_err_t e)
{
    switch (e) {
    case CORE_ERR_ORDER:
        return "motor efficiency_table fractions must increase (with "
               "efficiency_table_axis = output, fraction/efficiency too)";
    case CORE_ERR_PARAM:
        return "parameters are inconsistent (check ranges: efficiencies in (0,1], "
               "cg_to_front_m < wheelbase_m, positive mass, radius, ratio)";
    default:
        return "invalid parameters";
    }
}

int vehicle_load(const char *path_or_name, vehicle_params_t *out, char *err, size_t err_len)
{
    char path[PATH_MAX];
    ini_file_resolve(path_or_name, "vehicles", path, sizeof path);
    load_ctx_t c = {.regen_a = 500.0f, .regen_b = 0.99f}; /* FASTSim's hard-coded a and b */
    vehicle_defaults(&c.v);
    unsigned given = 0;
    int rc = ini_table_read(path, &vehicle_table, &c, &given, err, err_len);
    *out = c.v;
    if (rc != 0)
        return -1;
    if (given & M_EXPLICIT_INERTIA)
        out->explicit_inertia = true;
    bool have_drag_coeff = given & M_DRAG_COEFF, have_frontal_area = given & M_FRONTAL_AREA;
    if (have_drag_coeff != have_frontal_area) {
        snprintf(err, err_len, "%s: road.drag_coeff and road.frontal_area_m2 go together", path);
        return -1;
    }
    if (have_drag_coeff) {
        if (given & M_DRAG_AREA) {
            snprintf(err, err_len,
                     "%s: give road.drag_area_m2 or drag_coeff with frontal_area_m2, "
                     "not both",
                     path);
            return -1;
        }
        out->road.drag_area_m2 = c.drag_coeff * c.frontal_area_m2;
    }
    if (out->road.model == ROAD_LOAD_COASTDOWN && (given & M_COAST_ALL) != M_COAST_ALL) {
        snprintf(err, err_len,
                 "%s: road.model = coastdown needs coast_a_n, coast_b_nspm, coast_c_ns2pm2", path);
        return -1;
    }
    if ((given & M_REGEN_AB) && !(given & M_MAX_REGEN)) {
        snprintf(err, err_len,
                 "%s: brake.regen_a and regen_b shape the logistic regen share: "
                 "give brake.max_regen with them",
                 path);
        return -1;
    }
    if ((given & M_MAX_REGEN) && (given & M_SHARE_TABLE)) {
        snprintf(err, err_len,
                 "%s: give brake.regen_share_table or the logistic max_regen "
                 "(regen_a, regen_b), not both",
                 path);
        return -1;
    }
    if (given & M_MAX_REGEN)
        out->brake.share = (regen_share_t){.mode = REGEN_SHARE_LOGISTIC,
                                           .max_regen = c.max_regen,
                                           .regen_a = c.regen_a,
                                           .regen_b_per_mph = c.regen_b};
    core_err_t e = vehicle_finalize(out);
    if (e != CORE_OK) {
        snprintf(err, err_len, "%s: %s", path, finalize_message(e));
        return -1;
    }
    return 0;
}
