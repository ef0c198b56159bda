/* FASTSim vehicle database rows to hevlab vehicle files (battery-electric cars). */
#include "host/files/fastsim_vehicle.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "host/files/csv_reader.h"
#include "host/util/printable.h"
#include "host/files/vehicle_file.h"
#include "host/util/ini_file.h"

/* FASTSim constants the mapping mirrors (python/fastsim/parameters.py, vehicle.py). */
#define FS_AIR_DENSITY_KGPM3 1.2
#define FS_REGEN_A 500.0
#define FS_REGEN_B_PER_MPH 0.99
#define FS_MODERN_MAX_EFF 0.95
#define FS_MAX_CURVE_POINTS 16 /* the vehicle file's efficiency_table limit */

/* FASTSim's baseline motor curves on output-power fractions (vehicle.py). */
static const double fs_perc[11] = {0, .02, .04, .06, .08, .10, .20, .40, .60, .80, 1.0};
static const double fs_large[11] = {.83, .85, .87, .89, .90, .91, .93, .94, .94, .93, .92};
static const double fs_small[11] = {.12, .16, .21, .29, .35, .42, .75, .92, .93, .93, .92};

/* The numeric columns the mapping reads. */
enum {
    C_DRAG,
    C_AREA,
    C_GLIDER,
    C_CG,
    C_AXLE_FRAC,
    C_WHEELBASE,
    C_CARGO,
    C_OVERRIDE,
    C_FS_KW,
    C_FS_KWH,
    C_FS_KWH_PER_KG,
    C_FC_KW,
    C_FC_BASE,
    C_FC_KW_PER_KG,
    C_MC_KW,
    C_MC_KG_PER_KW,
    C_MC_BASE,
    C_ESS_KW,
    C_ESS_KWH,
    C_ESS_KG_PER_KWH,
    C_ESS_BASE,
    C_ESS_RT,
    C_WHEEL_J,
    C_NUM_WHEELS,
    C_RR,
    C_RADIUS,
    C_AUX,
    C_TRANS_KG,
    C_TRANS_EFF,
    C_MULT,
    C_MAX_REGEN,
    C_VAL_UDDS,
    C_VAL_HWY,
    C_COUNT
};
static const char *const col_names[C_COUNT] = {"drag_coef",
                                               "frontal_area_m2",
                                               "glider_kg",
                                               "veh_cg_m",
                                               "drive_axle_weight_frac",
                                               "wheel_base_m",
                                               "cargo_kg",
                                               "veh_override_kg",
                                               "fs_max_kw",
                                               "fs_kwh",
                                               "fs_kwh_per_kg",
                                               "fc_max_kw",
                                               "fc_base_kg",
                                               "fc_kw_per_kg",
                                               "mc_max_kw",
                                               "mc_pe_kg_per_kw",
                                               "mc_pe_base_kg",
                                               "ess_max_kw",
                                               "ess_max_kwh",
                                               "ess_kg_per_kwh",
                                               "ess_base_kg",
                                               "ess_round_trip_eff",
                                               "wheel_inertia_kg_m2",
                                               "num_wheels",
                                               "wheel_rr_coef",
                                               "wheel_radius_m",
                                               "aux_kw",
                                               "trans_kg",
                                               "trans_eff",
                                               "comp_mass_multiplier",
                                               "max_regen",
                                               "val_udds_kwh_per_mile",
                                               "val_hwy_kwh_per_mile"};
/* Columns that may be empty (0 or "not given"). */
static bool may_be_empty(int c)
{
    return c == C_OVERRIDE || c == C_VAL_UDDS || c == C_VAL_HWY || c == C_CG || c == C_AXLE_FRAC ||
           c == C_WHEELBASE;
}

typedef struct {
    const char *path;
    char *err;
    size_t err_len;
} ctx_t;

static int at_fail(const ctx_t *c, const csv_field_t *f, const char *fmt, const char *a,
                   const char *b)
{
    char msg[300];
    snprintf(msg, sizeof msg, fmt, a, b);
    snprintf(c->err, c->err_len, "%s:%d:%d: %s", c->path, f->line, f->column, msg);
    return -1;
}

static int find_col(const csv_record_t *h, const char *name)
{
    for (size_t j = 0; j < h->count; j++)
        if (!strcmp(h->fields[j].text, name))
            return (int)j;
    return -1;
}

