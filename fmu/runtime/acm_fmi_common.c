/* acausal FMU runtime: the part of the FMI interface that FMI 2 and FMI 3 share.
 *
 * The FMU's binary holds the engine (acm_engine.c, acm_integrator.c, acm_linalg.c), this
 * file and one wrapper: acm_fmi2.c or acm_fmi3.c. The FMI functions of both versions do
 * much the same on the engine; that common work is here, once, and the wrappers call it.
 *
 * What lives here (see acm_fmi_common.h for the conventions: an fn name for the messages,
 * ACM_ statuses, no interface-state checks):
 *  - instances: finding the instance behind a handle, the token check, creation with a copy
 *    of the importer's callbacks and teardown, the interface-state check and its message;
 *  - the experiment setup (tolerance, start/stop time) and leaving the initialisation mode;
 *  - values by value reference: Real/Float64, Integer/Int32 and Boolean arrays, the one
 *    helper converting each FMI array type (ACM_VALUES_*), and the refusal to set a String;
 *  - Model Exchange: the event iteration of fmi2NewDiscreteStates/fmi3UpdateDiscreteStates,
 *    setting time, continuous states and their derivatives, event indicators, nominals;
 *  - Co-Simulation: the step of doStep;
 *  - FMU state: get/set/free, serialisation (one blob format for both versions).
 *
 * What stays in each wrapper:
 *  - the FMI types and the exported functions with their signatures, each of which finds
 *    the instance and checks the interface state (the version's GET/CHECK macros and its
 *    masks of allowed states), calls in here and maps the status (done());
 *  - the logger (FMI 2 passes the message as a format string, FMI 3 as text), the
 *    instantiation (FMI 2: fmuType, the importer's allocator; FMI 3: one function per
 *    interface type, Co-Simulation options) and its messages before an instance exists;
 *  - acm_fmi2.c: fmi2SetupExperiment as its own call, the status getters of Co-Simulation,
 *    fmi2EventInfo, the input/output derivatives that the FMU does not provide;
 *  - acm_fmi3.c: the array-size checks of the get/set functions (nValues), the getters and
 *    setters of the types the model never has, Binary, clocks, configuration mode,
 *    Scheduled Execution, variable dependencies, adjoint derivatives (all refused),
 *    fmi3DoStep's early return and lastSuccessfulTime.
 */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "acm_fmi_common.h"

/* --- instances ------------------------------------------------------------------------------ */

acm_inst *acm_fmi_instance(void *handle, int fmi_version)
{
    acm_inst *m = (acm_inst *)handle;
    if (!acm_valid(m) || m->fmi_version != fmi_version) return NULL;
    return m;
}

int acm_fmi_token_matches(const char *token)
{
    return token && strcmp(token, acm_model.token) == 0;
}

acm_inst *acm_fmi_new(const char *name, int fmi_version, int is_cs, acm_logfn log, void *env,
                      const void *callbacks, size_t cb_size,
                      void *(*calloc_fn)(size_t, size_t), void (*free_fn)(void *),
                      int logging_on)
{
    acm_inst *m;
    void *cb = calloc_fn(1, cb_size);
    if (!cb) return NULL;
    memcpy(cb, callbacks, cb_size);
    m = acm_new(name, fmi_version, is_cs, log, env, cb, calloc_fn, free_fn, logging_on);
    if (!m) free_fn(cb);
    return m;
}

void acm_fmi_free_instance(acm_inst *m)
{
    void (*free_fn)(void *) = m->free_fn;
    void *cb = m->cb;
    acm_free(m);
    free_fn(cb);
}

int acm_fmi_bad_state(acm_inst *m, const char *fn, unsigned allowed)
{
    if (allowed & ACM_S_BIT(m->state)) return 0;
    if (m->state == ACM_S_ERROR)
        acm_log(m, ACM_ERROR, "logStatusError", "%s: the FMU is in the error state after a "
                "failure; only fmi%dReset, fmi%dFreeInstance and getters are allowed", fn,
                m->fmi_version, m->fmi_version);
    else
        acm_log(m, ACM_ERROR, "logStatusError", "%s is not allowed in %s", fn,
                acm_state_name(m->state));
    return 1;
}

