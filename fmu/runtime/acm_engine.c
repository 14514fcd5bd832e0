/* acausal FMU runtime: the model engine (see acm_engine.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "acm_engine.h"

#define M_ (m->M)

static double dmax(double a, double b) { return a > b ? a : b; }
static double inf_norm(const double *v, int n)
{
    double r = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        double a = fabs(v[i]);
        if (!(a <= r)) r = a;   /* NaN propagates */
    }
    return r;
}

const char *acm_state_name(int state)
{
    switch (state) {
    case ACM_S_INSTANTIATED: return "Instantiated";
    case ACM_S_INIT: return "Initialization Mode";
    case ACM_S_EVENT: return "Event Mode";
    case ACM_S_CONT: return "Continuous-Time Mode";
    case ACM_S_STEP: return "Step Mode";
    case ACM_S_TERMINATED: return "Terminated";
    case ACM_S_ERROR: return "Error";
    default: return "unknown";
    }
}

void acm_log(acm_inst *m, int status, const char *category, const char *fmt, ...)
{
    char buf[2048];
    va_list ap;
    if (!m || !m->log) return;
    if (status < ACM_WARNING && !m->logging_on) return;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    m->log(m, status, category, buf);
}

int acm_valid(const acm_inst *m) { return m != NULL && m->magic == ACM_MAGIC; }

/* --- allocation -------------------------------------------------------------------------- */

static void *zalloc(acm_inst *m, size_t n, size_t size)
{
    if (n == 0) n = 1;
    return m->calloc_fn(n, size);
}

static int imax(int a, int b) { return a > b ? a : b; }

acm_inst *acm_new(const char *name, int fmi_version, int is_cs, acm_logfn log, void *env,
                  void *cb, void *(*calloc_fn)(size_t, size_t), void (*free_fn)(void *),
                  int logging_on)
{
    const acm_model_t *M = &acm_model;
    acm_inst *m;
    int k, big;
    acm_int sz_arg = 0, sz_res = 0, sz_iw = 0, sz_w = 0;
    m = (acm_inst *)calloc_fn(1, sizeof(acm_inst));
    if (!m) return NULL;
    m->calloc_fn = calloc_fn;
    m->free_fn = free_fn;
    m->M = M;
    m->fmi_version = fmi_version;
    m->is_cs = is_cs;
    m->log = log;
    m->env = env;
    m->cb = cb;
    m->logging_on = logging_on;
    m->name = (char *)zalloc(m, strlen(name ? name : "") + 1, 1);
    if (!m->name) { free_fn(m); return NULL; }
    strcpy(m->name, name ? name : "");
    big = imax(imax(imax(M->nx, M->nz), imax(M->np, M->nd)),
               imax(imax(M->nout, 2 * M->ncross), imax(M->nwhenv, M->nupd)));
    big = imax(big, imax(imax(M->npre, M->nassert), imax(M->nguard, M->nzi)));
    big = imax(big, imax(M->nstart, M->nev)) + 1;
    m->x = zalloc(m, M->nx, sizeof(double));
    m->z = zalloc(m, M->nz, sizeof(double));
    m->pi = zalloc(m, M->npi, sizeof(double));
    m->p = zalloc(m, M->np, sizeof(double));
    m->d = zalloc(m, M->nd, sizeof(double));
    m->start = zalloc(m, M->nstart, sizeof(double));
    m->out = zalloc(m, M->nout, sizeof(double));
    m->xdot = zalloc(m, M->nx, sizeof(double));
    m->ev = zalloc(m, M->nev, sizeof(double));
    m->guard = zalloc(m, M->nguard, sizeof(double));
    m->dnew = zalloc(m, M->nd, sizeof(double));
    m->dprev = zalloc(m, M->nd, sizeof(double));
    m->vals = zalloc(m, big, sizeof(double));
    m->tmp = zalloc(m, big, sizeof(double));
    m->tmp2 = zalloc(m, big, sizeof(double));
    m->cross = zalloc(m, 2 * M->ncross, sizeof(double));
    m->dcross = zalloc(m, M->ncross, sizeof(double));
    m->zi = zalloc(m, M->nzi, sizeof(double));
    m->zi_try = zalloc(m, M->nzi, sizeof(double));
    m->ri = zalloc(m, imax(M->nzi, M->nz), sizeof(double));
    m->ri_try = zalloc(m, imax(M->nzi, M->nz), sizeof(double));
    m->Ji = zalloc(m, 2 * (size_t)imax(M->nzi, M->nz) * (size_t)imax(M->nzi, M->nz) +
                   (size_t)imax(M->nzi, M->nz) * 3, sizeof(double));
    m->x_save = zalloc(m, M->nx, sizeof(double));
    m->z_save = zalloc(m, M->nz, sizeof(double));
    m->lit = zalloc(m, M->ncross, sizeof(double));
    m->ddw = zalloc(m, 2 * (size_t)M->nx + M->nu + 2 * (size_t)M->nz + M->ny, sizeof(double));
    m->piv = zalloc(m, imax(M->nzi, M->nz), sizeof(int));
    m->assert_warned = zalloc(m, M->nassert, sizeof(int));
    m->lk_active = zalloc(m, M->nlookup, sizeof(int));
    for (k = 0; k < ACM_NFN; k++) {
        acm_int a = 0, r = 0, iw = 0, w = 0;
        M->fn_work[k](&a, &r, &iw, &w);
        if (a > sz_arg) sz_arg = a;
        if (r > sz_res) sz_res = r;
        if (iw > sz_iw) sz_iw = iw;
        if (w > sz_w) sz_w = w;
    }
    m->arg = (const double **)zalloc(m, (size_t)sz_arg + 8, sizeof(double *));
    m->res = (double **)zalloc(m, (size_t)sz_res + 8, sizeof(double *));
    m->iw = (acm_int *)zalloc(m, (size_t)sz_iw + 1, sizeof(acm_int));
    m->w = (double *)zalloc(m, (size_t)sz_w + 1, sizeof(double));
    if (!m->x || !m->z || !m->pi || !m->p || !m->d || !m->start || !m->out || !m->xdot ||
        !m->ev || !m->guard || !m->dnew || !m->dprev || !m->vals || !m->tmp || !m->tmp2 ||
        !m->cross || !m->dcross || !m->zi || !m->zi_try || !m->ri || !m->ri_try || !m->Ji ||
        !m->x_save || !m->z_save || !m->lit || !m->ddw || !m->piv || !m->assert_warned || !m->lk_active || !m->arg || !m->res || !m->iw ||
        !m->w || (is_cs && acm_integ_alloc(m) != 0)) {
        m->magic = ACM_MAGIC;
        acm_free(m);
        return NULL;
    }
    m->magic = ACM_MAGIC;
    acm_reset(m);
    return m;
}

void acm_free(acm_inst *m)
{
    void (*f)(void *);
    acm_integ *g;
    if (!acm_valid(m)) return;
    f = m->free_fn;
    g = &m->integ;
    f(g->J); f(g->A); f(g->T); f(g->y); f(g->del); f(g->del0); f(g->f0); f(g->f1);
    f(g->x1); f(g->scal); f(g->rhs); f(g->S); f(g->Gz); f(g->piv); f(g->pivz);
    f(g->zs); f(g->z1);
    f(m->x); f(m->z); f(m->pi); f(m->p); f(m->d); f(m->start); f(m->out); f(m->xdot);
    f(m->ev); f(m->guard); f(m->dnew); f(m->dprev); f(m->vals); f(m->tmp); f(m->tmp2);
    f(m->cross); f(m->dcross); f(m->zi); f(m->zi_try); f(m->ri); f(m->ri_try); f(m->Ji);
    f(m->x_save); f(m->z_save); f(m->lit); f(m->ddw); f(m->piv); f(m->assert_warned); f(m->lk_active); f((void *)m->arg); f(m->res);
    f(m->iw); f(m->w); f(m->name);
    m->magic = 0;
    f(m);
}

