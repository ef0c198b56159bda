/* Maps the VCU settings onto the compiled VCU (see settings_vcu.h). */
#include "common/hev/settings_vcu.h"

core_err_t settings_apply_vcu_coef(const settings_t *s, vcu_coef_t *k)
{
    core_err_t err = settings_validate(s);
    if (err != CORE_OK)
        return err;
    if (!k)
        return CORE_ERR_NULL;
    /* settings_validate() holds what vcu_validate() needs (low < high, a base speed > 0): what
     * it accepts is applied, so a PARAM_SET is refused before anything changes */
    int32_t low_ppm = s->value[SET_SOC_LOW_PERMILLE] * 1000;
    int32_t high_ppm = s->value[SET_SOC_HIGH_PERMILLE] * 1000;
    k->config = (uint8_t)s->value[SET_CONFIG];
    k->mode = (uint8_t)(s->value[SET_MODE] == 1 ? VCU_MODE_DRIVER : VCU_MODE_DRIVE_CYCLE);
    k->thermostat.soc_low_ppm = low_ppm;
    k->thermostat.soc_high_ppm = high_ppm;
    k->follower.soc_min_ppm = low_ppm;
    k->follower.soc_charge_stop_ppm = high_ppm;
    k->follower.base_motor_speed_rpm = s->value[SET_BASE_SPEED_RPM];
    k->split.cs_soc_ppm = s->value[SET_CS_SOC_PERMILLE] * 1000;
    pi_fix_set_gains_x1000(&k->speed_pi, s->value[SET_SPEED_KP_X1000], s->value[SET_SPEED_KI_X1000],
                           k->period_us);
    return CORE_OK;
}

core_err_t settings_to_vcu_coef(const settings_t *s, vcu_coef_t *k)
{
    vcu_params_t p; /* the firmware's path: the compiled defaults, the settings over them */
    vcu_defaults(&p, VCU_CONFIG_ELECTRIC);
    core_err_t err = vcu_compile(&p, k);
    if (err == CORE_OK)
        err = settings_apply_vcu_coef(s, k);
    return err;
}
