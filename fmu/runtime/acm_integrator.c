/* acausal FMU runtime: the embedded integrator of the co-simulation FMUs.
 *
 * Linearly implicit Euler with polynomial extrapolation (the Deuflhard / Hairer-Wanner
 * extrapolation of the W-method  (I - h J)(y[i+1] - y[i]) = h f(t[i], y[i])  with J the
 * Jacobian at the start of the step), harmonic step-number sequence 1, 2, 3, ...
 * The linearly implicit Euler step has an asymptotic error expansion in powers of h for any
 * fixed matrix J, so Aitken-Neville extrapolation of the results of n_j substeps raises the
 * order by one per column; it is L-stable in the first column and stays stable for stiff
 * problems. Column j gives order j; the difference of the two highest-order values of a row
 * estimates the error of the lower one and controls step size and order (work per unit step).
 *
 * An index-1 DAE is integrated as an ODE in x: the algebraic iteration variables z are
 * solved by Newton's method in every right-hand side evaluation, and the Jacobian is
 * J = f_x - f_z g_z^-1 g_x.
 *
 * State events: after each accepted step the state-dependent relations are evaluated at the
 * step end; a relation that differs from its frozen value is located by bisection on the
 * cubic Hermite interpolant of the step (values and derivatives at both ends) to 1e-12
 * relative in time, as the in-process solver does below its integrator's resolution.
 */
#include <math.h>
#include <string.h>
#include "acm_engine.h"

#define KMAX 8

static double dmax(double a, double b) { return a > b ? a : b; }
static double dmin(double a, double b) { return a < b ? a : b; }

int acm_integ_alloc(acm_inst *m)
{
    const acm_model_t *M = m->M;
    acm_integ *g = &m->integ;
    size_t n = (size_t)(M->nx > 0 ? M->nx : 1), nz = (size_t)(M->nz > 0 ? M->nz : 1);
    g->n = M->nx;
    g->kmax = KMAX;
    g->J = m->calloc_fn(n * n, sizeof(double));
    g->A = m->calloc_fn(n * n, sizeof(double));
    g->T = m->calloc_fn(n * (KMAX + 1), sizeof(double));
    g->y = m->calloc_fn(n, sizeof(double));
    g->del = m->calloc_fn(n, sizeof(double));
    g->del0 = m->calloc_fn(n, sizeof(double));
    g->f0 = m->calloc_fn(n, sizeof(double));
    g->f1 = m->calloc_fn(n, sizeof(double));
    g->x1 = m->calloc_fn(n, sizeof(double));
    g->scal = m->calloc_fn(n, sizeof(double));
    g->rhs = m->calloc_fn(n, sizeof(double));
    g->S = m->calloc_fn(n * n + 2 * n * nz + 1, sizeof(double));
    g->Gz = m->calloc_fn(nz * nz, sizeof(double));
    g->piv = m->calloc_fn(n, sizeof(int));
    g->pivz = m->calloc_fn(nz, sizeof(int));
    g->zs = m->calloc_fn(nz, sizeof(double));
    g->z1 = m->calloc_fn(nz, sizeof(double));
    if (!g->J || !g->A || !g->T || !g->y || !g->del || !g->del0 || !g->f0 || !g->f1 ||
        !g->x1 || !g->scal || !g->rhs || !g->S || !g->Gz || !g->piv || !g->pivz || !g->zs ||
        !g->z1)
        return 1;
    return 0;
}

void acm_integ_reset(acm_inst *m)
{
    acm_integ *g = &m->integ;
    g->fresh = 1;
    g->gz_valid = 0;
    if (g->kopt < 2 || g->kopt > KMAX - 1) g->kopt = 4;
}

static double rtol_of(acm_inst *m) { return m->tol > 0 && m->tol < 1 ? m->tol : 1e-6; }

static void set_scale(acm_inst *m, const double *x0, const double *x1)
{
    const acm_model_t *M = m->M;
    acm_integ *g = &m->integ;
    double rtol = rtol_of(m);
    int i;
    for (i = 0; i < g->n; i++) {
        double nom = M->x_nominal[i] > 0 ? M->x_nominal[i] : 1.0;
        g->scal[i] = 1e-2 * rtol * nom + rtol * dmax(fabs(x0[i]), x1 ? fabs(x1[i]) : 0.0);
    }
}

