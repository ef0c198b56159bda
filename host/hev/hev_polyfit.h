/* Least-squares polynomial fit in double (Householder QR) for the host's OCV refit. */
#ifndef HEV_POLYFIT_H
#define HEV_POLYFIT_H

#include <stddef.h>

#define HEV_POLYFIT_MAX_DEGREE 9

/* Fits y = sum_k c[k] x^k, k = 0..degree, to n points (n > degree). Returns 0, or -1 when the
 * points cannot determine the coefficients (too few distinct x). */
int hev_polyfit(const double *x, const double *y, size_t n, int degree, double *coef);
double hev_polyval(const double *coef, int degree, double x);

#endif
