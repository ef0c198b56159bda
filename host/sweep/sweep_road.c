/* Road cases in-process: the base vehicle with the case's keys (loaded once per variant), the
 * backward run. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/base/units.h"
#include "common/vehicle/backward_run.h"
#include "host/files/cycle_file.h"
#include "host/sweep/sweep_base.h"
#include "host/sweep/sweep_runner.h"

typedef struct {
    sweep_runner_t r;
    const sweep_plan_t *pl;
    sweep_base_t base;
    char variant[SWEEP_MAX_PARAMS * (SWEEP_NAME_MAX + SWEEP_VALUE_MAX)]; /* its base-file keys */
    bool have_variant;
    bool variant_ok;
    char variant_msg[500];
    vehicle_params_t v;
    cycle_data_t cyc[SWEEP_MAX_CYCLES];
    bool have_cyc[SWEEP_MAX_CYCLES];
    char cyc_msg[SWEEP_MAX_CYCLES][300];
} road_runner_t;

static const cycle_data_t *cycle_of(road_runner_t *rr, const char *name, sweep_result_t *res)
{
    const sweep_file_t *sf = rr->pl->sf;
    for (size_t i = 0; i < sf->cycle_count; i++) {
        if (strcmp(sf->cycles[i], name))
            continue;
        if (!rr->have_cyc[i] && !rr->cyc_msg[i][0]) {
            if (cycle_load(name, &rr->cyc[i], rr->cyc_msg[i], sizeof rr->cyc_msg[i]) == 0)
                rr->have_cyc[i] = true;
        }
        if (rr->have_cyc[i])
            return &rr->cyc[i];
        sweep_result_fail(res, "%s", rr->cyc_msg[i]);
        return NULL;
    }
    sweep_result_fail(res, "cycle %s is not in the sweep", name);
    return NULL;
}

static void figures(sweep_result_t *res, const vehicle_params_t *v, const backward_summary_t *s)
{
    const energy_ledger_t *l = &s->ledger;
    double km = s->distance_m / 1000.0;
    double net_wh = ledger_net_wh(l);
    sweep_result_num(res, "duration_s", s->duration_s);
    sweep_result_num(res, "steps", s->steps);
    sweep_result_num(res, "distance_km", km);
    sweep_result_num(res, "max_dm_torque_nm", s->max_dm_torque_nm);
    sweep_result_num(res, "min_dm_torque_nm", s->min_dm_torque_nm);
    sweep_result_num(res, "max_dyno_torque_nm", s->max_dyno_torque_nm);
    sweep_result_num(res, "min_dyno_torque_nm", s->min_dyno_torque_nm);
    sweep_result_num(res, "max_dm_power_w", s->max_dm_power_w);
    sweep_result_num(res, "min_dm_power_w", s->min_dm_power_w);
    sweep_result_num(res, "torque_limited_steps", s->torque_limited_steps);
    sweep_result_num(res, "energy_wh.consumed", ledger_consumed_wh(l));
    sweep_result_num(res, "energy_wh.recovered", ledger_recovered_wh(l));
    sweep_result_num(res, "energy_wh.net", net_wh);
    sweep_result_num(res, "energy_wh.friction", ledger_friction_wh(l));
    sweep_result_num(res, "mechanical_wh.rolling", l->rolling_j.sum / 3600.0);
    sweep_result_num(res, "mechanical_wh.aero", l->aero_j.sum / 3600.0);
    sweep_result_num(res, "mechanical_wh.grade", l->grade_j.sum / 3600.0);
    sweep_result_num(res, "mechanical_wh.kinetic_change",
                     (l->kinetic_j - l->kinetic_start_j) / 3600.0);
    sweep_result_num(res, "mechanical_wh.losses", l->loss_j.sum / 3600.0);
    sweep_result_num(res, "mechanical_wh.aux", l->aux_j.sum / 3600.0);
    sweep_result_num(res, "wh_per_km", km > 0 ? net_wh / km : 0.0);
    sweep_result_num(res, "kwh_per_mi", km > 0 ? net_wh / 1000.0 / (km / 1.609344) : 0.0);
    sweep_result_num(res, "inertia_wheel_effective_kgm2", v->inertia_wheel_kgm2);
}

