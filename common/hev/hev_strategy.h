/* Shared input/output of the small-scale HEV energy-management strategies (SPEC 4.4). */
#ifndef HEV_STRATEGY_H
#define HEV_STRATEGY_H

#include <stdbool.h>
#include <stdint.h>

/* What every strategy sees each control step (measured or derived by the VCU). Integers: the step
 * runs on the ATmega328P within 2,000 cycles (docs/firmware.md). */
typedef struct {
    int32_t ref_speed_mmps;  /* vehicle speed reference (cycle or dial), >= 0 */
    int32_t ref_motor_rpm;   /* the same as a motor speed */
    int32_t motor_speed_rpm; /* measured motor (ring / drive shaft) speed */
    int32_t soc_ppm;         /* state of charge from the coulomb counter, 0..1,000,000 */
    uint32_t dt_ms;          /* whole milliseconds since the previous step */
} hev_strategy_in_t;

/* What every strategy asks for: the set-points of the source (motor speed, engine start/stop and
 * its operating point, generator). The VCU turns them into actuator commands; it solves the engine
 * operating point (power at a speed -> throttle and generator current feed-forwards) itself. */
typedef struct {
    int32_t motor_speed_cmd_rpm;  /* motor drive speed set-point (the motor is always
                                     speed-controlled) */
    bool engine_on;               /* true = start / keep running, false = stop */
    int32_t engine_speed_cmd_rpm; /* engine speed the generator must hold; 0 = not speed-held */
    int32_t engine_power_mw;     /* engine power asked for at engine_op_speed_rpm; HEV_ENGINE_IDLE =
                                    throttle closed */
    int32_t engine_op_speed_rpm; /* the engine speed that power is asked at */
    bool generator_reacts;       /* the generator carries the engine torque (series, split): current
                                    feed-forward */
    uint8_t phase;               /* strategy-specific phase, see each strategy header */
} hev_strategy_out_t;

#define HEV_ENGINE_IDLE (-1) /* engine_power_mw: idle, throttle closed */

#endif
