/* Speed from Hall edges: period measurement over the edges of a window, low-speed decay, timeout to
 * zero. */
#ifndef HALL_SPEED_H
#define HALL_SPEED_H

#include <stdint.h>

/* The ISR keeps, per channel, a wrapping edge counter and the timestamp of the last edge
 * (free-running tick, tick_hz). Every window (10 ms) the main loop passes a snapshot here.
 * - >= 1 new edge: speed = new edges / (last edge - previous counted edge): the mean period over
 *   all edges since the last counted one, exact at high speed and down to one edge per window
 *   (at low speed the interval simply spans several windows: edge counting + period measurement).
 * - no new edge: the speed can be at most one edge over the time since the last edge, so the
 *   estimate decays as 1/t (a stopping machine reads down smoothly), and drops to 0 when the last
 *   edge is older than timeout_ticks. */
typedef struct {
    uint32_t tick_hz;       /* timestamp clock, e.g. 2,000,000 (Timer1 at clk/8) */
    uint8_t edges_per_rev;  /* 1..48 */
    uint32_t timeout_ticks; /* no edge for this long => 0 */
} hall_speed_params_t;

typedef struct {
    uint16_t last_count;     /* edge counter at the last counted edge */
    uint32_t last_edge_tick; /* timestamp of that edge */
    uint8_t have_edge;       /* at least one edge seen */
    float speed_rpm;         /* last estimate */
} hall_speed_state_t;

void hall_speed_init(hall_speed_state_t *s);
/* count, last_edge_tick: ISR snapshot (taken with interrupts off); now_tick: current time.
 * Returns the speed in rpm (>= 0). */
float hall_speed_update(hall_speed_state_t *s, const hall_speed_params_t *p, uint16_t count,
                        uint32_t last_edge_tick, uint32_t now_tick);

#endif
