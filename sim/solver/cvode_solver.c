/* One CVODE integrator for the plants: every SUNDIALS call checked and named in the failure
 * message. */
#include "sim/solver/cvode_solver.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct cvode_solver {
    SUNContext sun;
    void *cvode;
    N_Vector y;
    N_Vector atol; /* NULL with a scalar tolerance */
    SUNMatrix jac;
    SUNLinearSolver ls;
    sunrealtype t_s;              /* time CVODE last reached */
    cvode_solver_counts_t before; /* totals of the runs before the last CVodeReInit */
    char msg[200];                /* last message from CVODE's error handler */
};

static void on_cvode_error(int code, const char *module, const char *function, char *msg,
                           void *user)
{
    cvode_solver_t *s = user;
    (void)code;
    (void)module;
    snprintf(s->msg, sizeof s->msg, "%s: %s", function, msg);
}

/* "SUNDIALS <call> failed at t = ... s (<flag name>): <CVODE's message>"; returns flag. */
static int fail(const cvode_solver_t *s, const char *call, int flag, char *err, size_t err_len)
{
    char *name = CVodeGetReturnFlagName(flag);
    snprintf(err, err_len, "SUNDIALS %s failed at t = %.6f s (%s)%s%s", call, (double)s->t_s,
             name ? name : "?", s->msg[0] ? ": " : "", s->msg);
    free(name);
    return flag;
}

/* A constructor that returned NULL (SUNDIALS allocates, so that is out of memory). */
static cvode_solver_t *fail_alloc(cvode_solver_t *s, const char *call, char *err, size_t err_len)
{
    snprintf(err, err_len, "SUNDIALS %s failed (out of memory)", call);
    cvode_solver_destroy(s);
    return NULL;
}

static const char *invalid(const cvode_solver_params_t *p)
{
    if (!p->rhs)
        return "rhs";
    if (p->size < 1)
        return "size";
    if (!isfinite(p->t0_s))
        return "t0_s";
    if (!(p->rtol > 0.0) || !isfinite(p->rtol))
        return "rtol";
    if (!p->atol && (!(p->atol_scalar > 0.0) || !isfinite(p->atol_scalar)))
        return "atol_scalar";
    for (int i = 0; p->atol && i < p->size; i++)
        if (!(p->atol[i] > 0.0) || !isfinite(p->atol[i]))
            return "atol";
    if (p->max_steps < 0)
        return "max_steps";
    if (!(p->dgmax_lsetup >= 0.0) || !isfinite(p->dgmax_lsetup))
        return "dgmax_lsetup";
    return NULL;
}

cvode_solver_t *cvode_solver_create(const cvode_solver_params_t *p, char *err, size_t err_len)
{
    const char *bad = invalid(p);
    if (bad) {
        snprintf(err, err_len, "cvode solver: parameter %s is invalid", bad);
        return NULL;
    }
    cvode_solver_t *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, err_len, "cvode solver: out of memory");
        return NULL;
    }
    s->t_s = p->t0_s;
    int flag = SUNContext_Create(NULL, &s->sun);
    if (flag) {
        s->sun = NULL;
        snprintf(err, err_len, "SUNDIALS SUNContext_Create failed (%d)", flag);
        cvode_solver_destroy(s);
        return NULL;
    }
    if (!(s->y = N_VNew_Serial(p->size, s->sun)))
        return fail_alloc(s, "N_VNew_Serial", err, err_len);
    if (p->atol && !(s->atol = N_VNew_Serial(p->size, s->sun)))
        return fail_alloc(s, "N_VNew_Serial", err, err_len);
    if (!(s->jac = SUNDenseMatrix(p->size, p->size, s->sun)))
        return fail_alloc(s, "SUNDenseMatrix", err, err_len);
    sunrealtype *y = N_VGetArrayPointer(s->y);
    for (int i = 0; i < p->size; i++)
        y[i] = p->y0 ? p->y0[i] : 0.0;
    if (p->atol)
        memcpy(N_VGetArrayPointer(s->atol), p->atol, (size_t)p->size * sizeof *p->atol);
    if (!(s->ls = SUNLinSol_Dense(s->y, s->jac, s->sun)))
        return fail_alloc(s, "SUNLinSol_Dense", err, err_len);
    if (!(s->cvode = CVodeCreate(CV_BDF, s->sun)))
        return fail_alloc(s, "CVodeCreate", err, err_len);
    const char *call = "CVodeSetErrHandlerFn";
    flag = CVodeSetErrHandlerFn(s->cvode, on_cvode_error, s);
    if (flag == CV_SUCCESS && (call = "CVodeInit"))
        flag = CVodeInit(s->cvode, p->rhs, p->t0_s, s->y);
    if (flag == CV_SUCCESS && p->atol && (call = "CVodeSVtolerances"))
        flag = CVodeSVtolerances(s->cvode, p->rtol, s->atol);
    if (flag == CV_SUCCESS && !p->atol && (call = "CVodeSStolerances"))
        flag = CVodeSStolerances(s->cvode, p->rtol, p->atol_scalar);
    if (flag == CV_SUCCESS && (call = "CVodeSetUserData"))
        flag = CVodeSetUserData(s->cvode, p->user);
    if (flag == CV_SUCCESS && (call = "CVodeSetLinearSolver"))
        flag = CVodeSetLinearSolver(s->cvode, s->ls, s->jac);
    if (flag == CV_SUCCESS && p->jac && (call = "CVodeSetJacFn"))
        flag = CVodeSetJacFn(s->cvode, p->jac);
    if (flag == CV_SUCCESS && p->dgmax_lsetup > 0.0 && (call = "CVodeSetDeltaGammaMaxLSetup"))
        flag = CVodeSetDeltaGammaMaxLSetup(s->cvode, p->dgmax_lsetup);
    if (flag == CV_SUCCESS && p->max_steps > 0 && (call = "CVodeSetMaxNumSteps"))
        flag = CVodeSetMaxNumSteps(s->cvode, p->max_steps);
    if (flag != CV_SUCCESS) {
        fail(s, call, flag, err, err_len);
        cvode_solver_destroy(s);
        return NULL;
    }
    return s;
}

