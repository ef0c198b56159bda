/* A delay line for frames (fault injection of `hevlab drives sim --delay-ms D --jitter-ms J`):
 * each frame is held until its arrival + D + a uniform 0..J draw, in arrival order (a CAN bus
 * does not reorder), so a frame never overtakes the one before it. Fixed capacity, no allocation
 * after init. */
#ifndef CO_DELAY_H
#define CO_DELAY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/can/can_frame.h"

#define CO_DELAY_FRAMES 4096u /* 4,096 frames: 2.9 s of this bench's traffic at 10 ms */

typedef struct {
    can_frame_t f;
    int64_t due_us;
} co_delay_slot_t;

typedef struct {
    co_delay_slot_t *slot;
    uint32_t head, count;
    uint32_t delay_us, jitter_us;
    uint32_t rng;
    int64_t last_due_us;
    uint64_t delayed, overflowed; /* frames held / refused because the line was full */
} co_delay_t;

/* 0, or -1 when out of memory. delay_us == 0 && jitter_us == 0: the line is off. */
int co_delay_init(co_delay_t *d, uint32_t delay_us, uint32_t jitter_us, uint32_t seed);
void co_delay_free(co_delay_t *d);
bool co_delay_on(const co_delay_t *d);
/* Holds f (arrived at now_us); false when the line is full (the frame is lost, counted). */
bool co_delay_push(co_delay_t *d, const can_frame_t *f, int64_t now_us);
/* The oldest frame whose time has come (true), or false. */
bool co_delay_pop(co_delay_t *d, int64_t now_us, can_frame_t *out);
/* Microseconds until the next frame is due (0 when due now), or -1 when the line is empty. */
int64_t co_delay_next_us(const co_delay_t *d, int64_t now_us);

#endif
