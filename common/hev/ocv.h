/* NiMH open-circuit voltage vs SOC polynomial (per cell) and its inverse (SOC_0 from a rested
 * pack). */
#ifndef OCV_H
#define OCV_H

#include <stdint.h>

#include "common/base/core_error.h"
#include "common/base/fix_math.h"

#define OCV_MAX_DEGREE 9

/* v_cell(soc) = sum_k coef_v[k] * x^k with x = 2 soc - 1 (centred for conditioning), soc in [0,1].
 * The shipped coefficients (ocv_nimh_default) are a least-squares fit of degree 7 to
 * data/battery/nimh_ocv.csv; docs/hev-sim.md lists them and their residuals. */
typedef struct {
    uint8_t degree;                   /* 1..OCV_MAX_DEGREE */
    uint8_t cells;                    /* cells in series (6 for the 7.2 V pack) */
    float coef_v[OCV_MAX_DEGREE + 1]; /* per cell, in x = 2 soc - 1 */
} ocv_params_t;

enum {
    OCV_FLAG_BELOW = 1u << 0, /* voltage below ocv(0): SOC clamped to 0 */
    OCV_FLAG_ABOVE = 1u << 1, /* voltage above ocv(1): SOC clamped to 1 */
};

/* Fills p with the shipped NiMH fit for `cells` cells. */
void ocv_nimh_default(ocv_params_t *p, uint8_t cells);
core_err_t ocv_validate(const ocv_params_t *p);
/* Pack open-circuit voltage at soc_frac (clamped to [0,1]). */
float ocv_pack_v(const ocv_params_t *p, float soc_frac);
/* SOC (ppm) whose pack OCV equals voltage_mv, by bisection on the monotone polynomial (22 steps,
 * < 1 ppm of interval); out-of-range voltages return 0 or 1,000,000 with *flags set (flags may be
 * NULL). */
int32_t ocv_soc_ppm_from_mv(const ocv_params_t *p, int32_t voltage_mv, uint8_t *flags);

/* The pack OCV every 5 % of SOC in whole mV, for the control step's SOC_0 in integers (the
 * firmware carries no float code): ocv_table_from_params() derives it (host, at compile time),
 * ocv_table_soc_ppm() inverts it by linear interpolation (tests/unit/test_ocv.c has its error
 * against the polynomial's inverse). */
#define OCV_TABLE_POINTS 21
typedef struct {
    int16_t pack_mv[OCV_TABLE_POINTS]; /* at SOC = i x 5 % */
} ocv_table_t;
/* CORE_ERR_PARAM when the OCV is not increasing (to the mV) or beyond 32.7 V. */
core_err_t ocv_table_from_params(const ocv_params_t *p, ocv_table_t *t);
/* SOC (ppm) whose table OCV is voltage_mv; 0 below the first point, 1e6 above the last. */
int32_t ocv_table_soc_ppm(const ocv_table_t *t, int32_t voltage_mv);

#endif
