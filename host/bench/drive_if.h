/* The drive seam: one command and one feedback per tick, with CiA 402 state semantics. */
#ifndef DRIVE_IF_H
#define DRIVE_IF_H

#include <stdint.h>

/* Operating mode (CiA 402 modes of operation 0x6060: cyclic synchronous torque / velocity). */
typedef enum {
    DRIVE_MODE_TORQUE = 0, /* reference in N m */
    DRIVE_MODE_SPEED = 1,  /* reference in rad/s; the drive's own speed loop makes the torque */
} drive_mode_t;

/* What the master asks of the drive's state machine this tick (CiA 402 controlword 0x6040). */
typedef enum {
    DRIVE_REQ_DISABLE = 0,     /* disable voltage (0x0000): power stage off, the machine coasts */
    DRIVE_REQ_SHUTDOWN = 1,    /* shutdown (0x0006): to ready to switch on */
    DRIVE_REQ_SWITCH_ON = 2,   /* switch on (0x0007): power stage on, no torque yet */
    DRIVE_REQ_ENABLE = 3,      /* enable operation (0x000F): follow the reference */
    DRIVE_REQ_QUICK_STOP = 4,  /* quick stop (0x0002) */
    DRIVE_REQ_FAULT_RESET = 5, /* fault reset (0x0080, rising edge): fault to switch on disabled */
} drive_request_t;

/* The drive's state (CiA 402 statusword 0x6041 decoded). Torque only in OPERATION_ENABLED. */
typedef enum {
    DRIVE_STATE_NOT_READY = 0,          /* not ready to switch on (booting) */
    DRIVE_STATE_SWITCH_ON_DISABLED = 1, /* the state after boot and after a fault reset */
    DRIVE_STATE_READY = 2,              /* ready to switch on */
    DRIVE_STATE_SWITCHED_ON = 3,
    DRIVE_STATE_ENABLED = 4,        /* operation enabled */
    DRIVE_STATE_QUICK_STOP = 5,     /* quick stop active */
    DRIVE_STATE_FAULT_REACTION = 6, /* fault reaction active */
    DRIVE_STATE_FAULT = 7,          /* latched; leaves only on DRIVE_REQ_FAULT_RESET */
} drive_state_t;

/* One tick's command (the RPDOs of one SYNC). Speed positive in the bench's forward direction
 * for both machines (one shaft); torque positive when the machine drives the shaft forward. */
typedef struct {
    drive_request_t request;
    drive_mode_t mode;
    float reference;      /* N m (torque mode) or rad/s (speed mode), at this instant */
    float reference_rate; /* N m/s or rad/s^2 until the next tick: first-order hold, or 0 */
    float torque_ff_nm;   /* speed mode: added to the speed-PI output (torque offset 0x60B2) */
    float torque_min_nm;  /* torque window inside the drive's own limits (0x60E1 / 0x60E0) */
    float torque_max_nm;
} drive_command_t;

/* One tick's feedback (the TPDOs the drive sent for this SYNC). */
typedef struct {
    float speed_radps;   /* velocity actual (0x606C) */
    float torque_nm;     /* torque actual (0x6077): the drive's air-gap estimate */
    double position_rad; /* position actual (0x6064): integral of the speed since power-up */
    drive_state_t state;
    uint16_t fault_code; /* error code (0x603F; CiA 301 EMCY codes), 0 = none */
    uint64_t sample_us;  /* bench time at which the drive took this sample */
} drive_feedback_t;

/* Call errors of the seam (not drive faults: those are the feedback's state and fault code). */
typedef enum {
    DRIVE_OK = 0,
    DRIVE_ERR_INVALID = -1,     /* the command is malformed (a non-finite number, min > max) */
    DRIVE_ERR_UNREACHABLE = -2, /* the drive cannot be reached (bus down, no answer) */
    DRIVE_ERR_STALE = -3,       /* no fresh sample for this tick */
} drive_err_t;

/* Both calls are made from the real-time tick: implementations must not block, allocate or do
 * file I/O (a CANopen implementation queues the RPDOs and returns the last TPDOs received). */
typedef struct {
    void *ctx;
    const char *name;
    drive_err_t (*read)(void *ctx, uint64_t now_us, drive_feedback_t *out);
    drive_err_t (*command)(void *ctx, uint64_t now_us, const drive_command_t *cmd);
} drive_if_t;

/* Names for messages and traces ("operation enabled", "quick stop", ...). */
const char *drive_state_name(drive_state_t s);
const char *drive_request_name(drive_request_t r);
const char *drive_err_name(drive_err_t e);

/* The request that moves a drive one step from `state` towards OPERATION_ENABLED (shutdown,
 * switch on, enable; fault reset from a fault). */
drive_request_t drive_request_towards_enabled(drive_state_t state);

/* A seam with no drive behind it: reads switch on disabled, takes every command and does
 * nothing (a simulated drive's dictionary built for its EDS, without a plant). */
drive_if_t drive_if_idle(const char *name);

#endif
