/* acausal FMU runtime: the FMI 2.0 interface (Model Exchange and Co-Simulation).
 *
 * The types and signatures are declared here from the FMI 2.0.4 specification (section 2.1);
 * the standard's header files are not needed.
 */
#include <stdlib.h>
#include <string.h>
#include <stdio.h>
#include <math.h>
#include "acm_engine.h"

#define FMI2_EXPORT __attribute__((visibility("default")))

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime,
               fmi2Terminated } fmi2StatusKind;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status,
                                   fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);

typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
    fmi2Boolean newDiscreteStatesNeeded;
    fmi2Boolean terminateSimulation;
    fmi2Boolean nominalsOfContinuousStatesChanged;
    fmi2Boolean valuesOfContinuousStatesChanged;
    fmi2Boolean nextEventTimeDefined;
    fmi2Real nextEventTime;
} fmi2EventInfo;

#define fmi2True 1
#define fmi2False 0

/* --- helpers ------------------------------------------------------------------------------- */

static void logger2(acm_inst *m, int status, const char *category, const char *message)
{
    fmi2CallbackFunctions *cb = (fmi2CallbackFunctions *)m->cb;
    char buf[4200];
    size_t i, j = 0;
    if (!cb || !cb->logger) return;
    /* the logger treats the message as a format string: escape '%' */
    for (i = 0; message[i] && j < sizeof buf - 2; i++) {
        if (message[i] == '%') buf[j++] = '%';
        buf[j++] = message[i];
    }
    buf[j] = 0;
    cb->logger(m->env, m->name, (fmi2Status)status, category, buf);
}

static acm_inst *get(fmi2Component c, const char *fn)
{
    acm_inst *m = (acm_inst *)c;
    (void)fn;
    if (!acm_valid(m) || m->fmi_version != 2) return NULL;
    return m;
}

/* set the error state on errors */
static fmi2Status done(acm_inst *m, int status)
{
    if (status >= ACM_ERROR) m->state = ACM_S_ERROR;
    return (fmi2Status)status;
}

#define S_BIT(s) (1u << (s))
#define ANY_STATE 0xffffu
#define AFTER_INIT (S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT) | S_BIT(ACM_S_STEP) | \
                    S_BIT(ACM_S_TERMINATED))

/* check the interface state; logs and returns nonzero when the call is not allowed */
static int bad_state(acm_inst *m, const char *fn, unsigned allowed)
{
    if (allowed & S_BIT(m->state)) return 0;
    if (m->state == ACM_S_ERROR)
        acm_log(m, ACM_ERROR, "logStatusError", "%s: the FMU is in the error state after a "
                "failure; only fmi2Reset, fmi2FreeInstance and getters are allowed", fn);
    else
        acm_log(m, ACM_ERROR, "logStatusError", "%s is not allowed in %s", fn,
                acm_state_name(m->state));
    return 1;
}

#define GET(fn) acm_inst *m = get(c, fn); if (!m) return fmi2Error
#define CHECK(fn, allowed) GET(fn); if (bad_state(m, fn, allowed)) return done(m, ACM_ERROR)

/* --- common functions ------------------------------------------------------------------------ */