static double rms(acm_inst *m, const double *v)
{
    acm_integ *g = &m->integ;
    double s = 0;
    int i;
    if (g->n == 0) return 0;
    for (i = 0; i < g->n; i++) {
        double q = v[i] / g->scal[i];
        s += q * q;
    }
    return sqrt(s / g->n);
}

static double rms_diff(acm_inst *m, const double *a, const double *b)
{
    acm_integ *g = &m->integ;
    double s = 0;
    int i;
    if (g->n == 0) return 0;
    for (i = 0; i < g->n; i++) {
        double q = (a[i] - b[i]) / g->scal[i];
        s += q * q;
    }
    return sqrt(s / g->n);
}

/* One extrapolation step of size at most *h from (m->t, m->x, m->z) with f0 = f(t, x).
 * On success: g->x1, g->z1 hold the result, *h the step taken, *h_next the proposal. */
static int extrapolation_step(acm_inst *m, double *h, double *h_next)
{
    acm_integ *g = &m->integ;
    const acm_model_t *M = m->M;
    int n = g->n, nz = M->nz, i, j, l, rejections = 0;
    double H = *h, t = m->t;
    double *T = g->T;       /* T + l*n, l = 1..KMAX (Hairer's storage) */
    if (acm_jacobian(m, t, m->x, m->z, g->J)) {
        acm_log(m, ACM_ERROR, "logStatusError", "t = %.10g: the Jacobian of the model could "
                "not be evaluated", t);
        return ACM_ERROR;
    }
    g->jacs++;
    for (;;) {
        int k_target = g->kopt, jacc = 0, reject = 0, jmax, jlast = 1;
        double err[KMAX + 1];
        if (!(H > 1e-14 * dmax(1.0, fabs(t)))) {
            acm_log(m, ACM_ERROR, "logStatusError",
                    "t = %.10g: the step size of the integrator fell below %.3g (%d rejected "
                    "steps); the model may be singular or discontinuous here", t, H, rejections);
            return ACM_ERROR;
        }
        jmax = k_target + 1 < KMAX ? k_target + 1 : KMAX;
        set_scale(m, m->x, NULL);
        g->Aw[0] = 1.0;
        for (j = 1; j <= jmax && !jacc && !reject; j++) {
            int nj = j, c;
            double hj = H / nj;
            double *row = T + (size_t)j * n;
            jlast = j;
            g->Aw[j] = g->Aw[j - 1] + nj + 1.0;
            for (c = 0; c < n * n; c++) g->A[c] = -hj * g->J[c];
            for (i = 0; i < n; i++) g->A[i + (size_t)i * n] += 1.0;
            if (acm_lu(n, g->A, g->piv)) { reject = 2; break; }
            memcpy(g->y, m->x, sizeof(double) * (size_t)n);
            if (nz) memcpy(g->zs, m->z, sizeof(double) * (size_t)nz);
            for (i = 0; i < nj; i++) {
                const double *f = g->f0;
                if (i > 0) {
                    if (acm_rhs(m, t + i * hj, g->y, g->zs, g->rhs)) { reject = 2; break; }
                    g->fevals++;
                    f = g->rhs;
                }
                for (c = 0; c < n; c++) g->del[c] = hj * f[c];
                acm_lu_solve(n, g->A, g->piv, g->del);
                for (c = 0; c < n; c++)
                    if (!isfinite(g->del[c])) { reject = 2; break; }
                if (reject) break;
                if (i == 0) memcpy(g->del0, g->del, sizeof(double) * (size_t)n);
                else if (i == 1 && rms(m, g->del) > 2.0 * rms(m, g->del0) + 1e-300 &&
                         rms(m, g->del) > 1.0) {
                    reject = 2;     /* the substeps diverge: step too large */
                    break;
                }
                for (c = 0; c < n; c++) g->y[c] += g->del[c];
            }
            if (reject) break;
            /* Aitken-Neville: T[j] = Y_j, then T[l-1] = T[l] + (T[l] - T[l-1]) / fac */
            memcpy(row, g->y, sizeof(double) * (size_t)n);
            for (l = j; l >= 2; l--) {
                double fac = (double)nj / (double)(l - 1) - 1.0;
                double *a = T + (size_t)l * n, *b = T + (size_t)(l - 1) * n;
                for (c = 0; c < n; c++) b[c] = a[c] + (a[c] - b[c]) / fac;
            }
            if (j >= 2) {
                double e, fac;
                set_scale(m, m->x, T + n);
                e = rms_diff(m, T + n, T + 2 * (size_t)n);
                if (!isfinite(e)) { reject = 2; break; }
                err[j] = e;
                fac = e > 0 ? 0.94 * pow(0.65 / e, 1.0 / j) : 4.0;
                fac = dmin(4.0, dmax(0.1, fac));
                g->Hw[j] = H * fac;
                if (e <= 1.0 && (j >= k_target - 1 || j == jmax)) jacc = j;
                else if (j == k_target && e > 1.0) {
                    /* continue with one more column only if it is likely to converge */
                    if (!(j < jmax && e <= (double)(j + 1) * (j + 1))) reject = 1;
                } else if (j == jmax && e > 1.0) reject = 1;
            }
        }
        if (!jacc && !reject) reject = 1;
        if (reject) {
            g->rejected++;
            rejections++;
            if (reject == 2 || jlast < 2) H *= 0.5;
            else {
                int jr = jlast;
                H = dmin(g->Hw[jr], 0.9 * H);
                if (g->kopt > 2 && jr <= g->kopt) g->kopt = jr > 2 ? jr : 2;
            }
            if (rejections > 60) {
                acm_log(m, ACM_ERROR, "logStatusError", "t = %.10g: the integrator rejected "
                        "%d steps in a row", t, rejections);
                return ACM_ERROR;
            }
            continue;
        }
        /* accepted at column jacc: the highest-order value T[1] */
        memcpy(g->x1, T + n, sizeof(double) * (size_t)n);
        if (nz) memcpy(g->z1, g->zs, sizeof(double) * (size_t)nz);
        {
            int kn = jacc;
            double hn = g->Hw[jacc];
            if (jacc >= 3 && g->Aw[jacc - 1] / g->Hw[jacc - 1] < 0.8 * g->Aw[jacc] / g->Hw[jacc]) {
                kn = jacc - 1;
                hn = g->Hw[jacc - 1];
            } else if (jacc < KMAX - 1 &&
                       (jacc == 2 || g->Aw[jacc] / g->Hw[jacc] <
                                         0.9 * g->Aw[jacc - 1] / g->Hw[jacc - 1])) {
                kn = jacc + 1;
                hn = g->Hw[jacc] * (g->Aw[jacc] + jacc + 2.0) / g->Aw[jacc];
            }
            if (kn < 2) kn = 2;
            if (kn > KMAX - 1) kn = KMAX - 1;
            g->kopt = kn;
            *h_next = dmin(hn, 4.0 * H);
            (void)err;
        }
        *h = H;
        g->steps++;
        return ACM_OK;
    }
}

