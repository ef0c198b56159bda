/* The CVODE wrapper against closed-form decays, and its failures naming the SUNDIALS call. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim/solver/cvode_solver.h"

/* dy_i/dt = -k_i y_i: y_i(t) = y_i(t0) exp(-k_i (t - t0)). */
typedef struct {
    sunrealtype k[2];
    int rhs_result; /* what the RHS returns (0 = fine) */
    long jac_calls;
} decay_t;

static int decay_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    (void)t;
    decay_t *d = user;
    for (sunindextype i = 0; i < N_VGetLength(y); i++)
        N_VGetArrayPointer(ydot)[i] = -d->k[i] * N_VGetArrayPointer(y)[i];
    return d->rhs_result;
}

static int decay_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                     N_Vector t2, N_Vector t3)
{
    (void)t, (void)fy, (void)t1, (void)t2, (void)t3;
    decay_t *d = user;
    SUNMatZero(J);
    for (sunindextype i = 0; i < N_VGetLength(y); i++)
        SM_ELEMENT_D(J, i, i) = -d->k[i];
    d->jac_calls++;
    return 0;
}

static const sunrealtype RTOL = 1e-8;
/* Global error of a BDF run over a few time constants: a small multiple of the local
 * tolerance. The bound the tests hold (relative): */
static const double REL_TOL = 1e-6;

static void test_scalar_decay_matches_exp(void **state)
{
    (void)state;
    decay_t d = {.k = {2.0, 0.0}};
    char err[256] = "";
    cvode_solver_params_t p = {.rhs = decay_rhs,
                               .user = &d,
                               .size = 1,
                               .t0_s = 0.0,
                               .y0 = (const sunrealtype[]){1.0},
                               .rtol = RTOL,
                               .atol_scalar = 1e-14,
                               .max_steps = 5000};
    cvode_solver_t *s = cvode_solver_create(&p, err, sizeof err);
    assert_non_null(s);
    for (int i = 1; i <= 3; i++) {
        assert_int_equal(cvode_solver_advance(s, 0.5 * i, err, sizeof err), 0);
        assert_true(cvode_solver_time(s) == 0.5 * i); /* the stop time is hit exactly */
        double exact = exp(-2.0 * 0.5 * i);
        assert_float_equal(cvode_solver_state(s)[0], exact, REL_TOL * exact);
    }
    cvode_solver_counts_t c;
    cvode_solver_counts(s, &c);
    assert_true(c.steps > 10);
    assert_true(c.rhs_evals >= c.steps);
    assert_int_equal(c.reinits, 0);
    cvode_solver_destroy(s);
}

/* Vector tolerances and an analytic Jacobian; one internal step at a time to the stop time. */
static void test_vector_decay_one_step_with_jacobian(void **state)
{
    (void)state;
    decay_t d = {.k = {1.0, 10.0}};
    char err[256] = "";
    cvode_solver_params_t p = {.rhs = decay_rhs,
                               .jac = decay_jac,
                               .user = &d,
                               .size = 2,
                               .t0_s = 1.0,
                               .y0 = (const sunrealtype[]){3.0, 2.0},
                               .rtol = RTOL,
                               .atol = (const sunrealtype[]){1e-12, 1e-13},
                               .max_steps = 5000,
                               .dgmax_lsetup = 1.0};
    cvode_solver_t *s = cvode_solver_create(&p, err, sizeof err);
    assert_non_null(s);
    assert_int_equal(cvode_solver_set_stop_time(s, 1.4, err, sizeof err), 0);
    long steps = 0;
    sunrealtype t = 1.0, t_prev = 1.0;
    int flag;
    do {
        flag = cvode_solver_step(s, 1.4, &t, err, sizeof err);
        assert_true(flag == CV_SUCCESS || flag == CV_TSTOP_RETURN);
        assert_true(t > t_prev && t <= 1.4);
        t_prev = t;
        steps++;
    } while (flag != CV_TSTOP_RETURN);
    assert_true(t == 1.4);
    const sunrealtype *y = cvode_solver_state(s);
    assert_float_equal(y[0], 3.0 * exp(-0.4), REL_TOL * 3.0 * exp(-0.4));
    assert_float_equal(y[1], 2.0 * exp(-4.0), REL_TOL * 2.0 * exp(-4.0));
    cvode_solver_counts_t c;
    cvode_solver_counts(s, &c);
    assert_int_equal(c.steps, steps);
    assert_true(d.jac_calls > 0);
    assert_int_equal(c.jac_evals, d.jac_calls);
    cvode_solver_destroy(s);
}

