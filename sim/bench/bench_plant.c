/* The simulated full-scale bench in CVODE (BDF, dense analytic Jacobian, stop at each instant). */
#include "sim/bench/bench_plant.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#define I_ID 0
#define I_IQ 1
#define I_IA 2
#define I_W1 3
#define N_MAX 8 /* states of the torsional layout (rigid: 6) */
/* energy integrals (bench_plant_t.energy) */
enum { E_DC_POS, E_DC_NEG, E_PMSM_CU, E_INV, E_VISC, E_DAMP, E_DYNO, E_DCM_CU, E_ANGLE, E_COUNT };

#define TWO_PI 6.283185307179586

/* Everything the right-hand side computes at one (t, y). */
typedef struct {
    torque_cmd_t tc_dm, tc_dyno;
    pmsm_eval_t pm;
    dc_machine_eval_t dc;
    shaft_eval_t sh;
    sunrealtype inverter_loss_w;
    sunrealtype dc_power_w;
} plant_eval_t;

void bench_plant_defaults(bench_plant_params_t *p)
{
    memset(p, 0, sizeof *p);
    p->pmsm.pole_pairs = 3;
    p->pmsm.rs_ohm = 0.04;
    p->pmsm.ld_h = 0.4e-3;
    p->pmsm.lq_h = 0.4e-3;
    p->pmsm.flux_wb = 0.12;
    p->pmsm.current_max_a = 250.0;
    p->pmsm.current_bw_hz = 1000.0;
    p->pmsm.modulation_max = 0.95;
    p->pmsm.loop.torque_max_nm = 130.0;
    p->pmsm.loop.power_max_w = 30000.0;
    p->pmsm.loop.speed_max_radps = 4500.0 * TWO_PI / 60.0;
    p->inverter.const_w = 15.0;
    p->inverter.linear_w_per_a = 1.2;
    p->inverter.square_ohm = 0.01;
    p->inverter.standby_w = 10.0;
    p->dcm.k_vspr = 1.2;
    p->dcm.ra_ohm = 0.15;
    p->dcm.la_h = 3e-3;
    p->dcm.current_max_a = 110.0;
    p->dcm.current_bw_hz = 500.0;
    p->dcm.link_voltage_v = 400.0;
    p->dcm.loop.torque_max_nm = 130.0;
    p->dcm.loop.power_max_w = 30000.0;
    p->dcm.loop.speed_max_radps = 3000.0 * TWO_PI / 60.0;
    p->shaft.rigid = false;
    p->shaft.inertia_dm_kgm2 = 0.016 + 0.0015;
    p->shaft.inertia_dyno_kgm2 = 0.019 + 0.0015;
    p->shaft.viscous_dm_nmspr = 0.0086;
    p->shaft.viscous_dyno_nmspr = 0.0133;
    p->shaft.stiffness_nmpr = 5e3;
    p->shaft.damping_nmspr = 2.0;
    p->source.voltage_v = 320.0;
    p->source.voltage_max_v = 400.0;
    p->rtol = 1e-4;
    p->atol_current_a = 1e-2;
    p->atol_speed_radps = 1e-4;
    p->atol_twist_rad = 1e-6;
    p->atol_torque_nm = 1e-4;
    p->reinit_jump_nm = 0.5;
    p->max_steps_per_interval = 5000;
    sunrealtype j = shaft_total_inertia_kgm2(&p->shaft);
    speed_loop_tune(&p->pmsm.loop, j, 20.0);
    speed_loop_tune(&p->dcm.loop, j, 20.0);
}

