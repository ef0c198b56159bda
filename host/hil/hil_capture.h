/* --capture of `hevlab bench run`: every frame in and out of the master's bus handle to a
 * candump -L .log or a .pcap. The tap (in the tick) only dates the frame and puts it in a ring;
 * a writer thread writes the file, one write(2) per frame (host/can/can_capture). */
#ifndef HIL_CAPTURE_H
#define HIL_CAPTURE_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/can/can_bus.h"
#include "host/can/can_capture.h"

#define HIL_CAPTURE_RING_FRAMES (1u << 15) /* 1 MB: 20 s of a 10 ms cycle's ~15 frames */

typedef struct {
    can_bus_t *bus;
    can_capture_t *cap;
    /* the SPSC ring: the tap produces, the writer thread consumes */
    can_frame_t *slots;
    uint32_t mask, head, tail;
    bool lossless;            /* lockstep: the tap waits for room; real time: a full ring drops */
    const uint64_t *bench_us; /* lockstep: frames dated epoch + this bench time; NULL: wall */
    int64_t epoch_ns;
    uint64_t taken, dropped; /* tap-owned */
    pthread_t thread;
    bool running;
    int done;        /* set by close (atomic) */
    int write_errno; /* writer-owned: the first failed write's errno (the rest are not written) */
    unsigned long written; /* writer-owned: frames in the file */
    char path[256];
} hil_capture_t;

/* Creates path (.log or .pcap), starts the writer and taps bus. bench_us: the bench time to date
 * frames with in lockstep (then the tap never drops: it waits for the writer), or NULL in real
 * time (CLOCK_REALTIME at the tap; a full ring drops and counts). 0, or -1 with the message. */
int hil_capture_open(hil_capture_t *c, const char *path, can_bus_t *bus, const uint64_t *bench_us,
                     char *err, size_t err_len);

/* Removes the tap, lets the writer drain the ring, joins it and closes the file: the capture is
 * complete up to the last frame. 0, or -1 with "PATH: write failed (...)". Safe to call twice. */
int hil_capture_close(hil_capture_t *c, char *err, size_t err_len);

/* Frames in the file, read after close (0 before): all that were taken, less the dropped. */
unsigned long hil_capture_written(const hil_capture_t *c);

#endif