void cvode_solver_destroy(cvode_solver_t *s)
{
    if (!s)
        return;
    if (s->cvode)
        CVodeFree(&s->cvode);
    if (s->ls)
        SUNLinSolFree(s->ls);
    if (s->jac)
        SUNMatDestroy(s->jac);
    if (s->y)
        N_VDestroy(s->y);
    if (s->atol)
        N_VDestroy(s->atol);
    if (s->sun)
        SUNContext_Free(&s->sun);
    free(s);
}

sunrealtype *cvode_solver_state(const cvode_solver_t *s)
{
    return N_VGetArrayPointer(s->y);
}

sunrealtype cvode_solver_time(const cvode_solver_t *s)
{
    return s->t_s;
}

int cvode_solver_reinit(cvode_solver_t *s, sunrealtype t_s, char *err, size_t err_len)
{
    s->msg[0] = '\0';
    cvode_solver_counts(s, &s->before);
    s->t_s = t_s;
    int flag = CVodeReInit(s->cvode, t_s, s->y);
    if (flag != CV_SUCCESS)
        return fail(s, "CVodeReInit", flag, err, err_len);
    s->before.reinits++;
    return 0;
}

int cvode_solver_set_stop_time(cvode_solver_t *s, sunrealtype t_stop_s, char *err, size_t err_len)
{
    s->msg[0] = '\0';
    int flag = CVodeSetStopTime(s->cvode, t_stop_s);
    return flag == CV_SUCCESS ? 0 : fail(s, "CVodeSetStopTime", flag, err, err_len);
}

int cvode_solver_step(cvode_solver_t *s, sunrealtype tout_s, sunrealtype *t_ret_s, char *err,
                      size_t err_len)
{
    s->msg[0] = '\0';
    sunrealtype t = s->t_s;
    int flag = CVode(s->cvode, tout_s, s->y, &t, CV_ONE_STEP);
    if (flag < 0)
        return fail(s, "CVode", flag, err, err_len);
    s->t_s = t;
    *t_ret_s = t;
    return flag;
}

int cvode_solver_advance(cvode_solver_t *s, sunrealtype t_stop_s, char *err, size_t err_len)
{
    int flag = cvode_solver_set_stop_time(s, t_stop_s, err, err_len);
    if (flag)
        return flag;
    sunrealtype t = s->t_s;
    flag = CVode(s->cvode, t_stop_s, s->y, &t, CV_NORMAL);
    if (flag < 0)
        return fail(s, "CVode", flag, err, err_len);
    s->t_s = t;
    return 0;
}

void cvode_solver_counts(const cvode_solver_t *s, cvode_solver_counts_t *c)
{
    *c = s->before;
    long v = 0;
    if (CVodeGetNumSteps(s->cvode, &v) == CV_SUCCESS)
        c->steps += v;
    if (CVodeGetNumRhsEvals(s->cvode, &v) == CV_SUCCESS)
        c->rhs_evals += v;
    if (CVodeGetNumJacEvals(s->cvode, &v) == CV_SUCCESS)
        c->jac_evals += v;
    if (CVodeGetNumLinSolvSetups(s->cvode, &v) == CV_SUCCESS)
        c->lin_setups += v;
    if (CVodeGetNumErrTestFails(s->cvode, &v) == CV_SUCCESS)
        c->err_test_fails += v;
    if (CVodeGetNumNonlinSolvConvFails(s->cvode, &v) == CV_SUCCESS)
        c->nonlin_fails += v;
}
