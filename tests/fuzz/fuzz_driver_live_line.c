/* Fuzz target: the live driver stream's lines (host/bench/driver_live_parse_line), bench run
 * --driver stdin. */
#include <math.h>
#include <string.h>

#include "host/bench/driver_live.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise, for every line of the input (as the reader splits it, at most
 * DRIVER_LIVE_LINE_MAX bytes): a blank or comment line is 1; a refused line is -1 with one
 * non-empty line of message; an accepted one is a time in [0, 1e6] s or none (< 0), pedal
 * travels in [0, 1] or unchanged (< 0), and an E-stop only as the whole command. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char line[DRIVER_LIVE_LINE_MAX + 1];
    size_t at = 0;
    while (at < size) {
        size_t n = 0;
        while (at + n < size && data[at + n] != '\n' && n < DRIVER_LIVE_LINE_MAX)
            n++;
        memcpy(line, data + at, n);
        line[n] = '\0';
        at += n + (at + n < size && data[at + n] == '\n');
        driver_live_update_t u;
        char err[200];
        err[0] = '\0';
        int rc = driver_live_parse_line(line, &u, err, sizeof err);
        FUZZ_REQUIRE(rc == 0 || rc == 1 || rc == -1);
        if (rc == -1) {
            FUZZ_REQUIRE(err[0] != '\0' && strchr(err, '\n') == NULL);
            continue;
        }
        if (rc == 1)
            continue;
        FUZZ_REQUIRE(u.t_s < 0.0 || (u.t_s >= 0.0 && u.t_s <= 1e6));
        FUZZ_REQUIRE(u.accel < 0.0f || (u.accel >= 0.0f && u.accel <= 1.0f));
        FUZZ_REQUIRE(u.brake < 0.0f || (u.brake >= 0.0f && u.brake <= 1.0f));
        FUZZ_REQUIRE(!isnan(u.accel) && !isnan(u.brake) && !isnan(u.t_s));
        FUZZ_REQUIRE(!u.estop || (u.accel < 0.0f && u.brake < 0.0f));
    }
    return 0;
}
