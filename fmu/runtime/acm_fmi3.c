/* acausal FMU runtime: the FMI 3.0 interface (Model Exchange and Co-Simulation).
 *
 * The types and signatures are declared here from the FMI 3.0 specification (section 2.2);
 * the standard's header files are not needed.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "acm_engine.h"

#define FMI3_EXPORT __attribute__((visibility("default")))

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char *fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte *fmi3Binary;
typedef bool fmi3Clock;

typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum { fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete,
               fmi3Dependent } fmi3DependencyKind;
typedef enum { fmi3IntervalNotYetKnown, fmi3IntervalUnchanged,
               fmi3IntervalChanged } fmi3IntervalQualifier;

typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, fmi3String,
                                       fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64,
                                               fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean *, fmi3Float64 *);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);

typedef struct { fmi3LogMessageCallback log; } cb3;

static void logger3(acm_inst *m, int status, const char *category, const char *message)
{
    cb3 *cb = (cb3 *)m->cb;
    if (cb && cb->log) cb->log(m->env, (fmi3Status)status, category, message);
}

static acm_inst *get(fmi3Instance c)
{
    acm_inst *m = (acm_inst *)c;
    if (!acm_valid(m) || m->fmi_version != 3) return NULL;
    return m;
}

static fmi3Status done(acm_inst *m, int status)
{
    if (status >= ACM_ERROR) m->state = ACM_S_ERROR;
    return (fmi3Status)status;
}

#define S_BIT(s) (1u << (s))
#define ANY_STATE 0xffffu
#define AFTER_INIT (S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT) | S_BIT(ACM_S_STEP) | \
                    S_BIT(ACM_S_TERMINATED))
#define SETTABLE (S_BIT(ACM_S_INSTANTIATED) | S_BIT(ACM_S_INIT) | S_BIT(ACM_S_EVENT) | \
                  S_BIT(ACM_S_CONT) | S_BIT(ACM_S_STEP))
#define EVAL_STATES (S_BIT(ACM_S_INIT) | AFTER_INIT)

static int bad_state(acm_inst *m, const char *fn, unsigned allowed)
{
    if (allowed & S_BIT(m->state)) return 0;
    if (m->state == ACM_S_ERROR)
        acm_log(m, ACM_ERROR, "logStatusError", "%s: the FMU is in the error state after a "
                "failure; only fmi3Reset, fmi3FreeInstance and getters are allowed", fn);
    else
        acm_log(m, ACM_ERROR, "logStatusError", "%s is not allowed in %s", fn,
                acm_state_name(m->state));
    return 1;
}

#define GET(fn) acm_inst *m = get(instance); if (!m) return fmi3Error
#define CHECK(fn, allowed) GET(fn); if (bad_state(m, fn, allowed)) return done(m, ACM_ERROR)

static fmi3Status unsupported(acm_inst *m, const char *fn)
{
    acm_log(m, ACM_ERROR, "logStatusError", "%s is not supported by this FMU", fn);
    return done(m, ACM_ERROR);
}

/* --- common ---------------------------------------------------------------------------------- */

FMI3_EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

FMI3_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn,
                                           size_t nCategories, const fmi3String categories[])
{
    GET("fmi3SetDebugLogging");
    (void)nCategories; (void)categories;
    m->logging_on = loggingOn ? 1 : 0;
    return fmi3OK;
}

static fmi3Instance instantiate(fmi3String instanceName, fmi3String token, int is_cs,
                                fmi3Boolean loggingOn, fmi3InstanceEnvironment env,
                                fmi3LogMessageCallback logMessage)
{
    cb3 *cb;
    acm_inst *m;
    if (!instanceName) instanceName = "";
    if (!token || strcmp(token, acm_model.token) != 0) {
        if (logMessage)
            logMessage(env, fmi3Error, "logStatusError", "fmi3Instantiate: the instantiation "
                       "token does not match this FMU's modelDescription.xml");
        return NULL;
    }
    cb = (cb3 *)calloc(1, sizeof(cb3));
    if (!cb) return NULL;
    cb->log = logMessage;
    m = acm_new(instanceName, 3, is_cs, logger3, env, cb, calloc, free, loggingOn ? 1 : 0);
    if (!m) {
        free(cb);
        if (logMessage) logMessage(env, fmi3Error, "logStatusError", "out of memory");
        return NULL;
    }
    return m;
}

