/* Energy ledger of a run (SPEC 3.3 table) plus per-term mechanical accumulators. */
#ifndef ENERGY_LEDGER_H
#define ENERGY_LEDGER_H

/* Compensated (Kahan) float sum: an hour at 1 kHz keeps ~1e-7 relative error in float. */
typedef struct {
    float sum;
    float comp;
} ksum_t;

void ksum_add(ksum_t *k, float x);

/* Powers over one step (mean over the step, W). Signs: battery positive = drawn from the
 * source; dissipations (friction, rolling, aero) positive when they take energy from the car;
 * grade positive when climbing. */
typedef struct {
    float battery_power_w;
    float friction_power_w;
    float rolling_power_w;
    float aero_power_w;
    float grade_power_w;
    float loss_power_w; /* drivetrain + motor + battery losses, positive */
    float aux_power_w;
    /* the three stages of loss_power_w (a breakdown: the closure uses loss_power_w) */
    float battery_loss_w;
    float motor_loss_w;
    float driveline_loss_w;
} ledger_powers_t;

typedef struct {
    ksum_t consumed_j;  /* integral of positive battery power */
    ksum_t recovered_j; /* integral of negative battery power (<= 0) */
    ksum_t friction_j;  /* dissipated in friction brakes (>= 0) */
    ksum_t rolling_j;
    ksum_t aero_j;
    ksum_t grade_j;
    ksum_t loss_j;
    ksum_t aux_j;
    ksum_t battery_loss_j; /* the stages of loss_j */
    ksum_t motor_loss_j;
    ksum_t driveline_loss_j;
    float kinetic_start_j; /* kinetic energy of the equivalent flywheel at the start */
    float kinetic_j;       /* now */
    ksum_t elapsed_s;      /* time integrated (.sum): compensated too, a plain float sum of 1 ms
                            * steps is 1.9 % short after an hour */
} energy_ledger_t;

void ledger_init(energy_ledger_t *l, float kinetic_j);
void ledger_step(energy_ledger_t *l, const ledger_powers_t *p, float kinetic_now_j, float dt_s);

/* The source's table, in Wh (recovered and friction reported negative, as the source does). */
float ledger_consumed_wh(const energy_ledger_t *l);
float ledger_recovered_wh(const energy_ledger_t *l);
float ledger_net_wh(const energy_ledger_t *l);
float ledger_friction_wh(const energy_ledger_t *l);

/* Closure residual (J): battery in - (rolling + aero + grade + friction + losses + aux + dKE).
 * Zero for a consistent model; report it relative to the consumed energy. */
float ledger_closure_residual_j(const energy_ledger_t *l);

#endif