int acm_fmi_null_argument(acm_inst *m, const char *fn)
{
    acm_log(m, ACM_ERROR, "logStatusError", "%s: NULL argument", fn);
    return ACM_ERROR;
}

/* --- initialisation ------------------------------------------------------------------------- */

int acm_fmi_setup_experiment(acm_inst *m, const char *fn, int tolerance_defined,
                             double tolerance, double start_time, int stop_time_defined,
                             double stop_time)
{
    if (tolerance_defined && !(tolerance > 0 && tolerance < 1)) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: tolerance %g must be between 0 and 1",
                fn, tolerance);
        return ACM_ERROR;
    }
    if (!isfinite(start_time) || (stop_time_defined && !(stop_time >= start_time))) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: invalid start/stop time %g/%g", fn,
                start_time, stop_time);
        return ACM_ERROR;
    }
    m->tol_defined = tolerance_defined ? 1 : 0;
    if (tolerance_defined) m->tol = tolerance;
    m->t = m->t_start = start_time;
    m->stop_defined = stop_time_defined ? 1 : 0;
    m->t_stop = stop_time;
    return ACM_OK;
}

void acm_fmi_enter_initialization(acm_inst *m)
{
    m->state = ACM_S_INIT;
    m->initialized = 0;
}

int acm_fmi_exit_initialization(acm_inst *m)
{
    if (!m->initialized && acm_initialize(m)) return ACM_ERROR;
    m->state = m->is_cs ? ACM_S_STEP : ACM_S_EVENT;
    if (m->is_cs) acm_integ_reset(m);
    return ACM_OK;
}

/* --- values by value reference -------------------------------------------------------------- */

int acm_fmi_get_values(acm_inst *m, const unsigned *vr, size_t nvr, void *values, int kind)
{
    int type = kind == ACM_VALUES_INT ? ACM_T_INT : ACM_T_BOOL;
    size_t i;
    if (kind == ACM_VALUES_FLOAT64)
        return acm_get_real(m, vr, nvr, (double *)values, ACM_T_REAL);
    if (nvr > 0 && (!vr || !values)) {
        acm_log(m, ACM_ERROR, "logStatusError", "NULL value reference or value array");
        return ACM_ERROR;
    }
    /* one at a time: the engine keeps every value as a double */
    for (i = 0; i < nvr; i++) {
        double v;
        if (acm_get_real(m, vr + i, 1, &v, type)) return ACM_ERROR;
        switch (kind) {
        case ACM_VALUES_INT: ((int *)values)[i] = (int)lround(v); break;
        case ACM_VALUES_INT_BOOL: ((int *)values)[i] = v > 0.5 ? 1 : 0; break;
        default: ((bool *)values)[i] = v > 0.5; break;
        }
    }
    return ACM_OK;
}

int acm_fmi_set_values(acm_inst *m, const unsigned *vr, size_t nvr, const void *values,
                       int kind)
{
    int type = kind == ACM_VALUES_INT ? ACM_T_INT : ACM_T_BOOL;
    size_t i;
    if (kind == ACM_VALUES_FLOAT64)
        return acm_set_real(m, vr, nvr, (const double *)values, ACM_T_REAL);
    if (nvr > 0 && (!vr || !values)) {
        acm_log(m, ACM_ERROR, "logStatusError", "NULL value reference or value array");
        return ACM_ERROR;
    }
    for (i = 0; i < nvr; i++) {
        double v;
        switch (kind) {
        case ACM_VALUES_INT: v = (double)((const int *)values)[i]; break;
        case ACM_VALUES_INT_BOOL: v = ((const int *)values)[i] ? 1.0 : 0.0; break;
        default: v = ((const bool *)values)[i] ? 1.0 : 0.0; break;
        }
        if (acm_set_real(m, vr + i, 1, &v, type)) return ACM_ERROR;
    }
    return ACM_OK;
}

int acm_fmi_set_string(acm_inst *m, const unsigned *vr, size_t nvr)
{
    const char *dummy;
    if (nvr == 0) return ACM_OK;
    if (!vr || acm_get_string(m, vr, 1, &dummy)) return ACM_ERROR;
    acm_log(m, ACM_ERROR, "logStatusError", "%s is a structural parameter: a constant of the "
            "FMU", m->M->vr_name[vr[0]]);
    return ACM_ERROR;
}