/* back to the state right after instantiation (default parameters and start values) */
void acm_reset(acm_inst *m)
{
    const acm_model_t *M = m->M;
    int k;
    memcpy(m->pi, M->pi_default, sizeof(double) * (size_t)M->npi);
    memcpy(m->start, M->start_default, sizeof(double) * (size_t)M->nstart);
    for (k = 0; k < M->nd; k++) m->d[k] = M->d_start[k];
    memset(m->x, 0, sizeof(double) * (size_t)M->nx);
    memset(m->z, 0, sizeof(double) * (size_t)M->nz);
    m->t = m->t_start = 0.0;
    m->t_stop = 0.0;
    m->stop_defined = 0;
    m->tol = M->default_tolerance;
    m->tol_defined = 0;
    m->state = ACM_S_INSTANTIATED;
    m->out_valid = m->xdot_valid = m->z_valid = m->p_valid = 0;
    m->initialized = 0;
    m->skip_event_iteration = 0;
    m->params_dirty = m->inputs_dirty = 0;
    m->terminated = 0;
    m->failed = 0;
    m->last_successful_time = 0.0;
    m->n_events = 0;
    memset(m->assert_warned, 0, sizeof(int) * (size_t)(M->nassert ? M->nassert : 1));
    for (k = 0; k < M->nlookup; k++) m->lk_active[k] = -1;
    if (m->is_cs) acm_integ_reset(m);
}

void acm_invalidate(acm_inst *m)
{
    m->z_valid = 0;
    m->out_valid = 0;
    m->xdot_valid = 0;
}

int acm_call(acm_inst *m, int fn, const double **args, int nargs, double **res, int nres)
{
    int k;
    for (k = 0; k < nargs; k++) m->arg[k] = args[k];
    for (k = 0; k < nres; k++) m->res[k] = res[k];
    if (m->M->fn[fn](m->arg, m->res, m->iw, m->w, 0) != 0) {
        acm_log(m, ACM_ERROR, "logStatusError", "evaluation of generated function %d failed", fn);
        return ACM_ERROR;
    }
    return ACM_OK;
}

/* running functions: (x, z, p, d, t) -> one output */
static int run_fn(acm_inst *m, int fn, double t, const double *x, const double *z,
                  const double *d, double *out)
{
    const double *a[5];
    double *r[1];
    a[0] = x; a[1] = z; a[2] = m->p; a[3] = d; a[4] = &t;
    r[0] = out;
    return acm_call(m, fn, a, 5, r, 1);
}

/* --- parameters -------------------------------------------------------------------------- */

/* p from the independent parameters (no checks) */
static int bind_parameters(acm_inst *m)
{
    const double *a[1];
    double *r[1];
    a[0] = m->pi;
    r[0] = m->p;
    return acm_call(m, ACM_F_PBIND, a, 1, r, 1);
}

/* p from the independent parameters, then the parameter checks of the model. The checks run
 * where the values are used (exiting Initialization Mode, the first step or event after a
 * tunable parameter changed), not in the setter: values set one after another may pass
 * through combinations that are invalid on the way to a valid one. */
int acm_update_parameters(acm_inst *m)
{
    const acm_model_t *M = m->M;
    const double *a[1];
    double *r[1];
    int k;
    if (bind_parameters(m)) return ACM_ERROR;
    for (k = 0; k < M->np; k++)
        if (!isfinite(m->p[k])) {
            acm_log(m, ACM_ERROR, "logStatusError", "parameter %s = %g is not finite",
                    M->p_name[k], m->p[k]);
            return ACM_ERROR;
        }
    if (M->nguard) {
        a[0] = m->p;
        r[0] = m->guard;
        if (acm_call(m, ACM_F_GUARD, a, 1, r, 1)) return ACM_ERROR;
        /* guard_expect: 1 or 0, the outcome a check must have; -1-j: a path through the
         * component check j that ends in an error (its message explains j's failure) */
        for (k = 0; k < M->nguard; k++) {
            int j;
            const char *why = NULL;
            if (M->guard_expect[k] < 0) continue;
            if ((m->guard[k] > 0.5) == (M->guard_expect[k] > 0.5)) continue;
            for (j = 0; j < M->nguard; j++)
                if (M->guard_expect[j] == -1.0 - k && m->guard[j] > 0.5) {
                    why = M->guard_text[j];
                    break;
                }
            if (why)
                acm_log(m, ACM_ERROR, "logStatusError", "invalid parameter values: %s", why);
            else
                acm_log(m, ACM_ERROR, "logStatusError",
                        "invalid parameter values: the check '%s' %s", M->guard_text[k],
                        M->guard_expect[k] > 0.5 ? "fails" : "changes its outcome");
            return ACM_ERROR;
        }
    }
    m->p_valid = 1;
    return ACM_OK;
}

/* --- algebraic iteration variables ----------------------------------------------------- */

/* damped Newton on 0 = alg(x, z, p, d, t) for z (in place) */
static int newton_alg(acm_inst *m, double t, const double *x, double *z, const double *d,
                      int quiet)
{
    const acm_model_t *M = m->M;
    int n = M->nz, it, k;
    double *r = m->ri, *rt = m->ri_try, *J = m->Ji, *dz = m->Ji + (size_t)n * n,
           *zt = dz + n;
    double nr, nrt;
    if (n == 0) return ACM_OK;
    if (run_fn(m, ACM_F_ALG, t, x, z, d, r)) return ACM_ERROR;
    nr = inf_norm(r, n);
    for (it = 0; it < 50; it++) {
        double lam = 1.0, step;
        if (!isfinite(nr)) break;
        if (nr <= 1e-12) return ACM_OK;
        if (run_fn(m, ACM_F_ALGZ, t, x, z, d, J)) return ACM_ERROR;
        if (acm_lu(n, J, m->piv)) {
            if (!quiet)
                acm_log(m, ACM_ERROR, "logStatusError",
                        "t = %.10g: the Jacobian of the algebraic loop (iteration variable "
                        "%s, ...) is singular", t, M->z_name[0]);
            return ACM_ERROR;
        }
        for (k = 0; k < n; k++) dz[k] = -r[k];
        acm_lu_solve(n, J, m->piv, dz);
        step = inf_norm(dz, n);
        for (;;) {
            for (k = 0; k < n; k++) zt[k] = z[k] + lam * dz[k];
            if (run_fn(m, ACM_F_ALG, t, x, zt, d, rt)) return ACM_ERROR;
            nrt = inf_norm(rt, n);
            if (isfinite(nrt) && (nrt < nr * (1 - 1e-4 * lam) || nrt <= 1e-12)) break;
            lam *= 0.5;
            if (lam < 1e-4) break;
        }
        if (lam < 1e-4) {
            /* no decrease along the Newton direction: converged to rounding level? */
            if (step <= 1e-10 * (1.0 + inf_norm(z, n)) && nr <= 1e-6) return ACM_OK;
            break;
        }
        memcpy(z, zt, sizeof(double) * (size_t)n);
        memcpy(r, rt, sizeof(double) * (size_t)n);
        nr = nrt;
        if (lam == 1.0 && step <= 1e-12 * (1.0 + inf_norm(z, n))) return ACM_OK;
    }
    if (isfinite(nr) && nr <= 1e-9) return ACM_OK;
    if (!quiet) {
        int worst = 0;
        for (k = 1; k < n; k++)
            if (!(fabs(r[k]) <= fabs(r[worst]))) worst = k;
        acm_log(m, ACM_ERROR, "logStatusError",
                "t = %.10g: Newton's method for the algebraic loop did not converge "
                "(residual %.3g of %s)", t, nr, M->alg_text[worst]);
    }
    return ACM_ERROR;
}