FMI2_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
FMI2_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn,
                                           size_t nCategories, const fmi2String categories[])
{
    GET("fmi2SetDebugLogging");
    (void)nCategories; (void)categories;
    m->logging_on = loggingOn ? 1 : 0;
    return fmi2OK;
}

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                                          fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                          const fmi2CallbackFunctions *functions,
                                          fmi2Boolean visible, fmi2Boolean loggingOn)
{
    void *(*al)(size_t, size_t) = calloc;
    void (*fr)(void *) = free;
    fmi2CallbackFunctions *cb;
    acm_inst *m;
    (void)fmuResourceLocation; (void)visible;
    if (!functions) return NULL;
    if (functions->allocateMemory && functions->freeMemory) {
        al = functions->allocateMemory;
        fr = functions->freeMemory;
    }
    if (!instanceName) instanceName = "";
    if (fmuType != fmi2ModelExchange && fmuType != fmi2CoSimulation) {
        if (functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error,
                              "logStatusError", "fmi2Instantiate: invalid fmuType");
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, acm_model.token) != 0) {
        if (functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error,
                              "logStatusError", "fmi2Instantiate: the GUID does not match "
                              "this FMU's modelDescription.xml");
        return NULL;
    }
    cb = (fmi2CallbackFunctions *)al(1, sizeof(fmi2CallbackFunctions));
    if (!cb) return NULL;
    *cb = *functions;
    m = acm_new(instanceName, 2, fmuType == fmi2CoSimulation, logger2,
                functions->componentEnvironment, cb, al, fr, loggingOn ? 1 : 0);
    if (!m) {
        fr(cb);
        if (functions->logger)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Error,
                              "logStatusError", "fmi2Instantiate: out of memory");
        return NULL;
    }
    return m;
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component c)
{
    acm_inst *m = get(c, "fmi2FreeInstance");
    void (*fr)(void *);
    void *cb;
    if (!m) return;
    fr = m->free_fn;
    cb = m->cb;
    acm_free(m);
    fr(cb);
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                                           fmi2Real tolerance, fmi2Real startTime,
                                           fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    CHECK("fmi2SetupExperiment", S_BIT(ACM_S_INSTANTIATED));
    if (toleranceDefined && !(tolerance > 0 && tolerance < 1)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2SetupExperiment: tolerance %g must be "
                "between 0 and 1", tolerance);
        return done(m, ACM_ERROR);
    }
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2SetupExperiment: invalid start/stop time "
                "%g/%g", startTime, stopTime);
        return done(m, ACM_ERROR);
    }
    m->tol_defined = toleranceDefined ? 1 : 0;
    if (toleranceDefined) m->tol = tolerance;
    m->t = m->t_start = startTime;
    m->stop_defined = stopTimeDefined ? 1 : 0;
    m->t_stop = stopTime;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    CHECK("fmi2EnterInitializationMode", S_BIT(ACM_S_INSTANTIATED));
    m->state = ACM_S_INIT;
    m->initialized = 0;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    CHECK("fmi2ExitInitializationMode", S_BIT(ACM_S_INIT));
    if (!m->initialized && acm_initialize(m)) return done(m, ACM_ERROR);
    m->state = m->is_cs ? ACM_S_STEP : ACM_S_EVENT;
    if (m->is_cs) acm_integ_reset(m);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    CHECK("fmi2Terminate", S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT) | S_BIT(ACM_S_STEP) |
                               S_BIT(ACM_S_INIT));
    m->state = ACM_S_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    GET("fmi2Reset");
    acm_reset(m);
    return fmi2OK;
}

/* --- values --------------------------------------------------------------------------------- */

#define GETTABLE (ANY_STATE & ~S_BIT(ACM_S_INSTANTIATED))
#define SETTABLE (S_BIT(ACM_S_INSTANTIATED) | S_BIT(ACM_S_INIT) | S_BIT(ACM_S_EVENT) | \
                  S_BIT(ACM_S_CONT) | S_BIT(ACM_S_STEP))

FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   fmi2Real value[])
{
    int st;
    GET("fmi2GetReal");
    st = acm_get_real(m, vr, nvr, value, ACM_T_REAL);
    return done(m, st);
}

static fmi2Status get_typed(acm_inst *m, const fmi2ValueReference vr[], size_t nvr, int *out,
                            int type)
{
    size_t i;
    if (nvr > 0 && (!vr || !out)) {
        acm_log(m, ACM_ERROR, "logStatusError", "NULL value reference or value array");
        return done(m, ACM_ERROR);
    }
    for (i = 0; i < nvr; i++) {
        double v;
        if (acm_get_real(m, vr + i, 1, &v, type)) return done(m, ACM_ERROR);
        out[i] = type == ACM_T_BOOL ? (v > 0.5 ? fmi2True : fmi2False) : (int)lround(v);
    }
    return fmi2OK;
}

static fmi2Status set_typed(acm_inst *m, const fmi2ValueReference vr[], size_t nvr,
                            const int *in, int type)
{
    size_t i;
    if (nvr > 0 && (!vr || !in)) {
        acm_log(m, ACM_ERROR, "logStatusError", "NULL value reference or value array");
        return done(m, ACM_ERROR);
    }
    for (i = 0; i < nvr; i++) {
        double v = type == ACM_T_BOOL ? (in[i] ? 1.0 : 0.0) : (double)in[i];
        if (acm_set_real(m, vr + i, 1, &v, type)) return done(m, ACM_ERROR);
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, fmi2Integer value[])
{
    GET("fmi2GetInteger");
    return get_typed(m, vr, nvr, value, ACM_T_INT);
}

FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, fmi2Boolean value[])
{
    GET("fmi2GetBoolean");
    return get_typed(m, vr, nvr, value, ACM_T_BOOL);
}

FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[],
                                     size_t nvr, fmi2String value[])
{
    GET("fmi2GetString");
    return done(m, acm_get_string(m, vr, nvr, value));
}

FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   const fmi2Real value[])
{
    CHECK("fmi2SetReal", SETTABLE);
    return done(m, acm_set_real(m, vr, nvr, value, ACM_T_REAL));
}

FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, const fmi2Integer value[])
{
    CHECK("fmi2SetInteger", SETTABLE);
    return set_typed(m, vr, nvr, value, ACM_T_INT);
}

FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, const fmi2Boolean value[])
{
    CHECK("fmi2SetBoolean", SETTABLE);
    return set_typed(m, vr, nvr, value, ACM_T_BOOL);
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[],
                                     size_t nvr, const fmi2String value[])
{
    size_t i;
    CHECK("fmi2SetString", SETTABLE);
    (void)value;
    for (i = 0; i < nvr; i++) {
        const char *dummy;
        if (!vr || acm_get_string(m, vr + i, 1, &dummy)) return done(m, ACM_ERROR);
        acm_log(m, ACM_ERROR, "logStatusError", "%s is a structural parameter: a constant of "
                "the FMU", m->M->vr_name[vr[i]]);
        return done(m, ACM_ERROR);
    }
    return fmi2OK;
}

/* --- FMU state ------------------------------------------------------------------------------- */

typedef struct { unsigned magic; size_t n; double v[1]; } state_blob;
#define BLOB_MAGIC 0x73746174u

FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    size_t n;
    state_blob *b;
    CHECK("fmi2GetFMUstate", SETTABLE | S_BIT(ACM_S_TERMINATED));
    if (!FMUstate) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetFMUstate: NULL argument");
        return done(m, ACM_ERROR);
    }
    n = acm_state_size(m);
    b = (state_blob *)(*FMUstate);
    if (!b || b->magic != BLOB_MAGIC || b->n != n) {
        b = (state_blob *)m->calloc_fn(1, sizeof(state_blob) + n * sizeof(double));
        if (!b) return done(m, ACM_ERROR);
        b->magic = BLOB_MAGIC;
        b->n = n;
    }
    acm_state_save(m, b->v);
    *FMUstate = b;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    state_blob *b = (state_blob *)FMUstate;
    GET("fmi2SetFMUstate");
    if (!b || b->magic != BLOB_MAGIC || b->n != acm_state_size(m)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2SetFMUstate: invalid FMU state");
        return done(m, ACM_ERROR);
    }
    acm_state_restore(m, b->v);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    GET("fmi2FreeFMUstate");
    if (!FMUstate) return fmi2OK;
    if (*FMUstate) {
        state_blob *b = (state_blob *)(*FMUstate);
        if (b->magic == BLOB_MAGIC) b->magic = 0;
        m->free_fn(b);
    }
    *FMUstate = NULL;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate,
                                                  size_t *size)
{
    state_blob *b = (state_blob *)FMUstate;
    GET("fmi2SerializedFMUstateSize");
    if (!b || b->magic != BLOB_MAGIC || !size) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2SerializedFMUstateSize: invalid argument");
        return done(m, ACM_ERROR);
    }
    *size = sizeof(size_t) + b->n * sizeof(double);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                             fmi2Byte serializedState[], size_t size)
{
    state_blob *b = (state_blob *)FMUstate;
    GET("fmi2SerializeFMUstate");
    if (!b || b->magic != BLOB_MAGIC || !serializedState ||
        size < sizeof(size_t) + b->n * sizeof(double)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2SerializeFMUstate: invalid argument");
        return done(m, ACM_ERROR);
    }
    memcpy(serializedState, &b->n, sizeof(size_t));
    memcpy(serializedState + sizeof(size_t), b->v, b->n * sizeof(double));
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                               size_t size, fmi2FMUstate *FMUstate)
{
    size_t n;
    state_blob *b;
    GET("fmi2DeSerializeFMUstate");
    if (!serializedState || !FMUstate || size < sizeof(size_t)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2DeSerializeFMUstate: invalid argument");
        return done(m, ACM_ERROR);
    }
    memcpy(&n, serializedState, sizeof(size_t));
    if (n != acm_state_size(m) || size < sizeof(size_t) + n * sizeof(double)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2DeSerializeFMUstate: the data is not a "
                "state of this FMU");
        return done(m, ACM_ERROR);
    }
    b = (state_blob *)m->calloc_fn(1, sizeof(state_blob) + n * sizeof(double));
    if (!b) return done(m, ACM_ERROR);
    b->magic = BLOB_MAGIC;
    b->n = n;
    memcpy(b->v, serializedState + sizeof(size_t), n * sizeof(double));
    if (((double *)b->v)[0] != (double)ACM_MAGIC) {
        m->free_fn(b);
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2DeSerializeFMUstate: corrupt data");
        return done(m, ACM_ERROR);
    }
    *FMUstate = b;
    return fmi2OK;
}

