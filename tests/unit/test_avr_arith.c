/* Cross-target check of the AVR inline assembly of common/base/fix_math and of
 * soc_counter_unwrap(): the cases of tests/avr/arith_cases.c run on the ATmega328P in simavr
 * (build/avr/test_arith.elf) and here; the two hashes of every result must be equal (bit-exact). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

#include "sim/avr/fil_core.h"

#include "tests/avr/arith_cases.c"

static uint32_t ram_u32(const avr_t *avr, uint32_t addr)
{
    const uint8_t *p = avr->data + addr;
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void avr_results_equal_the_hosts(void **state)
{
    (void)state;
    const char *build = getenv("HEVLAB_BUILD");
    char path[512], err[256];
    snprintf(path, sizeof path, "%s/avr/test_arith.elf", build ? build : "build");
    fil_quiet_logs();
    fil_core_t c;
    if (fil_core_load(&c, "arith", path, err, sizeof err) != 0)
        fail_msg("%s (make test builds it with the firmware)", err);
    uint32_t done_at, hash_at, count_at;
    assert_int_equal(fil_elf_symbol(path, "avr_arith_done", &done_at, NULL), 0);
    assert_int_equal(fil_elf_symbol(path, "avr_arith_hash", &hash_at, NULL), 0);
    assert_int_equal(fil_elf_symbol(path, "avr_arith_count", &count_at, NULL), 0);
    int st = cpu_Running;
    while (!c.avr->data[done_at] && c.avr->cycle < 400000000u && st != cpu_Crashed &&
           st != cpu_Done)
        st = avr_run(c.avr);
    assert_true(c.avr->data[done_at] == 1);
    uint32_t count = 0, hash = arith_cases_hash(ARITH_CASES_PER_KIND, &count);
    print_message("AVR arithmetic: %lu results, hash %08lx on the AVR, %08lx on the host, %.1f M "
                  "AVR cycles\n",
                  (unsigned long)ram_u32(c.avr, count_at), (unsigned long)ram_u32(c.avr, hash_at),
                  (unsigned long)hash, (double)c.avr->cycle * 1e-6);
    assert_int_equal(ram_u32(c.avr, count_at), count);
    assert_true(count > 6u * ARITH_CASES_PER_KIND);
    assert_int_equal(ram_u32(c.avr, hash_at), hash);
    fil_core_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(avr_results_equal_the_hosts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