int acm_solve_alg(acm_inst *m)
{
    if (m->z_valid) return ACM_OK;
    if (!m->p_valid && acm_update_parameters(m)) return ACM_ERROR;
    if (newton_alg(m, m->t, m->x, m->z, m->d, 0)) return ACM_ERROR;
    m->z_valid = 1;
    return ACM_OK;
}

/* z for the integrator's right-hand side: a simplified Newton iteration with the factors of
 * g_z from the step's Jacobian (acm_jacobian, while integ.gz_valid), which converges in a
 * few iterations from the warm start; the full damped Newton when it does not. */
static int simplified_newton(acm_inst *m, double t, const double *x, double *z)
{
    acm_integ *g = &m->integ;
    int n = m->M->nz, it, k;
    double *r = m->ri, *dz = m->ri_try, prev = INFINITY;
    for (it = 0; it < 8; it++) {
        double nr, step;
        if (run_fn(m, ACM_F_ALG, t, x, z, m->d, r)) return ACM_ERROR;
        nr = inf_norm(r, n);
        if (!isfinite(nr)) return ACM_ERROR;
        if (nr <= 1e-12) return ACM_OK;
        if (it > 0 && !(nr < 0.5 * prev)) return ACM_ERROR;     /* too slow: full Newton */
        prev = nr;
        for (k = 0; k < n; k++) dz[k] = -r[k];
        acm_lu_solve(n, g->Gz, g->pivz, dz);
        for (k = 0; k < n; k++) z[k] += dz[k];
        step = inf_norm(dz, n);
        if (step <= 1e-13 * (1.0 + inf_norm(z, n))) return ACM_OK;
    }
    return ACM_ERROR;
}

int acm_rhs(acm_inst *m, double t, const double *x, double *z, double *f)
{
    int n = m->M->nz;
    if (n && m->is_cs && m->integ.gz_valid) {
        memcpy(m->z_save, z, sizeof(double) * (size_t)n);
        if (simplified_newton(m, t, x, z)) {
            memcpy(z, m->z_save, sizeof(double) * (size_t)n);
            if (newton_alg(m, t, x, z, m->d, 1)) return ACM_ERROR;
        }
    } else if (newton_alg(m, t, x, z, m->d, 1)) {
        return ACM_ERROR;
    }
    return run_fn(m, ACM_F_ODE, t, x, z, m->d, f);
}

/* dense Jacobian of der(x) in x with z eliminated: J = fx - fz * inv(gz) * gx */
int acm_jacobian(acm_inst *m, double t, const double *x, const double *z, double *J)
{
    const acm_model_t *M = m->M;
    acm_integ *g = &m->integ;
    int nx = M->nx, nz = M->nz, i, j, k;
    double *buf = g->S;   /* fx | fz | gx */
    if (run_fn(m, ACM_F_JAC, t, x, z, m->d, buf)) return ACM_ERROR;
    memcpy(J, buf, sizeof(double) * (size_t)nx * nx);
    if (nz) {
        double *fz = buf + (size_t)nx * nx, *gx = fz + (size_t)nx * nz;
        g->gz_valid = 0;
        if (run_fn(m, ACM_F_ALGZ, t, x, z, m->d, g->Gz)) return ACM_ERROR;
        if (acm_lu(nz, g->Gz, g->pivz)) return ACM_ERROR;
        g->gz_valid = 1;
        for (j = 0; j < nx; j++) acm_lu_solve(nz, g->Gz, g->pivz, gx + (size_t)j * nz);
        for (j = 0; j < nx; j++)
            for (k = 0; k < nz; k++) {
                double s = gx[k + (size_t)j * nz];
                if (s != 0.0)
                    for (i = 0; i < nx; i++) J[i + (size_t)j * nx] -= fz[i + (size_t)k * nx] * s;
            }
    }
    return ACM_OK;
}

/* --- events ------------------------------------------------------------------------------ */

/* truth values of the relations at an event instant (acausal.solver.simulate
 * Simulator.condition_values): literal values, except that a relation of time whose own
 * crossing is at this instant takes the value it has just after it. */
static int condition_values(acm_inst *m, const double *d, double *lit)
{
    const acm_model_t *M = m->M;
    int nc = M->ncross, k;
    double t = m->t;
    if (run_fn(m, ACM_F_TCROSS, t, m->x, m->z, d, m->cross)) return ACM_ERROR;
    for (k = 0; k < nc; k++) {
        double g = m->cross[k], dg = m->cross[nc + k];
        lit[k] = M->cross_strict[k] ? (g > 0) : (g >= 0);
        if (M->cross_affine[k] && dg != 0 && fabs(g) <= 1e-12 * dmax(1.0, fabs(t)) * fabs(dg))
            lit[k] = dg > 0 ? 1.0 : 0.0;
    }
    return ACM_OK;
}

/* pre(v) := v for every pre() entry of dd, evaluated at (x, z, dd) */
static int set_pre(acm_inst *m, double *dd)
{
    const acm_model_t *M = m->M;
    int k;
    if (!M->npre) return ACM_OK;
    if (run_fn(m, ACM_F_PRE, m->t, m->x, m->z, dd, m->tmp)) return ACM_ERROR;
    for (k = 0; k < M->npre; k++) dd[M->pre_d[k]] = m->tmp[k];
    return ACM_OK;
}

/* --- time tables ---------------------------------------------------------------------- */

/* the piece of time table l that holds at t (the later one at a breakpoint), or -1 */
static int lookup_piece(const acm_model_t *M, int l, double t)
{
    int lo = M->lk_piece_off[l], hi = M->lk_piece_off[l + 1] - 1, p = -1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (M->lk_begin[mid] <= t) { p = mid; lo = mid + 1; }
        else hi = mid - 1;
    }
    if (p < 0) return -1;
    if (t < M->lk_next[p] || (t == M->lk_begin[p] && !(M->lk_next[p] > M->lk_begin[p])))
        return p;
    return -1;
}

/* d's time-table entries for the piece that holds at m->t (Simulator.update_lookups). This
 * runs at events only: a breakpoint within 1e-12 (relative) after t is this instant (a
 * step that ends at 1.41 and the breakpoint 0.51 + 0.9 = 1.4100000000000001 coincide),
 * as for the relations of time. The piece chosen stays active until the next event. */
static int update_lookups(acm_inst *m, double *dd)
{
    const acm_model_t *M = m->M;
    int l, c;
    double t_eff = m->t + 1e-12 * dmax(1.0, fabs(m->t));
    for (l = 0; l < M->nlookup; l++) {
        int p = lookup_piece(M, l, t_eff), n = M->lk_coef_off[l + 1] - M->lk_coef_off[l];
        const double *coef;
        if (p < 0) {
            int last = M->lk_piece_off[l + 1] - 1;
            acm_log(m, ACM_ERROR, "logStatusError", "t = %.10g: outside the time table "
                    "exported in the FMU (pieces from t = %g to %g; after that: %s)", m->t,
                    last >= M->lk_piece_off[l] ? M->lk_begin[M->lk_piece_off[l]] : 0.0,
                    last >= M->lk_piece_off[l] ? M->lk_next[last] : 0.0, M->lk_end_note[l]);
            return ACM_ERROR;
        }
        m->lk_active[l] = p;
        coef = M->lk_coef + M->lk_coef_base[l] + (size_t)(p - M->lk_piece_off[l]) * n;
        dd[M->lk_t0_d[l]] = M->lk_origin[p];
        for (c = 0; c < n; c++) dd[M->lk_coef_d[M->lk_coef_off[l] + c]] = coef[c];
    }
    return ACM_OK;
}

