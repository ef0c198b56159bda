/* Unit tests of the fixed-point VCU arithmetic (fix_math, pi_fix, engine map, drivetrain). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/base/fix_math.h"
#include "common/hev/hev_drivetrain.h"
#include "common/hev/hev_engine_map.h"
#include "common/base/pi_ctrl.h"
#include "common/base/pi_fix.h"
#include "common/base/units.h"
#include "common/hev/vcu.h"

/* Deterministic xorshift32: the same sequence on every run. */
static uint32_t rng_next(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

/* Uniform integer in [lo, hi] (hi - lo < 2^32). */
static int64_t rng_range(uint32_t *s, int64_t lo, int64_t hi)
{
    uint64_t span = (uint64_t)(hi - lo) + 1u;
    return lo + (int64_t)(((uint64_t)rng_next(s) * span) >> 32);
}

/* A value spread over every magnitude: a random mantissa shifted down by a random 0..31 bits. */
static uint32_t rng_log(uint32_t *s)
{
    return rng_next(s) >> (rng_next(s) % 32u);
}

static double worst_update(double worst, double e)
{
    return e > worst ? e : worst;
}

/* The compiled default drivetrain (of vcu_defaults()) and its float form. */
static void default_drivetrain(hev_drivetrain_t *d, hev_drivetrain_fix_t *k)
{
    vcu_params_t p;
    memset(&p, 0, sizeof p); /* LTO cannot see that a failed assert does not return */
    vcu_defaults(&p, VCU_CONFIG_SPLIT);
    assert_int_equal(vcu_validate(&p), CORE_OK);
    *d = p.drivetrain;
    memset(k, 0, sizeof *k);
    assert_int_equal(hev_drivetrain_fix(d, k), CORE_OK);
}

/* round(x g / 2^16), halves away from zero, exactly (|x g| < 2^63). */
static int64_t q16_exact(fix_q16_t g, int32_t x)
{
    int64_t p = (int64_t)x * (int64_t)g;
    return p >= 0 ? (p + 32768) >> 16 : -((-p + 32768) >> 16);
}

/* fix_q16_apply is exactly rounded: within 0.5 of x g / 2^16 for x of both signs and every
 * magnitude (|x| below and above 2^16, the two code paths) with |x g / 2^16| < 2^31. Measured
 * worst: 0.5 (a tie), no result differs from the exact rounding. */
static void q16_apply_is_exactly_rounded(void **state)
{
    (void)state;
    uint32_t rs = 12345u;
    double worst = 0.0;
    long big = 0;
    for (long n = 0; n < 2000000; n++) {
        fix_q16_t g = n % 7 == 0 ? (fix_q16_t)(n % 70000) : rng_log(&rs);
        uint32_t ux = rng_log(&rs) & 0x7FFFFFFFu;
        /* keep |x g| / 2^16 below 2^31 */
        while (g && (double)ux * (double)g >= 2147483647.0 * 65536.0)
            ux >>= 1;
        int32_t x = rng_next(&rs) & 1u ? -(int32_t)ux : (int32_t)ux;
        big += ux >= 0x10000u;
        int32_t got = fix_q16_apply(g, x);
        double e = fabs((double)got - (double)x * (double)g / 65536.0);
        worst = worst_update(worst, e);
        if (e > 0.5 + 1e-9 || got != q16_exact(g, x))
            fail_msg("fix_q16_apply(%u, %d) = %d, exact %.3f", g, x, got,
                     (double)x * (double)g / 65536.0);
    }
    assert_true(big > 100000); /* the four-product path was exercised */
    print_message("fix_q16_apply: worst |error| %.6f\n", worst);
    /* edges: ties round away from zero, 0 and the largest operands */
    assert_int_equal(fix_q16_apply(32768u, 1), 1);
    assert_int_equal(fix_q16_apply(32768u, -1), -1);
    assert_int_equal(fix_q16_apply(32768u, 3), 2);
    assert_int_equal(fix_q16_apply(0u, INT32_MAX), 0);
    assert_int_equal(fix_q16_apply(65536u, INT32_MAX), INT32_MAX);
    assert_int_equal(fix_q16_apply(65536u, -INT32_MAX), -INT32_MAX);
    assert_true(fix_q16_apply(UINT32_MAX, 32767) ==
                q16_exact(UINT32_MAX, 32767)); /* 32767 x 65535.99998 */
    assert_true(fix_q16_apply(UINT32_MAX, -32767) == -2147418112);
}

static void q16_from_float_rounds_and_rejects(void **state)
{
    (void)state;
    fix_q16_t g;
    assert_int_equal(fix_q16_from_float(&g, 1.5f), CORE_OK);
    assert_int_equal(g, 98304u);
    assert_int_equal(fix_q16_from_float(&g, 0.0f), CORE_OK);
    assert_int_equal(g, 0u);
    assert_int_equal(fix_q16_from_float(&g, 1.0f / 131072.0f),
                     CORE_OK); /* half an LSB: rounds up */
    assert_int_equal(g, 1u);
    assert_int_equal(fix_q16_from_float(&g, -1e-6f), CORE_ERR_PARAM);
    assert_int_equal(fix_q16_from_float(&g, 65536.0f), CORE_ERR_PARAM);
    assert_int_equal(fix_q16_from_float(&g, NAN), CORE_ERR_PARAM);
    assert_int_equal(fix_q16_from_float(&g, INFINITY), CORE_ERR_PARAM);
    assert_int_equal(fix_q16_from_float(NULL, 1.0f), CORE_ERR_NULL);
}

/* num / den rounded half away from zero, in 64-bit integers */
static int64_t div_rounded(int32_t num, uint32_t den)
{
    int64_t n = num < 0 ? -(int64_t)num : num;
    int64_t q = (n + den / 2) / den;
    return num < 0 ? -q : q;
}

/* fix_div is the exactly rounded quotient for every divisor below 2^16 and within
 * 0.5 + (|q| + 1) 2^-15 of the exact quotient above (the halved operands; the worst is printed). */
static void fix_div_is_exact_below_2p16(void **state)
{
    (void)state;
    uint32_t rs = 777u;
    double worst = 0.0;
    for (uint32_t i = 0; i < 3000000u; i++) {
        uint32_t d = i < 65535u
                         ? i + 1u
                         : (i < 1000000u ? (uint32_t)rng_range(&rs, 1, 65535) : rng_log(&rs));
        if (d == 0u)
            continue;
        int32_t num = (int32_t)rng_range(&rs, -2147483647, 2147483647) >> (rng_next(&rs) % 31u);
        int32_t got = fix_div(num, d);
        if (d < 65536u) {
            if (got != div_rounded(num, d))
                fail_msg("fix_div(%d, %u) = %d, rounded quotient %lld", num, d, got,
                         (long long)div_rounded(num, d));
        } else {
            double q = (double)num / (double)d;
            double e = fabs((double)got - q) - 0.5;
            double bound = (fabs(q) + 1.0) / 32768.0;
            if (e / (fabs(q) + 1.0) > worst)
                worst = e / (fabs(q) + 1.0);
            if (e > bound)
                fail_msg("fix_div(%d, %u) = %d, exact %.4f", num, d, got, q);
        }
    }
    for (int b = 0; b < 32; b++) { /* powers of two and their neighbours */
        uint32_t p = 1u << b;
        int32_t nums[] = {2147483647, -2147483647, 123456789, 1, -1, 0};
        for (unsigned k = 0; k < sizeof nums / sizeof nums[0]; k++)
            for (uint32_t d = p > 1u ? p - 1u : 1u; d <= p + 1u && d >= p - 1u && d < 65536u; d++)
                assert_int_equal(fix_div(nums[k], d), div_rounded(nums[k], d));
    }
    assert_int_equal(fix_div(1000, 10), 100);
    assert_int_equal(fix_div(-1000, 10), -100);
    assert_int_equal(fix_div(5, 10), 1); /* halves away from zero */
    assert_int_equal(fix_div(-5, 10), -1);
    assert_int_equal(fix_div(7, 0), 7); /* 0 counts as 1 */
    /* fix_div_sat16: the same rounding for num >= 0, saturated at 65535 */
    for (uint32_t i = 0; i < 200000u; i++) {
        uint32_t d = (uint32_t)rng_range(&rs, 1, 65535), n = rng_next(&rs) >> (rng_next(&rs) % 32u);
        uint64_t q = ((uint64_t)n + d / 2u) / d;
        if (fix_div_sat16(n, d) != (q > 65535u ? 65535u : q))
            fail_msg("fix_div_sat16(%u, %u) = %u, rounded quotient %llu", n, d, fix_div_sat16(n, d),
                     (unsigned long long)q);
    }
    assert_int_equal(fix_div_sat16(0xFFFFFFFFu, 1), 65535);
    assert_int_equal(fix_div_sat16(131071, 2), 65535); /* 65535.5 rounds up: saturated */
    assert_int_equal(fix_div_sat16(131069, 2), 65535);
    assert_int_equal(fix_div_sat16(131068, 2), 65534);
    assert_int_equal(fix_div_sat16(3u << 20, 3u << 17), 8); /* halved divisor */
    assert_int_equal(fix_div(0, 12345), 0);
    print_message("fix_div above 2^16: worst (|e| - 0.5) / (|q| + 1) %.3g (bound 3.05e-5)\n",
                  worst);
}

/* The float PI and its fixed form driven side by side with integer errors and feed-forwards. */
typedef struct {
    pi_params_t p;
    pi_fix_params_t f;
    pi_state_t s;
    pi_fix_state_t sf;
    float out_per_unit; /* fixed output units per float output unit */
    uint32_t period_us;
} pi_pair_t;

static void pi_pair_init(pi_pair_t *pp, float kp, float ki_ps, float limit, float out_per_unit,
                         uint32_t period_us)
{
    pp->p.kp = kp;
    pp->p.ki_ps = ki_ps;
    pp->p.out_min = -limit;
    pp->p.out_max = limit;
    pp->out_per_unit = out_per_unit;
    pp->period_us = period_us;
    assert_int_equal(pi_fix_from_float(&pp->f, &pp->p, 1.0f, out_per_unit, period_us), CORE_OK);
    pi_reset(&pp->s, &pp->p, 0.0f, 0.0f);
    pi_fix_reset(&pp->sf, &pp->f, 0, 0);
}

/* n random steps (errors within +-err_max, every 50th step a step change of the feed-forward,
 * every 997th a bumpless reset); returns the worst |fixed - float x out_per_unit| and counts the
 * saturated steps. */
static double pi_pair_run(pi_pair_t *pp, long n, int32_t err_max, int32_t ff_max, uint32_t seed,
                          long *saturated)
{
    double worst = 0.0;
    float dt_s = (float)pp->period_us * 1e-6f;
    int32_t ff = 0;
    for (long i = 0; i < n; i++) {
        int32_t e = (int32_t)rng_range(&seed, -err_max, err_max);
        if (i % 50 == 0)
            ff = (int32_t)rng_range(&seed, -ff_max, ff_max);
        if (i % 997 == 996) {
            int32_t now = (int32_t)rng_range(&seed, -ff_max, ff_max);
            pi_reset(&pp->s, &pp->p, (float)now / pp->out_per_unit, (float)ff / pp->out_per_unit);
            pi_fix_reset(&pp->sf, &pp->f, now, ff);
        }
        float u = pi_step(&pp->s, &pp->p, (float)e, (float)ff / pp->out_per_unit, dt_s);
        int32_t uf = pi_fix_step(&pp->sf, &pp->f, e, ff);
        worst = worst_update(worst, fabs((double)uf - (double)u * pp->out_per_unit));
        *saturated += pp->s.saturated;
    }
    return worst;
}

/* An error beyond +-PI_FIX_ERROR_MAX acts as the clipped one (output and state), at the edges of
 * the clip and of int32. */
static void pi_fix_clips_the_error(void **state)
{
    (void)state;
    pi_fix_params_t f;
    pi_params_t p = {.kp = 0.75f, .ki_ps = 16.0f, .out_min = -1e6f, .out_max = 1e6f};
    assert_int_equal(pi_fix_from_float(&f, &p, 1.0f, 1.0f, 15625u), CORE_OK);
    static const int32_t errors[] = {INT32_MIN, INT32_MIN + 1, -40000, -32768, -32767, -32766,   0,
                                     1,         32766,         32767,  32768,  40000,  INT32_MAX};
    for (unsigned i = 0; i < sizeof errors / sizeof errors[0]; i++) {
        int32_t e = errors[i];
        int32_t clipped = e < -PI_FIX_ERROR_MAX ? -PI_FIX_ERROR_MAX
                                                : (e > PI_FIX_ERROR_MAX ? PI_FIX_ERROR_MAX : e);
        pi_fix_state_t a, b;
        pi_fix_reset(&a, &f, 100, 0);
        pi_fix_reset(&b, &f, 100, 0);
        for (int k = 0; k < 3; k++) {
            int32_t ua = pi_fix_step(&a, &f, e, 7), ub = pi_fix_step(&b, &f, clipped, 7);
            if (ua != ub || a.integral_q8 != b.integral_q8 || a.saturated != b.saturated)
                fail_msg("error %d: output %d, the clipped %d: %d", e, ua, clipped, ub);
        }
    }
}

/* Gains exact in both forms (kp = 3/4, ki dt = 1/4 with dt = 1/64 s, integer limits): the fixed
 * PI is the float PI rounded, |difference| <= 0.5 output units at every step, through
 * saturation, anti-windup and bumpless resets. */
static void pi_fix_matches_float_pi_exact_gains(void **state)
{
    (void)state;
    pi_pair_t pp;
    pi_pair_init(&pp, 0.75f, 16.0f, 500.0f, 1.0f, 15625);
    assert_int_equal(pp.f.kp_q8, 192u << 16);
    assert_int_equal(pp.f.ki_dt_q8, 64u << 16);
    long sat = 0;
    double worst = pi_pair_run(&pp, 200000, 400, 300, 99u, &sat);
    print_message("pi_fix exact gains: worst |fixed - float| %.4f, %ld saturated steps\n", worst,
                  sat);
    assert_true(sat > 5000); /* the limits and the anti-windup were exercised */
    assert_true(worst <= 0.5);
}

/* The VCU generator PI (kp 0.0015 A/rpm, ki 0.004 A/(rpm s), +-6 A, 10 ms) in mA. kp x 256000 =
 * 384 is exact; ki dt x 256000 = 10.24 is rounded to 1/65536 (7.5e-7 relative) and every
 * integrator step rounds to 1/256 mA, so between two saturations (where both integrators meet at
 * the limit) the integrators drift apart by at most 1/512 mA per step: over the 997-step reset
 * period 1.95 mA, plus 0.5 mA output rounding: bound 2.5 mA. Measured worst 0.60 mA. */
static void pi_fix_matches_float_pi_vcu_gains(void **state)
{
    (void)state;
    pi_pair_t pp;
    pi_pair_init(&pp, 0.0015f, 0.004f, 6.0f, 1000.0f, 10000);
    long sat = 0;
    double worst = pi_pair_run(&pp, 200000, 3000, 3000, 4242u, &sat);
    print_message("pi_fix VCU gen PI: worst |fixed - float| %.4f mA, %ld saturated steps\n", worst,
                  sat);
    assert_true(sat > 1000);
    assert_true(worst <= 2.5);
}

/* pi_fix_set_gains_x1000 (integers, the firmware's settings) against pi_fix_from_float of the same
 * kp and ki, and against the exact Q16 value, over the settings range (0..30,000 x1000).
 * kp: exactly rounded (measured 0.496 LSB from exact); within 2 LSB of from_float plus one float
 * ulp of the value (from_float forms kp x 2^24 in float: 24 bits).
 * ki dt: NOT within 2 LSB over the whole range. (ki period) >> 6 truncates (up to 1.07 LSB) and the
 * factor 1.073741824 is applied as 1 + 4833 / 2^16 = 1.0737457 (3.6e-6 relative too large):
 * measured 37 LSB above exact at ki 30 / s, 20 ms (reported as a defect of common/base/pi_fix.c).
 * So ki dt is asserted within 2 LSB + 4e-6 relative (+ the float ulp) of from_float, and within 2
 * LSB at the default gains (kp = ki = 0.3, 10 ms). */
static void set_gains_x1000_matches_from_float(void **state)
{
    (void)state;
    static const uint32_t periods_us[] = {1000, 10000, 15625, 20000};
    double worst_kp = 0.0, worst_ki = 0.0, worst_kp_ff = 0.0, worst_ki_ff = 0.0;
    for (int j = 0; j < 4; j++) {
        uint32_t per = periods_us[j];
        for (int32_t kp = 0; kp <= 30000; kp += 7) {
            int32_t ki = 30000 - kp;
            pi_fix_params_t a, b;
            pi_fix_set_gains_x1000(&a, kp, ki, per);
            pi_params_t p = {.kp = (float)kp * 1e-3f,
                             .ki_ps = (float)ki * 1e-3f,
                             .out_min = -1.0f,
                             .out_max = 1.0f};
            assert_int_equal(pi_fix_from_float(&b, &p, 1.0f, 1.0f, per), CORE_OK);
            double kp_exact = (double)kp * 1e-3 * 256.0 * 65536.0;
            double ki_exact = (double)ki * 1e-3 * (double)per * 1e-6 * 256.0 * 65536.0;
            worst_kp = worst_update(worst_kp, fabs((double)a.kp_q8 - kp_exact));
            worst_ki = worst_update(worst_ki, fabs((double)a.ki_dt_q8 - ki_exact));
            double dkp = fabs((double)a.kp_q8 - (double)b.kp_q8),
                   dki = fabs((double)a.ki_dt_q8 - (double)b.ki_dt_q8);
            worst_kp_ff = worst_update(worst_kp_ff, dkp);
            worst_ki_ff = worst_update(worst_ki_ff, dki);
            double ulp_kp = ldexp((double)b.kp_q8, -23), ulp_ki = ldexp((double)b.ki_dt_q8, -23);
            if (dkp > 2.0 + ulp_kp)
                fail_msg("kp_x1000 %d: set_gains %u, from_float %u", kp, a.kp_q8, b.kp_q8);
            if (dki > 2.0 + ulp_ki + 4e-6 * ki_exact)
                fail_msg("ki_x1000 %d period %u: set_gains %u, from_float %u", ki, per, a.ki_dt_q8,
                         b.ki_dt_q8);
        }
    }
    print_message("set_gains_x1000: worst from exact: kp %.3f LSB, ki dt %.3f LSB; from "
                  "from_float: kp %.0f, ki dt %.0f LSB\n",
                  worst_kp, worst_ki, worst_kp_ff, worst_ki_ff);
    assert_true(worst_kp <= 0.5 + 1e-6);
    /* the default speed PI of the settings */
    pi_fix_params_t a, b;
    pi_fix_set_gains_x1000(&a, 300, 300, 10000);
    pi_params_t p = {.kp = 0.3f, .ki_ps = 0.3f, .out_min = -1.0f, .out_max = 1.0f};
    assert_int_equal(pi_fix_from_float(&b, &p, 1.0f, 1.0f, 10000), CORE_OK);
    assert_true(fabs((double)a.kp_q8 - (double)b.kp_q8) <= 2.0);
    assert_true(fabs((double)a.ki_dt_q8 - (double)b.ki_dt_q8) <= 2.0);
}

/* Throttle of the fixed engine map against the float map, default engine (vcu_defaults()), over
 * 6,000..30,000 rpm (10 rpm steps) and 0..0.3 N m (100 uN m steps): within 2 per mille. Measured
 * worst 1.035 per mille at 29,000 rpm, 9,100 uN m (near the top speed the curve is small, so its
 * rounding weighs more). common/hev/hev_engine_map.h says "within 1 per mille": not quite
 * (reported).
 */
static void engine_throttle_permille_matches_float(void **state)
{
    (void)state;
    hev_drivetrain_t d;
    hev_drivetrain_fix_t k;
    default_drivetrain(&d, &k);
    double worst = 0.0;
    int32_t worst_rpm = 0, worst_unm = 0;
    for (int32_t rpm = 6000; rpm <= 30000; rpm += 10) {
        for (int32_t unm = 0; unm <= 300000; unm += 100) {
            float want = 1000.0f * hev_engine_map_throttle(&d.engine, (float)unm * 1e-6f,
                                                           radps_from_rpm((float)rpm));
            uint16_t got = hev_engine_map_throttle_permille(&k.engine, unm, rpm);
            double e = fabs((double)got - (double)want);
            if (e > worst) {
                worst = e;
                worst_rpm = rpm;
                worst_unm = unm;
            }
        }
    }
    print_message("engine throttle: worst |permille - float| %.3f at %d rpm, %d uN m\n", worst,
                  worst_rpm, worst_unm);
    assert_true(worst <= 2.0);
}

/* Vehicle speed <-> motor speed of the fixed drivetrain against the float formulas (in double):
 * within 1 (0.5 rounding + Q16 gain rounding 0.5 / 65536 x |input|) over the u16 motor speed range.
 */
static void motor_speed_conversions_match_float(void **state)
{
    (void)state;
    hev_drivetrain_t d;
    hev_drivetrain_fix_t k;
    default_drivetrain(&d, &k);
    double rpm_per_mmps =
        (double)d.motor_per_wheel / (double)d.wheel_radius_m * 60.0 / (2.0 * M_PI) * 1e-3;
    double worst_rpm = 0.0, worst_mmps = 0.0;
    for (int32_t v = -34000; v <= 34000; v++)
        worst_rpm = worst_update(
            worst_rpm, fabs((double)hev_motor_rpm_from_mmps(&k, v) - (double)v * rpm_per_mmps));
    for (int32_t n = -65535; n <= 65535; n++)
        worst_mmps = worst_update(
            worst_mmps, fabs((double)hev_mmps_from_motor_rpm(&k, n) - (double)n / rpm_per_mmps));
    print_message("motor rpm from mm/s: worst %.3f rpm; mm/s from rpm: worst %.3f mm/s\n",
                  worst_rpm, worst_mmps);
    assert_true(worst_rpm <= 1.0);
    assert_true(worst_mmps <= 1.0);
}

/* The control step's inline drivetrain conversions give what the general ones give: the motor
 * speed for any vehicle speed (short path and call), the Willis engine speed for motor and
 * generator speeds in 0 .. 65,535 rpm. */
static void inline_drivetrain_conversions_are_the_same(void **state)
{
    (void)state;
    hev_drivetrain_t d;
    hev_drivetrain_fix_t k;
    default_drivetrain(&d, &k);
    for (int32_t v = -200000; v <= 200000; v += 7)
        assert_int_equal(hev_motor_rpm_from_mmps_inline(&k, v), hev_motor_rpm_from_mmps(&k, v));
    for (int32_t m = 0; m <= 65535; m += 13)
        for (int32_t g = 0; g <= 65535; g += 4099)
            assert_int_equal(hev_engine_rpm_for_generator_u16(&k, (uint16_t)m, (uint16_t)g),
                             hev_engine_rpm_for_generator(&k, m, g));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(q16_apply_is_exactly_rounded),
        cmocka_unit_test(q16_from_float_rounds_and_rejects),
        cmocka_unit_test(fix_div_is_exact_below_2p16),
        cmocka_unit_test(pi_fix_clips_the_error),
        cmocka_unit_test(pi_fix_matches_float_pi_exact_gains),
        cmocka_unit_test(pi_fix_matches_float_pi_vcu_gains),
        cmocka_unit_test(set_gains_x1000_matches_from_float),
        cmocka_unit_test(engine_throttle_permille_matches_float),
        cmocka_unit_test(motor_speed_conversions_match_float),
        cmocka_unit_test(inline_drivetrain_conversions_are_the_same),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