int bench_plant_validate(const bench_plant_params_t *p, char *err, size_t err_len)
{
    const char *what = NULL, *sec = NULL;
    if (pmsm_validate(&p->pmsm, &what))
        sec = "pmsm";
    else if (inverter_loss_validate(&p->inverter, &what))
        sec = "inverter";
    else if (dc_machine_validate(&p->dcm, &what))
        sec = "dcm";
    else if (shaft_validate(&p->shaft, &what))
        sec = "shaft";
    else if (dc_source_validate(&p->source, &what))
        sec = "dc_source";
    else if (!(p->rtol > 0.0) || !(p->rtol < 0.1))
        sec = "solver", what = "rtol";
    else if (!(p->atol_current_a > 0.0) || !(p->atol_speed_radps > 0.0) ||
             !(p->atol_twist_rad > 0.0) || !(p->atol_torque_nm > 0.0))
        sec = "solver", what = "atol";
    else if (!(p->reinit_jump_nm > 0.0))
        sec = "solver", what = "reinit_jump_nm";
    else if (p->max_steps_per_interval < 10)
        sec = "solver", what = "max_steps";
    if (!sec)
        return 0;
    snprintf(err, err_len, "%s.%s: value out of its physical range", sec, what);
    return -1;
}

static void plant_eval(const bench_plant_t *bp, sunrealtype t, const sunrealtype *y,
                       plant_eval_t *e)
{
    const bench_plant_params_t *p = &bp->p;
    sunrealtype w1 = y[I_W1];
    sunrealtype w2 = y[bp->i_w2];
    sunrealtype twist = bp->i_twist >= 0 ? y[bp->i_twist] : 0.0;
    e->tc_dm = speed_loop_torque(&p->pmsm.loop, &bp->cmd[PLANT_DRIVE_DM], t, w1, y[bp->i_x1]);
    e->tc_dyno = speed_loop_torque(&p->dcm.loop, &bp->cmd[PLANT_DRIVE_DYNO], t, w2, y[bp->i_x2]);
    pmsm_eval(&p->pmsm, y[I_ID], y[I_IQ], w1, p->source.voltage_v, e->tc_dm.torque_nm, &e->pm);
    dc_machine_eval(&p->dcm, y[I_IA], w2, e->tc_dyno.torque_nm, &e->dc);
    shaft_eval(&p->shaft, e->pm.torque_nm, e->dc.torque_nm, w1, w2, twist, &e->sh);
    sunrealtype is_a = sqrt(y[I_ID] * y[I_ID] + y[I_IQ] * y[I_IQ]);
    e->inverter_loss_w = inverter_loss_w(&p->inverter, is_a);
    e->dc_power_w = e->pm.ac_power_w + e->inverter_loss_w;
}

/* Powers whose integrals the plant reports (W; the angle entry is the DM speed). */
static void plant_powers(const bench_plant_t *bp, const sunrealtype *y, const plant_eval_t *e,
                         sunrealtype *q)
{
    q[E_DC_POS] = e->dc_power_w > 0.0 ? e->dc_power_w : 0.0;
    q[E_DC_NEG] = e->dc_power_w < 0.0 ? e->dc_power_w : 0.0;
    q[E_PMSM_CU] = e->pm.copper_loss_w;
    q[E_INV] = e->inverter_loss_w;
    q[E_VISC] = e->sh.viscous_loss_w;
    q[E_DAMP] = e->sh.damping_loss_w;
    q[E_DYNO] = -e->dc.torque_nm * y[bp->i_w2];
    q[E_DCM_CU] = e->dc.copper_loss_w;
    q[E_ANGLE] = y[I_W1];
}

static void powers_now(bench_plant_t *bp)
{
    plant_eval_t e;
    const sunrealtype *y = bp->y;
    plant_eval(bp, bp->t_s, y, &e);
    plant_powers(bp, y, &e, bp->power_prev);
    bp->powers_stale = false;
}

