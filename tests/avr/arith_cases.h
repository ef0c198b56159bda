/* Cross-target check of common/base/fix_math and the coulomb counter's soc_counter_unwrap(): the
 * same pseudo-random cases on the host and on the ATmega328P (in simavr), hashed; the two hashes
 * must be equal (tests/unit/test_avr_arith.c). */
#ifndef ARITH_CASES_H
#define ARITH_CASES_H

#include <stdint.h>

#define ARITH_CASES_PER_KIND 1500u /* seven kinds, plus the edge cases */

/* FNV-1a over every result of n pseudo-random cases of each primitive and the fixed edge cases;
 * *count: the number of results hashed. */
uint32_t arith_cases_hash(uint16_t n, uint32_t *count);

#endif
