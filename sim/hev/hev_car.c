/* Small-scale HEV plant part: CVODE (BDF, dense) integration to each control instant, sampled
 * outputs. */
#include "sim/hev/hev_car.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>

#include "sim/hev/hev_car_model.h"
#include "sim/solver/cvode_solver.h"

#define RADPS_TO_RPM (30.0 / M_PI)

struct hev_car {
    hev_car_params_t p;
    hev_car_derived_t d;
    hev_car_inputs_t in;      /* inputs of the current step (read by the RHS) */
    hev_car_inputs_t last_in; /* inputs of the previous step (re-init decision) */
    int have_last;
    cvode_solver_t *solver;
    sunrealtype *y; /* the solver's state vector */
    sunrealtype t;
    hev_car_aux_t aux;
    hev_sensors_state_t sensors;
    sunrealtype motor_revs, engine_revs; /* Hall phase accumulators (pulses) */
    hev_car_outputs_t out;
};

static int car_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    (void)t;
    struct hev_car *c = user;
    hev_car_aux_t aux;
    hev_car_rhs(&c->p, &c->d, &c->in, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), &aux);
    return 0;
}

static void fill_outputs(struct hev_car *c)
{
    hev_car_outputs_t *o = &c->out;
    const hev_car_aux_t *a = &c->aux;
    const sunrealtype *y = c->y;
    o->time_s = c->t;
    o->vehicle_speed_mps = a->vehicle_mps;
    o->motor_speed_rpm = a->motor_radps * RADPS_TO_RPM;
    o->ring_speed_rpm = y[HEV_Y_RING] * RADPS_TO_RPM;
    o->engine_speed_rpm = y[HEV_Y_ENGINE] * RADPS_TO_RPM;
    o->generator_speed_rpm = y[HEV_Y_SUN] * RADPS_TO_RPM;
    o->carrier_speed_rpm = a->carrier_radps * RADPS_TO_RPM;
    o->motor_torque_nm = a->motor_torque_nm;
    o->engine_torque_nm = a->engine_torque_nm;
    o->generator_torque_nm = a->gen_torque_nm;
    o->clutch_torque_nm = a->clutch_torque_nm;
    o->dyno_force_n = a->dyno_force_n;
    o->motor_current_a = a->motor_current_a;
    o->generator_current_a = a->gen_bus_current_a;
    o->starter_current_a = a->starter_current_a;
    o->battery_current_a = a->battery_current_a;
    o->pack_voltage_v = a->pack_v;
    o->pack_ocv_v = a->ocv_v;
    o->soc_frac = a->soc_frac;
    o->engine_firing = a->firing != 0;
    o->motor_saturated = a->motor_saturated != 0;
    o->motor_hall_hz = fabs(a->motor_radps) / (2 * M_PI) * c->p.motor_hall_ppr;
    o->engine_hall_hz = fabs(y[HEV_Y_ENGINE]) / (2 * M_PI) * c->p.engine_hall_ppr;
    o->generator_hall_hz = fabs(y[HEV_Y_SUN]) / (2 * M_PI) * c->p.gen_hall_ppr;
    o->motor_hall_count = (uint64_t)c->motor_revs;
    o->engine_hall_count = (uint64_t)c->engine_revs;
    o->current_sensor_ma = hev_sensors_current_ma(&c->sensors, &c->p.sensors, a->battery_current_a);
    o->pack_voltage_sensor_mv = hev_sensors_voltage_mv(&c->sensors, &c->p.sensors, a->pack_v);
}

static void eval_aux(struct hev_car *c)
{
    sunrealtype dy[HEV_Y_COUNT];
    hev_car_rhs(&c->p, &c->d, &c->in, c->y, dy, &c->aux);
}

static int setup_solver(struct hev_car *c, char *err, size_t err_len)
{
    sunrealtype atol[HEV_Y_COUNT];
    for (int i = 0; i < HEV_Y_COUNT; i++)
        atol[i] = c->p.atol_radps;
    atol[HEV_Y_DRIVE] = 1e-5;  /* N m */
    atol[HEV_Y_CHARGE] = 1e-2; /* C: 2.3e-6 of the 1.2 Ah capacity */
    cvode_solver_params_t sp = {.rhs = car_rhs,
                                .user = c,
                                .size = HEV_Y_COUNT,
                                .t0_s = 0.0,
                                .rtol = c->p.rtol,
                                .atol = atol,
                                .max_steps = 20000};
    c->solver = cvode_solver_create(&sp, err, (size_t)err_len);
    if (!c->solver)
        return -1;
    c->y = cvode_solver_state(c->solver);
    return 0;
}

hev_car_t *hev_car_create(const hev_car_params_t *p, const hev_car_locks_t *locks,
                          sunrealtype soc0_frac, char *err, size_t err_len)
{
    struct hev_car *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, (size_t)err_len, "out of memory");
        return NULL;
    }
    c->p = *p;
    if (hev_car_derive(p, soc0_frac, &c->d, err, err_len) != 0 ||
        setup_solver(c, err, err_len) != 0) {
        hev_car_destroy(c);
        return NULL;
    }
    c->in.locks = *locks;
    hev_sensors_init(&c->sensors, &p->sensors);
    eval_aux(c);
    fill_outputs(c);
    return c;
}