/* partial derivatives of state derivatives and outputs with respect to states and
 * continuous inputs (the unknowns and knowns of ModelStructure), after the initialisation */
FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
        const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
        const fmi2ValueReference vKnown_ref[], size_t nKnown, const fmi2Real dvKnown[],
        fmi2Real dvUnknown[])
{
    GET("fmi2GetDirectionalDerivative");
    return done(m, acm_directional_derivative(m, "fmi2GetDirectionalDerivative", vUnknown_ref,
                                              nUnknown, vKnown_ref, nKnown, dvKnown,
                                              dvUnknown));
}

/* --- Model Exchange --------------------------------------------------------------------------- */

FMI2_EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c)
{
    CHECK("fmi2EnterEventMode", S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT));
    if (m->is_cs) return done(m, (acm_log(m, ACM_ERROR, "logStatusError",
                                          "fmi2EnterEventMode: not a Model Exchange instance"),
                                  ACM_ERROR));
    m->state = ACM_S_EVENT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    int changed = 0, term = 0;
    double te;
    CHECK("fmi2NewDiscreteStates", S_BIT(ACM_S_EVENT));
    if (!info) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2NewDiscreteStates: NULL eventInfo");
        return done(m, ACM_ERROR);
    }
    if (m->skip_event_iteration && !m->params_dirty && !m->inputs_dirty) {
        /* the initialisation has just done the event iteration at the start time */
        m->skip_event_iteration = 0;
    } else {
        m->skip_event_iteration = 0;
        if (acm_event_update(m, &changed, &term)) return done(m, ACM_ERROR);
    }
    te = acm_next_time_event(m);
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = term || m->terminated ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = isfinite(te) ? fmi2True : fmi2False;
    info->nextEventTime = isfinite(te) ? te : 0.0;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    CHECK("fmi2EnterContinuousTimeMode", S_BIT(ACM_S_EVENT));
    m->state = ACM_S_CONT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                                   fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi2Boolean *enterEventMode,
                                                   fmi2Boolean *terminateSimulation)
{
    CHECK("fmi2CompletedIntegratorStep", S_BIT(ACM_S_CONT));
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2CompletedIntegratorStep: NULL argument");
        return done(m, ACM_ERROR);
    }
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    if (acm_check_asserts(m)) return done(m, ACM_ERROR);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    CHECK("fmi2SetTime", S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT) | S_BIT(ACM_S_INSTANTIATED) |
                             S_BIT(ACM_S_INIT));
    if (!isfinite(time)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2SetTime: time %g is not finite", time);
        return done(m, ACM_ERROR);
    }
    if (m->t != time) {
        m->t = time;
        acm_invalidate(m);
        if (m->state == ACM_S_INSTANTIATED || m->state == ACM_S_INIT) {
            m->t_start = time;
            m->initialized = 0;
        }
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    size_t i;
    CHECK("fmi2SetContinuousStates", S_BIT(ACM_S_CONT) | S_BIT(ACM_S_EVENT));
    if (nx != (size_t)m->M->nx || (nx && !x)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2SetContinuousStates: %u states given, the "
                "model has %d", (unsigned)nx, m->M->nx);
        return done(m, ACM_ERROR);
    }
    for (i = 0; i < nx; i++)
        if (!isfinite(x[i])) {
            acm_log(m, ACM_ERROR, "logStatusError", "fmi2SetContinuousStates: %s = %g is not "
                    "finite", m->M->x_name[i], x[i]);
            return done(m, ACM_ERROR);
        }
    memcpy(m->x, x, nx * sizeof(double));
    acm_invalidate(m);
    return fmi2OK;
}

#define EVAL_STATES (S_BIT(ACM_S_INIT) | AFTER_INIT)

static int ensure_init(acm_inst *m)
{
    if (m->state == ACM_S_INIT && !m->initialized) return acm_initialize(m);
    return ACM_OK;
}

