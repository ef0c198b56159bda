/* PI controller with feed-forward, limits, conditional-integration anti-windup, bumpless reset. */
#include "common/base/pi_ctrl.h"

#include "common/base/units.h"

core_err_t pi_validate(const pi_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (!(p->kp >= 0.0f) || !(p->ki_ps >= 0.0f) || !(p->out_min < p->out_max))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

void pi_reset(pi_state_t *s, const pi_params_t *p, float output_now, float feedforward)
{
    float u = clampf(output_now, p->out_min, p->out_max);
    s->integral = clampf(u - feedforward, p->out_min, p->out_max);
    s->output = u;
    s->saturated = false;
}

float pi_step(pi_state_t *s, const pi_params_t *p, float error, float feedforward, float dt_s)
{
    float integral = s->integral;
    float proposed = clampf(integral + p->ki_ps * error * dt_s, p->out_min, p->out_max);
    float ff_p = feedforward + p->kp * error; /* evaluated once (the same sum as u - I) */
    float u = ff_p + proposed;
    /* Integrate only if that does not push further into the limit. */
    if ((u > p->out_max && proposed > integral) || (u < p->out_min && proposed < integral))
        u = ff_p + integral;
    else
        s->integral = proposed;
    s->saturated = u > p->out_max || u < p->out_min;
    s->output = clampf(u, p->out_min, p->out_max);
    return s->output;
}
