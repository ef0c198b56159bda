/* Loader of the [hil] section of a bench file: a typed key table (host/util/ini_file). */
#include "host/files/hil_limits_file.h"

#include <limits.h>
#include <stdio.h>

#include "host/util/ini_file.h"

#define HO(field) offsetof(hil_limits_t, field)
#define HR(k, type_, field, lo, hi)                                                                \
    {                                                                                              \
        .section = "hil", .key = (k), .type = (type_), .offset = HO(field), .min = (lo),           \
        .max = (hi)                                                                                \
    }

static const ini_key_t hil_keys[] = {
    HR("dm_torque_rate_nm_per_s", INI_DOUBLE, dm_torque_rate_nmps, 0, 1e7),
    HR("dyno_torque_rate_nm_per_s", INI_DOUBLE, dyno_torque_rate_nmps, 0, 1e7),
    HR("torque_trip_margin_pct", INI_DOUBLE, torque_trip_margin_pct, 0, 100),
    HR("speed_trip_margin_pct", INI_DOUBLE, speed_trip_margin_pct, 0, 100),
    HR("tpdo_timeout_syncs", INI_U32, tpdo_timeout_syncs, 1, 10),
    HR("sync_window_pct", INI_DOUBLE, sync_window_pct, 10, 90),
    HR("trace_miss_max", INI_U32, trace_miss_max, 0, 1e9),
};

static const ini_table_t hil_table = {
    .keys = hil_keys,
    .count = sizeof hil_keys / sizeof hil_keys[0],
    .nocase = true,
    .skip_unknown_sections = true,
};

hil_limits_t hil_limits_defaults(void)
{
    return (hil_limits_t){.dm_torque_rate_nmps = 10000.0,
                          .dyno_torque_rate_nmps = 10000.0,
                          .torque_trip_margin_pct = 10.0,
                          .speed_trip_margin_pct = 10.0,
                          .tpdo_timeout_syncs = 2,
                          .sync_window_pct = 50.0,
                          .trace_miss_max = 0};
}

int hil_limits_load(const char *path_or_name, hil_limits_t *out, char *err, size_t err_len)
{
    char path[PATH_MAX];
    ini_file_resolve(path_or_name, "vehicles", path, sizeof path);
    hil_limits_t l = hil_limits_defaults();
    if (ini_table_read(path, &hil_table, &l, NULL, err, err_len) != 0)
        return -1;
    *out = l;
    return 0;
}
