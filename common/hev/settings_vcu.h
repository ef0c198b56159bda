/* Maps the VCU settings (EEPROM parameter table) onto the VCU: one place for firmware and host. */
#ifndef SETTINGS_VCU_H
#define SETTINGS_VCU_H

#include "common/base/core_error.h"
#include "common/hev/settings.h"
#include "common/hev/vcu.h"

/* The settings over a compiled VCU, in integers only: configuration, mode, SOC window, CS level,
 * base speed and the speed PI gains. The firmware applies them over its build-time image of the
 * compiled defaults; the host the same way, so both run on identical coefficients. */
core_err_t settings_apply_vcu_coef(const settings_t *s, vcu_coef_t *k);
/* Host: vcu_defaults() compiled, then settings_apply_vcu_coef() (what the firmware's image and
 * boot do); the drive cycle pointers are left NULL (the caller attaches its cycle). */
core_err_t settings_to_vcu_coef(const settings_t *s, vcu_coef_t *k);

#endif
