/* The "drive" seam: what the supervisor may do with a drive (simulated now, CiA 402 later). */
#ifndef DRIVE_IF_H
#define DRIVE_IF_H

/* Operating mode (CiA 402: cyclic synchronous torque / velocity). */
typedef enum {
    DRIVE_MODE_TORQUE = 0, /* reference in N m */
    DRIVE_MODE_SPEED = 1,  /* reference in rad/s; the drive's own speed loop makes the torque */
} drive_mode_t;

/* Conventions: speed positive in the bench's forward direction for both machines (one shaft);
 * torque positive when the machine drives the shaft forward (motoring). The supervisor turns
 * the dyno's torque into the bench-law convention (positive = resisting the DM) itself.
 * Every call returns 0 or a negative error (the drive refused or is unreachable). The calls are
 * made from the real-time tick: implementations must not block, allocate or do file I/O
 * (a CANopen implementation queues PDOs and returns the last values received). */
typedef struct {
    void *ctx;
    const char *name;
    int (*set_mode)(void *ctx, drive_mode_t mode);
    /* reference at this instant and its rate (N m/s or rad/s^2) until the next call: a drive may
     * use the rate as feed-forward / first-order hold, or ignore it (zero-order hold). */
    int (*set_reference)(void *ctx, float reference, float reference_rate);
    /* speed mode: torque feed-forward added to the drive's speed-PI output (N m, CiA 402 torque
     * offset 0x60B2); 0 = none. Ignored in torque mode. */
    int (*set_torque_feedforward)(void *ctx, float torque_nm);
    /* torque window (N m), inside the drive's own peak limits (CiA 402 0x60E0/0x60E1) */
    int (*set_torque_limits)(void *ctx, float min_nm, float max_nm);
    float (*speed_radps)(void *ctx); /* measured speed, sampled at this instant */
    float (*torque_nm)(void *ctx);   /* actual torque (the drive's air-gap estimate) */
} drive_if_t;

#endif