/* the event iteration of acausal.solver.simulate.Simulator.event_iteration */
static int event_iteration(acm_inst *m, int at_init, int *reinit_any, const char **terminate)
{
    const acm_model_t *M = m->M;
    int it, k, nd = M->nd;
    double *d = m->d, *nw = m->dnew;
    *reinit_any = 0;
    *terminate = NULL;
    if (set_pre(m, d)) return ACM_ERROR;
    if (M->nlookup && update_lookups(m, d)) return ACM_ERROR;
    for (it = 0; it < ACM_MAX_EVENT_ITERATIONS; it++) {
        int changed = 0, reinit = 0;
        if (newton_alg(m, m->t, m->x, m->z, d, 0)) return ACM_ERROR;
        memcpy(nw, d, sizeof(double) * (size_t)nd);
        if (M->ncond) {
            if (condition_values(m, d, m->lit)) return ACM_ERROR;
            for (k = 0; k < M->ncond; k++) nw[M->cond_d[k]] = m->lit[k];
        }
        if (M->nupd) {
            if (run_fn(m, ACM_F_UPD, m->t, m->x, m->z, nw, m->tmp)) return ACM_ERROR;
            for (k = 0; k < M->nupd; k++) nw[M->upd_d[k]] = m->tmp[k];
        }
        if (M->nwhen) {
            double *cnew = m->tmp, *cold = m->tmp2;
            if (run_fn(m, ACM_F_WHENC, m->t, m->x, m->z, nw, cnew)) return ACM_ERROR;
            if (run_fn(m, ACM_F_WHENC, m->t, m->x, m->z, d, cold)) return ACM_ERROR;
            for (k = 0; k < M->nwhen; k++) {
                int fire = at_init ? (cnew[k] > 0.5 && M->when_initial[k])
                                   : (cnew[k] > 0.5 && !(cold[k] > 0.5));
                int j, off = M->when_off[k], nv = M->when_off[k + 1] - M->when_off[k];
                if (!fire) continue;
                if (nv) {
                    if (run_fn(m, ACM_F_WHENV, m->t, m->x, m->z, nw, m->vals)) return ACM_ERROR;
                    for (j = 0; j < nv; j++) {
                        double v = m->vals[off + j];
                        if (j < M->when_nreinit[k]) {
                            m->x[M->when_target[off + j]] = v;
                            reinit = 1;
                        } else {
                            nw[M->when_target[off + j]] = v;
                        }
                    }
                }
                if (M->when_terminate[k]) *terminate = M->when_terminate[k];
                if (m->logging_on)
                    acm_log(m, ACM_OK, "logEvents", "t = %.12g: when-clause in %s fires",
                            m->t, M->when_origin[k]);
            }
        }
        for (k = 0; k < nd; k++)
            if (!(nw[k] == d[k])) { changed = 1; break; }
        if (set_pre(m, nw)) return ACM_ERROR;
        memcpy(d, nw, sizeof(double) * (size_t)nd);
        if (reinit) *reinit_any = 1;
        if (!changed && !reinit) break;
    }
    if (it == ACM_MAX_EVENT_ITERATIONS) {
        acm_log(m, ACM_ERROR, "logStatusError",
                "the event iteration at t = %.10g did not converge after %d iterations "
                "(conditions keep switching): %s", m->t, ACM_MAX_EVENT_ITERATIONS,
                M->ncross ? M->cross_text[0] : "");
        return ACM_ERROR;
    }
    if (newton_alg(m, m->t, m->x, m->z, d, 0)) return ACM_ERROR;
    m->z_valid = 1;
    m->out_valid = m->xdot_valid = 0;
    m->n_events++;
    return ACM_OK;
}

double acm_next_time_event(acm_inst *m)
{
    const acm_model_t *M = m->M;
    int nc = M->ncross, k, any = 0;
    double best = INFINITY, t = m->t, scale;
    scale = dmax(1.0, fabs(t));
    if (m->stop_defined) scale = dmax(scale, fabs(m->t_stop));
    for (k = 0; k < M->nlookup; k++) {
        int p = m->lk_active[k];
        if (p >= 0 && M->lk_next[p] > t + 1e-12 * scale && M->lk_next[p] < best)
            best = M->lk_next[p];
    }
    for (k = 0; k < nc; k++) any |= M->cross_affine[k];
    if (!any) return best;
    if (run_fn(m, ACM_F_TCROSS, t, NULL, NULL, m->d, m->cross)) return best;
    for (k = 0; k < nc; k++) {
        double g = m->cross[k], dg = m->cross[nc + k];
        if (M->cross_affine[k] && dg != 0) {
            double te = t - g / dg;
            if (te > t + 1e-12 * scale && te < best) best = te;
        }
    }
    return best;
}

int acm_event_update(acm_inst *m, int *values_changed, int *terminate)
{
    int reinit = 0;
    const char *term = NULL;
    *values_changed = 0;
    *terminate = 0;
    if (!m->p_valid || m->params_dirty) {
        if (acm_update_parameters(m)) return ACM_ERROR;
        m->params_dirty = 0;
    }
    m->inputs_dirty = 0;
    if (event_iteration(m, 0, &reinit, &term)) return ACM_ERROR;
    *values_changed = reinit;
    if (term) {
        acm_log(m, ACM_OK, "logEvents", "t = %.12g: terminate(\"%s\")", m->t, term);
        *terminate = 1;
        m->terminated = 1;
    }
    return ACM_OK;
}

/* --- initialisation ---------------------------------------------------------------------- */

static int ini_fn(acm_inst *m, int fn, const double *zi, double *out, double *out2)
{
    const double *a[5];
    double *r[2];
    double t = m->t;
    a[0] = zi; a[1] = m->p; a[2] = m->d; a[3] = &t; a[4] = m->start;
    r[0] = out; r[1] = out2;
    return acm_call(m, fn, a, 5, r, out2 ? 2 : 1);
}