/* --- Model Exchange ------------------------------------------------------------------------- */

int acm_fmi_update_discrete_states(acm_inst *m, int *values_changed, int *terminate,
                                   int *next_time_defined, double *next_time)
{
    int changed = 0, term = 0;
    double te;
    if (m->skip_event_iteration && !m->params_dirty && !m->inputs_dirty) {
        /* the initialisation has just done the event iteration at the start time */
        m->skip_event_iteration = 0;
    } else {
        m->skip_event_iteration = 0;
        if (acm_event_update(m, &changed, &term)) return ACM_ERROR;
    }
    te = acm_next_time_event(m);
    *values_changed = changed != 0;
    *terminate = term || m->terminated;
    *next_time_defined = isfinite(te) != 0;
    *next_time = isfinite(te) ? te : 0.0;
    return ACM_OK;
}

int acm_fmi_set_time(acm_inst *m, const char *fn, double time)
{
    if (!isfinite(time)) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: time %g is not finite", fn, time);
        return ACM_ERROR;
    }
    if (m->t != time) {
        m->t = time;
        acm_invalidate(m);
        /* before the initialisation (FMI 2 allows it there), the time is the start time */
        if (m->state == ACM_S_INSTANTIATED || m->state == ACM_S_INIT) {
            m->t_start = time;
            m->initialized = 0;
        }
    }
    return ACM_OK;
}

int acm_fmi_set_continuous_states(acm_inst *m, const char *fn, const double *x, size_t nx)
{
    size_t i;
    if (nx != (size_t)m->M->nx || (nx && !x)) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: %u states given, the model has %d", fn,
                (unsigned)nx, m->M->nx);
        return ACM_ERROR;
    }
    for (i = 0; i < nx; i++)
        if (!isfinite(x[i])) {
            acm_log(m, ACM_ERROR, "logStatusError", "%s: %s = %g is not finite", fn,
                    m->M->x_name[i], x[i]);
            return ACM_ERROR;
        }
    memcpy(m->x, x, nx * sizeof(double));
    acm_invalidate(m);
    return ACM_OK;
}

/* logs and returns nonzero unless the importer's array (values, n long) has the model's
 * number (expected) of what */
static int bad_count(acm_inst *m, const char *fn, const void *values, size_t n, int expected,
                     const char *what)
{
    if (n == (size_t)expected && (n == 0 || values)) return 0;
    acm_log(m, ACM_ERROR, "logStatusError", "%s: %u values requested, the model has %d %s", fn,
            (unsigned)n, expected, what);
    return 1;
}

/* getters in the initialisation mode initialise first */
static int ensure_init(acm_inst *m)
{
    if (m->state == ACM_S_INIT && !m->initialized) return acm_initialize(m);
    return ACM_OK;
}

int acm_fmi_get_continuous_states(acm_inst *m, const char *fn, double *x, size_t nx)
{
    if (bad_count(m, fn, x, nx, m->M->nx, "states") || ensure_init(m)) return ACM_ERROR;
    memcpy(x, m->x, nx * sizeof(double));
    return ACM_OK;
}

int acm_fmi_get_derivatives(acm_inst *m, const char *fn, double *dx, size_t nx)
{
    if (bad_count(m, fn, dx, nx, m->M->nx, "states") || ensure_init(m) || acm_derivatives(m))
        return ACM_ERROR;
    memcpy(dx, m->xdot, nx * sizeof(double));
    return ACM_OK;
}

int acm_fmi_get_event_indicators(acm_inst *m, const char *fn, double *ei, size_t ni)
{
    if (bad_count(m, fn, ei, ni, m->M->nev, "event indicators") || ensure_init(m))
        return ACM_ERROR;
    return acm_event_indicators(m, ei, ni);
}

int acm_fmi_get_nominals(acm_inst *m, const char *fn, double *nominals, size_t nx)
{
    size_t i;
    if (bad_count(m, fn, nominals, nx, m->M->nx, "states")) return ACM_ERROR;
    for (i = 0; i < nx; i++) nominals[i] = m->M->x_nominal[i];
    return ACM_OK;
}

/* --- Co-Simulation -------------------------------------------------------------------------- */

