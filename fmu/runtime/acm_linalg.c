/* acausal FMU runtime: dense LU factorisation with partial pivoting (column-major). */
#include <math.h>
#include "acm_engine.h"

/* Factorise A (n x n, column major, A[i + j*n]) in place: P A = L U.
 * Returns 0, or k+1 when column k has no usable pivot (singular matrix). */
int acm_lu(int n, double *A, int *piv)
{
    int i, j, k;
    for (k = 0; k < n; k++) {
        int p = k;
        double best = fabs(A[k + k * n]);
        for (i = k + 1; i < n; i++) {
            double a = fabs(A[i + k * n]);
            if (a > best) { best = a; p = i; }
        }
        piv[k] = p;
        if (!(best > 1e-300) || !(best <= 1e300)) return k + 1;
        if (p != k)
            for (j = 0; j < n; j++) {
                double tmp = A[k + j * n];
                A[k + j * n] = A[p + j * n];
                A[p + j * n] = tmp;
            }
        {
            double inv = 1.0 / A[k + k * n];
            for (i = k + 1; i < n; i++) A[i + k * n] *= inv;
        }
        for (j = k + 1; j < n; j++) {
            double a = A[k + j * n];
            if (a != 0.0)
                for (i = k + 1; i < n; i++) A[i + j * n] -= A[i + k * n] * a;
        }
    }
    return 0;
}

/* Solve A x = b with the factors of acm_lu; b is overwritten by x. */
void acm_lu_solve(int n, const double *A, const int *piv, double *b)
{
    int i, j;
    for (i = 0; i < n; i++) {
        int p = piv[i];
        if (p != i) { double t = b[i]; b[i] = b[p]; b[p] = t; }
    }
    for (j = 0; j < n; j++) {
        double bj = b[j];
        if (bj != 0.0)
            for (i = j + 1; i < n; i++) b[i] -= A[i + j * n] * bj;
    }
    for (j = n - 1; j >= 0; j--) {
        b[j] /= A[j + j * n];
        {
            double bj = b[j];
            if (bj != 0.0)
                for (i = 0; i < j; i++) b[i] -= A[i + j * n] * bj;
        }
    }
}