/* "[0.1, 0.2, ...]" (FASTSim's list cells) into xs; the count, or -1. */
static int parse_list(const char *s, double *xs, int max)
{
    while (*s == ' ')
        s++;
    if (*s != '[')
        return -1;
    s++;
    int n = 0;
    for (;;) {
        while (*s == ' ')
            s++;
        if (*s == ']' && n == 0)
            return 0;
        char *end;
        double x = strtod(s, &end);
        if (end == s || !isfinite(x) || n == max)
            return -1;
        xs[n++] = x;
        s = end;
        while (*s == ' ')
            s++;
        if (*s == ',') {
            s++;
            continue;
        }
        if (*s == ']') {
            s++;
            while (*s == ' ')
                s++;
            return *s ? -1 : n;
        }
        return -1;
    }
}

/* FASTSim's default motor curve for a motor of mc_kw (vehicle.py): the large curve raised so
 * its peak is modern_max, blended with the small one by motor size. */
static void default_curve(double mc_kw, double *eff)
{
    double w = (mc_kw - 7.5) / (75.0 - 7.5);
    w = w < 0 ? 0 : w > 1 ? 1 : w;
    double peak = 0;
    for (int i = 0; i < 11; i++)
        peak = fs_large[i] > peak ? fs_large[i] : peak;
    for (int i = 0; i < 11; i++)
        eff[i] = (fs_large[i] + FS_MODERN_MAX_EFF - peak) * w + fs_small[i] * (1 - w);
}