/* A state changed by the caller and a reinit: the solution restarts from it, counters carry on. */
static void test_reinit_restarts_from_edited_state(void **state)
{
    (void)state;
    decay_t d = {.k = {2.0, 0.0}};
    char err[256] = "";
    cvode_solver_params_t p = {.rhs = decay_rhs,
                               .user = &d,
                               .size = 1,
                               .y0 = (const sunrealtype[]){1.0},
                               .rtol = RTOL,
                               .atol_scalar = 1e-14,
                               .max_steps = 5000};
    cvode_solver_t *s = cvode_solver_create(&p, err, sizeof err);
    assert_non_null(s);
    assert_int_equal(cvode_solver_advance(s, 1.0, err, sizeof err), 0);
    cvode_solver_counts_t before, after;
    cvode_solver_counts(s, &before);
    cvode_solver_state(s)[0] = 5.0; /* a jump, as a plant's discrete input makes */
    assert_int_equal(cvode_solver_reinit(s, 1.0, err, sizeof err), 0);
    assert_int_equal(cvode_solver_advance(s, 2.0, err, sizeof err), 0);
    assert_float_equal(cvode_solver_state(s)[0], 5.0 * exp(-2.0), REL_TOL * 5.0 * exp(-2.0));
    cvode_solver_counts(s, &after);
    assert_int_equal(after.reinits, 1);
    assert_true(after.steps > before.steps + 5); /* the second run's steps were added */
    assert_true(after.rhs_evals > before.rhs_evals);
    cvode_solver_destroy(s);
}

static void test_failures_name_the_call(void **state)
{
    (void)state;
    decay_t d = {.k = {2.0, 0.0}};
    char err[256] = "";
    cvode_solver_params_t p = {.rhs = decay_rhs,
                               .user = &d,
                               .size = 1,
                               .y0 = (const sunrealtype[]){1.0},
                               .rtol = RTOL,
                               .atol_scalar = 1e-14,
                               .max_steps = 5};
    cvode_solver_t *s = cvode_solver_create(&p, err, sizeof err);
    assert_non_null(s);
    /* mxstep = 5 is not enough to reach t = 10 at this tolerance */
    assert_int_equal(cvode_solver_advance(s, 10.0, err, sizeof err), CV_TOO_MUCH_WORK);
    assert_non_null(
        strstr(err, "SUNDIALS CVode failed at t = 0.000000 s (CV_TOO_MUCH_WORK): CVode: "));
    assert_non_null(strstr(err, "mxstep"));
    cvode_solver_destroy(s);

    p.max_steps = 5000;
    s = cvode_solver_create(&p, err, sizeof err);
    assert_non_null(s);
    assert_int_equal(cvode_solver_advance(s, 1.0, err, sizeof err), 0);
    /* a stop time behind the present: CVODE refuses and says why */
    assert_int_equal(cvode_solver_set_stop_time(s, 0.5, err, sizeof err), CV_ILL_INPUT);
    assert_non_null(strstr(err,
                           "SUNDIALS CVodeSetStopTime failed at t = 1.000000 s (CV_ILL_INPUT): "
                           "CVodeSetStopTime: "));
    assert_non_null(strstr(err, "behind"));
    /* an unrecoverable right-hand side */
    d.rhs_result = -1;
    assert_int_equal(cvode_solver_reinit(s, 1.0, err, sizeof err), 0);
    assert_int_equal(cvode_solver_advance(s, 2.0, err, sizeof err), CV_RHSFUNC_FAIL);
    assert_non_null(
        strstr(err, "SUNDIALS CVode failed at t = 1.000000 s (CV_RHSFUNC_FAIL): CVode: "));
    cvode_solver_destroy(s);
}

static void test_create_validates_its_parameters(void **state)
{
    (void)state;
    decay_t d = {.k = {2.0, 0.0}};
    char err[256] = "";
    cvode_solver_params_t good = {
        .rhs = decay_rhs, .user = &d, .size = 1, .rtol = RTOL, .atol_scalar = 1e-14};
    cvode_solver_params_t p = good;
    p.rtol = 0.0;
    assert_null(cvode_solver_create(&p, err, sizeof err));
    assert_string_equal(err, "cvode solver: parameter rtol is invalid");
    p = good;
    p.atol_scalar = -1.0;
    assert_null(cvode_solver_create(&p, err, sizeof err));
    assert_string_equal(err, "cvode solver: parameter atol_scalar is invalid");
    p = good;
    p.atol = (const sunrealtype[]){1e-6, NAN};
    p.size = 2;
    assert_null(cvode_solver_create(&p, err, sizeof err));
    assert_string_equal(err, "cvode solver: parameter atol is invalid");
    p = good;
    p.size = 0;
    assert_null(cvode_solver_create(&p, err, sizeof err));
    assert_string_equal(err, "cvode solver: parameter size is invalid");
    p = good;
    p.rhs = NULL;
    assert_null(cvode_solver_create(&p, err, sizeof err));
    assert_string_equal(err, "cvode solver: parameter rhs is invalid");
    cvode_solver_destroy(NULL); /* accepted */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scalar_decay_matches_exp),
        cmocka_unit_test(test_vector_decay_one_step_with_jacobian),
        cmocka_unit_test(test_reinit_restarts_from_edited_state),
        cmocka_unit_test(test_failures_name_the_call),
        cmocka_unit_test(test_create_validates_its_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
