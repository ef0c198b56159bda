/* E-stop latch: claimed by compare-and-swap, the cause published with release ordering. */
#include "host/bench/bench_estop.h"

#include <stdarg.h>
#include <stdio.h>

void bench_estop_request(bench_estop_t *e, const char *fmt, ...)
{
    int expected = 0;
    if (!__atomic_compare_exchange_n(&e->claimed, &expected, 1, false, __ATOMIC_ACQ_REL,
                                     __ATOMIC_ACQUIRE))
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->cause, sizeof e->cause, fmt, ap);
    va_end(ap);
    __atomic_store_n(&e->published, 1, __ATOMIC_RELEASE);
}

const char *bench_estop_cause(const bench_estop_t *e)
{
    return __atomic_load_n(&e->published, __ATOMIC_ACQUIRE) ? e->cause : NULL;
}
