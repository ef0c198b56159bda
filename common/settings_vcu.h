/* Maps the VCU settings (EEPROM parameter table) onto vcu_params_t: one place for firmware and host. */
#ifndef SETTINGS_VCU_H
#define SETTINGS_VCU_H

#include "core_error.h"
#include "settings.h"
#include "vcu.h"

/* vcu_defaults(config) then the settings on top (SOC window, CS level, base speed, speed PI, mode);
 * the drive cycle pointer is left NULL (the caller attaches its cycle). Validates the result. */
core_err_t settings_to_vcu_params(const settings_t *s, vcu_params_t *p);

#endif