static int plant_rhs(sunrealtype t, N_Vector yv, N_Vector ydotv, void *user)
{
    const bench_plant_t *bp = user;
    const sunrealtype *y = N_VGetArrayPointer(yv);
    sunrealtype *yd = N_VGetArrayPointer(ydotv);
    plant_eval_t e;
    plant_eval(bp, t, y, &e);
    yd[I_ID] = e.pm.did_dt;
    yd[I_IQ] = e.pm.diq_dt;
    yd[I_IA] = e.dc.dia_dt;
    yd[I_W1] = e.sh.dw_dm_dt;
    if (bp->i_w2 != I_W1)
        yd[bp->i_w2] = e.sh.dw_dyno_dt;
    if (bp->i_twist >= 0)
        yd[bp->i_twist] = e.sh.dtwist_dt;
    yd[bp->i_x1] = e.tc_dm.dx_dt;
    yd[bp->i_x2] = e.tc_dyno.dx_dt;
    for (int i = 0; i < bp->n; i++)
        if (!isfinite(yd[i]))
            return 1; /* recoverable: CVODE retries with a smaller step, then fails cleanly */
    return 0;
}

static void jadd(SUNMatrix J, int row, int col, sunrealtype v)
{
    SM_ELEMENT_D(J, row, col) += v;
}

/* Analytic Jacobian, exact in the unsaturated region (current and voltage limits inactive);
 * in saturation it keeps the unsaturated current-loop pole, which modified Newton tolerates.
 * Energy rows are left zero: they never feed back into the dynamics. */
static int plant_jac(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void *user,
                     N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)
{
    (void)fy;
    (void)tmp1;
    (void)tmp2;
    (void)tmp3;
    const bench_plant_t *bp = user;
    const bench_plant_params_t *p = &bp->p;
    const sunrealtype *y = N_VGetArrayPointer(yv);
    plant_eval_t e;
    plant_eval(bp, t, y, &e);
    SUNMatZero(J);
    sunrealtype wc_pm = pmsm_current_bw_radps(&p->pmsm);
    sunrealtype wc_dc = dc_machine_current_bw_radps(&p->dcm);
    int w1 = I_W1, w2 = bp->i_w2;
    jadd(J, I_ID, I_ID, -wc_pm);
    jadd(J, I_IQ, I_IQ, -wc_pm);
    jadd(J, I_IQ, w1, e.pm.diq_dtorque * e.tc_dm.dtorque_domega);
    jadd(J, I_IQ, bp->i_x1, e.pm.diq_dtorque * e.tc_dm.dtorque_dx);
    jadd(J, I_IA, I_IA, -wc_dc);
    jadd(J, I_IA, w2, e.dc.dia_dtorque * e.tc_dyno.dtorque_domega);
    jadd(J, I_IA, bp->i_x2, e.dc.dia_dtorque * e.tc_dyno.dtorque_dx);
    jadd(J, bp->i_x1, w1, e.tc_dm.dxdot_domega);
    jadd(J, bp->i_x2, w2, e.tc_dyno.dxdot_domega);
    sunrealtype c15p = 1.5 * p->pmsm.pole_pairs;
    sunrealtype dT_diq = c15p * (p->pmsm.flux_wb + (p->pmsm.ld_h - p->pmsm.lq_h) * y[I_ID]);
    sunrealtype dT_did = c15p * (p->pmsm.ld_h - p->pmsm.lq_h) * y[I_IQ];
    const shaft_params_t *s = &p->shaft;
    if (s->rigid) {
        sunrealtype jt = shaft_total_inertia_kgm2(s);
        jadd(J, w1, I_IQ, dT_diq / jt);
        jadd(J, w1, I_ID, dT_did / jt);
        jadd(J, w1, I_IA, p->dcm.k_vspr / jt);
        jadd(J, w1, w1, -(s->viscous_dm_nmspr + s->viscous_dyno_nmspr) / jt);
        return 0;
    }
    sunrealtype j1 = s->inertia_dm_kgm2, j2 = s->inertia_dyno_kgm2;
    jadd(J, w1, I_IQ, dT_diq / j1);
    jadd(J, w1, I_ID, dT_did / j1);
    jadd(J, w1, w1, -(s->viscous_dm_nmspr + s->damping_nmspr) / j1);
    jadd(J, w1, w2, s->damping_nmspr / j1);
    jadd(J, w1, bp->i_twist, -s->stiffness_nmpr / j1);
    jadd(J, w2, I_IA, p->dcm.k_vspr / j2);
    jadd(J, w2, w1, s->damping_nmspr / j2);
    jadd(J, w2, w2, -(s->viscous_dyno_nmspr + s->damping_nmspr) / j2);
    jadd(J, w2, bp->i_twist, s->stiffness_nmpr / j2);
    jadd(J, bp->i_twist, w1, 1.0);
    jadd(J, bp->i_twist, w2, -1.0);
    return 0;
}

