/* Shared input/output of the small-scale HEV energy-management strategies (SPEC 4.4). */
#ifndef HEV_STRATEGY_H
#define HEV_STRATEGY_H

#include <stdbool.h>
#include <stdint.h>

/* What every strategy sees each control step (measured or derived by the VCU). */
typedef struct {
    float ref_speed_mps;       /* vehicle speed reference (cycle or dial), >= 0 */
    float vehicle_speed_mps;   /* measured (from the motor Hall speed) */
    float motor_speed_rpm;     /* measured motor (ring / drive shaft) speed */
    float engine_speed_rpm;    /* measured engine crank speed */
    float generator_speed_rpm; /* measured generator (sun) speed */
    int32_t soc_ppm;           /* state of charge from the coulomb counter, 0..1,000,000 */
    float pack_voltage_v;      /* measured pack voltage */
    bool engine_running;       /* the VCU's engine sequencer reports the engine running */
    uint32_t dt_us;            /* time since the previous step */
} hev_strategy_in_t;

/* What every strategy asks for: the set-points of the source (motor speed, engine start/stop and
 * throttle, generator converter). The VCU turns them into actuator commands. */
typedef struct {
    float motor_speed_cmd_rpm;    /* motor drive speed set-point (the motor is always speed-controlled) */
    bool engine_on;               /* true = start / keep running, false = stop */
    float engine_speed_cmd_rpm;   /* engine speed the generator must hold; 0 = not speed-held */
    float throttle_frac;          /* throttle feed-forward, 0..1 (0 = idle stop) */
    float generator_current_cmd_a;/* generator current feed-forward (>= 0; 0 = converter off) */
    uint8_t phase;                /* strategy-specific phase, see each strategy header */
} hev_strategy_out_t;

#endif