FMI3_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName,
        fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
        fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
        fmi3LogMessageCallback logMessage)
{
    (void)resourcePath; (void)visible;
    return instantiate(instanceName, instantiationToken, 0, loggingOn, instanceEnvironment,
                       logMessage);
}

FMI3_EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName,
        fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
        fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
        const fmi3ValueReference requiredIntermediateVariables[],
        size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
        fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    acm_inst *m;
    (void)resourcePath; (void)visible;
    (void)requiredIntermediateVariables; (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage)
            logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                       "fmi3InstantiateCoSimulation: this FMU has no event mode "
                       "(hasEventMode=false); events are handled inside fmi3DoStep");
        return NULL;
    }
    m = (acm_inst *)instantiate(instanceName, instantiationToken, 1, loggingOn,
                                instanceEnvironment, logMessage);
    if (m) m->early_return_allowed = earlyReturnAllowed ? 1 : 0;
    return m;
}

FMI3_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName,
        fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,
        fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
        fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
        fmi3LockPreemptionCallback lockPreemption,
        fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible;
    (void)loggingOn; (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "Scheduled Execution is not supported by this FMU");
    return NULL;
}

FMI3_EXPORT void fmi3FreeInstance(fmi3Instance instance)
{
    acm_inst *m = get(instance);
    void *cb;
    if (!m) return;
    cb = m->cb;
    acm_free(m);
    free(cb);
}

FMI3_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance instance,
        fmi3Boolean toleranceDefined, fmi3Float64 tolerance, fmi3Float64 startTime,
        fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    CHECK("fmi3EnterInitializationMode", S_BIT(ACM_S_INSTANTIATED));
    if (toleranceDefined && !(tolerance > 0 && tolerance < 1)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3EnterInitializationMode: tolerance %g "
                "must be between 0 and 1", tolerance);
        return done(m, ACM_ERROR);
    }
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3EnterInitializationMode: invalid "
                "start/stop time %g/%g", startTime, stopTime);
        return done(m, ACM_ERROR);
    }
    m->tol_defined = toleranceDefined ? 1 : 0;
    if (toleranceDefined) m->tol = tolerance;
    m->t = m->t_start = startTime;
    m->stop_defined = stopTimeDefined ? 1 : 0;
    m->t_stop = stopTime;
    m->state = ACM_S_INIT;
    m->initialized = 0;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    CHECK("fmi3ExitInitializationMode", S_BIT(ACM_S_INIT));
    if (!m->initialized && acm_initialize(m)) return done(m, ACM_ERROR);
    m->state = m->is_cs ? ACM_S_STEP : ACM_S_EVENT;
    if (m->is_cs) acm_integ_reset(m);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    CHECK("fmi3EnterEventMode", S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT));
    if (m->is_cs) return unsupported(m, "fmi3EnterEventMode (Co-Simulation without event mode)");
    m->state = ACM_S_EVENT;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3Terminate(fmi3Instance instance)
{
    CHECK("fmi3Terminate", S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT) | S_BIT(ACM_S_STEP) |
                               S_BIT(ACM_S_INIT));
    m->state = ACM_S_TERMINATED;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3Reset(fmi3Instance instance)
{
    GET("fmi3Reset");
    acm_reset(m);
    return fmi3OK;
}

/* --- values ------------------------------------------------------------------------------------ */

