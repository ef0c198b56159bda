/* The [hil] section of a bench file: the safety limits and guard thresholds of `hevlab bench run`
 * (docs/hil.md "Safety: trips and the safe state"). The drives' torque limits themselves are the
 * bench file's [pmsm] / [dcm] torque_max_nm (host/files/plant_file). */
#ifndef HIL_LIMITS_FILE_H
#define HIL_LIMITS_FILE_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    double dm_torque_rate_nmps; /* the commanded torque's slope limit per drive (0 = off) */
    double dyno_torque_rate_nmps;
    double torque_trip_margin_pct; /* torque actual beyond torque_max_nm by this trips */
    double speed_trip_margin_pct;  /* velocity actual beyond speed_max_rpm by this trips */
    uint32_t tpdo_timeout_syncs;   /* SYNCs in a row without a drive's TPDO1: TPDO timeout */
    double sync_window_pct;        /* the synchronous window, in % of the period */
    uint32_t trace_miss_max;       /* trace samples the writer may lose before the run trips */
} hil_limits_t;

/* The project defaults (docs/hil.md): 10,000 N m/s per drive, 10 % margins, 2 SYNCs, 50 %, 0. */
hil_limits_t hil_limits_defaults(void);

/* The defaults, then the file's [hil] section (other sections are other loaders'). A bare name
 * such as "bench_a" is data/vehicles/NAME.ini. 0, or -1 with "FILE:LINE: problem" in err. */
int hil_limits_load(const char *path_or_name, hil_limits_t *out, char *err, size_t err_len);

#endif
