/* `hevlab road`: the backward (quasi-static) calculation of a vehicle over a drive cycle. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/vehicle/backward_run.h"
#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "common/base/units.h"
#include "host/files/vehicle_file.h"

int cmd_road(int argc, char **argv);

static const char road_help[] =
    "usage: hevlab road --vehicle FILE|NAME --cycle NAME|FILE [--brake on|off] [--repeat N]\n"
    "                   [--scale-max-mph X] [--csv OUT] [--json]\n\n"
    "Backward (quasi-static) calculation: for every 1 s interval of the cycle, the wheel force\n"
    "and torque, motor speed, the DM torque and power the trace needs, the dynamometer torque\n"
    "command of the drive-cycle mode (SPEC 3.1) and the brake split (SPEC 3.3); then the energy\n"
    "ledger at the battery.\n"
    "  --vehicle   parameter file (INI, docs/parameters.md) or a name in data/vehicles\n"
    "              (bench_a, bench_b, ev_compact, ev_coastdown)\n"
    "  --cycle     built-in cycle name or cycle file (see hevlab cycle --help)\n"
    "  --brake     on: the brake controller (I curve, regen limit, fade); off: the DM does all\n"
    "              braking. Default: the file's [brake] policy.\n"
    "  --repeat N  drive the cycle N times back to back (default 1)\n"
    "  --scale-max-mph X  scale the cycle so its top speed is X mph\n"
    "  --csv OUT   write every step as CSV (header has units)\n"
    "  --json      one JSON object on stdout instead of the table\n";

typedef struct {
    const char *vehicle, *cycle, *csv;
    int brake; /* -1 file, 0 off, 1 on */
    bool json;
    long repeat;
    double scale_max_mph;
} road_opts_t;

static int parse_opts(int argc, char **argv, road_opts_t *o)
{
    *o = (road_opts_t){.brake = -1, .repeat = 1};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has_val = i + 1 < argc;
        if (!strcmp(a, "--json")) {
            o->json = true;
        } else if (!strcmp(a, "--vehicle") && has_val) {
            o->vehicle = argv[++i];
        } else if (!strcmp(a, "--cycle") && has_val) {
            o->cycle = argv[++i];
        } else if (!strcmp(a, "--csv") && has_val) {
            o->csv = argv[++i];
        } else if (!strcmp(a, "--brake") && has_val) {
            const char *b = argv[++i];
            if (!strcmp(b, "on"))
                o->brake = 1;
            else if (!strcmp(b, "off"))
                o->brake = 0;
            else
                return cli_usage_error("road: --brake takes on or off, not '%s'", b);
        } else if (!strcmp(a, "--repeat") && has_val) {
            double r;
            if (!cli_parse_double(argv[++i], &r) || r < 1 || r > 1000 || r != (long)r)
                return cli_usage_error("road: --repeat takes a whole number 1..1000, not '%s'",
                                       argv[i]);
            o->repeat = (long)r;
        } else if (!strcmp(a, "--scale-max-mph") && has_val) {
            if (!cli_parse_double(argv[++i], &o->scale_max_mph) || o->scale_max_mph <= 0 ||
                o->scale_max_mph > 300)
                return cli_usage_error("road: --scale-max-mph takes a speed in (0, 300], not '%s'",
                                       argv[i]);
        } else if (!has_val && (!strcmp(a, "--vehicle") || !strcmp(a, "--cycle") ||
                                !strcmp(a, "--csv") || !strcmp(a, "--brake") ||
                                !strcmp(a, "--repeat") || !strcmp(a, "--scale-max-mph"))) {
            return cli_usage_error("road: option '%s' needs a value", a);
        } else {
            return cli_usage_error("road: unknown argument '%s' (hevlab road --help)", a);
        }
    }
    if (!o->vehicle)
        return cli_usage_error("road: --vehicle FILE is required");
    if (!o->cycle)
        return cli_usage_error("road: --cycle NAME|FILE is required");
    return EXIT_OK;
}

static void csv_header(FILE *f)
{
    fprintf(f, "time_s,speed_mps,accel_mps2,motor_speed_radps,road_force_n,wheel_force_n,"
               "wheel_torque_nm,dm_torque_needed_nm,dm_torque_nm,dm_power_w,dyno_torque_nm,"
               "brake_active,regen_torque_nm,friction_front_wheel_nm,friction_rear_wheel_nm,"
               "friction_motor_nm,battery_power_w,torque_limited\n");
}

