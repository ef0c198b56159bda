/* Fuzz target: sweep files (host/sweep/sweep_file, hevlab sweep run FILE). */
#include "host/sweep/sweep_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line (its base file's loaders
 * included); an accepted one loads and frees. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sweep_file_t sf;
    char err[1024] = "";
    const char *path = fuzz_scratch_file(data, size, "ini");
    int rc = sweep_file_load(path, &sf, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc == 0)
        sweep_file_free(&sf);
    return 0;
}
