/* HAL seam: named digital outputs and inputs (the board maps names to pins). */
#ifndef HAL_GPIO_H
#define HAL_GPIO_H

#include <stdbool.h>

typedef enum {
    HAL_OUT_LED = 0,      /* status LED */
    HAL_OUT_TEST_POINT,   /* spare pin high around the control step (timing in simulation) */
    HAL_OUT_STARTER,      /* engine starter relay */
    HAL_OUT_IGNITION,     /* engine ignition enable (low = kill) */
    HAL_OUT_DRIVE_ENABLE, /* motor drive enable (low = drive off, no torque) */
    HAL_OUT_COUNT
} hal_out_t;

typedef enum {
    HAL_IN_RING_COUPLED = 0, /* jumper fitted: the ring coupling shaft is in place */
    HAL_IN_RING_LOCKED,      /* jumper fitted: ring gear locked */
    HAL_IN_SUN_LOCKED,       /* jumper fitted: sun gear locked */
    HAL_IN_COUNT
} hal_in_t;

void hal_gpio_init(void);
void hal_out_set(hal_out_t o, bool on);
void hal_out_toggle(hal_out_t o);
bool hal_in_get(hal_in_t i); /* true = jumper fitted (pin pulled low) */

#endif