static void csv_row(const backward_step_t *s, void *user)
{
    FILE *f = user;
    fprintf(
        f,
        "%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n",
        (double)s->t_s, (double)s->speed_mps, (double)s->accel_mps2, (double)s->omega_motor_radps,
        (double)s->road_force_n, (double)s->wheel_force_n, (double)s->wheel_torque_nm,
        (double)s->dm_torque_needed_nm, (double)s->dm_torque_nm, (double)s->dm_power_w,
        (double)s->dyno_torque_nm, s->brake.active, (double)s->brake.regen_torque_nm,
        (double)s->brake.friction_front_wheel_nm, (double)s->brake.friction_rear_wheel_nm,
        (double)s->brake.friction_motor_nm, (double)s->battery_power_w, s->torque_limited);
}

static const char *policy_name(brake_policy_t p)
{
    return p == BRAKE_POLICY_SPLIT         ? "split"
           : p == BRAKE_POLICY_ALL_REGEN   ? "all-regen"
           : p == BRAKE_POLICY_REGEN_SHARE ? "regen-share"
                                           : "none";
}

static void print_json(const road_opts_t *o, const vehicle_params_t *v, const backward_summary_t *s)
{
    const energy_ledger_t *l = &s->ledger;
    double km = s->distance_m / 1000.0;
    json_out_t j;
    json_begin(&j, stdout);
    json_str(&j, "vehicle", o->vehicle);
    json_str(&j, "cycle", o->cycle);
    json_str(&j, "brake_policy", policy_name(v->brake.policy));
    json_str(&j, "drivetrain_law",
             v->drivetrain_law == DRIVETRAIN_LAW_SOURCE ? "source" : "physical");
    json_num(&j, "inertia_wheel_computed_kgm2", v->inertia_wheel_computed_kgm2);
    json_num(&j, "inertia_wheel_effective_kgm2", v->inertia_wheel_kgm2);
    json_num(&j, "rotor_inertia_kgm2", v->bench.rotor_inertia_kgm2);
    json_num(&j, "duration_s", s->duration_s);
    json_int(&j, "steps", s->steps);
    json_num(&j, "distance_km", km);
    json_num(&j, "max_dm_torque_nm", s->max_dm_torque_nm);
    json_num(&j, "min_dm_torque_nm", s->min_dm_torque_nm);
    json_num(&j, "max_dyno_torque_nm", s->max_dyno_torque_nm);
    json_num(&j, "min_dyno_torque_nm", s->min_dyno_torque_nm);
    json_num(&j, "max_dm_power_w", s->max_dm_power_w);
    json_num(&j, "min_dm_power_w", s->min_dm_power_w);
    json_int(&j, "torque_limited_steps", s->torque_limited_steps);
    json_key_object(&j, "energy_wh");
    json_num(&j, "consumed", ledger_consumed_wh(l));
    json_num(&j, "recovered", ledger_recovered_wh(l));
    json_num(&j, "net", ledger_net_wh(l));
    json_num(&j, "friction", ledger_friction_wh(l));
    json_close(&j);
    json_key_object(&j, "mechanical_wh");
    json_num(&j, "rolling", l->rolling_j.sum / 3600.0);
    json_num(&j, "aero", l->aero_j.sum / 3600.0);
    json_num(&j, "grade", l->grade_j.sum / 3600.0);
    json_num(&j, "kinetic_change", (l->kinetic_j - l->kinetic_start_j) / 3600.0);
    json_num(&j, "losses", l->loss_j.sum / 3600.0);
    json_num(&j, "losses_battery", l->battery_loss_j.sum / 3600.0);
    json_num(&j, "losses_motor", l->motor_loss_j.sum / 3600.0);
    json_num(&j, "losses_driveline", l->driveline_loss_j.sum / 3600.0);
    json_num(&j, "aux", l->aux_j.sum / 3600.0);
    json_num(&j, "closure_residual", ledger_closure_residual_j(l) / 3600.0);
    json_close(&j);
    json_num(&j, "wh_per_km", km > 0 ? ledger_net_wh(l) / km : 0.0);
    json_num(&j, "kwh_per_mi", km > 0 ? ledger_net_wh(l) / 1000.0 / (km / 1.609344) : 0.0);
    json_end(&j);
}