/* damped Newton of acausal.solver.initialize.Initializer.newton; returns 1 if converged */
static int ini_newton(acm_inst *m, double *zi, double *nr_out, int *err)
{
    const acm_model_t *M = m->M;
    int n = M->nzi, it, k;
    const double tol = 1e-10;
    double *r = m->ri, *rn = m->ri_try, *J = m->Ji, *step = m->tmp, *zn = m->zi_try;
    double nr;
    *err = 0;
    if (n == 0) { *nr_out = 0; return 1; }
    if (ini_fn(m, ACM_F_INIRES, zi, r, NULL)) { *err = 1; return 0; }
    nr = inf_norm(r, n);
    for (it = 0; it < 60; it++) {
        double lam = 1.0, nrn = INFINITY;
        int ok = 0;
        if (!isfinite(nr)) { *nr_out = INFINITY; return 0; }
        if (nr <= tol * (1 + inf_norm(zi, n))) { *nr_out = nr; return 1; }
        if (ini_fn(m, ACM_F_INIJAC, zi, J, NULL)) { *err = 1; return 0; }
        for (k = 0; k < n; k++) step[k] = -r[k];
        if (acm_lu(n, J, m->piv)) {
            /* singular: least squares by regularised normal equations (J'J + mu I) s = -J'r */
            double *A = m->Ji + (size_t)n * n, tr = 0;
            int i, j, l;
            if (ini_fn(m, ACM_F_INIJAC, zi, J, NULL)) { *err = 1; return 0; }
            for (i = 0; i < n; i++) {
                double s = 0;
                for (l = 0; l < n; l++) s += J[l + (size_t)i * n] * r[l];
                step[i] = -s;
                for (j = 0; j < n; j++) {
                    double a = 0;
                    for (l = 0; l < n; l++) a += J[l + (size_t)i * n] * J[l + (size_t)j * n];
                    A[i + (size_t)j * n] = a;
                }
                tr += A[i + (size_t)i * n];
            }
            for (i = 0; i < n; i++) A[i + (size_t)i * n] += 1e-10 * (tr > 0 ? tr / n : 1.0);
            if (acm_lu(n, A, m->piv)) { *nr_out = nr; return 0; }
            acm_lu_solve(n, A, m->piv, step);
        } else {
            acm_lu_solve(n, J, m->piv, step);
        }
        while (lam > 1e-6) {
            for (k = 0; k < n; k++) zn[k] = zi[k] + lam * step[k];
            if (ini_fn(m, ACM_F_INIRES, zn, rn, NULL)) { *err = 1; return 0; }
            nrn = inf_norm(rn, n);
            if (!isfinite(nrn)) nrn = INFINITY;
            if (nrn < nr * (1 - 1e-4 * lam) || nrn <= tol) { ok = 1; break; }
            lam *= 0.5;
        }
        if (!ok) { *nr_out = nr; return 0; }
        memcpy(zi, zn, sizeof(double) * (size_t)n);
        memcpy(r, rn, sizeof(double) * (size_t)n);
        nr = nrn;
    }
    *nr_out = nr;
    return nr <= tol * 1e3 * (1 + inf_norm(zi, n));
}

/* Initializer.solve: (x, z) of the initial system for the current d; the redundant initial
 * equations are checked once the discrete values have settled (check_redundant) */
static int ini_solve(acm_inst *m, int check_redundant)
{
    const acm_model_t *M = m->M;
    int n = M->nzi, ok, err, k;
    double nr = 0;
    {
        const double *a[2];
        double *r[1];
        a[0] = m->p; a[1] = m->start;
        r[0] = m->zi;
        if (acm_call(m, ACM_F_INIGUESS, a, 2, r, 1)) return ACM_ERROR;
    }
    ok = ini_newton(m, m->zi, &nr, &err);
    if (err) return ACM_ERROR;
    if (!ok && M->uses_homotopy) {
        double lam0 = m->d[M->d_lambda];
        double *zh = m->vals, *zg = m->zi_try;
        int s, okh = 1;
        const double *a[2];
        double *r[1];
        a[0] = m->p; a[1] = m->start;
        r[0] = zh;
        if (acm_call(m, ACM_F_INIGUESS, a, 2, r, 1)) return ACM_ERROR;
        (void)zg;
        for (s = 0; s <= 20; s++) {
            m->d[M->d_lambda] = s / 20.0;
            okh = ini_newton(m, zh, &nr, &err);
            if (err) { m->d[M->d_lambda] = lam0; return ACM_ERROR; }
            if (!okh) break;
        }
        m->d[M->d_lambda] = lam0;
        if (okh) {
            memcpy(m->zi, zh, sizeof(double) * (size_t)n);
            ok = 1;
        }
    }
    if (!ok) {
        double *r = m->ri;
        int worst[5] = {-1, -1, -1, -1, -1}, j;
        char buf[1500];
        size_t len = 0;
        if (ini_fn(m, ACM_F_INIRES, m->zi, r, NULL)) return ACM_ERROR;
        for (j = 0; j < 5 && j < n; j++) {
            int best = -1;
            for (k = 0; k < n; k++) {
                int used = 0, q;
                for (q = 0; q < j; q++) used |= worst[q] == k;
                if (used) continue;
                if (best < 0 || !(fabs(r[k]) <= fabs(r[best]))) best = k;
            }
            worst[j] = best;
            len += (size_t)snprintf(buf + len, len < sizeof buf ? sizeof buf - len : 0,
                                    "\n  - %s: residual %.4g", M->ini_res_text[best], r[best]);
            if (len >= sizeof buf) break;
        }
        acm_log(m, ACM_ERROR, "logStatusError",
                "initialisation failed at t = %g: no consistent start point found (Newton on "
                "%d iteration variables, residual %.3g). Equations with the largest "
                "residuals:%s", m->t, n, nr, buf);
        return ACM_ERROR;
    }
    if (M->nred && check_redundant) {
        double *r = m->tmp;
        double scale = 1 + inf_norm(m->zi, n);
        if (ini_fn(m, ACM_F_INIRED, m->zi, r, NULL)) return ACM_ERROR;
        for (k = 0; k < M->nred; k++)
            if (!(fabs(r[k]) <= 1e-8 * scale)) {
                acm_log(m, ACM_ERROR, "logStatusError",
                        "the initial conditions are inconsistent: this initial equation is "
                        "redundant and does not hold at the start point found: %s "
                        "(residual %.4g)", M->ini_red_text[k], r[k]);
                return ACM_ERROR;
            }
    }
    if (ini_fn(m, ACM_F_INIPT, m->zi, m->x, m->z)) return ACM_ERROR;
    return ACM_OK;
}

/* the initialisation of Simulator.run: fixed point of the discrete values around the
 * solution of the initial system, then the initial system once more with initial() false */
int acm_initialize(acm_inst *m)
{
    const acm_model_t *M = m->M;
    int it, k, have_prev = 0;
    if (acm_update_parameters(m)) return ACM_ERROR;
    /* discrete start values; inputs keep the values that were set */
    for (k = 0; k < M->nd; k++) {
        if (M->d_kind[k] == ACM_D_INPUT) continue;
        m->d[k] = M->d_start_idx[k] >= 0 ? m->start[M->d_start_idx[k]] : M->d_start[k];
    }
    m->d[M->d_lambda] = 1.0;
    if (M->nlookup && update_lookups(m, m->d)) return ACM_ERROR;
    m->d[M->d_initial] = 1.0;
    for (it = 0; it < ACM_MAX_EVENT_ITERATIONS; it++) {
        int reinit;
        const char *term;
        if (ini_solve(m, 0)) return ACM_ERROR;
        if (event_iteration(m, 1, &reinit, &term)) return ACM_ERROR;
        if (have_prev) {
            int same = 1;
            for (k = 0; k < M->nd; k++)
                if (!(m->d[k] == m->dprev[k])) { same = 0; break; }
            if (same) break;
        }
        memcpy(m->dprev, m->d, sizeof(double) * (size_t)M->nd);
        have_prev = 1;
    }
    m->d[M->d_initial] = 0.0;
    if (ini_solve(m, 1)) return ACM_ERROR;
    m->z_valid = 1;
    m->out_valid = m->xdot_valid = 0;
    m->initialized = 1;
    m->params_dirty = m->inputs_dirty = 0;
    m->skip_event_iteration = 1;
    if (acm_check_asserts(m)) return ACM_ERROR;
    return ACM_OK;
}

/* --- outputs ----------------------------------------------------------------------------- */

