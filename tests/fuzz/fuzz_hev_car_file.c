/* Fuzz target: the small car's INI file (host/files/hev_car_file: plant parameters and VCU
 * calibration). */
#include "host/files/hev_car_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted one compiles into
 * the VCU's integer coefficients as a run would (vcu_compile). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static hev_car_params_t car;
    static vcu_params_t vcu;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "ini");
    hev_car_defaults(&car);
    vcu_defaults(&vcu, VCU_CONFIG_SPLIT);
    int rc = hev_car_file_load(path, &car, &vcu, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc == 0) {
        static vcu_coef_t k;
        (void)vcu_compile(&vcu, &k); /* may refuse; must not overflow a conversion */
    }
    return 0;
}
