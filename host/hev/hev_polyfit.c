/* Least-squares polynomial fit by Householder QR on the Vandermonde matrix (host, double). */
#include "host/hev/hev_polyfit.h"

#include <math.h>
#include <stdlib.h>

double hev_polyval(const double *coef, int degree, double x)
{
    double v = coef[degree];
    for (int k = degree - 1; k >= 0; k--)
        v = v * x + coef[k];
    return v;
}

/* In-place QR of the n x m column-major A, applied to b as well; then back substitution. */
static int qr_solve(double *a, double *b, size_t n, int m, double *coef)
{
    for (int j = 0; j < m; j++) {
        double *col = a + (size_t)j * n;
        double norm = 0.0;
        for (size_t i = (size_t)j; i < n; i++)
            norm += col[i] * col[i];
        norm = sqrt(norm);
        if (norm < 1e-12)
            return -1;
        double alpha = col[j] > 0 ? -norm : norm;
        col[j] -= alpha; /* v = x - alpha e1, stored in col[j..] */
        double vnorm2 = 0.0;
        for (size_t i = (size_t)j; i < n; i++)
            vnorm2 += col[i] * col[i];
        for (int k = j + 1; k <= m; k++) { /* column m is b */
            double *c = k < m ? a + (size_t)k * n : b;
            double dot = 0.0;
            for (size_t i = (size_t)j; i < n; i++)
                dot += col[i] * c[i];
            double f = 2.0 * dot / vnorm2;
            for (size_t i = (size_t)j; i < n; i++)
                c[i] -= f * col[i];
        }
        col[j] = alpha; /* R diagonal (below-diagonal entries are no longer needed) */
    }
    for (int j = m - 1; j >= 0; j--) {
        double s = b[j];
        for (int k = j + 1; k < m; k++)
            s -= a[(size_t)k * n + (size_t)j] * coef[k];
        coef[j] = s / a[(size_t)j * n + (size_t)j];
    }
    return 0;
}

int hev_polyfit(const double *x, const double *y, size_t n, int degree, double *coef)
{
    if (degree < 0 || degree > HEV_POLYFIT_MAX_DEGREE || n <= (size_t)degree)
        return -1;
    int m = degree + 1;
    double *a = malloc(sizeof(double) * n * (size_t)m);
    double *b = malloc(sizeof(double) * n);
    if (!a || !b) {
        free(a);
        free(b);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        double p = 1.0;
        for (int k = 0; k < m; k++) {
            a[(size_t)k * n + i] = p;
            p *= x[i];
        }
        b[i] = y[i];
    }
    int rc = qr_solve(a, b, n, m, coef);
    free(a);
    free(b);
    return rc;
}