FMI2_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    CHECK("fmi2GetDerivatives", EVAL_STATES);
    if (nx != (size_t)m->M->nx || (nx && !derivatives)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetDerivatives: %u values requested, the "
                "model has %d states", (unsigned)nx, m->M->nx);
        return done(m, ACM_ERROR);
    }
    if (ensure_init(m) || acm_derivatives(m)) return done(m, ACM_ERROR);
    memcpy(derivatives, m->xdot, nx * sizeof(double));
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[],
                                              size_t ni)
{
    CHECK("fmi2GetEventIndicators", EVAL_STATES);
    if (ni != (size_t)m->M->nev || (ni && !eventIndicators)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetEventIndicators: %u values requested, "
                "the model has %d event indicators", (unsigned)ni, m->M->nev);
        return done(m, ACM_ERROR);
    }
    if (ensure_init(m)) return done(m, ACM_ERROR);
    return done(m, acm_event_indicators(m, eventIndicators, ni));
}

FMI2_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    CHECK("fmi2GetContinuousStates", EVAL_STATES);
    if (nx != (size_t)m->M->nx || (nx && !x)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetContinuousStates: %u values requested, "
                "the model has %d states", (unsigned)nx, m->M->nx);
        return done(m, ACM_ERROR);
    }
    if (ensure_init(m)) return done(m, ACM_ERROR);
    memcpy(x, m->x, nx * sizeof(double));
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[],
                                                         size_t nx)
{
    size_t i;
    GET("fmi2GetNominalsOfContinuousStates");
    if (nx != (size_t)m->M->nx || (nx && !x_nominal)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetNominalsOfContinuousStates: %u values "
                "requested, the model has %d states", (unsigned)nx, m->M->nx);
        return done(m, ACM_ERROR);
    }
    for (i = 0; i < nx; i++) x_nominal[i] = m->M->x_nominal[i];
    return fmi2OK;
}

/* --- Co-Simulation ------------------------------------------------------------------------------ */

FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[],
        const fmi2Real value[])
{
    GET("fmi2SetRealInputDerivatives");
    (void)vr; (void)order; (void)value;
    if (nvr == 0) return fmi2OK;
    acm_log(m, ACM_ERROR, "logStatusError", "fmi2SetRealInputDerivatives: the FMU cannot "
            "interpolate inputs (canInterpolateInputs=false)");
    return done(m, ACM_ERROR);
}

FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    GET("fmi2GetRealOutputDerivatives");
    (void)vr; (void)order; (void)value;
    if (nvr == 0) return fmi2OK;
    acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetRealOutputDerivatives: not provided "
            "(maxOutputDerivativeOrder=0)");
    return done(m, ACM_ERROR);
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize,
                                  fmi2Boolean noSetFMUStatePriorToCurrentCommunicationPoint)
{
    int term = 0, st;
    CHECK("fmi2DoStep", S_BIT(ACM_S_STEP));
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (!m->is_cs) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2DoStep: not a Co-Simulation instance");
        return done(m, ACM_ERROR);
    }
    if (m->terminated) {
        acm_log(m, ACM_DISCARD, "logStatusDiscard", "fmi2DoStep: the model terminated at t = %g",
                m->last_successful_time);
        return fmi2Discard;
    }
    st = acm_do_step(m, currentCommunicationPoint, communicationStepSize, &term);
    if (st) return done(m, st);
    if (term) {
        m->terminated = 1;
        return fmi2Discard;
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c)
{
    GET("fmi2CancelStep");
    acm_log(m, ACM_ERROR, "logStatusError", "fmi2CancelStep: doStep never returns fmi2Pending");
    return done(m, ACM_ERROR);
}

FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    GET("fmi2GetStatus");
    if (!value || s != fmi2DoStepStatus) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetStatus: unsupported status kind");
        return fmi2Error;
    }
    *value = m->terminated ? fmi2Discard : fmi2OK;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    GET("fmi2GetRealStatus");
    if (!value || s != fmi2LastSuccessfulTime) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetRealStatus: unsupported status kind");
        return fmi2Error;
    }
    *value = m->last_successful_time;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s,
                                            fmi2Integer *value)
{
    GET("fmi2GetIntegerStatus");
    (void)s; (void)value;
    acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetIntegerStatus: no integer status");
    return fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                            fmi2Boolean *value)
{
    GET("fmi2GetBooleanStatus");
    if (!value || s != fmi2Terminated) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetBooleanStatus: unsupported status kind");
        return fmi2Error;
    }
    *value = m->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s,
                                           fmi2String *value)
{
    GET("fmi2GetStringStatus");
    if (!value || s != fmi2PendingStatus) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2GetStringStatus: unsupported status kind");
        return fmi2Error;
    }
    *value = "";
    return fmi2OK;
}