static int import_row(const char *csv_path, const fastsim_pick_t *pick, FILE *out,
                      fastsim_import_info_t *info, char *err, size_t err_len)
{
    ctx_t c = {csv_path, err, err_len};
    *info = (fastsim_import_info_t){0};
    csv_table_t t;
    if (csv_read(csv_path, &t, err, err_len) != 0)
        return -1;
    int rc = -1;
    if (t.count < 2) {
        snprintf(err, err_len, "%s: no vehicle rows (a header and one row per vehicle expected)",
                 csv_path);
        goto done;
    }
    const csv_record_t *h = &t.records[0];
    int col[C_COUNT], c_sel = find_col(h, "selection"), c_name = find_col(h, "Scenario name");
    int c_type = find_col(h, "veh_pt_type"), c_perc = find_col(h, "mc_pwr_out_perc");
    int c_map = find_col(h, "mc_eff_map"), c_year = find_col(h, "veh_year");
    if (c_sel < 0 || c_name < 0 || c_type < 0 || c_perc < 0 || c_map < 0) {
        at_fail(&c, &h->fields[0], "header lacks %s (not FASTSim_py_veh_db.csv's columns?)%s",
                c_sel < 0    ? "'selection'"
                : c_name < 0 ? "'Scenario name'"
                : c_type < 0 ? "'veh_pt_type'"
                : c_perc < 0 ? "'mc_pwr_out_perc'"
                             : "'mc_eff_map'",
                "");
        goto done;
    }
    for (int k = 0; k < C_COUNT; k++) {
        col[k] = find_col(h, col_names[k]);
        if (col[k] < 0) {
            at_fail(&c, &h->fields[0], "header lacks the column '%s'%s", col_names[k], "");
            goto done;
        }
    }
    /* the row */
    const csv_record_t *row = NULL;
    for (size_t r = 1; r < t.count; r++) {
        const csv_record_t *x = &t.records[r];
        if (x->count != h->count) {
            char a[64], b[64];
            snprintf(a, sizeof a, "%zu", x->count);
            snprintf(b, sizeof b, "%zu", h->count);
            at_fail(&c, &x->fields[0], "row has %s fields, the header %s", a, b);
            goto done;
        }
        bool hit;
        if (pick->by_name) {
            hit = !strcasecmp(x->fields[c_name].text, pick->name);
        } else {
            double s;
            hit = ini_parse_number(x->fields[c_sel].text, &s) && s == (double)pick->selection;
        }
        if (hit && row) {
            char name_s[80], sel_s[24];
            at_fail(&c, &x->fields[c_name],
                    "a second row named '%s' (use --select with its "
                    "selection number %s)",
                    printable_text(pick->name, name_s, sizeof name_s),
                    printable_text(x->fields[c_sel].text, sel_s, sizeof sel_s));
            goto done;
        }
        if (hit)
            row = x;
    }
    if (!row) {
        char name_s[80];
        if (pick->by_name)
            snprintf(err, err_len, "%s: no row with Scenario name '%s'", csv_path,
                     printable_text(pick->name, name_s, sizeof name_s));
        else
            snprintf(err, err_len, "%s: no row with selection %ld", csv_path, pick->selection);
        goto done;
    }
    double x[C_COUNT];
    for (int k = 0; k < C_COUNT; k++) {
        const csv_field_t *f = &row->fields[col[k]];
        if (!f->text[0] && may_be_empty(k)) {
            x[k] = 0;
            continue;
        }
        if (!ini_parse_number(f->text, &x[k])) {
            char shown[48];
            at_fail(&c, f, "%s = '%s' is not a number", col_names[k],
                    printable_text(f->text, shown, sizeof shown));
            goto done;
        }
    }
    /* the row's texts as they go into messages and the written file's comments: one line each */
    char name[128], type[32];
    printable_text(row->fields[c_name].text, name, sizeof name);
    printable_text(row->fields[c_type].text, type, sizeof type);
    snprintf(info->name, sizeof info->name, "%s", name);
    info->line = row->line;
    double sel = 0;
    ini_parse_number(row->fields[c_sel].text, &sel);
    info->selection = (long)sel;
    /* what hevlab can represent: a battery-electric car */
    const csv_field_t *tf = &row->fields[c_type];
    if (strcasecmp(type, "BEV") != 0 && strcmp(type, "4") != 0) {
        const char *what =
            !strcasecmp(type, "Conv") || !strcmp(type, "1")
                ? "a conventional car: an engine and fuel (fc_*, fs_*)"
            : !strcasecmp(type, "HEV") || !strcmp(type, "2")
                ? "a hybrid: an engine and fuel storage beside the motor (fc_*, fs_*) and the "
                  "hybrid's control (mph_fc_on, kw_demand_fc_on, ess_*_to_fc_*)"
            : !strcasecmp(type, "PHEV") || !strcmp(type, "3")
                ? "a plug-in hybrid: an engine and fuel storage (fc_*, fs_*) and "
                  "charge-depleting/sustaining control"
                : "an unknown powertrain type";
        at_fail(&c, tf,
                "veh_pt_type '%s' is %s; hevlab vehicle files model battery-electric "
                "cars only (no engine, fuel converter or fuel storage model)",
                type, what);
        goto done;
    }
    if (x[C_FC_KW] > 0 || x[C_FS_KWH] > 0 || x[C_FS_KW] > 0) {
        at_fail(&c, &row->fields[col[x[C_FC_KW] > 0 ? C_FC_KW : C_FS_KWH]],
                "a BEV row with a fuel converter or fuel store (%s); hevlab has no engine or "
                "fuel-cell model%s",
                x[C_FC_KW] > 0 ? "fc_max_kw > 0" : "fs_kwh or fs_max_kw > 0", "");
        goto done;
    }
    if (!(x[C_MC_KW] > 0) || !(x[C_ESS_KWH] > 0) || !(x[C_RADIUS] > 0) || !(x[C_TRANS_EFF] > 0) ||
        x[C_TRANS_EFF] > 1 || !(x[C_ESS_RT] > 0) || x[C_ESS_RT] > 1 || x[C_MAX_REGEN] < 0 ||
        x[C_MAX_REGEN] > 1 || !(x[C_NUM_WHEELS] >= 0)) {
        at_fail(&c, &row->fields[c_name],
                "row '%s' lacks a motor, a battery, a wheel radius, "
                "or has an efficiency/max_regen outside [0, 1]%s",
                name, "");
        goto done;
    }
    /* mass: FASTSim's rule (vehicle.py set_veh_mass) */
    double ess_kg = (x[C_ESS_KWH] * x[C_ESS_KG_PER_KWH] + x[C_ESS_BASE]) * x[C_MULT];
    double mc_kg = (x[C_MC_BASE] + x[C_MC_KG_PER_KW] * x[C_MC_KW]) * x[C_MULT];
    double trans_kg = x[C_TRANS_KG] * x[C_MULT];
    double mass =
        x[C_OVERRIDE] > 0 ? x[C_OVERRIDE] : x[C_GLIDER] + x[C_CARGO] + trans_kg + ess_kg + mc_kg;
    info->mass_kg = mass;
    /* motor curve */
    double perc[FS_MAX_CURVE_POINTS + 1], eff[FS_MAX_CURVE_POINTS + 1];
    const csv_field_t *mf = &row->fields[c_map], *pf = &row->fields[c_perc];
    int ne = mf->text[0] ? parse_list(mf->text, eff, FS_MAX_CURVE_POINTS + 1) : 0;
    int np = pf->text[0] ? parse_list(pf->text, perc, FS_MAX_CURVE_POINTS + 1) : 0;
    bool default_map = ne == 0;
    if (ne < 0) {
        at_fail(&c, mf, "mc_eff_map is not a list [e1, e2, ...] of at most 16 numbers%s%s", "", "");
        goto done;
    }
    if (default_map) {
        memcpy(perc, fs_perc, sizeof fs_perc);
        default_curve(x[C_MC_KW], eff);
        ne = 11; /* the default curve: 11 points of perc and eff */
    } else if (np != ne) {
        at_fail(&c, pf, "mc_pwr_out_perc has not as many points as mc_eff_map%s%s", "", "");
        goto done;
    }
    char year[16] = "", path_s[104];
    if (c_year >= 0)
        printable_text(row->fields[c_year].text, year, sizeof year);

    fprintf(out, "; %s (FASTSim vehicle database, selection %ld%s%s), imported by\n", name,
            info->selection, year[0] ? ", model year " : "", year);
    fprintf(out, "; `hevlab vehicle import fastsim %s` from line %d. Mirrors FASTSim's battery-\n",
            printable_text(csv_path, path_s, sizeof path_s), row->line);
    fprintf(out, "; electric model (NREL FASTSim, Apache-2.0; docs/validation.md):\n");
    fprintf(out,
            ";   mass = glider %g + cargo %g + %g x (trans %g + ESS %g kWh x %g + %g + motor %g + "
            "%g x %g kW)\n",
            x[C_GLIDER], x[C_CARGO], x[C_MULT], x[C_TRANS_KG], x[C_ESS_KWH], x[C_ESS_KG_PER_KWH],
            x[C_ESS_BASE], x[C_MC_BASE], x[C_MC_KG_PER_KW], x[C_MC_KW]);
    if (x[C_OVERRIDE] > 0)
        fprintf(out, ";   (veh_override_kg = %g is given and used instead)\n", x[C_OVERRIDE]);
    fprintf(
        out,
        ";   air density 1.2 kg/m^3 as FASTSim; no gear ratio in FASTSim: the motor turns with "
        "the\n"
        ";   wheels here (gear_ratio 1) and nothing depends on its speed (no regen cut-off, no "
        "map);\n"
        ";   trans_eff as the physical drivetrain law; regen share max_regen / (1 + 500 e^(-0.99 "
        "(mph+1)));\n"
        ";   battery round trip split as its square root each way; aux_kw drawn all the time.\n");
    fprintf(out,
            ";   Not represented: FASTSim's motor/battery power caps (ess_max_kw %g, mc_max_kw %g: "
            "the\n"
            ";   backward run only counts steps beyond peak power), SOC limits, traction limit.\n",
            x[C_ESS_KW], x[C_MC_KW]);
    if (x[C_VAL_UDDS] > 0 || x[C_VAL_HWY] > 0)
        fprintf(out, ";   The row's label values (val_*, adjusted): UDDS %g, HWY %g kWh/mi.\n",
                x[C_VAL_UDDS], x[C_VAL_HWY]);
    fprintf(out,
            "\n[vehicle]\nmass_kg = %.8g\nwheel_radius_m = %.6g\ngear_ratio = 1\n"
            "drivetrain_eff = %.6g\ndrivetrain_law = physical\n",
            mass, x[C_RADIUS], x[C_TRANS_EFF]);
    fprintf(out,
            "\n[road]\nmodel = physical\nrolling_coeff = %.6g\nair_density_kgpm3 = %.6g\n"
            "drag_coeff = %.6g\nfrontal_area_m2 = %.6g\n",
            x[C_RR], FS_AIR_DENSITY_KGPM3, x[C_DRAG], x[C_AREA]);
    fprintf(out,
            "\n[inertia]\n; wheel_inertia_kg_m2 %g x num_wheels %g; FASTSim has no other rotating "
            "inertia\n"
            "wheels_kgm2 = %.6g\npowerplant_kgm2 = 0\n",
            x[C_WHEEL_J], x[C_NUM_WHEELS], x[C_WHEEL_J] * x[C_NUM_WHEELS]);
    fprintf(out,
            "\n[motor]\npeak_power_w = %.6g\n; FASTSim limits power, not torque\npeak_torque_nm = "
            "100000\n"
            "rated_power_w = %.6g\n",
            x[C_MC_KW] * 1000.0, x[C_MC_KW] * 1000.0);
    fprintf(out,
            "; %s, against output power (FASTSim looks it up on output power motoring and\n"
            "; on input power = output / efficiency generating)\nefficiency_table_axis = output\n"
            "efficiency_table =",
            default_map ? "FASTSim's default curve for this motor size (large curve raised to a "
                          "0.95 peak, blended by kW)"
                        : "the row's mc_eff_map on mc_pwr_out_perc");
    for (int i = 0; i < ne; i++)
        fprintf(out, " %.4g:%.4g", perc[i], eff[i]);
    fprintf(out, "\n\n[battery]\nround_trip_eff = %.6g\n\n[aux]\npower_w = %.6g\n", x[C_ESS_RT],
            x[C_AUX] * 1000.0);
    double wb = x[C_WHEELBASE] > 0 ? x[C_WHEELBASE] : 2.6;
    double frac = x[C_AXLE_FRAC] > 0 && x[C_AXLE_FRAC] < 1 ? x[C_AXLE_FRAC] : 0.6;
    double cg = x[C_CG] > 0 ? x[C_CG] : 0.53;
    fprintf(out,
            "\n[brake]\n; FASTSim's model: no axle split, the logistic share of the braking demand "
            "regenerates\n"
            "policy = regen-share\nmax_regen = %.6g\nregen_a = %g\nregen_b = %g\n"
            "regen_limit_nm = -100000\nregen_cutoff_rpm = 0\nregen_fade_band_rpm = 0\n"
            "; for --brake on (I curve): wheel_base_m, veh_cg_m, drive_axle_weight_frac %g\n"
            "wheelbase_m = %.6g\ncg_height_m = %.6g\ncg_to_front_m = %.6g\n",
            x[C_MAX_REGEN], FS_REGEN_A, FS_REGEN_B_PER_MPH, frac, wb, cg, wb * (1.0 - frac));
    rc = ferror(out) ? -1 : 0;
    if (rc)
        snprintf(err, err_len, "write failed");
done:
    csv_free(&t);
    return rc;
}

