/* Fuzz target: the CANopen sections of a bench file (host/files/canopen_file: [canopen],
 * [canopen.dm], [canopen.dyno], [canopen.source], as bench run and drives sim read them). */
#include "host/canopen/co_net.h"
#include "host/files/canopen_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted network has node
 * ids 1..127, all different and none the master's, and maps that pass the checks the loader
 * promises (against the named EDS, else the built-in dictionary: re-checked here without one
 * when no EDS is named), every entry 8, 16 or 32 bits; every PDO in use on a COB-id CiA 301
 * leaves to PDOs, no two on the same one. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static co_net_t n;
    char err[1024] = "";
    const char *path = fuzz_scratch_file(data, size, "ini");
    int rc = canopen_file_load(path, &n, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    FUZZ_REQUIRE(n.master_id >= 1u && n.master_id <= 127u);
    char why[256];
    for (int r = 0; r < CO_NET_NODES; r++) {
        const co_net_node_t *x = &n.node[r];
        FUZZ_REQUIRE(x->id >= 1u && x->id <= 127u && x->id != n.master_id);
        for (int q = 0; q < r; q++)
            FUZZ_REQUIRE(n.node[q].id != x->id);
        for (unsigned p = 0; p < CO_NET_PDOS; p++)
            for (int t = 0; t < 2; t++) {
                const canopen_pdo_map_t *m = t ? &x->tpdo[p] : &x->rpdo[p];
                FUZZ_REQUIRE(canopen_pdo_map_bytes(m) >= 0);
                if (!x->eds[0])
                    FUZZ_REQUIRE(
                        co_net_check_map(NULL, (co_net_role_t)r, t == 1, m, why, sizeof why) == 0);
            }
        FUZZ_REQUIRE(co_net_check_roles(x, (co_net_role_t)r, why, sizeof why) == 0);
        for (unsigned p = 1; p <= CO_NET_PDOS; p++) {
            if (x->rpdo[p - 1].count)
                FUZZ_REQUIRE(co_net_cob_allowed(co_net_cob(x, false, p)));
            if (x->tpdo[p - 1].count)
                FUZZ_REQUIRE(co_net_cob_allowed(co_net_cob(x, true, p)));
        }
    }
    FUZZ_REQUIRE(co_net_check_cobs(&n, why, sizeof why) == 0);
    return 0;
}
