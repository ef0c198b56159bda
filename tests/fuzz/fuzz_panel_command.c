/* Fuzz target: the panel's control commands (host/panel/panel_command over panel_json), POST
 * /api/command bodies. */
#include <math.h>
#include <string.h>

#include "host/panel/panel_command.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: any body is refused with one non-empty line, or accepted as a known command whose
 * settings are names of [a-z0-9_-], fractions in [0, 1] (window low < high), a time scale in
 * [0.1, 100] and a dial value in [-1, 1]. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    panel_command_t c;
    char err[300];
    err[0] = '\0';
    int rc = panel_command_parse((const char *)data, size, &c, err, sizeof err);
    FUZZ_REQUIRE(rc == 0 || rc == -1);
    if (rc != 0) {
        FUZZ_REQUIRE(err[0] != '\0' && strchr(err, '\n') == NULL);
        return 0;
    }
    FUZZ_REQUIRE(c.kind >= PANEL_CMD_CONFIGURE && c.kind <= PANEL_CMD_DIAL);
    const char *names[] = {c.s.config, c.s.mode, c.s.cycle};
    const unsigned flags[] = {PANEL_SET_CONFIG, PANEL_SET_MODE, PANEL_SET_CYCLE};
    for (int i = 0; i < 3; i++) {
        if (!(c.set & flags[i]))
            continue;
        FUZZ_REQUIRE(names[i][0] != '\0' && strlen(names[i]) < PANEL_NAME_MAX);
        FUZZ_REQUIRE(strspn(names[i], "abcdefghijklmnopqrstuvwxyz0123456789-_") ==
                     strlen(names[i]));
    }
    if (c.set & PANEL_SET_SOC_WINDOW)
        FUZZ_REQUIRE(c.s.soc_low_frac >= 0.0 && c.s.soc_low_frac < c.s.soc_high_frac &&
                     c.s.soc_high_frac <= 1.0);
    if (c.set & PANEL_SET_CS)
        FUZZ_REQUIRE(c.s.cs_soc_frac >= 0.0 && c.s.cs_soc_frac <= 1.0);
    if (c.set & PANEL_SET_TIME_SCALE)
        FUZZ_REQUIRE(c.s.time_scale >= 0.1 && c.s.time_scale <= 100.0);
    if (c.kind == PANEL_CMD_DIAL)
        FUZZ_REQUIRE(c.dial >= -1.0 && c.dial <= 1.0);
    else
        FUZZ_REQUIRE(c.dial == 0.0);
    return 0;
}
