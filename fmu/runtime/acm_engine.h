/* acausal FMU runtime: the model engine shared by the FMI 2 and FMI 3 wrappers.
 *
 * It reproduces the in-process solver of acausal (acausal/solver): initialisation by a
 * damped Newton method on the tearing variables of the initial system (homotopy sweep as
 * fallback), the fixed-point event iteration (conditions, discrete equations, when-clauses
 * with reinit and terminate, pre() values), time events from relations affine in time,
 * state events from crossing functions, conditions frozen between events, and a damped
 * Newton method for the algebraic iteration variables z of the torn loops.
 * For co-simulation it adds an embedded stiff integrator (acm_integrator.c).
 */
#ifndef ACM_ENGINE_H
#define ACM_ENGINE_H

#include <stddef.h>
#include "acm_model.h"

#define ACM_MAGIC 0x61636d31u
#define ACM_MAX_EVENT_ITERATIONS 50

/* status codes (the same numbers as fmi2Status / fmi3Status) */
enum { ACM_OK = 0, ACM_WARNING = 1, ACM_DISCARD = 2, ACM_ERROR = 3, ACM_FATAL = 4 };

/* interface states (FMI 2 and FMI 3 share these) */
enum { ACM_S_INSTANTIATED, ACM_S_INIT, ACM_S_EVENT, ACM_S_CONT, ACM_S_STEP,
       ACM_S_TERMINATED, ACM_S_ERROR };

struct acm_inst;
typedef void (*acm_logfn)(struct acm_inst *m, int status, const char *category,
                          const char *message);

typedef struct {
    int n, kmax, kopt;
    double H;                   /* proposed step */
    int fresh;                  /* no step taken since the last reset */
    int gz_valid;               /* Gz holds the LU factors of g_z of this step */
    double *J, *A, *T, *y, *del, *del0, *f0, *f1, *x1, *scal, *rhs, *S, *Gz, *zs, *z1;
    double Hw[16], Aw[16];
    int *piv, *pivz;
    long steps, rejected, fevals, jacs;
} acm_integ;

typedef struct acm_inst {
    unsigned magic;
    int fmi_version;            /* 2 or 3 */
    int is_cs;                  /* co-simulation */
    char *name;
    acm_logfn log;
    void *env;                  /* importer's environment pointer */
    void *cb;                   /* FMI-specific callback data */
    void *(*calloc_fn)(size_t, size_t);
    void (*free_fn)(void *);
    int logging_on;
    int state;
    const acm_model_t *M;

    double t, t_start, t_stop, tol;
    int stop_defined, tol_defined;

    double *x, *z, *pi, *p, *d, *start, *out, *xdot, *ev, *guard;
    double *dnew, *dprev, *vals, *tmp, *tmp2, *cross, *dcross, *zi, *zi_try, *ri, *ri_try,
           *Ji, *x_save, *z_save, *lit, *ddw;
    int *piv, *assert_warned, *lk_active;
    /* CasADi work */
    const double **arg;
    double **res;
    acm_int *iw;
    double *w;

    int out_valid, xdot_valid, z_valid, p_valid, initialized, skip_event_iteration;
    int params_dirty;           /* a tunable parameter changed since the last event */
    int inputs_dirty;
    int terminated;
    double last_successful_time;
    int failed;
    int early_return_allowed;   /* FMI 3 Co-Simulation */

    acm_integ integ;
    long n_events;
} acm_inst;

/* lifecycle */
acm_inst *acm_new(const char *name, int fmi_version, int is_cs, acm_logfn log, void *env,
                  void *cb, void *(*calloc_fn)(size_t, size_t), void (*free_fn)(void *),
                  int logging_on);
void acm_free(acm_inst *m);
void acm_reset(acm_inst *m);
int acm_valid(const acm_inst *m);

void acm_log(acm_inst *m, int status, const char *category, const char *fmt, ...);
const char *acm_state_name(int state);

/* computations; each returns an ACM_ status and logs its errors */
int acm_update_parameters(acm_inst *m);
int acm_initialize(acm_inst *m);
int acm_solve_alg(acm_inst *m);
int acm_outputs(acm_inst *m);
int acm_derivatives(acm_inst *m);
int acm_event_indicators(acm_inst *m, double *out, size_t n);
int acm_event_update(acm_inst *m, int *values_changed, int *terminate);
double acm_next_time_event(acm_inst *m);
int acm_check_asserts(acm_inst *m);
int acm_do_step(acm_inst *m, double tc, double h, int *terminate);
void acm_invalidate(acm_inst *m);

/* directional derivatives of state derivatives and outputs (unknowns) with respect to
 * states and continuous inputs (knowns), z of the torn loops eliminated */
int acm_directional_derivative(acm_inst *m, const char *fn, const unsigned *unknown,
                               size_t n_unknown, const unsigned *known, size_t n_known,
                               const double *seed, double *sensitivity);

/* value access by value reference (type checked) */
int acm_get_real(acm_inst *m, const unsigned *vr, size_t n, double *v, int expect_type);
int acm_set_real(acm_inst *m, const unsigned *vr, size_t n, const double *v, int expect_type);
int acm_get_string(acm_inst *m, const unsigned *vr, size_t n, const char **v);

/* FMU state (copy of everything that evolves) */
size_t acm_state_size(const acm_inst *m);
void acm_state_save(const acm_inst *m, double *buf);
void acm_state_restore(acm_inst *m, const double *buf);

/* integrator (acm_integrator.c) */
int acm_integ_alloc(acm_inst *m);
void acm_integ_reset(acm_inst *m);
int acm_integ_advance(acm_inst *m, double t_target, int *event);

/* helpers shared with the integrator */
int acm_call(acm_inst *m, int fn, const double **args, int nargs, double **res, int nres);
int acm_rhs(acm_inst *m, double t, const double *x, double *z, double *f);
int acm_jacobian(acm_inst *m, double t, const double *x, const double *z, double *J);
int acm_state_mismatch(acm_inst *m, double t, const double *x, const double *z);
int acm_lu(int n, double *A, int *piv);
void acm_lu_solve(int n, const double *A, const int *piv, double *b);

#endif