static void layout(bench_plant_t *bp)
{
    if (bp->p.shaft.rigid) {
        bp->i_w2 = I_W1;
        bp->i_twist = -1;
        bp->i_x1 = 4;
    } else {
        bp->i_w2 = 4;
        bp->i_twist = 5;
        bp->i_x1 = 6;
    }
    bp->i_x2 = bp->i_x1 + 1;
    bp->n = bp->i_x2 + 1;
}

static void fill_atol(const bench_plant_t *bp, sunrealtype *a)
{
    const bench_plant_params_t *p = &bp->p;
    a[I_ID] = a[I_IQ] = a[I_IA] = p->atol_current_a;
    a[I_W1] = a[bp->i_w2] = p->atol_speed_radps;
    if (bp->i_twist >= 0)
        a[bp->i_twist] = p->atol_twist_rad;
    a[bp->i_x1] = a[bp->i_x2] = p->atol_torque_nm;
}

static sunrealtype stored_energy_j(const bench_plant_t *bp)
{
    plant_eval_t e;
    plant_eval(bp, bp->t_s, bp->y, &e);
    return e.sh.stored_j + e.pm.magnetic_energy_j +
           0.5 * bp->p.dcm.la_h * bp->y[I_IA] * bp->y[I_IA];
}

int bench_plant_create(bench_plant_t *bp, const bench_plant_params_t *p, sunrealtype t0_s,
                       sunrealtype omega0_radps, char *err, size_t err_len)
{
    memset(bp, 0, sizeof *bp);
    if (bench_plant_validate(p, err, err_len))
        return -1;
    if (!isfinite(t0_s) || !isfinite(omega0_radps)) {
        snprintf(err, err_len, "bench plant: initial time/speed not finite");
        return -1;
    }
    bp->p = *p;
    bp->t_s = t0_s;
    layout(bp);
    for (int d = 0; d < 2; d++) {
        bp->cmd[d] = (plant_drive_cmd_t){
            .mode = PLANT_MODE_TORQUE, .t0_s = t0_s, .torque_min_nm = -1e9, .torque_max_nm = 1e9};
    }
    sunrealtype y0[N_MAX] = {0}, atol[N_MAX];
    y0[I_W1] = omega0_radps;
    y0[bp->i_w2] = omega0_radps;
    fill_atol(bp, atol);
    /* The stop at every control instant changes h (and gamma = h/l1) all the time; with the
     * default 30 % threshold CVODE refactors the Newton matrix every ~3 steps. Newton still
     * converges with a matrix up to 100 % off in gamma here (measured: 4.5x fewer setups, same
     * step count), so allow that (dgmax_lsetup). */
    cvode_solver_params_t sp = {.rhs = plant_rhs,
                                .jac = plant_jac,
                                .user = bp,
                                .size = bp->n,
                                .t0_s = t0_s,
                                .y0 = y0,
                                .rtol = p->rtol,
                                .atol = atol,
                                .max_steps = p->max_steps_per_interval,
                                .dgmax_lsetup = 1.0};
    bp->solver = cvode_solver_create(&sp, err, err_len);
    if (!bp->solver)
        return -1;
    bp->y = cvode_solver_state(bp->solver);
    bp->stored_start_j = stored_energy_j(bp);
    powers_now(bp);
    return 0;
}

void bench_plant_destroy(bench_plant_t *bp)
{
    cvode_solver_destroy(bp->solver);
    bp->solver = NULL;
    bp->y = NULL;
}