int acm_outputs(acm_inst *m)
{
    if (m->out_valid) return ACM_OK;
    if (acm_solve_alg(m)) return ACM_ERROR;
    if (run_fn(m, ACM_F_OUT, m->t, m->x, m->z, m->d, m->out)) return ACM_ERROR;
    m->out_valid = 1;
    return ACM_OK;
}

int acm_derivatives(acm_inst *m)
{
    if (m->xdot_valid) return ACM_OK;
    if (acm_solve_alg(m)) return ACM_ERROR;
    if (run_fn(m, ACM_F_ODE, m->t, m->x, m->z, m->d, m->xdot)) return ACM_ERROR;
    m->xdot_valid = 1;
    return ACM_OK;
}

int acm_event_indicators(acm_inst *m, double *out, size_t n)
{
    const acm_model_t *M = m->M;
    size_t k;
    if (n > (size_t)M->nev) {
        acm_log(m, ACM_ERROR, "logStatusError", "%u event indicators requested, the model has %d",
                (unsigned)n, M->nev);
        return ACM_ERROR;
    }
    if (acm_solve_alg(m)) return ACM_ERROR;
    if (run_fn(m, ACM_F_CROSS, m->t, m->x, m->z, m->d, m->cross)) return ACM_ERROR;
    /* An importer locates the zero of an indicator and calls the event iteration there,
     * where the relation is evaluated literally. At g == 0 exactly, a strict relation g > 0
     * has not changed yet, and the importer would not see the zero again. So the indicator
     * is offset by eps towards the side the relation changes to: g - eps while the relation
     * is false (the zero is where g = eps, the relation true), g + eps while it is true; eps
     * is 1e-12 of the magnitude of the relation's sides (a hysteresis of that width). */
    for (k = 0; k < n; k++) {
        int c = M->ev_cross[k];
        double g = m->cross[c], scale = m->cross[M->ncross + c];
        double eps = 1e-12 * (1.0 + (isfinite(scale) ? scale : 0.0));
        out[k] = m->d[M->cond_d[c]] > 0.5 ? g + eps : g - eps;
    }
    return ACM_OK;
}

/* 1 if a state-dependent relation's literal value differs from its frozen value */
int acm_state_mismatch(acm_inst *m, double t, const double *x, const double *z)
{
    const acm_model_t *M = m->M;
    int k;
    if (!M->nev) return 0;
    if (run_fn(m, ACM_F_CROSS, t, x, z, m->d, m->cross)) return -1;
    for (k = 0; k < M->nev; k++) {
        int c = M->ev_cross[k];
        double g = m->cross[c];
        int lit = M->cross_strict[c] ? (g > 0) : (g >= 0);
        int frozen = m->d[M->cond_d[c]] > 0.5;
        if (lit != frozen) return 1;
    }
    return 0;
}

int acm_check_asserts(acm_inst *m)
{
    const acm_model_t *M = m->M;
    int k;
    if (!M->nassert) return ACM_OK;
    if (acm_solve_alg(m)) return ACM_ERROR;
    if (run_fn(m, ACM_F_ASSERT, m->t, m->x, m->z, m->d, m->tmp)) return ACM_ERROR;
    for (k = 0; k < M->nassert; k++)
        if (!(m->tmp[k] > 0.5)) {
            if (M->assert_level[k]) {        /* level warning: reported once, run goes on */
                if (!m->assert_warned[k])
                    acm_log(m, ACM_WARNING, "logStatusWarning", "t = %.10g: assertion "
                            "(level warning) failed: %s", m->t, M->assert_text[k]);
                m->assert_warned[k] = 1;
                continue;
            }
            acm_log(m, ACM_ERROR, "logStatusError", "t = %.10g: assertion failed: %s", m->t,
                    M->assert_text[k]);
            return ACM_ERROR;
        }
    return ACM_OK;
}

/* --- co-simulation step ------------------------------------------------------------------- */

int acm_do_step(acm_inst *m, double tc, double h, int *terminate)
{
    double t_end, scale, t_last_event = NAN;
    int same_time_events = 0;
    *terminate = 0;
    if (!(h >= 0) || !isfinite(h)) {
        acm_log(m, ACM_ERROR, "logStatusError", "communication step size %g is invalid", h);
        return ACM_ERROR;
    }
    if (!(fabs(tc - m->t) <= 1e-9 * dmax(1.0, fabs(m->t)))) {
        acm_log(m, ACM_ERROR, "logStatusError",
                "currentCommunicationPoint = %.17g differs from the FMU's time %.17g", tc, m->t);
        return ACM_ERROR;
    }
    if (m->terminated) {
        acm_log(m, ACM_ERROR, "logStatusError", "the model has terminated at t = %.10g",
                m->last_successful_time);
        return ACM_ERROR;
    }
    t_end = m->t + h;
    scale = dmax(1.0, fabs(t_end));
    if (m->params_dirty || m->inputs_dirty || !m->p_valid) {
        int changed, term;
        if (acm_event_update(m, &changed, &term)) return ACM_ERROR;
        acm_integ_reset(m);
        if (term) { *terminate = 1; m->last_successful_time = m->t; return ACM_OK; }
    }
    if (acm_solve_alg(m)) return ACM_ERROR;
    while (m->t < t_end) {
        double te = acm_next_time_event(m), target;
        int time_event = 0, state_event = 0;
        if (m->t == t_last_event) {
            if (++same_time_events > 1000) {
                acm_log(m, ACM_ERROR, "logStatusError", "t = %.12g: more than 1000 events at "
                        "the same instant (the conditions chatter)", m->t);
                return ACM_ERROR;
            }
        } else {
            same_time_events = 0;
        }
        if (te <= t_end + 1e-13 * scale) { target = te < t_end ? te : t_end; time_event = 1; }
        else target = t_end;
        if (acm_integ_advance(m, target, &state_event)) {
            m->last_successful_time = m->t;
            return ACM_ERROR;
        }
        if (state_event || time_event) {
            int changed, term;
            if (time_event && !state_event) m->t = target;
            if (m->logging_on)
                acm_log(m, ACM_OK, "logEvents", "t = %.12g: %s event", m->t,
                        state_event ? "state" : "time");
            if (acm_event_update(m, &changed, &term)) {
                m->last_successful_time = m->t;
                return ACM_ERROR;
            }
            t_last_event = m->t;
            acm_integ_reset(m);
            if (term) {
                *terminate = 1;
                m->last_successful_time = m->t;
                return ACM_OK;
            }
        }
        if (!state_event && target == t_end) break;
    }
    m->t = t_end;
    m->last_successful_time = t_end;
    acm_invalidate(m);
    m->z_valid = 1;   /* the integrator leaves z consistent with x at t_end */
    if (acm_check_asserts(m)) return ACM_ERROR;
    return ACM_OK;
}

/* --- directional derivatives ------------------------------------------------------------ */

/* ACM_F_DD at the current point in the direction (sx, su, sz): o0 = [d ode; d outputs],
 * o1 = d alg */
static int dd_call(acm_inst *m, const double *sx, const double *su, const double *sz,
                   double *o0, double *o1)
{
    const double *a[8];
    double *r[2];
    double t = m->t;
    a[0] = m->x; a[1] = m->z; a[2] = m->p; a[3] = m->d; a[4] = &t;
    a[5] = sx; a[6] = su; a[7] = sz;
    r[0] = o0; r[1] = o1;
    return acm_call(m, ACM_F_DD, a, 8, r, 2);
}

/* sensitivity = J seed, J the partial derivatives of the unknowns (state derivatives,
 * outputs) with respect to the knowns (states, continuous Real inputs) at the current point.
 * The iteration variables z of the torn loops depend on x and u through 0 = g(x, u, z):
 * dz = -g_z^-1 (g_x dx + g_u du) (implicit function theorem, LU of g_z), then
 * d f = f_x dx + f_u du + f_z dz, all products exact (CasADi forward mode). */