void hev_car_destroy(hev_car_t *c)
{
    if (!c)
        return;
    cvode_solver_destroy(c->solver);
    free(c);
}

/* Discrete changes and large jumps restart the BDF history (CVodeReInit); small set-point moves do
 * not. */
static int needs_reinit(const struct hev_car *c, const hev_car_inputs_t *in)
{
    const hev_car_inputs_t *l = &c->last_in;
    if (!c->have_last)
        return 1;
    return in->ignition != l->ignition || in->starter != l->starter ||
           in->drive_enable != l->drive_enable ||
           memcmp(&in->locks, &l->locks, sizeof in->locks) != 0 ||
           fabs(in->motor_speed_cmd_rpm - l->motor_speed_cmd_rpm) > 300.0 ||
           fabs(in->throttle_frac - l->throttle_frac) > 0.05 ||
           fabs(in->generator_duty - l->generator_duty) > 0.05;
}

/* A lock that engages stops its member at once; coupling the ring puts it at the motor's speed. */
static void apply_locks(struct hev_car *c, const hev_car_inputs_t *in)
{
    sunrealtype *y = c->y;
    if (in->locks.ring_coupled && !c->in.locks.ring_coupled)
        y[HEV_Y_RING] = y[HEV_Y_MOTOR];
    if (!in->locks.ring_coupled && c->in.locks.ring_coupled)
        y[HEV_Y_MOTOR] = y[HEV_Y_RING];
    if (in->locks.sun_locked)
        y[HEV_Y_SUN] = 0.0;
    if (in->locks.ring_locked)
        y[HEV_Y_RING] = 0.0;
}

static void accumulate(struct hev_car *c, const hev_car_aux_t *a0, sunrealtype dt)
{
    const hev_car_aux_t *a1 = &c->aux;
    hev_car_outputs_t *o = &c->out;
    sunrealtype h = 0.5 * dt;
    o->battery_energy_j +=
        h * (a0->battery_current_a * a0->pack_v + a1->battery_current_a * a1->pack_v);
    o->motor_energy_j += h * (a0->motor_power_w + a1->motor_power_w);
    o->generator_energy_j += h * (a0->gen_bus_power_w + a1->gen_bus_power_w);
    o->engine_energy_j += h * (a0->engine_power_w + a1->engine_power_w);
    o->dyno_energy_j += h * (a0->dyno_load_power_w + a1->dyno_load_power_w);
    o->rolling_energy_j += h * (a0->rolling_power_w + a1->rolling_power_w);
    o->starter_energy_j += h * (a0->starter_power_w + a1->starter_power_w);
    o->fuel_g += h * (a0->fuel_gps + a1->fuel_gps);
    c->motor_revs +=
        h * (fabs(a0->motor_radps) + fabs(a1->motor_radps)) / (2 * M_PI) * c->p.motor_hall_ppr;
    const sunrealtype *y = c->y;
    c->engine_revs += dt * fabs(y[HEV_Y_ENGINE]) / (2 * M_PI) * c->p.engine_hall_ppr;
}

int hev_car_advance(hev_car_t *c, const hev_car_inputs_t *in, sunrealtype dt_s, char *err,
                    size_t err_len)
{
    if (!(dt_s > 0)) {
        snprintf(err, (size_t)err_len, "advance: dt must be > 0");
        return -100;
    }
    if (in->locks.ring_coupled && in->locks.ring_locked) {
        snprintf(err, (size_t)err_len,
                 "advance: the ring cannot be locked while coupled to the motor");
        return -101;
    }
    int reinit = needs_reinit(c, in);
    apply_locks(c, in);
    c->in = *in;
    eval_aux(c); /* flows at the start of the step with the new inputs */
    hev_car_aux_t a0 = c->aux;
    if (reinit && cvode_solver_reinit(c->solver, c->t, err, (size_t)err_len) != 0)
        return -102;
    sunrealtype tout = c->t + dt_s;
    int flag = cvode_solver_advance(c->solver, tout, err, (size_t)err_len);
    if (flag < 0)
        return flag;
    c->t = tout;
    c->last_in = *in;
    c->have_last = 1;
    eval_aux(c);
    accumulate(c, &a0, dt_s);
    fill_outputs(c);
    return 0;
}

const hev_car_outputs_t *hev_car_outputs(const hev_car_t *c)
{
    return &c->out;
}

void hev_car_stats(const hev_car_t *c, long *steps, long *rhs_evals, long *reinits)
{
    cvode_solver_counts_t n;
    cvode_solver_counts(c->solver, &n);
    *steps = n.steps;
    *rhs_evals = n.rhs_evals;
    *reinits = n.reinits;
}
