/* Drive cycle: interpolation, segment-slope acceleration, scaling to a maximum, repetition. */
#include "common/vehicle/drive_cycle.h"

static float read_float_array(const void *ctx, uint32_t index)
{
    return ((const float *)ctx)[index];
}

core_err_t drive_cycle_init_reader(drive_cycle_t *c, drive_cycle_read_fn read, const void *ctx,
                                   uint32_t sample_count, float period_s)
{
    if (!c || !read)
        return CORE_ERR_NULL;
    if (sample_count < 2)
        return CORE_ERR_EMPTY;
    if (!(period_s > 0.0f))
        return CORE_ERR_PARAM;
    c->read_speed = read;
    c->ctx = ctx;
    c->time_s = 0;
    c->sample_count = sample_count;
    c->sample_period_s = period_s;
    c->speed_scale = 1.0f;
    c->repeat_count = 1;
    return CORE_OK;
}

core_err_t drive_cycle_init_array(drive_cycle_t *c, const float *time_s, const float *speed_mps,
                                  uint32_t sample_count, float period_s)
{
    if (!speed_mps)
        return CORE_ERR_NULL;
    if (time_s) {
        for (uint32_t i = 1; i < sample_count; i++)
            if (!(time_s[i] > time_s[i - 1]))
                return CORE_ERR_ORDER;
        period_s = 1.0f; /* unused */
    }
    core_err_t err =
        drive_cycle_init_reader(c, read_float_array, speed_mps, sample_count, period_s);
    if (err == CORE_OK)
        c->time_s = time_s;
    return err;
}

static float sample_time(const drive_cycle_t *c, uint32_t i)
{
    return c->time_s ? c->time_s[i] - c->time_s[0] : (float)i * c->sample_period_s;
}

float drive_cycle_pass_s(const drive_cycle_t *c)
{
    return sample_time(c, c->sample_count - 1);
}

float drive_cycle_duration_s(const drive_cycle_t *c)
{
    return drive_cycle_pass_s(c) * (float)c->repeat_count;
}

float drive_cycle_raw_max_mps(const drive_cycle_t *c)
{
    float max_mps = 0.0f;
    for (uint32_t i = 0; i < c->sample_count; i++) {
        float v = c->read_speed(c->ctx, i);
        if (v > max_mps)
            max_mps = v;
    }
    return max_mps;
}

core_err_t drive_cycle_scale_to_max(drive_cycle_t *c, float max_mps)
{
    float raw = drive_cycle_raw_max_mps(c);
    if (!(raw > 0.0f) || !(max_mps > 0.0f))
        return CORE_ERR_PARAM;
    c->speed_scale = max_mps / raw;
    return CORE_OK;
}

/* Finds the segment [i, i+1] holding local time t (0 <= t <= pass) and the fraction in it. */
static uint32_t find_segment(const drive_cycle_t *c, float t_local, float *frac)
{
    uint32_t last = c->sample_count - 1;
    uint32_t i;
    if (!c->time_s) {
        float pos = t_local / c->sample_period_s;
        i = (uint32_t)pos;
        if (i >= last)
            i = last - 1;
        *frac = pos - (float)i;
    } else {
        uint32_t lo = 0, hi = last;
        while (hi - lo > 1) {
            uint32_t mid = lo + (hi - lo) / 2;
            if (sample_time(c, mid) <= t_local)
                lo = mid;
            else
                hi = mid;
        }
        i = lo;
        float t0 = sample_time(c, i);
        *frac = (t_local - t0) / (sample_time(c, i + 1) - t0);
    }
    if (*frac > 1.0f)
        *frac = 1.0f;
    return i;
}

/* Maps t over all repetitions to the local time of one pass; returns 0 when beyond the end. */
static int local_time(const drive_cycle_t *c, float t_s, float *t_local)
{
    float pass = drive_cycle_pass_s(c);
    if (t_s <= 0.0f) {
        *t_local = 0.0f;
        return 1;
    }
    if (t_s >= pass * (float)c->repeat_count) {
        *t_local = pass;
        return 0;
    }
    uint32_t rep = (uint32_t)(t_s / pass);
    *t_local = t_s - (float)rep * pass;
    return 1;
}

float drive_cycle_speed_mps(const drive_cycle_t *c, float t_s)
{
    float t_local, frac;
    local_time(c, t_s, &t_local);
    uint32_t i = find_segment(c, t_local, &frac);
    float v0 = c->read_speed(c->ctx, i);
    float v1 = c->read_speed(c->ctx, i + 1);
    return c->speed_scale * (v0 + (v1 - v0) * frac);
}

float drive_cycle_accel_mps2(const drive_cycle_t *c, float t_s)
{
    float t_local, frac;
    if (!local_time(c, t_s, &t_local))
        return 0.0f;
    uint32_t i = find_segment(c, t_local, &frac);
    float v0 = c->read_speed(c->ctx, i);
    float v1 = c->read_speed(c->ctx, i + 1);
    float dt = sample_time(c, i + 1) - sample_time(c, i);
    return c->speed_scale * (v1 - v0) / dt;
}

uint32_t drive_cycle_total_samples(const drive_cycle_t *c)
{
    return (c->sample_count - 1) * (uint32_t)c->repeat_count + 1;
}

void drive_cycle_sample(const drive_cycle_t *c, uint32_t i, float *t_s, float *speed_mps)
{
    uint32_t per = c->sample_count - 1;
    uint32_t rep = i / per;
    uint32_t k = i - rep * per;
    if (rep >= c->repeat_count) { /* the very last sample */
        rep = c->repeat_count - 1;
        k = per;
    }
    *t_s = (float)rep * drive_cycle_pass_s(c) + sample_time(c, k);
    *speed_mps = c->speed_scale * c->read_speed(c->ctx, k);
}