int acm_fmi_do_step(acm_inst *m, const char *fn, double current_time, double step_size,
                    int *terminate)
{
    int st;
    *terminate = 0;
    if (!m->is_cs) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: not a Co-Simulation instance", fn);
        return ACM_ERROR;
    }
    st = acm_do_step(m, current_time, step_size, terminate);
    if (st) return st;
    if (*terminate) m->terminated = 1;
    return ACM_OK;
}

/* --- FMU state ------------------------------------------------------------------------------ */

/* an FMU state: a copy of acm_state_save's vector (its first value is ACM_MAGIC); serialised
 * as n (a size_t) followed by the n doubles */
typedef struct { unsigned magic; size_t n; double v[1]; } state_blob;
#define BLOB_MAGIC 0x73746174u

static state_blob *blob_new(acm_inst *m, size_t n)
{
    state_blob *b = (state_blob *)m->calloc_fn(1, sizeof(state_blob) + n * sizeof(double));
    if (!b) return NULL;
    b->magic = BLOB_MAGIC;
    b->n = n;
    return b;
}

int acm_fmi_get_fmu_state(acm_inst *m, const char *fn, void **state)
{
    size_t n;
    state_blob *b;
    if (!state) return acm_fmi_null_argument(m, fn);
    n = acm_state_size(m);
    b = (state_blob *)(*state);
    if (!b || b->magic != BLOB_MAGIC || b->n != n) {
        b = blob_new(m, n);
        if (!b) return ACM_ERROR;
    }
    acm_state_save(m, b->v);
    *state = b;
    return ACM_OK;
}

int acm_fmi_set_fmu_state(acm_inst *m, const char *fn, void *state)
{
    state_blob *b = (state_blob *)state;
    if (!b || b->magic != BLOB_MAGIC || b->n != acm_state_size(m)) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: invalid FMU state", fn);
        return ACM_ERROR;
    }
    acm_state_restore(m, b->v);
    return ACM_OK;
}

void acm_fmi_free_fmu_state(acm_inst *m, void **state)
{
    if (!state) return;
    if (*state) {
        state_blob *b = (state_blob *)(*state);
        if (b->magic == BLOB_MAGIC) b->magic = 0;
        m->free_fn(b);
    }
    *state = NULL;
}

static int invalid_argument(acm_inst *m, const char *fn)
{
    acm_log(m, ACM_ERROR, "logStatusError", "%s: invalid argument", fn);
    return ACM_ERROR;
}

int acm_fmi_serialized_fmu_state_size(acm_inst *m, const char *fn, void *state, size_t *size)
{
    state_blob *b = (state_blob *)state;
    if (!b || b->magic != BLOB_MAGIC || !size) return invalid_argument(m, fn);
    *size = sizeof(size_t) + b->n * sizeof(double);
    return ACM_OK;
}

int acm_fmi_serialize_fmu_state(acm_inst *m, const char *fn, void *state, void *bytes,
                                size_t size)
{
    state_blob *b = (state_blob *)state;
    if (!b || b->magic != BLOB_MAGIC || !bytes || size < sizeof(size_t) + b->n * sizeof(double))
        return invalid_argument(m, fn);
    memcpy(bytes, &b->n, sizeof(size_t));
    memcpy((char *)bytes + sizeof(size_t), b->v, b->n * sizeof(double));
    return ACM_OK;
}

int acm_fmi_deserialize_fmu_state(acm_inst *m, const char *fn, const void *bytes, size_t size,
                                  void **state)
{
    size_t n;
    state_blob *b;
    if (!bytes || !state || size < sizeof(size_t)) return invalid_argument(m, fn);
    memcpy(&n, bytes, sizeof(size_t));
    if (n != acm_state_size(m) || size < sizeof(size_t) + n * sizeof(double)) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: the data is not a state of this FMU", fn);
        return ACM_ERROR;
    }
    b = blob_new(m, n);
    if (!b) return ACM_ERROR;
    memcpy(b->v, (const char *)bytes + sizeof(size_t), n * sizeof(double));
    if (b->v[0] != (double)ACM_MAGIC) {
        m->free_fn(b);
        acm_log(m, ACM_ERROR, "logStatusError", "%s: corrupt data", fn);
        return ACM_ERROR;
    }
    *state = b;
    return ACM_OK;
}
