/* The E-stop latch of a run: a thread that is not the tick (live input) or the tick itself asks
 * for it with a cause in words; the bench's clock takes it at the next tick and trips the run. */
#ifndef BENCH_ESTOP_H
#define BENCH_ESTOP_H

#include <stdbool.h>

#define BENCH_ESTOP_CAUSE_MAX 160

typedef struct {
    int claimed;   /* the first request claims the latch (atomic) */
    int published; /* the cause is whole (atomic, release) */
    char cause[BENCH_ESTOP_CAUSE_MAX];
} bench_estop_t;

/* Latches an E-stop with its cause (printf format); the first request wins, later ones are
 * ignored. Any thread; no I/O, no allocation (not async-signal-safe: a signal handler sets a
 * sig_atomic_t instead). */
void bench_estop_request(bench_estop_t *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* The cause once an E-stop was latched, else NULL. */
const char *bench_estop_cause(const bench_estop_t *e);

#endif
