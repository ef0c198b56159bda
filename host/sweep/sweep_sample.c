/* Seeded sampling: splitmix64 over (seed, name, row, stream), Fisher-Yates strata for the
 * hypercube. */
#include "host/sweep/sweep_sample.h"

#include <stdlib.h>

static uint64_t splitmix64(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static uint64_t name_hash(const char *s)
{
    uint64_t h = 0xcbf29ce484222325ull; /* FNV-1a */
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 0x100000001b3ull;
    return h;
}

static double unit(uint64_t x)
{
    return (double)(x >> 11) * 0x1.0p-53; /* 53 bits: [0, 1) */
}

double sweep_sample_u01(uint32_t seed, const char *name, size_t row, unsigned stream)
{
    uint64_t x = splitmix64(name_hash(name) ^ ((uint64_t)seed << 32 | stream));
    return unit(splitmix64(x ^ splitmix64((uint64_t)row)));
}

double sweep_sample_random(uint32_t seed, const char *name, size_t row, double lo, double hi)
{
    return lo + (hi - lo) * sweep_sample_u01(seed, name, row, 0);
}

double sweep_sample_lhs(uint32_t seed, const char *name, const uint32_t *perm, size_t n, size_t row,
                        double lo, double hi)
{
    double u = sweep_sample_u01(seed, name, row, 1);
    double x = lo + (hi - lo) * (((double)perm[row] + u) / (double)n);
    return x < hi ? x : lo + (hi - lo) * ((double)perm[row] / (double)n); /* rounding at the top */
}

uint32_t *sweep_sample_lhs_perm(uint32_t seed, const char *name, size_t n)
{
    uint32_t *p = malloc((n ? n : 1) * sizeof *p);
    if (!p)
        return NULL;
    for (size_t i = 0; i < n; i++)
        p[i] = (uint32_t)i;
    uint64_t state = splitmix64(name_hash(name) ^ ((uint64_t)seed << 32 | 2u));
    for (size_t i = n; i > 1; i--) {
        state = splitmix64(state);
        size_t j = (size_t)(unit(state) * (double)i); /* 0 .. i-1 */
        uint32_t t = p[i - 1];
        p[i - 1] = p[j];
        p[j] = t;
    }
    return p;
}