static void print_text(const road_opts_t *o, const vehicle_params_t *v, const backward_summary_t *s)
{
    const energy_ledger_t *l = &s->ledger;
    double km = s->distance_m / 1000.0;
    printf("vehicle %s on %s, brake policy %s\n", o->vehicle, o->cycle,
           policy_name(v->brake.policy));
    printf("  J_ew computed %.3f kg m^2, in effect %.3f kg m^2; J_rot %.4f kg m^2\n",
           (double)v->inertia_wheel_computed_kgm2, (double)v->inertia_wheel_kgm2,
           (double)v->bench.rotor_inertia_kgm2);
    printf("  distance %.3f km in %.0f s\n", km, (double)s->duration_s);
    printf("  DM torque   %8.2f .. %8.2f N m\n", (double)s->min_dm_torque_nm,
           (double)s->max_dm_torque_nm);
    printf("  dyno torque %8.2f .. %8.2f N m\n", (double)s->min_dyno_torque_nm,
           (double)s->max_dyno_torque_nm);
    if (s->torque_limited_steps)
        printf("  WARNING: %u steps exceed the motor's peak torque or power\n",
               s->torque_limited_steps);
    printf("  energy at the battery (Wh): consumed %.2f  recovered %.2f  net %.2f  friction %.2f\n",
           (double)ledger_consumed_wh(l), (double)ledger_recovered_wh(l), (double)ledger_net_wh(l),
           (double)ledger_friction_wh(l));
    printf("  %.1f Wh/km, %.4f kWh/mi\n", km > 0 ? ledger_net_wh(l) / km : 0.0,
           km > 0 ? ledger_net_wh(l) / 1000.0 / (km / 1.609344) : 0.0);
}

int cmd_road(int argc, char **argv)
{
    if (cli_wants_help(argc, argv)) {
        fputs(road_help, stdout);
        return EXIT_OK;
    }
    road_opts_t o;
    int rc = parse_opts(argc, argv, &o);
    if (rc != EXIT_OK)
        return rc;
    char err[512];
    vehicle_params_t v;
    if (vehicle_load(o.vehicle, &v, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return EXIT_BAD_INPUT;
    }
    if (o.brake >= 0) {
        v.brake.policy = o.brake ? BRAKE_POLICY_SPLIT : BRAKE_POLICY_ALL_REGEN;
        if (vehicle_finalize(&v) != CORE_OK) {
            fprintf(stderr, "hevlab: %s: --brake on needs a complete [brake] section\n", o.vehicle);
            return EXIT_BAD_INPUT;
        }
    }
    cycle_data_t d;
    if (cycle_load(o.cycle, &d, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return EXIT_BAD_INPUT;
    }
    if (o.repeat > 1 && d.speed_mps[0] != d.speed_mps[d.count - 1]) {
        /* Back to back, the pass's last sample would be replaced by the next pass's first. */
        fprintf(stderr,
                "hevlab: %s: --repeat needs a cycle that ends at its starting speed "
                "(%g m/s at the end, %g m/s at the start)\n",
                o.cycle, (double)d.speed_mps[d.count - 1], (double)d.speed_mps[0]);
        cycle_free(&d);
        return EXIT_BAD_INPUT;
    }
    d.cycle.repeat_count = (uint16_t)o.repeat;
    if (o.scale_max_mph > 0 &&
        drive_cycle_scale_to_max(&d.cycle, mps_from_mph((float)o.scale_max_mph)) != CORE_OK) {
        fprintf(stderr, "hevlab: %s: cannot scale a cycle that never moves\n", o.cycle);
        cycle_free(&d);
        return EXIT_BAD_INPUT;
    }
    FILE *csv = NULL;
    if (o.csv) {
        csv = fopen(o.csv, "w");
        if (!csv) {
            fprintf(stderr, "hevlab: %s: cannot write: %s\n", o.csv, strerror(errno));
            cycle_free(&d);
            return EXIT_BAD_INPUT; /* a bad --csv path is bad input, as a bad --out is elsewhere */
        }
        csv_header(csv);
    }
    backward_summary_t s;
    backward_run(&v, &d.cycle, csv ? csv_row : NULL, csv, &s);
    cycle_free(&d);
    if (csv && fclose(csv) != 0) {
        fprintf(stderr, "hevlab: %s: write failed\n", o.csv);
        return EXIT_FAILURE_RUN;
    }
    if (o.json)
        print_json(&o, &v, &s);
    else
        print_text(&o, &v, &s);
    return EXIT_OK;
}
