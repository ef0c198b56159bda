/* Energy ledger of a run (SPEC 3.3). */
#include "common/vehicle/energy_ledger.h"

#include "common/base/units.h"

void ksum_add(ksum_t *k, float x)
{
    float y = x - k->comp;
    float t = k->sum + y;
    k->comp = (t - k->sum) - y;
    k->sum = t;
}

void ledger_init(energy_ledger_t *l, float kinetic_j)
{
    *l = (energy_ledger_t){0};
    l->kinetic_start_j = kinetic_j;
    l->kinetic_j = kinetic_j;
}

void ledger_step(energy_ledger_t *l, const ledger_powers_t *p, float kinetic_now_j, float dt_s)
{
    float e_batt = p->battery_power_w * dt_s;
    if (e_batt >= 0.0f)
        ksum_add(&l->consumed_j, e_batt);
    else
        ksum_add(&l->recovered_j, e_batt);
    ksum_add(&l->friction_j, p->friction_power_w * dt_s);
    ksum_add(&l->rolling_j, p->rolling_power_w * dt_s);
    ksum_add(&l->aero_j, p->aero_power_w * dt_s);
    ksum_add(&l->grade_j, p->grade_power_w * dt_s);
    ksum_add(&l->loss_j, p->loss_power_w * dt_s);
    ksum_add(&l->aux_j, p->aux_power_w * dt_s);
    ksum_add(&l->battery_loss_j, p->battery_loss_w * dt_s);
    ksum_add(&l->motor_loss_j, p->motor_loss_w * dt_s);
    ksum_add(&l->driveline_loss_j, p->driveline_loss_w * dt_s);
    l->kinetic_j = kinetic_now_j;
    ksum_add(&l->elapsed_s, dt_s);
}

float ledger_consumed_wh(const energy_ledger_t *l)
{
    return l->consumed_j.sum / UNITS_J_PER_WH;
}
float ledger_recovered_wh(const energy_ledger_t *l)
{
    return l->recovered_j.sum / UNITS_J_PER_WH;
}
float ledger_net_wh(const energy_ledger_t *l)
{
    return (l->consumed_j.sum + l->recovered_j.sum) / UNITS_J_PER_WH;
}
float ledger_friction_wh(const energy_ledger_t *l)
{
    return -l->friction_j.sum / UNITS_J_PER_WH;
}

float ledger_closure_residual_j(const energy_ledger_t *l)
{
    float in_j = l->consumed_j.sum + l->recovered_j.sum;
    float out_j = l->rolling_j.sum + l->aero_j.sum + l->grade_j.sum + l->friction_j.sum +
                  l->loss_j.sum + l->aux_j.sum + (l->kinetic_j - l->kinetic_start_j);
    return in_j - out_j;
}