static const speed_loop_params_t *loop_of(const bench_plant_t *bp, plant_drive_id_t d)
{
    return d == PLANT_DRIVE_DM ? &bp->p.pmsm.loop : &bp->p.dcm.loop;
}

void bench_plant_command(bench_plant_t *bp, plant_drive_id_t drive, const plant_drive_cmd_t *c)
{
    sunrealtype *y = bp->y;
    const speed_loop_params_t *lp = loop_of(bp, drive);
    int iw = drive == PLANT_DRIVE_DM ? I_W1 : bp->i_w2;
    int ix = drive == PLANT_DRIVE_DM ? bp->i_x1 : bp->i_x2;
    plant_drive_cmd_t old = bp->cmd[drive];
    plant_drive_cmd_t nc = *c;
    nc.t0_s = bp->t_s;
    torque_cmd_t before = speed_loop_torque(lp, &old, bp->t_s, y[iw], y[ix]);
    if (nc.mode != old.mode && nc.mode == PLANT_MODE_SPEED) {
        /* bumpless: the integrator takes the torque the drive makes now */
        sunrealtype err = speed_loop_reference(lp, &nc, bp->t_s) - y[iw];
        y[ix] = before.torque_nm - lp->speed_kp_nmspr * err -
                lp->inertia_ff_kgm2 * nc.reference_rate - nc.torque_ff_nm;
        bp->need_reinit = true;
    }
    bp->cmd[drive] = nc;
    torque_cmd_t after = speed_loop_torque(lp, &nc, bp->t_s, y[iw], y[ix]);
    if (fabs(after.torque_nm - before.torque_nm) > bp->p.reinit_jump_nm || nc.mode != old.mode)
        bp->need_reinit = true;
    bp->powers_stale = true;
}

int bench_plant_set_source_voltage(bench_plant_t *bp, sunrealtype voltage_v)
{
    if (!(voltage_v > 0.0) || !(voltage_v <= bp->p.source.voltage_max_v))
        return -1;
    if (voltage_v != bp->p.source.voltage_v)
        bp->need_reinit = true;
    bp->powers_stale = true;
    bp->p.source.voltage_v = voltage_v;
    return 0;
}

int bench_plant_advance(bench_plant_t *bp, sunrealtype t_next_s, char *err, size_t err_len)
{
    if (!bp->solver || bp->failed) {
        snprintf(err, err_len, "bench plant: advance after a failure");
        return -1;
    }
    if (!(t_next_s > bp->t_s)) {
        snprintf(err, err_len, "bench plant: time %.9f s is not after %.9f s", (double)t_next_s,
                 (double)bp->t_s);
        return -1;
    }
    if (bp->need_reinit) {
        if (cvode_solver_reinit(bp->solver, bp->t_s, err, err_len))
            return -1;
        bp->need_reinit = false;
    }
    if (cvode_solver_set_stop_time(bp->solver, t_next_s, err, err_len))
        return -1;
    if (bp->powers_stale)
        powers_now(bp);
    /* One internal step at a time, so the energy integrals follow the solver's own steps
     * (trapezoidal rule on each step; the steps are short exactly where powers change fast). */
    for (long steps = 0; bp->t_s < t_next_s; steps++) {
        if (steps >= bp->p.max_steps_per_interval) {
            snprintf(err, err_len,
                     "SUNDIALS CVode failed at t = %.6f s (too much work: more than %ld steps "
                     "before the next control instant %.6f s; loosen [solver] tolerances)",
                     (double)bp->t_s, bp->p.max_steps_per_interval, (double)t_next_s);
            bp->failed = true;
            return -1;
        }
        sunrealtype t_ret = bp->t_s;
        int flag = cvode_solver_step(bp->solver, t_next_s, &t_ret, err, err_len);
        if (flag < 0) {
            bp->failed = true;
            return -1;
        }
        const sunrealtype *y = bp->y;
        for (int i = 0; i < bp->n; i++) {
            if (!isfinite(y[i])) {
                snprintf(err, err_len, "bench plant: state %d not finite at t = %.6f s", i,
                         (double)t_ret);
                bp->failed = true;
                return -1;
            }
        }
        sunrealtype h = t_ret - bp->t_s;
        bp->t_s = t_ret;
        sunrealtype prev[E_COUNT];
        memcpy(prev, bp->power_prev, sizeof prev);
        powers_now(bp);
        for (int i = 0; i < E_COUNT; i++)
            bp->energy[i] += 0.5 * h * (prev[i] + bp->power_prev[i]);
        if (flag == CV_TSTOP_RETURN)
            break;
    }
    bp->t_s = t_next_s;
    return 0;
}

