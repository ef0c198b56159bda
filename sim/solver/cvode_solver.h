/* One CVODE integrator (BDF, dense direct solver) for the plants: create, stop times, reinit,
 * counts, every call checked. */
#ifndef CVODE_SOLVER_H
#define CVODE_SOLVER_H

#include <stddef.h>

#include <cvode/cvode.h>
#include <sundials/sundials_types.h>

/* Written for SUNDIALS 6.4 (libsundials-dev 6.4.1): SUNContext_Create(NULL, ...),
 * CVodeSetErrHandlerFn, CVodeGetReturnFlagName returning malloc'd text. */

typedef struct {
    CVRhsFn rhs;             /* ydot = f(t, y): 0, > 0 recoverable (CVODE retries), < 0 fatal */
    CVLsJacFn jac;           /* dense analytic Jacobian, or NULL for CVODE's difference quotients */
    void *user;              /* handed to rhs and jac (CVodeSetUserData) */
    int size;                /* number of states, >= 1 */
    sunrealtype t0_s;        /* initial time (s) */
    const sunrealtype *y0;   /* size initial values, or NULL for all zero */
    sunrealtype rtol;        /* relative tolerance, > 0 */
    const sunrealtype *atol; /* size absolute tolerances (CVodeSVtolerances), or NULL: */
    sunrealtype atol_scalar; /* one absolute tolerance for every state (CVodeSStolerances) */
    long max_steps; /* CVodeSetMaxNumSteps (internal steps per CVode call); 0: CVODE's 500 */
    sunrealtype dgmax_lsetup; /* CVodeSetDeltaGammaMaxLSetup; 0: CVODE's 0.3 */
} cvode_solver_params_t;

/* Totals since create; CVodeReInit zeroes CVODE's own counters, these carry on. */
typedef struct {
    long steps, rhs_evals, jac_evals, lin_setups, err_test_fails, nonlin_fails, reinits;
} cvode_solver_counts_t;

typedef struct cvode_solver
    cvode_solver_t; /* opaque: owns the SUNContext, vectors, matrix, solver */

/* Every failure message has the form
 *   "SUNDIALS <call> failed at t = <t> s (<CVODE flag name>): <CVODE's own message>"
 * (the message as CVODE's error handler reported it, when it reported one). */

/* Creates the integrator at p->t0_s from p->y0 with the options in this order: error handler,
 * CVodeInit, tolerances, user data, dense linear solver, Jacobian (if any), delta-gamma
 * threshold (if set), max steps (if set). NULL on failure with the failing call in err. */
cvode_solver_t *cvode_solver_create(const cvode_solver_params_t *p, char *err, size_t err_len);
/* Frees everything; NULL is accepted. */
void cvode_solver_destroy(cvode_solver_t *s);

/* The state vector's values (size entries). The caller may change them between calls; CVODE
 * sees a change only after cvode_solver_reinit. */
sunrealtype *cvode_solver_state(const cvode_solver_t *s);
/* Time CVODE last reached (s): t0, a reinit time, or the end of the last step/advance. */
sunrealtype cvode_solver_time(const cvode_solver_t *s);

/* CVodeReInit at t_s from the current state (restarts the BDF history; the counters carry on).
 * 0, or the negative CVODE flag with the message in err. */
int cvode_solver_reinit(cvode_solver_t *s, sunrealtype t_s, char *err, size_t err_len);
/* CVodeSetStopTime. 0, or the negative CVODE flag with the message in err. */
int cvode_solver_set_stop_time(cvode_solver_t *s, sunrealtype t_stop_s, char *err, size_t err_len);
/* One internal step towards tout_s (CV_ONE_STEP); *t_ret_s is where it ended. CV_SUCCESS,
 * CV_TSTOP_RETURN when the stop time was reached, or the negative CVODE flag (err filled). */
int cvode_solver_step(cvode_solver_t *s, sunrealtype tout_s, sunrealtype *t_ret_s, char *err,
                      size_t err_len);
/* Integrates to exactly t_stop_s: CVodeSetStopTime(t_stop_s), then CVode in CV_NORMAL mode.
 * 0, or the negative CVODE flag with the message in err. */
int cvode_solver_advance(cvode_solver_t *s, sunrealtype t_stop_s, char *err, size_t err_len);

/* Counters since create. A counter CVODE cannot report stays at the total so far. */
void cvode_solver_counts(const cvode_solver_t *s, cvode_solver_counts_t *out);

#endif