static fmi3Status check_counts(acm_inst *m, const char *fn, size_t nvr, size_t nv,
                               const void *vr, const void *v)
{
    if (nvr != nv) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: %u value references but %u values (the "
                "model has only scalar variables)", fn, (unsigned)nvr, (unsigned)nv);
        return done(m, ACM_ERROR);
    }
    if (nvr > 0 && (!vr || !v)) {
        acm_log(m, ACM_ERROR, "logStatusError", "%s: NULL argument", fn);
        return done(m, ACM_ERROR);
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance instance,
                                      const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, fmi3Float64 values[],
                                      size_t nValues)
{
    GET("fmi3GetFloat64");
    if (check_counts(m, "fmi3GetFloat64", nValueReferences, nValues, valueReferences, values))
        return fmi3Error;
    return done(m, acm_get_real(m, valueReferences, nValueReferences, values, ACM_T_REAL));
}

FMI3_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance instance,
                                      const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, const fmi3Float64 values[],
                                      size_t nValues)
{
    CHECK("fmi3SetFloat64", SETTABLE);
    if (check_counts(m, "fmi3SetFloat64", nValueReferences, nValues, valueReferences, values))
        return fmi3Error;
    return done(m, acm_set_real(m, valueReferences, nValueReferences, values, ACM_T_REAL));
}

