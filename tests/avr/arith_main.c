/* ATmega328P image of the cross-target arithmetic check: runs the cases, leaves the hash in RAM
 * for the simavr runner (tests/unit/test_avr_arith.c), then idles. */
#include <stdint.h>

#include "tests/avr/arith_cases.h"

volatile uint32_t avr_arith_hash;
volatile uint32_t avr_arith_count;
volatile uint8_t avr_arith_done;

int main(void)
{
    uint32_t count = 0;
    uint32_t hash = arith_cases_hash(ARITH_CASES_PER_KIND, &count);
    avr_arith_hash = hash;
    avr_arith_count = count;
    avr_arith_done = 1u;
    for (;;) {
    }
}
