/* Seeded sampling of sweep parameters: uniform random draws and Latin hypercube designs. */
#ifndef SWEEP_SAMPLE_H
#define SWEEP_SAMPLE_H

#include <stddef.h>
#include <stdint.h>

/* A number in [0, 1) that depends only on (seed, name, row, stream): the same parameter of the
 * same row draws the same number whatever else the sweep holds (splitmix64 of a mix). */
double sweep_sample_u01(uint32_t seed, const char *name, size_t row, unsigned stream);

/* Uniform draw of row in [lo, hi). */
double sweep_sample_random(uint32_t seed, const char *name, size_t row, double lo, double hi);

/* Latin hypercube: perm is a permutation of 0 .. n-1 (sweep_sample_lhs_perm); row falls in
 * stratum perm[row] of n equal strata of [lo, hi), uniformly within it. */
double sweep_sample_lhs(uint32_t seed, const char *name, const uint32_t *perm, size_t n, size_t row,
                        double lo, double hi);

/* The permutation of one parameter (Fisher-Yates, seeded by seed and name): malloc'd, or NULL. */
uint32_t *sweep_sample_lhs_perm(uint32_t seed, const char *name, size_t n);

#endif