FMI3_EXPORT fmi3Status fmi3GetInt32(fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, fmi3Int32 values[], size_t nValues)
{
    size_t i;
    GET("fmi3GetInt32");
    if (check_counts(m, "fmi3GetInt32", nValueReferences, nValues, valueReferences, values))
        return fmi3Error;
    for (i = 0; i < nValueReferences; i++) {
        double v;
        if (acm_get_real(m, valueReferences + i, 1, &v, ACM_T_INT)) return done(m, ACM_ERROR);
        values[i] = (fmi3Int32)lround(v);
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetInt32(fmi3Instance instance,
                                    const fmi3ValueReference valueReferences[],
                                    size_t nValueReferences, const fmi3Int32 values[],
                                    size_t nValues)
{
    size_t i;
    CHECK("fmi3SetInt32", SETTABLE);
    if (check_counts(m, "fmi3SetInt32", nValueReferences, nValues, valueReferences, values))
        return fmi3Error;
    for (i = 0; i < nValueReferences; i++) {
        double v = values[i];
        if (acm_set_real(m, valueReferences + i, 1, &v, ACM_T_INT)) return done(m, ACM_ERROR);
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetBoolean(fmi3Instance instance,
                                      const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, fmi3Boolean values[],
                                      size_t nValues)
{
    size_t i;
    GET("fmi3GetBoolean");
    if (check_counts(m, "fmi3GetBoolean", nValueReferences, nValues, valueReferences, values))
        return fmi3Error;
    for (i = 0; i < nValueReferences; i++) {
        double v;
        if (acm_get_real(m, valueReferences + i, 1, &v, ACM_T_BOOL)) return done(m, ACM_ERROR);
        values[i] = v > 0.5;
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetBoolean(fmi3Instance instance,
                                      const fmi3ValueReference valueReferences[],
                                      size_t nValueReferences, const fmi3Boolean values[],
                                      size_t nValues)
{
    size_t i;
    CHECK("fmi3SetBoolean", SETTABLE);
    if (check_counts(m, "fmi3SetBoolean", nValueReferences, nValues, valueReferences, values))
        return fmi3Error;
    for (i = 0; i < nValueReferences; i++) {
        double v = values[i] ? 1.0 : 0.0;
        if (acm_set_real(m, valueReferences + i, 1, &v, ACM_T_BOOL)) return done(m, ACM_ERROR);
    }
    return fmi3OK;
}

/* types the model never has: any non-empty access is an invalid value reference */
#define NO_VARIABLES_GET(NAME, T)                                                             \
    FMI3_EXPORT fmi3Status NAME(fmi3Instance instance, const fmi3ValueReference vr[],        \
                                size_t nvr, T values[], size_t nValues)                      \
    {                                                                                        \
        GET(#NAME);                                                                          \
        (void)values; (void)nValues;                                                         \
        if (nvr == 0) return fmi3OK;                                                         \
        acm_log(m, ACM_ERROR, "logStatusError", "%s: the model has no variables of this "    \
                "type (value reference %u)", #NAME, vr ? (unsigned)vr[0] : 0u);              \
        return done(m, ACM_ERROR);                                                           \
    }
#define NO_VARIABLES_SET(NAME, T)                                                             \
    FMI3_EXPORT fmi3Status NAME(fmi3Instance instance, const fmi3ValueReference vr[],        \
                                size_t nvr, const T values[], size_t nValues)                \
    {                                                                                        \
        GET(#NAME);                                                                          \
        (void)values; (void)nValues;                                                         \
        if (nvr == 0) return fmi3OK;                                                         \
        acm_log(m, ACM_ERROR, "logStatusError", "%s: the model has no variables of this "    \
                "type (value reference %u)", #NAME, vr ? (unsigned)vr[0] : 0u);              \
        return done(m, ACM_ERROR);                                                           \
    }

NO_VARIABLES_GET(fmi3GetFloat32, fmi3Float32)
NO_VARIABLES_GET(fmi3GetInt8, fmi3Int8)
NO_VARIABLES_GET(fmi3GetUInt8, fmi3UInt8)
NO_VARIABLES_GET(fmi3GetInt16, fmi3Int16)
NO_VARIABLES_GET(fmi3GetUInt16, fmi3UInt16)
NO_VARIABLES_GET(fmi3GetUInt32, fmi3UInt32)
NO_VARIABLES_GET(fmi3GetInt64, fmi3Int64)
NO_VARIABLES_GET(fmi3GetUInt64, fmi3UInt64)
NO_VARIABLES_SET(fmi3SetFloat32, fmi3Float32)
NO_VARIABLES_SET(fmi3SetInt8, fmi3Int8)
NO_VARIABLES_SET(fmi3SetUInt8, fmi3UInt8)
NO_VARIABLES_SET(fmi3SetInt16, fmi3Int16)
NO_VARIABLES_SET(fmi3SetUInt16, fmi3UInt16)
NO_VARIABLES_SET(fmi3SetUInt32, fmi3UInt32)
NO_VARIABLES_SET(fmi3SetInt64, fmi3Int64)
NO_VARIABLES_SET(fmi3SetUInt64, fmi3UInt64)

FMI3_EXPORT fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, fmi3String values[], size_t nValues)
{
    GET("fmi3GetString");
    if (check_counts(m, "fmi3GetString", nvr, nValues, vr, values)) return fmi3Error;
    return done(m, acm_get_string(m, vr, nvr, values));
}

FMI3_EXPORT fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, const fmi3String values[], size_t nValues)
{
    const char *dummy;
    CHECK("fmi3SetString", SETTABLE);
    if (check_counts(m, "fmi3SetString", nvr, nValues, vr, values)) return fmi3Error;
    if (nvr == 0) return fmi3OK;
    if (acm_get_string(m, vr, 1, &dummy)) return done(m, ACM_ERROR);
    acm_log(m, ACM_ERROR, "logStatusError", "%s is a structural parameter: a constant of the "
            "FMU", m->M->vr_name[vr[0]]);
    return done(m, ACM_ERROR);
}

FMI3_EXPORT fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, size_t valueSizes[], fmi3Binary values[],
                                     size_t nValues)
{
    GET("fmi3GetBinary");
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    if (nvr == 0) return fmi3OK;
    return unsupported(m, "fmi3GetBinary (no Binary variables)");
}

FMI3_EXPORT fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, const size_t valueSizes[],
                                     const fmi3Binary values[], size_t nValues)
{
    GET("fmi3SetBinary");
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    if (nvr == 0) return fmi3OK;
    return unsupported(m, "fmi3SetBinary (no Binary variables)");
}

FMI3_EXPORT fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, fmi3Clock values[])
{
    GET("fmi3GetClock");
    (void)vr; (void)values;
    if (nvr == 0) return fmi3OK;
    return unsupported(m, "fmi3GetClock (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, const fmi3Clock values[])
{
    GET("fmi3SetClock");
    (void)vr; (void)values;
    if (nvr == 0) return fmi3OK;
    return unsupported(m, "fmi3SetClock (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
        fmi3ValueReference valueReference, size_t *nDependencies)
{
    GET("fmi3GetNumberOfVariableDependencies");
    (void)valueReference; (void)nDependencies;
    return unsupported(m, "fmi3GetNumberOfVariableDependencies (the dependencies are in "
                          "modelDescription.xml)");
}

FMI3_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance instance,
        fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
        fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
        fmi3DependencyKind dependencyKinds[], size_t nDependencies)
{
    GET("fmi3GetVariableDependencies");
    (void)dependent; (void)elementIndicesOfDependent; (void)independents;
    (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
    return unsupported(m, "fmi3GetVariableDependencies (the dependencies are in "
                          "modelDescription.xml)");
}

/* --- FMU state ------------------------------------------------------------------------------ */

typedef struct { unsigned magic; size_t n; double v[1]; } state_blob;
#define BLOB_MAGIC 0x73746174u

FMI3_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    size_t n;
    state_blob *b;
    CHECK("fmi3GetFMUState", SETTABLE | S_BIT(ACM_S_TERMINATED));
    if (!FMUState) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3GetFMUState: NULL argument");
        return done(m, ACM_ERROR);
    }
    n = acm_state_size(m);
    b = (state_blob *)(*FMUState);
    if (!b || b->magic != BLOB_MAGIC || b->n != n) {
        b = (state_blob *)calloc(1, sizeof(state_blob) + n * sizeof(double));
        if (!b) return done(m, ACM_ERROR);
        b->magic = BLOB_MAGIC;
        b->n = n;
    }
    acm_state_save(m, b->v);
    *FMUState = b;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    state_blob *b = (state_blob *)FMUState;
    GET("fmi3SetFMUState");
    if (!b || b->magic != BLOB_MAGIC || b->n != acm_state_size(m)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3SetFMUState: invalid FMU state");
        return done(m, ACM_ERROR);
    }
    acm_state_restore(m, b->v);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    GET("fmi3FreeFMUState");
    if (!FMUState) return fmi3OK;
    if (*FMUState) {
        state_blob *b = (state_blob *)(*FMUState);
        if (b->magic == BLOB_MAGIC) b->magic = 0;
        free(b);
    }
    *FMUState = NULL;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                                  size_t *size)
{
    state_blob *b = (state_blob *)FMUState;
    GET("fmi3SerializedFMUStateSize");
    if (!b || b->magic != BLOB_MAGIC || !size) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3SerializedFMUStateSize: invalid argument");
        return done(m, ACM_ERROR);
    }
    *size = sizeof(size_t) + b->n * sizeof(double);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                             fmi3Byte serializedState[], size_t size)
{
    state_blob *b = (state_blob *)FMUState;
    GET("fmi3SerializeFMUState");
    if (!b || b->magic != BLOB_MAGIC || !serializedState ||
        size < sizeof(size_t) + b->n * sizeof(double)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3SerializeFMUState: invalid argument");
        return done(m, ACM_ERROR);
    }
    memcpy(serializedState, &b->n, sizeof(size_t));
    memcpy(serializedState + sizeof(size_t), b->v, b->n * sizeof(double));
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance instance,
                                               const fmi3Byte serializedState[], size_t size,
                                               fmi3FMUState *FMUState)
{
    size_t n;
    state_blob *b;
    GET("fmi3DeserializeFMUState");
    if (!serializedState || !FMUState || size < sizeof(size_t)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3DeserializeFMUState: invalid argument");
        return done(m, ACM_ERROR);
    }
    memcpy(&n, serializedState, sizeof(size_t));
    if (n != acm_state_size(m) || size < sizeof(size_t) + n * sizeof(double)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3DeserializeFMUState: the data is not a "
                "state of this FMU");
        return done(m, ACM_ERROR);
    }
    b = (state_blob *)calloc(1, sizeof(state_blob) + n * sizeof(double));
    if (!b) return done(m, ACM_ERROR);
    b->magic = BLOB_MAGIC;
    b->n = n;
    memcpy(b->v, serializedState + sizeof(size_t), n * sizeof(double));
    if (b->v[0] != (double)ACM_MAGIC) {
        free(b);
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3DeserializeFMUState: corrupt data");
        return done(m, ACM_ERROR);
    }
    *FMUState = b;
    return fmi3OK;
}

/* partial derivatives of state derivatives and outputs with respect to states and
 * continuous inputs (the unknowns and knowns of ModelStructure), after the initialisation */
FMI3_EXPORT fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance,
        const fmi3ValueReference unknowns[], size_t nUnknowns,
        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    GET("fmi3GetDirectionalDerivative");
    if (nSeed != nKnowns || nSensitivity != nUnknowns) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3GetDirectionalDerivative: %u seeds for %u "
                "knowns and %u sensitivities for %u unknowns (the sizes must agree: this FMU "
                "has scalar variables only)", (unsigned)nSeed, (unsigned)nKnowns,
                (unsigned)nSensitivity, (unsigned)nUnknowns);
        return done(m, ACM_ERROR);
    }
    return done(m, acm_directional_derivative(m, "fmi3GetDirectionalDerivative", unknowns,
                                              nUnknowns, knowns, nKnowns, seed, sensitivity));
}

FMI3_EXPORT fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance,
        const fmi3ValueReference unknowns[], size_t nUnknowns,
        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity)
{
    GET("fmi3GetAdjointDerivative");
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed;
    (void)sensitivity; (void)nSensitivity;
    return unsupported(m, "fmi3GetAdjointDerivative (providesAdjointDerivatives=false)");
}

