/* CAN bus budget: frame bits with worst-case stuffing, bus load of SYNC + PDOs per period. */
#ifndef CAN_BUDGET_H
#define CAN_BUDGET_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Bits one classic data frame occupies on the bus, 3-bit interframe space included:
 *   nominal = g + 8 dlc + 13, worst = nominal + floor((g + 8 dlc - 1) / 4),
 * with g = 34 (11-bit id) or 54 (29-bit id) the stuffable bits before the data (Davis, Burns,
 * Bril, Lukkien, "Controller Area Network (CAN) schedulability analysis: refuted, revisited and
 * revised", Real-Time Systems 35, 2007, eq. 3). 8 bytes, 11-bit id: 111 nominal, 135 worst. */
typedef struct {
    unsigned nominal_bits;
    unsigned worst_bits;
} can_frame_bits_t;

can_frame_bits_t can_budget_frame_bits(bool extended, unsigned dlc);

/* One kind of frame sent `count` times in every period. */
typedef struct {
    const char *name; /* "SYNC", "RPDO1", ... */
    unsigned count;
    bool extended;
    unsigned dlc; /* 0..8 */
} can_budget_frame_t;

typedef struct {
    uint32_t bitrate_bps; /* 10,000 .. 1,000,000 (classic CAN) */
    uint32_t period_us;   /* 1 .. 10,000,000 */
    double ceiling_frac;  /* highest acceptable worst-case load, 0 < c <= 1; default 0.70 */
} can_budget_params_t;

typedef struct {
    unsigned frames;       /* frames per period */
    unsigned nominal_bits; /* bits per period */
    unsigned worst_bits;
    double nominal_us; /* bus time per period */
    double worst_us;
    double nominal_load_frac; /* bus time / period */
    double worst_load_frac;
    bool fits; /* worst_load_frac <= ceiling_frac */
} can_budget_t;

#define CAN_BUDGET_DEFAULT_CEILING 0.70

/* Adds up the frames of one period. Returns 0, or -1 with the parameter named in err
 * ("bit rate 2000000 bit/s is outside 10000..1000000"). A load above the ceiling is not an
 * error: out->fits says it. */
int can_budget_compute(const can_budget_frame_t *frames, size_t n, const can_budget_params_t *p,
                       can_budget_t *out, char *err, size_t errlen);

/* The frames of one SYNC period of the standard hevlab bench, until the [hil] work reads real
 * PDO maps: SYNC (11-bit, 0 bytes), and per drive one RPDO (controlword + target, 8 bytes) and
 * one TPDO (statusword + actual values, 8 bytes). Fills out[3] and returns 3. */
size_t can_budget_bench_frames(unsigned drives, can_budget_frame_t out[3]);

#endif