int acm_directional_derivative(acm_inst *m, const char *fn, const unsigned *unknown,
                               size_t n_unknown, const unsigned *known, size_t n_known,
                               const double *seed, double *sensitivity)
{
    const acm_model_t *M = m->M;
    int nx = M->nx, nz = M->nz, nu = M->nu, k;
    double *sx = m->ddw, *su = sx + nx, *sz = su + nu, *o0 = sz + nz, *o1 = o0 + nx + M->ny;
    size_t i;
    if (m->state == ACM_S_INSTANTIATED || m->state == ACM_S_INIT) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: directional derivatives are provided "
                "after the initialisation (Event, Continuous-Time or Step Mode), not in %s",
                fn, acm_state_name(m->state));
        return ACM_ERROR;
    }
    if (m->state == ACM_S_ERROR) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: the FMU is in the error state after a "
                "failure", fn);
        return ACM_ERROR;
    }
    if ((n_unknown && (!unknown || !sensitivity)) || (n_known && (!known || !seed))) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: NULL value reference, seed or "
                "sensitivity array", fn);
        return ACM_ERROR;
    }
    for (k = 0; k < nx; k++) sx[k] = 0.0;
    for (k = 0; k < nu; k++) su[k] = 0.0;
    for (k = 0; k < nz; k++) sz[k] = 0.0;
    for (i = 0; i < n_known; i++) {
        unsigned r = known[i];
        if (r >= (unsigned)M->nvr) {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: invalid value reference %u of a known "
                    "(the model has %d)", fn, r, M->nvr);
            return ACM_ERROR;
        }
        if (!isfinite(seed[i])) {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: the seed %g of %s is not finite", fn,
                    seed[i], M->vr_name[r]);
            return ACM_ERROR;
        }
        if (M->vr_state[r] >= 0) sx[M->vr_state[r]] += seed[i];
        else if (M->vr_u[r] >= 0) su[M->vr_u[r]] += seed[i];
        else {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: %s (value reference %u) is not a "
                    "known of the directional derivatives (a continuous state or a Real "
                    "input)", fn, M->vr_name[r], r);
            return ACM_ERROR;
        }
    }
    for (i = 0; i < n_unknown; i++) {
        unsigned r = unknown[i];
        if (r >= (unsigned)M->nvr) {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: invalid value reference %u of an "
                    "unknown (the model has %d)", fn, r, M->nvr);
            return ACM_ERROR;
        }
        if (M->vr_der[r] < 0 && M->vr_output[r] < 0) {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: %s (value reference %u) is not an "
                    "unknown of the directional derivatives (a state derivative or an "
                    "output)", fn, M->vr_name[r], r);
            return ACM_ERROR;
        }
    }
    if (acm_solve_alg(m)) return ACM_ERROR;
    if (nz) {
        double *J = m->Ji;
        const double *a[5];
        double *res[1];
        double t = m->t;
        if (dd_call(m, sx, su, sz, o0, o1)) return ACM_ERROR;
        a[0] = m->x; a[1] = m->z; a[2] = m->p; a[3] = m->d; a[4] = &t;
        res[0] = J;
        if (acm_call(m, ACM_F_ALGZ, a, 5, res, 1)) return ACM_ERROR;
        if (acm_lu(nz, J, m->piv)) {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: t = %.10g: the Jacobian of the "
                    "algebraic loop (iteration variable %s, ...) is singular", fn, m->t,
                    M->z_name[0]);
            return ACM_ERROR;
        }
        for (k = 0; k < nz; k++) sz[k] = -o1[k];
        acm_lu_solve(nz, J, m->piv, sz);
    }
    if (dd_call(m, sx, su, sz, o0, o1)) return ACM_ERROR;
    for (i = 0; i < n_unknown; i++) {
        unsigned r = unknown[i];
        sensitivity[i] = M->vr_der[r] >= 0 ? o0[M->vr_der[r]] : o0[nx + M->vr_output[r]];
    }
    return ACM_OK;
}

/* --- value access ------------------------------------------------------------------------ */

static const char *type_name(int t)
{
    return t == ACM_T_REAL ? "Real" : t == ACM_T_BOOL ? "Boolean" :
           t == ACM_T_INT ? "Integer" : "String";
}

static int check_vr(acm_inst *m, unsigned vr, int expect_type)
{
    const acm_model_t *M = m->M;
    if (vr >= (unsigned)M->nvr) {
        acm_log(m, ACM_ERROR, "logStatusError", "invalid value reference %u (the model has %d)",
                vr, M->nvr);
        return ACM_ERROR;
    }
    if (M->vr_type[vr] != expect_type) {
        acm_log(m, ACM_ERROR, "logStatusError", "variable %s (value reference %u) is %s, not %s",
                M->vr_name[vr], vr, type_name(M->vr_type[vr]), type_name(expect_type));
        return ACM_ERROR;
    }
    return ACM_OK;
}

int acm_get_real(acm_inst *m, const unsigned *vr, size_t n, double *v, int expect_type)
{
    const acm_model_t *M = m->M;
    size_t i;
    if (n > 0 && (!vr || !v)) {
        acm_log(m, ACM_ERROR, "logStatusError", "NULL value reference or value array");
        return ACM_ERROR;
    }
    for (i = 0; i < n; i++) {
        unsigned r = vr[i];
        int idx;
        if (check_vr(m, r, expect_type)) return ACM_ERROR;
        idx = M->vr_index[r];
        switch (M->vr_kind[r]) {
        case ACM_VK_TIME: v[i] = m->t; break;
        case ACM_VK_PARAM: v[i] = m->pi[idx]; break;
        case ACM_VK_CPARAM:
            if (!m->p_valid && bind_parameters(m)) return ACM_ERROR;
            v[i] = m->p[idx];
            break;
        case ACM_VK_VAR:
            if (m->state == ACM_S_INSTANTIATED || (m->state == ACM_S_INIT && !m->initialized)) {
                if (M->vr_input_d[r] >= 0) { v[i] = m->d[M->vr_input_d[r]]; break; }
                if (M->vr_start[r] >= 0) { v[i] = m->start[M->vr_start[r]]; break; }
                if (m->state == ACM_S_INSTANTIATED) {
                    acm_log(m, ACM_ERROR, "logStatusError",
                            "%s is computed by the initialisation: not available before "
                            "Initialization Mode", M->vr_name[r]);
                    return ACM_ERROR;
                }
                if (acm_initialize(m)) return ACM_ERROR;
            }
            if (acm_outputs(m)) return ACM_ERROR;
            v[i] = m->out[idx];
            break;
        case ACM_VK_EVIND:
            if (m->state == ACM_S_INSTANTIATED) {
                acm_log(m, ACM_ERROR, "logStatusError", "event indicators are not available "
                        "before Initialization Mode");
                return ACM_ERROR;
            }
            if (m->state == ACM_S_INIT && !m->initialized && acm_initialize(m)) return ACM_ERROR;
            if (acm_event_indicators(m, m->ev, (size_t)M->nev)) return ACM_ERROR;
            v[i] = m->ev[idx];
            break;
        case ACM_VK_CONST:
            v[i] = M->const_value[idx];
            break;
        default:
            acm_log(m, ACM_ERROR, "logStatusError", "value reference %u has no value", r);
            return ACM_ERROR;
        }
    }
    return ACM_OK;
}