static void road_run(sweep_runner_t *r, const sweep_case_t *c, sweep_result_t *res)
{
    road_runner_t *rr = (road_runner_t *)r;
    sweep_result_clear(res);
    char key[sizeof rr->variant];
    size_t used = 0;
    for (size_t i = 0; i < c->count && used < sizeof key; i++)
        if (!c->param[i]->option) {
            int w =
                snprintf(key + used, sizeof key - used, "%s=%s\n", c->param[i]->name, c->value[i]);
            used += w > 0 ? (size_t)w : 0;
        }
    key[used < sizeof key ? used : sizeof key - 1] = '\0';
    if (!rr->have_variant || strcmp(key, rr->variant)) { /* a new vehicle: through its loader */
        char *text = sweep_base_apply(&rr->base, c);
        if (!text) {
            sweep_result_fail(res, "out of memory");
            return;
        }
        memcpy(rr->variant, key, sizeof key);
        rr->have_variant = true;
        rr->variant_ok = sweep_base_load(&rr->base, text, &rr->v, rr->variant_msg,
                                         sizeof rr->variant_msg, NULL) == 0;
        free(text);
    }
    if (!rr->variant_ok) {
        sweep_result_fail(res, "vehicle file %s with this case's keys: %s", rr->pl->sf->base,
                          rr->variant_msg);
        return;
    }
    vehicle_params_t v = rr->v;
    const char *brake = sweep_case_value(c, "brake");
    if (brake) {
        v.brake.policy = !strcmp(brake, "on") ? BRAKE_POLICY_SPLIT : BRAKE_POLICY_ALL_REGEN;
        if (vehicle_finalize(&v) != CORE_OK) {
            sweep_result_fail(res, "brake = on needs a complete [brake] section");
            return;
        }
    }
    const cycle_data_t *d = cycle_of(rr, c->cycle, res);
    if (!d)
        return;
    drive_cycle_t cyc = d->cycle;
    double repeat, scale_mph;
    if (sweep_case_number(c, "repeat", &repeat)) { /* 1..1000, whole: sweep_options */
        cyc.repeat_count = (uint16_t)repeat;
        if (cyc.repeat_count > 1 && d->speed_mps[0] != d->speed_mps[d->count - 1]) {
            sweep_result_fail(res, "%s: repeat needs a cycle that ends at its starting speed",
                              c->cycle);
            return;
        }
    }
    if (sweep_case_number(c, "scale_max_mph", &scale_mph) &&
        drive_cycle_scale_to_max(&cyc, mps_from_mph((float)scale_mph)) != CORE_OK) {
        sweep_result_fail(res, "%s: cannot scale a cycle that never moves", c->cycle);
        return;
    }
    backward_summary_t s;
    backward_run(&v, &cyc, NULL, NULL, &s);
    figures(res, &v, &s);
}

static void road_close(sweep_runner_t *r)
{
    road_runner_t *rr = (road_runner_t *)r;
    for (size_t i = 0; i < SWEEP_MAX_CYCLES; i++)
        if (rr->have_cyc[i])
            cycle_free(&rr->cyc[i]);
    sweep_base_close(&rr->base);
    free(rr);
}

sweep_runner_t *sweep_road_open(const sweep_plan_t *pl, char *err, size_t err_len)
{
    road_runner_t *rr = calloc(1, sizeof *rr);
    if (!rr) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    rr->pl = pl;
    if (sweep_base_open(&rr->base, pl->sf, err, err_len) != 0) {
        free(rr);
        return NULL;
    }
    rr->r = (sweep_runner_t){.run = road_run, .close = road_close, .long_cases = false};
    return &rr->r;
}