FMI3_EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    GET("fmi3EnterConfigurationMode");
    return unsupported(m, "fmi3EnterConfigurationMode (no structural parameters)");
}

FMI3_EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    GET("fmi3ExitConfigurationMode");
    return unsupported(m, "fmi3ExitConfigurationMode (no structural parameters)");
}

FMI3_EXPORT fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, fmi3Float64 intervals[],
        fmi3IntervalQualifier qualifiers[])
{
    GET("fmi3GetIntervalDecimal");
    (void)vr; (void)nvr; (void)intervals; (void)qualifiers;
    return unsupported(m, "fmi3GetIntervalDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetIntervalFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
        fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
{
    GET("fmi3GetIntervalFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions; (void)qualifiers;
    return unsupported(m, "fmi3GetIntervalFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                           size_t nvr, fmi3Float64 shifts[])
{
    GET("fmi3GetShiftDecimal");
    (void)vr; (void)nvr; (void)shifts;
    return unsupported(m, "fmi3GetShiftDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetShiftFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
        fmi3UInt64 resolutions[])
{
    GET("fmi3GetShiftFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return unsupported(m, "fmi3GetShiftFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 intervals[])
{
    GET("fmi3SetIntervalDecimal");
    (void)vr; (void)nvr; (void)intervals;
    return unsupported(m, "fmi3SetIntervalDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 counters[],
        const fmi3UInt64 resolutions[])
{
    GET("fmi3SetIntervalFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return unsupported(m, "fmi3SetIntervalFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                           size_t nvr, const fmi3Float64 shifts[])
{
    GET("fmi3SetShiftDecimal");
    (void)vr; (void)nvr; (void)shifts;
    return unsupported(m, "fmi3SetShiftDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetShiftFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 counters[],
        const fmi3UInt64 resolutions[])
{
    GET("fmi3SetShiftFraction");
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return unsupported(m, "fmi3SetShiftFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    GET("fmi3EvaluateDiscreteStates");
    return unsupported(m, "fmi3EvaluateDiscreteStates (providesEvaluateDiscreteStates=false)");
}

FMI3_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance,
        fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation,
        fmi3Boolean *nominalsOfContinuousStatesChanged,
        fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
        fmi3Float64 *nextEventTime)
{
    int changed = 0, term = 0;
    double te;
    CHECK("fmi3UpdateDiscreteStates", S_BIT(ACM_S_EVENT));
    if (!discreteStatesNeedUpdate || !terminateSimulation || !nominalsOfContinuousStatesChanged
        || !valuesOfContinuousStatesChanged || !nextEventTimeDefined || !nextEventTime) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3UpdateDiscreteStates: NULL argument");
        return done(m, ACM_ERROR);
    }
    if (m->skip_event_iteration && !m->params_dirty && !m->inputs_dirty) {
        m->skip_event_iteration = 0;
    } else {
        m->skip_event_iteration = 0;
        if (acm_event_update(m, &changed, &term)) return done(m, ACM_ERROR);
    }
    te = acm_next_time_event(m);
    *discreteStatesNeedUpdate = false;
    *terminateSimulation = term || m->terminated;
    *nominalsOfContinuousStatesChanged = false;
    *valuesOfContinuousStatesChanged = changed != 0;
    *nextEventTimeDefined = isfinite(te) != 0;
    *nextEventTime = isfinite(te) ? te : 0.0;
    return fmi3OK;
}

/* --- Model Exchange ----------------------------------------------------------------------------- */

FMI3_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    CHECK("fmi3EnterContinuousTimeMode", S_BIT(ACM_S_EVENT));
    m->state = ACM_S_CONT;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
        fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *enterEventMode,
        fmi3Boolean *terminateSimulation)
{
    CHECK("fmi3CompletedIntegratorStep", S_BIT(ACM_S_CONT));
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3CompletedIntegratorStep: NULL argument");
        return done(m, ACM_ERROR);
    }
    *enterEventMode = false;
    *terminateSimulation = false;
    if (acm_check_asserts(m)) return done(m, ACM_ERROR);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    CHECK("fmi3SetTime", S_BIT(ACM_S_EVENT) | S_BIT(ACM_S_CONT));
    if (!isfinite(time)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3SetTime: time %g is not finite", time);
        return done(m, ACM_ERROR);
    }
    if (m->t != time) {
        m->t = time;
        acm_invalidate(m);
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance instance,
                                               const fmi3Float64 continuousStates[],
                                               size_t nContinuousStates)
{
    size_t i;
    CHECK("fmi3SetContinuousStates", S_BIT(ACM_S_CONT) | S_BIT(ACM_S_EVENT));
    if (nContinuousStates != (size_t)m->M->nx || (nContinuousStates && !continuousStates)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3SetContinuousStates: %u states given, the "
                "model has %d", (unsigned)nContinuousStates, m->M->nx);
        return done(m, ACM_ERROR);
    }
    for (i = 0; i < nContinuousStates; i++)
        if (!isfinite(continuousStates[i])) {
            acm_log(m, ACM_ERROR, "logStatusError", "fmi3SetContinuousStates: %s = %g is not "
                    "finite", m->M->x_name[i], continuousStates[i]);
            return done(m, ACM_ERROR);
        }
    memcpy(m->x, continuousStates, nContinuousStates * sizeof(double));
    acm_invalidate(m);
    return fmi3OK;
}

static int ensure_init(acm_inst *m)
{
    if (m->state == ACM_S_INIT && !m->initialized) return acm_initialize(m);
    return ACM_OK;
}

FMI3_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance,
                                                         fmi3Float64 derivatives[],
                                                         size_t nContinuousStates)
{
    CHECK("fmi3GetContinuousStateDerivatives", EVAL_STATES);
    if (nContinuousStates != (size_t)m->M->nx || (nContinuousStates && !derivatives)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3GetContinuousStateDerivatives: %u values "
                "requested, the model has %d states", (unsigned)nContinuousStates, m->M->nx);
        return done(m, ACM_ERROR);
    }
    if (ensure_init(m) || acm_derivatives(m)) return done(m, ACM_ERROR);
    memcpy(derivatives, m->xdot, nContinuousStates * sizeof(double));
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance instance,
                                              fmi3Float64 eventIndicators[],
                                              size_t nEventIndicators)
{
    CHECK("fmi3GetEventIndicators", EVAL_STATES);
    if (nEventIndicators != (size_t)m->M->nev || (nEventIndicators && !eventIndicators)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3GetEventIndicators: %u values requested, "
                "the model has %d event indicators", (unsigned)nEventIndicators, m->M->nev);
        return done(m, ACM_ERROR);
    }
    if (ensure_init(m)) return done(m, ACM_ERROR);
    return done(m, acm_event_indicators(m, eventIndicators, nEventIndicators));
}

FMI3_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance instance,
                                               fmi3Float64 continuousStates[],
                                               size_t nContinuousStates)
{
    CHECK("fmi3GetContinuousStates", EVAL_STATES);
    if (nContinuousStates != (size_t)m->M->nx || (nContinuousStates && !continuousStates)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3GetContinuousStates: %u values requested, "
                "the model has %d states", (unsigned)nContinuousStates, m->M->nx);
        return done(m, ACM_ERROR);
    }
    if (ensure_init(m)) return done(m, ACM_ERROR);
    memcpy(continuousStates, m->x, nContinuousStates * sizeof(double));
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance,
                                                         fmi3Float64 nominals[],
                                                         size_t nContinuousStates)
{
    size_t i;
    GET("fmi3GetNominalsOfContinuousStates");
    if (nContinuousStates != (size_t)m->M->nx || (nContinuousStates && !nominals)) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3GetNominalsOfContinuousStates: %u values "
                "requested, the model has %d states", (unsigned)nContinuousStates, m->M->nx);
        return done(m, ACM_ERROR);
    }
    for (i = 0; i < nContinuousStates; i++) nominals[i] = m->M->x_nominal[i];
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance,
                                                      size_t *nEventIndicators)
{
    GET("fmi3GetNumberOfEventIndicators");
    if (!nEventIndicators) return done(m, ACM_ERROR);
    *nEventIndicators = (size_t)m->M->nev;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance,
                                                       size_t *nContinuousStates)
{
    GET("fmi3GetNumberOfContinuousStates");
    if (!nContinuousStates) return done(m, ACM_ERROR);
    *nContinuousStates = (size_t)m->M->nx;
    return fmi3OK;
}