void bench_plant_outputs(const bench_plant_t *bp, bench_plant_outputs_t *o)
{
    const sunrealtype *y = bp->y;
    plant_eval_t e;
    plant_eval(bp, bp->t_s, y, &e);
    memset(o, 0, sizeof *o);
    o->t_s = bp->t_s;
    o->omega_dm_radps = y[I_W1];
    o->omega_dyno_radps = y[bp->i_w2];
    o->torque_dm_nm = e.pm.torque_nm;
    o->torque_dyno_nm = e.dc.torque_nm;
    o->torque_dm_ref_nm = e.tc_dm.torque_nm;
    o->torque_dyno_ref_nm = e.tc_dyno.torque_nm;
    o->shaft_torque_nm = e.sh.shaft_torque_nm;
    o->id_a = y[I_ID];
    o->iq_a = y[I_IQ];
    o->ia_a = y[I_IA];
    o->vd_v = e.pm.vd_v;
    o->vq_v = e.pm.vq_v;
    o->va_v = e.dc.va_v;
    o->duty = e.dc.duty;
    dc_source_meter_t m = dc_source_meter(&bp->p.source, e.dc_power_w);
    o->dc_voltage_v = m.voltage_v;
    o->dc_current_a = m.current_a;
    o->dc_power_w = m.power_w;
    o->inverter_loss_w = e.inverter_loss_w;
    o->pmsm_voltage_limited = e.pm.voltage_limited;
    o->dcm_voltage_limited = e.dc.voltage_limited;
    const sunrealtype *q = bp->energy;
    o->dc_positive_j = q[E_DC_POS];
    o->dc_negative_j = q[E_DC_NEG];
    o->pmsm_copper_j = q[E_PMSM_CU];
    o->inverter_j = q[E_INV];
    o->viscous_j = q[E_VISC];
    o->damping_j = q[E_DAMP];
    o->dyno_absorbed_j = q[E_DYNO];
    o->dcm_copper_j = q[E_DCM_CU];
    o->angle_dm_rad = q[E_ANGLE];
    o->stored_j = e.sh.stored_j + e.pm.magnetic_energy_j;
}

void bench_plant_counts(const bench_plant_t *bp, bench_plant_counts_t *c)
{
    if (bp->solver)
        cvode_solver_counts(bp->solver, c);
    else
        memset(c, 0, sizeof *c);
}

const plant_drive_cmd_t *bench_plant_command_of(const bench_plant_t *bp, plant_drive_id_t drive)
{
    return &bp->cmd[drive];
}

sunrealtype bench_plant_angle_dm_rad(const bench_plant_t *bp)
{
    return bp->energy[E_ANGLE];
}

sunrealtype bench_plant_speed_radps(const bench_plant_t *bp, plant_drive_id_t drive)
{
    const sunrealtype *y = bp->y;
    return drive == PLANT_DRIVE_DM ? y[I_W1] : y[bp->i_w2];
}

sunrealtype bench_plant_torque_nm(const bench_plant_t *bp, plant_drive_id_t drive)
{
    const sunrealtype *y = bp->y;
    if (drive == PLANT_DRIVE_DYNO)
        return bp->p.dcm.k_vspr * y[I_IA];
    const pmsm_params_t *m = &bp->p.pmsm;
    return 1.5 * m->pole_pairs * (m->flux_wb * y[I_IQ] + (m->ld_h - m->lq_h) * y[I_ID] * y[I_IQ]);
}