int acm_get_string(acm_inst *m, const unsigned *vr, size_t n, const char **v)
{
    const acm_model_t *M = m->M;
    size_t i;
    if (n > 0 && (!vr || !v)) {
        acm_log(m, ACM_ERROR, "logStatusError", "NULL value reference or value array");
        return ACM_ERROR;
    }
    for (i = 0; i < n; i++) {
        if (check_vr(m, vr[i], ACM_T_STRING)) return ACM_ERROR;
        v[i] = M->const_string[M->vr_index[vr[i]]];
    }
    return ACM_OK;
}

int acm_set_real(acm_inst *m, const unsigned *vr, size_t n, const double *v, int expect_type)
{
    const acm_model_t *M = m->M;
    size_t i;
    int before_init = m->state == ACM_S_INSTANTIATED || m->state == ACM_S_INIT;
    if (n > 0 && (!vr || !v)) {
        acm_log(m, ACM_ERROR, "logStatusError", "NULL value reference or value array");
        return ACM_ERROR;
    }
    for (i = 0; i < n; i++) {
        unsigned r = vr[i];
        int idx;
        if (check_vr(m, r, expect_type)) return ACM_ERROR;
        idx = M->vr_index[r];
        if (!isfinite(v[i])) {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: the value %g is not finite",
                    M->vr_name[r], v[i]);
            return ACM_ERROR;
        }
        switch (M->vr_kind[r]) {
        case ACM_VK_PARAM: {
            int tun = M->pi_tunable[idx];
            double old = m->pi[idx];
            if (tun < 0) {
                acm_log(m, ACM_ERROR, "logStatusError", "%s is a constant of the model (it "
                        "influences no equation) and cannot be set", M->vr_name[r]);
                return ACM_ERROR;
            }
            if (!before_init) {
                int ok_mode = m->is_cs ? m->state == ACM_S_STEP : m->state == ACM_S_EVENT;
                if (!tun) {
                    acm_log(m, ACM_ERROR, "logStatusError",
                            "parameter %s has variability 'fixed' (it enters the "
                            "initialisation): it can only be set before or during "
                            "Initialization Mode", M->vr_name[r]);
                    return ACM_ERROR;
                }
                if (!ok_mode) {
                    acm_log(m, ACM_ERROR, "logStatusError",
                            "tunable parameter %s can only be changed in %s, not in %s",
                            M->vr_name[r], m->is_cs ? "Step Mode" : "Event Mode",
                            acm_state_name(m->state));
                    return ACM_ERROR;
                }
            }
            if (old == v[i]) break;
            m->pi[idx] = v[i];
            m->p_valid = 0;
            if (before_init) m->initialized = 0;
            else m->params_dirty = 1;
            acm_invalidate(m);
            break;
        }
        case ACM_VK_VAR:
            if (M->vr_input_d[r] >= 0) {
                int k = M->vr_input_d[r];
                if (m->d[k] != v[i]) {
                    m->d[k] = v[i];
                    if (before_init) m->initialized = 0;
                    else m->inputs_dirty = 1;
                    acm_invalidate(m);
                }
                break;
            }
            if (M->vr_start[r] >= 0 && before_init) {
                m->start[M->vr_start[r]] = v[i];
                m->initialized = 0;
                acm_invalidate(m);
                break;
            }
            if (M->vr_start[r] >= 0)
                acm_log(m, ACM_ERROR, "logStatusError", "the start value of %s can only be set "
                        "before or during Initialization Mode", M->vr_name[r]);
            else
                acm_log(m, ACM_ERROR, "logStatusError", "%s is computed by the model and "
                        "cannot be set", M->vr_name[r]);
            return ACM_ERROR;
        case ACM_VK_TIME:
            acm_log(m, ACM_ERROR, "logStatusError", "time cannot be set through its value "
                    "reference (use the SetTime function)");
            return ACM_ERROR;
        case ACM_VK_CONST:
            acm_log(m, ACM_ERROR, "logStatusError", "%s is a structural parameter: a constant "
                    "of the FMU (export the model again with another value)", M->vr_name[r]);
            return ACM_ERROR;
        default:
            acm_log(m, ACM_ERROR, "logStatusError", "%s is computed by the model and cannot be "
                    "set", M->vr_name[r]);
            return ACM_ERROR;
        }
    }
    return ACM_OK;
}

/* --- FMU state ---------------------------------------------------------------------------- */

#define ACM_STATE_HEADER 16

size_t acm_state_size(const acm_inst *m)
{
    const acm_model_t *M = m->M;
    return (size_t)(ACM_STATE_HEADER + M->nx + M->nz + M->npi + M->np + M->nd + M->nstart);
}

void acm_state_save(const acm_inst *m, double *b)
{
    const acm_model_t *M = m->M;
    double *q = b + ACM_STATE_HEADER;
    b[0] = (double)ACM_MAGIC;
    b[1] = m->t; b[2] = m->t_start; b[3] = m->t_stop; b[4] = m->stop_defined;
    b[5] = m->tol; b[6] = m->tol_defined; b[7] = m->state; b[8] = m->initialized;
    b[9] = m->terminated; b[10] = m->last_successful_time; b[11] = m->skip_event_iteration;
    b[12] = m->params_dirty; b[13] = m->inputs_dirty;
    b[14] = m->is_cs ? m->integ.H : 0; b[15] = m->is_cs ? m->integ.kopt : 0;
    memcpy(q, m->x, sizeof(double) * (size_t)M->nx); q += M->nx;
    memcpy(q, m->z, sizeof(double) * (size_t)M->nz); q += M->nz;
    memcpy(q, m->pi, sizeof(double) * (size_t)M->npi); q += M->npi;
    memcpy(q, m->p, sizeof(double) * (size_t)M->np); q += M->np;
    memcpy(q, m->d, sizeof(double) * (size_t)M->nd); q += M->nd;
    memcpy(q, m->start, sizeof(double) * (size_t)M->nstart);
}

void acm_state_restore(acm_inst *m, const double *b)
{
    const acm_model_t *M = m->M;
    const double *q = b + ACM_STATE_HEADER;
    m->t = b[1]; m->t_start = b[2]; m->t_stop = b[3]; m->stop_defined = (int)b[4];
    m->tol = b[5]; m->tol_defined = (int)b[6]; m->state = (int)b[7];
    m->initialized = (int)b[8]; m->terminated = (int)b[9]; m->last_successful_time = b[10];
    m->skip_event_iteration = (int)b[11]; m->params_dirty = (int)b[12];
    m->inputs_dirty = (int)b[13];
    memcpy(m->x, q, sizeof(double) * (size_t)M->nx); q += M->nx;
    memcpy(m->z, q, sizeof(double) * (size_t)M->nz); q += M->nz;
    memcpy(m->pi, q, sizeof(double) * (size_t)M->npi); q += M->npi;
    memcpy(m->p, q, sizeof(double) * (size_t)M->np); q += M->np;
    memcpy(m->d, q, sizeof(double) * (size_t)M->nd); q += M->nd;
    memcpy(m->start, q, sizeof(double) * (size_t)M->nstart);
    m->p_valid = 1;
    m->z_valid = 1;
    m->out_valid = m->xdot_valid = 0;
    {
        int l;
        for (l = 0; l < M->nlookup; l++)
            m->lk_active[l] = lookup_piece(M, l, m->t + 1e-12 * dmax(1.0, fabs(m->t)));
    }
    if (m->is_cs) {
        acm_integ_reset(m);
        if (b[14] > 0) m->integ.H = b[14];
        if (b[15] >= 2) m->integ.kopt = (int)b[15];
    }
}
