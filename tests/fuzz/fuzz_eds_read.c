/* Fuzz target: EDS and DCF files (host/canopen/co_eds_read, what a bench file's eds = / dcf =
 * names). */
#include "host/canopen/co_eds_read.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted one has the device
 * type 0x1000, its objects sorted with no index/sub-index twice, each found by co_eds_find, a
 * known data type on every VAR, numbers inside their type, and a DCF's node id 0..127. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    co_eds_t e;
    char err[1024] = "";
    const char *path = fuzz_scratch_file(data, size, "eds");
    int rc = co_eds_read(path, &e, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    FUZZ_REQUIRE(co_eds_find(&e, 0x1000, 0) != NULL);
    FUZZ_REQUIRE(e.node_id <= 127u);
    for (size_t i = 0; i < e.count; i++) {
        const co_eds_obj_t *o = &e.obj[i];
        FUZZ_REQUIRE(co_eds_find(&e, o->index, o->sub) == o);
        if (i > 0)
            FUZZ_REQUIRE(e.obj[i - 1].index < o->index ||
                         (e.obj[i - 1].index == o->index && e.obj[i - 1].sub < o->sub));
        if (o->object_type == 0x7)
            FUZZ_REQUIRE(o->has_data_type && o->has_access);
        int64_t v;
        unsigned bits = co_eds_type_bits(o->data_type);
        if (co_eds_value(o, 0, &v) && !o->def.plus_node_id && !o->param.plus_node_id && bits > 0u &&
            bits < 64u && o->data_type != 0x0008)
            FUZZ_REQUIRE(co_eds_type_signed(o->data_type)
                             ? v >= -((int64_t)1 << (bits - 1u)) && v < ((int64_t)1 << (bits - 1u))
                             : v >= 0 && v < ((int64_t)1 << bits));
    }
    co_eds_free(&e);
    return 0;
}