static void hermite(int n, double t0, double h, const double *x0, const double *f0,
                    const double *x1, const double *f1, double t, double *out)
{
    double s = (t - t0) / h;
    double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
    double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
    int i;
    for (i = 0; i < n; i++)
        out[i] = h00 * x0[i] + h10 * h * f0[i] + h01 * x1[i] + h11 * h * f1[i];
}

/* Integrate from m->t to t_target. Returns with m->t == t_target, or (*event = 1) at the
 * located instant of a state event (the first point where a relation shows its change). */
int acm_integ_advance(acm_inst *m, double t_target, int *event)
{
    acm_integ *g = &m->integ;
    const acm_model_t *M = m->M;
    int n = g->n, nz = M->nz;
    *event = 0;
    if (n == 0) {
        /* purely algebraic model: z at the target; bisect on a relation change */
        double lo = m->t, hi = t_target;
        memcpy(g->z1, m->z, sizeof(double) * (size_t)nz);
        if (acm_rhs(m, hi, m->x, g->z1, g->rhs)) {
            acm_log(m, ACM_ERROR, "logStatusError", "t = %.10g: the algebraic equations have no "
                    "solution", hi);
            return ACM_ERROR;
        }
        if (acm_state_mismatch(m, hi, m->x, g->z1) == 1) {
            double tol = 1e-12 * dmax(1.0, fabs(hi));
            while (hi - lo > tol) {
                double mid = 0.5 * (lo + hi);
                memcpy(g->zs, g->z1, sizeof(double) * (size_t)nz);
                if (acm_rhs(m, mid, m->x, g->zs, g->rhs)) return ACM_ERROR;
                if (acm_state_mismatch(m, mid, m->x, g->zs) == 1) {
                    hi = mid;
                    memcpy(g->z1, g->zs, sizeof(double) * (size_t)nz);
                } else lo = mid;
            }
            *event = 1;
        }
        m->t = hi;
        memcpy(m->z, g->z1, sizeof(double) * (size_t)nz);
        acm_invalidate(m);
        m->z_valid = 1;
        return ACM_OK;
    }
    if (g->fresh) {
        if (acm_rhs(m, m->t, m->x, m->z, g->f0)) {
            acm_log(m, ACM_ERROR, "logStatusError", "t = %.10g: the right-hand side cannot be "
                    "evaluated at the start of the step", m->t);
            return ACM_ERROR;
        }
        g->fevals++;
        g->fresh = 0;
        if (!(g->H > 0)) {
            double d0, d1, h0;
            set_scale(m, m->x, NULL);
            d0 = rms(m, m->x);
            d1 = rms(m, g->f0);
            h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
            g->H = dmin(h0, dmax(1e-6, fabs(t_target - m->t)));
        }
    }
    while (m->t < t_target) {
        double rem = t_target - m->t, h, h_next = 0, t1;
        int last = 0, mis, c;
        if (rem <= 1e-13 * dmax(1.0, fabs(t_target))) {
            for (c = 0; c < n; c++) m->x[c] += rem * g->f0[c];
            m->t = t_target;
            if (acm_rhs(m, m->t, m->x, m->z, g->f0)) return ACM_ERROR;
            break;
        }
        h = g->H > 0 ? g->H : rem;
        if (h >= 0.95 * rem) { h = rem; last = 1; }
        else if (h > 0.5 * rem) h = 0.5 * rem;
        {
            double h_req = h;
            if (extrapolation_step(m, &h, &h_next)) return ACM_ERROR;
            if (h < h_req) last = 0;
        }
        t1 = last ? t_target : m->t + h;
        if (nz) memcpy(g->zs, g->z1, sizeof(double) * (size_t)nz);
        if (acm_rhs(m, t1, g->x1, g->z1, g->f1)) {
            /* the end point has no solution of the algebraic loop: retry smaller */
            g->H = 0.25 * h;
            continue;
        }
        g->fevals++;
        mis = acm_state_mismatch(m, t1, g->x1, g->z1);
        if (mis < 0) return ACM_ERROR;
        if (mis) {
            double lo = m->t, hi = t1, tol = 1e-12 * dmax(1.0, fabs(t1));
            double *xm = g->y, *zm = g->S;     /* scratch: S holds n*n + 2*n*nz + 1 values */
            while (hi - lo > tol) {
                double mid = 0.5 * (lo + hi), s = (mid - m->t) / h;
                hermite(n, m->t, t1 - m->t, m->x, g->f0, g->x1, g->f1, mid, xm);
                for (c = 0; c < nz; c++) zm[c] = m->z[c] + s * (g->z1[c] - m->z[c]);
                if (acm_state_mismatch(m, mid, xm, zm) == 1) hi = mid;
                else lo = mid;
            }
            if (hi < t1) {
                double s = (hi - m->t) / (t1 - m->t);
                hermite(n, m->t, t1 - m->t, m->x, g->f0, g->x1, g->f1, hi, g->x1);
                for (c = 0; c < nz; c++) g->z1[c] = m->z[c] + s * (g->z1[c] - m->z[c]);
                if (acm_rhs(m, hi, g->x1, g->z1, g->f1)) return ACM_ERROR;
                t1 = hi;
            }
            m->t = t1;
            memcpy(m->x, g->x1, sizeof(double) * (size_t)n);
            if (nz) memcpy(m->z, g->z1, sizeof(double) * (size_t)nz);
            memcpy(g->f0, g->f1, sizeof(double) * (size_t)n);
            g->H = h_next;
            acm_invalidate(m);
            m->z_valid = 1;
            *event = 1;
            return ACM_OK;
        }
        m->t = t1;
        memcpy(m->x, g->x1, sizeof(double) * (size_t)n);
        if (nz) memcpy(m->z, g->z1, sizeof(double) * (size_t)nz);
        memcpy(g->f0, g->f1, sizeof(double) * (size_t)n);
        g->H = last ? dmax(h_next, g->H) : h_next;
    }
    acm_invalidate(m);
    m->z_valid = 1;
    return ACM_OK;
}
