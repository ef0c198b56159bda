/* Live input for driver mode: the pedals from a line stream on stdin or from keys on a terminal,
 * read by a thread of their own; a dead-man that brakes gently when the input goes silent; the
 * E-stop key and command (docs/hil.md "Driver input and E-stop"). */
#ifndef DRIVER_LIVE_H
#define DRIVER_LIVE_H

#include <pthread.h>
#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <termios.h>

#include "host/bench/bench_estop.h"
#include "host/bench/driver_if.h"

typedef enum {
    DRIVER_LIVE_STREAM = 0, /* one line per update: "[T] accel X", "brake X", "release", "estop" */
    DRIVER_LIVE_KEYS = 1,   /* keys on a terminal in raw mode (up/down, 0-9, space, e) */
} driver_live_kind_t;

#define DRIVER_LIVE_QUEUE 1024u             /* updates between the reader and the tick */
#define DRIVER_LIVE_LINE_MAX 256u           /* longest stream line */
#define DRIVER_LIVE_DEADMAN_BRAKE 0.1f      /* the dead-man's brake pedal (0..1): gentle */
#define DRIVER_LIVE_DEADMAN_MOVING_MPS 0.1f /* ...applied above this speed, 0 N m below */
#define DRIVER_LIVE_DEADMAN_MS_STREAM 1000u /* default silence before the dead-man: a program */
#define DRIVER_LIVE_DEADMAN_MS_KEYS 3000u   /* ...and a human at the keys */
#define DRIVER_LIVE_KEY_STEP 0.1f           /* one up/down key press */

/* One update of the pedals (0..1 of full travel). */
typedef struct {
    double t_s;         /* bench time it applies at; < 0: at the next tick */
    float accel, brake; /* < 0: unchanged */
    bool estop;
    unsigned long line; /* the stream line it came from (0: a key) */
} driver_live_update_t;

typedef struct {
    driver_live_kind_t kind;
    int fd;
    bool lockstep; /* the tick waits for the stream (every line timed) */
    float accel_max_nm, brake_max_nm;
    double deadman_s;
    bench_estop_t *estop;
    volatile sig_atomic_t *signal; /* may be NULL: a signal's E-stop ends a lockstep wait */
    FILE *msg;                     /* where the reader says what happens (stderr) */
    /* reader -> tick: SPSC queue */
    driver_live_update_t q[DRIVER_LIVE_QUEUE];
    uint32_t head, tail;
    int eof; /* atomic: the reader reads no more (end of input, a read error, a bad line) */
    /* tick-owned */
    float accel, brake;
    double last_s; /* bench time of the last update */
    bool silent;   /* the dead-man holds the safe state */
    double first_silent_t_s;
    double silent_t_s[8]; /* the latest entries' times, by entry number modulo 8 */
    int silences;         /* atomic: dead-man entries so far (the reader says each once) */
    /* reader-owned */
    unsigned long line;
    double line_t_s;
    float key_accel, key_brake;
    int said;
    pthread_t thread;
    bool running;
    int done; /* atomic: stop() asks the reader to end */
    struct termios saved;
    bool raw;
} driver_live_t;

/* Starts the reader on fd (stdin). keys: fd must be a terminal; it is put in raw mode (no echo,
 * no line editing, signals kept: Ctrl-C stays an E-stop by SIGINT) and restored by stop(), at
 * exit and on a fatal signal. lockstep: the stream must time every line and the tick waits for
 * it (a keys run must be real time). torque_max_nm: the accelerator's full travel at the motor
 * shaft (the brake pedal reaches 4x, as the driver model's). deadman_ms: 0 = the default of the
 * kind. 0, or -1 with the message. */
int driver_live_start(driver_live_t *d, driver_live_kind_t kind, int fd, bool lockstep,
                      float torque_max_nm, uint32_t deadman_ms, bench_estop_t *estop, FILE *msg,
                      char *err, size_t err_len);
void driver_live_bind(driver_live_t *d, driver_if_t *out);
/* Ends the reader, says what is left to say, restores the terminal. Safe to call twice. */
void driver_live_stop(driver_live_t *d);

/* The demand of the interval (driver_if.h): the updates due by t applied, the dead-man checked.
 * Real time: never blocks; lockstep: waits until the stream has a line beyond t or has ended. */
float driver_live_demand_nm(void *ctx, float t_s, float dt_s, float speed_mps);

/* Parses one stream line. 0 with *u, 1 for a blank or comment line, -1 with the problem in err
 * ("unknown command 'acel' (accel X, brake X, release, estop)"). */
int driver_live_parse_line(const char *line, driver_live_update_t *u, char *err, size_t err_len);

#endif
