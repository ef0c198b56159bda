/* Fuzz target: the RFC 4180 CSV reader (host/files/csv_reader) behind the FASTSim importer and
 * motor maps. */
#include <string.h>

#include "host/files/csv_reader.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE:LINE:COLUMN: problem" line; an accepted table has
 * fields that are NUL-terminated strings with positions inside the file, in record order. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    csv_table_t t;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "csv");
    int rc = csv_read(path, &t, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    int last_line = 0;
    for (size_t r = 0; r < t.count; r++) {
        const csv_record_t *rec = &t.records[r];
        FUZZ_REQUIRE(rec->line > last_line && rec->count >= 1 && rec->count <= CSV_MAX_FIELDS);
        last_line = rec->line;
        for (size_t f = 0; f < rec->count; f++) {
            FUZZ_REQUIRE(rec->fields[f].line >= rec->line && rec->fields[f].column >= 1);
            FUZZ_REQUIRE(strlen(rec->fields[f].text) <= CSV_MAX_FIELD_BYTES);
        }
    }
    csv_free(&t);
    return 0;
}
