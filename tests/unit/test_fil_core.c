/* sim/avr/fil_core and the FIL harness give back what they allocate (issue 15, defect 12: the ELF
 * image, the simavr cores and their IRQ pools were never freed, about 62 KB per run). Measured
 * by the heap in use (glibc's mallinfo2) across repeated runs; under AddressSanitizer, where the
 * allocator is ASan's, LeakSanitizer's own check after the runs instead. */
#include <malloc.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "sim/avr/fil_core.h"
#include "sim/avr/fil_harness.h"

#ifdef __SANITIZE_ADDRESS__
#include <sanitizer/lsan_interface.h>
#endif

static const char *build_dir(void)
{
    const char *b = getenv("HEVLAB_BUILD");
    return b && *b ? b : "build";
}

static size_t heap_in_use(void)
{
    struct mallinfo2 m = mallinfo2();
    return m.uordblks + m.hblkhd;
}

/* Nothing leaked since the start of the process (LSan), or the heap in use grew by at most slack
 * bytes since before (glibc). */
static void assert_no_growth(size_t before, size_t slack, const char *what)
{
#ifdef __SANITIZE_ADDRESS__
    (void)before;
    (void)slack;
    if (__lsan_do_recoverable_leak_check() != 0)
        fail_msg("%s: LeakSanitizer found leaks (above)", what);
#else
    size_t after = heap_in_use();
    print_message("%s: heap in use %zu -> %zu bytes\n", what, before, after);
    if (after > before + slack)
        fail_msg("%s: the heap grew by %zu bytes", what, after - before);
#endif
}

static void load_free_gives_everything_back(void **state)
{
    (void)state;
    char path[512], err[256];
    snprintf(path, sizeof path, "%s/avr/vcu.elf", build_dir());
    fil_quiet_logs();
    fil_core_t c;
    /* the first load may allocate what a process keeps (libelf's and stdio's state) */
    if (fil_core_load(&c, "vcu", path, err, sizeof err) != 0)
        fail_msg("%s (make test builds it with the firmware)", err);
    fil_core_free(&c);
    size_t before = heap_in_use();
    for (int i = 0; i < 20; i++) {
        assert_int_equal(fil_core_load(&c, "vcu", path, err, sizeof err), 0);
        for (int k = 0; k < 20000; k++) /* boot a little: the cores' timers and IRQs in use */
            avr_run(c.avr);
        fil_core_free(&c);
        assert_null(c.avr);
        fil_core_free(&c); /* a second free does nothing */
    }
    /* before the fix: 59.8 KB more per load */
    assert_no_growth(before, 0, "20 loads of vcu.elf");
}

static void failed_load_leaves_nothing(void **state)
{
    (void)state;
    char err[256];
    fil_core_t c;
    size_t before = heap_in_use();
    assert_int_equal(fil_core_load(&c, "vcu", "/nonexistent/vcu.elf", err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot read firmware /nonexistent/vcu.elf"));
    assert_null(c.avr);
    fil_core_free(&c);
    assert_no_growth(before, 0, "a failed load");
}

static int run_once(double seconds, fil_summary_t *sum, char *err, size_t err_len)
{
    fil_config_t cfg;
    fil_defaults(&cfg, build_dir());
    cfg.seconds = seconds;
    cfg.rest_s = 1.0;
    return fil_run(&cfg, NULL, NULL, sum, err, err_len);
}

static void fil_run_gives_everything_back(void **state)
{
    (void)state;
    char err[512];
    fil_summary_t sum;
    if (run_once(0.2, &sum, err, sizeof err) != 0)
        fail_msg("fil_run: %s", err);
    size_t before = heap_in_use();
    for (int i = 0; i < 3; i++) {
        if (run_once(0.2, &sum, err, sizeof err) != 0)
            fail_msg("fil_run: %s", err);
        assert_true(sum.steps > 0);
    }
    /* before the fix: 97.4 KB more per run (both cores and images) */
    assert_no_growth(before, 0, "3 FIL runs of 0.2 s");
}

int main(int argc, char **argv)
{
    (void)argc;
#ifdef __SANITIZE_ADDRESS__
    (void)argv;
#else
    /* glibc's per-thread cache holds freed chunks that mallinfo2 still counts as in use: the
     * test runs again with it off, where the counts are exact */
    const char *tun = getenv("GLIBC_TUNABLES");
    if (!tun || strcmp(tun, "glibc.malloc.tcache_count=0") != 0) {
        setenv("GLIBC_TUNABLES", "glibc.malloc.tcache_count=0", 1);
        execv("/proc/self/exe", argv);
        fprintf(stderr, "test_fil_core: cannot run itself again without the malloc cache\n");
        return 1;
    }
#endif
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(load_free_gives_everything_back),
        cmocka_unit_test(failed_load_leaves_nothing),
        cmocka_unit_test(fil_run_gives_everything_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
