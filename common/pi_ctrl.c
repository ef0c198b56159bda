/* PI controller with feed-forward, limits, conditional-integration anti-windup, bumpless reset. */
#include "pi_ctrl.h"

#include "units.h"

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
    float proposed = s->integral + p->ki_ps * error * dt_s;
    proposed = clampf(proposed, p->out_min, p->out_max);
    float u = feedforward + p->kp * error + proposed;
    bool high = u > p->out_max;
    bool low = u < p->out_min;
    /* Integrate only if that does not push further into the limit. */
    if ((high && proposed > s->integral) || (low && proposed < s->integral))
        proposed = s->integral;
    s->integral = proposed;
    u = feedforward + p->kp * error + s->integral;
    s->saturated = u > p->out_max || u < p->out_min;
    s->output = clampf(u, p->out_min, p->out_max);
    return s->output;
}
