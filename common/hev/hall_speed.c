/* Speed from Hall edges: see hall_speed.h for the method. */
#include "common/hev/hall_speed.h"

void hall_speed_init(hall_speed_state_t *s)
{
    s->last_count = 0;
    s->last_edge_tick = 0;
    s->have_edge = 0;
    s->speed_rpm = 0.0f;
}

static float rpm_from(uint32_t edges, uint32_t ticks, const hall_speed_params_t *p)
{
    if (ticks == 0)
        return 0.0f;
    return (float)edges * (60.0f * (float)p->tick_hz) / ((float)ticks * (float)p->edges_per_rev);
}

float hall_speed_update(hall_speed_state_t *s, const hall_speed_params_t *p, uint16_t count,
                        uint32_t last_edge_tick, uint32_t now_tick)
{
    uint16_t new_edges = (uint16_t)(count - s->last_count);
    if (new_edges > 0) {
        if (s->have_edge) {
            uint32_t span = last_edge_tick - s->last_edge_tick;
            if (span > p->timeout_ticks)
                s->speed_rpm = 0.0f; /* first edge after a stop: no period yet */
            else
                s->speed_rpm = rpm_from(new_edges, span, p);
        }
        s->have_edge = 1;
        s->last_count = count;
        s->last_edge_tick = last_edge_tick;
        return s->speed_rpm;
    }
    if (!s->have_edge)
        return s->speed_rpm = 0.0f;
    uint32_t since = now_tick - s->last_edge_tick;
    if (since > p->timeout_ticks) {
        s->speed_rpm = 0.0f;
        return 0.0f;
    }
    float bound = rpm_from(1, since, p);
    if (bound < s->speed_rpm)
        s->speed_rpm = bound;
    return s->speed_rpm;
}