int fastsim_vehicle_import(const char *csv_path, const fastsim_pick_t *pick, FILE *out,
                           fastsim_import_info_t *info, char *err, size_t err_len)
{
    /* written to a scratch file first and read back by hevlab's own loader, so that a row whose
     * values fall outside a vehicle file's ranges is refused here, not by the next command */
    FILE *tmp = tmpfile();
    if (!tmp) {
        snprintf(err, err_len, "%s: cannot make a scratch file: %s", csv_path, strerror(errno));
        return -1;
    }
    int rc = import_row(csv_path, pick, tmp, info, err, err_len);
    if (rc == 0 && fflush(tmp) != 0) {
        snprintf(err, err_len, "%s: cannot write the scratch file: %s", csv_path, strerror(errno));
        rc = -1;
    }
    if (rc == 0) {
        char path[64], why[512];
        static vehicle_params_t v; /* large */
        snprintf(path, sizeof path, "/proc/self/fd/%d", fileno(tmp));
        if (vehicle_load(path, &v, why, sizeof why) != 0) {
            const char *what = strncmp(why, path, strlen(path)) ? why : why + strlen(path);
            what += strspn(what, ":0123456789 "); /* the scratch file's name and line */
            snprintf(err, err_len, "%s:%d: the row makes no valid hevlab vehicle file: %s",
                     csv_path, info->line, what);
            rc = -1;
        }
    }
    if (rc == 0) {
        rewind(tmp);
        char buf[4096];
        size_t n;
        while ((n = fread(buf, 1, sizeof buf, tmp)) > 0)
            if (fwrite(buf, 1, n, out) != n)
                break;
        if (ferror(tmp) || ferror(out)) {
            snprintf(err, err_len, "write failed");
            rc = -1;
        }
    }
    fclose(tmp);
    return rc;
}