/* --- Co-Simulation ------------------------------------------------------------------------------ */

FMI3_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    GET("fmi3EnterStepMode");
    return unsupported(m, "fmi3EnterStepMode (no event mode in Co-Simulation)");
}

FMI3_EXPORT fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 orders[],
        fmi3Float64 values[], size_t nValues)
{
    GET("fmi3GetOutputDerivatives");
    (void)vr; (void)orders; (void)values; (void)nValues;
    if (nvr == 0) return fmi3OK;
    return unsupported(m, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder=0)");
}

FMI3_EXPORT fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
        fmi3Float64 communicationStepSize,
        fmi3Boolean noSetFMUStatePriorToCurrentCommunicationPoint,
        fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
        fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    int term = 0, st;
    CHECK("fmi3DoStep", S_BIT(ACM_S_STEP));
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3DoStep: NULL argument");
        return done(m, ACM_ERROR);
    }
    *eventHandlingNeeded = false;
    *earlyReturn = false;
    *terminateSimulation = false;
    if (!m->is_cs) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi3DoStep: not a Co-Simulation instance");
        return done(m, ACM_ERROR);
    }
    st = acm_do_step(m, currentCommunicationPoint, communicationStepSize, &term);
    *lastSuccessfulTime = m->last_successful_time;
    if (st) return done(m, st);
    if (term) {
        m->terminated = 1;
        *terminateSimulation = true;
        /* the importer may take lastSuccessfulTime as the end of the step */
        if (m->early_return_allowed && m->last_successful_time < currentCommunicationPoint +
                                                                 communicationStepSize)
            *earlyReturn = true;
    }
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3ActivateModelPartition(fmi3Instance instance,
                                                  fmi3ValueReference clockReference,
                                                  fmi3Float64 activationTime)
{
    GET("fmi3ActivateModelPartition");
    (void)clockReference; (void)activationTime;
    return unsupported(m, "fmi3ActivateModelPartition (no Scheduled Execution)");
}
