/* The "driver" seam of driver mode: who presses the pedals (a model, a replay, later a human). */
#ifndef DRIVER_IF_H
#define DRIVER_IF_H

/* Pedal demand for the interval [t, t + dt], as a torque at the motor shaft (N m): positive =
 * accelerator (the DM torque command), negative = brake pedal (split by
 * common/vehicle/brake_split). speed_mps is the emulated vehicle's speed at t. Called from the
 * tick: no I/O, no allocation. */
typedef struct {
    void *ctx;
    const char *name;
    float (*demand_nm)(void *ctx, float t_s, float dt_s, float speed_mps);
} driver_if_t;

#endif
