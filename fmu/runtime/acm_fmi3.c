/* acausal FMU runtime: the FMI 3.0 interface (Model Exchange and Co-Simulation).
 *
 * The types and signatures are declared here from the FMI 3.0 specification (section 2.2);
 * the standard's header files are not needed.
 *
 * The work both FMI versions share (values, events, states, FMU state, ...) is in
 * acm_fmi_common.c; this file holds the FMI 3 types and functions and what only FMI 3 has.
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include "acm_fmi_common.h"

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


static fmi3Status done(acm_inst *m, int status)
{
    if (status >= ACM_ERROR) m->state = ACM_S_ERROR;
    return (fmi3Status)status;
}

#define GET(fn) acm_inst *m = acm_fmi_instance(instance, 3); if (!m) return fmi3Error
#define CHECK(fn, allowed) GET(fn); if (acm_fmi_bad_state(m, fn, allowed)) return done(m, ACM_ERROR)

static fmi3Status unsupported(acm_inst *m, const char *fn)
{
    acm_log(m, ACM_ERROR, "logStatusError", "%s is not supported by this FMU", fn);
    return done(m, ACM_ERROR);
}

/* the body of a function this FMU does not provide: what says which and why */
static fmi3Status refuse(fmi3Instance instance, const char *what)
{
    GET(what);
    return unsupported(m, what);
}

/* the same for a function on nvr variables: none is no error */
static fmi3Status refuse_values(fmi3Instance instance, size_t nvr, const char *what)
{
    GET(what);
    if (nvr == 0) return fmi3OK;
    return unsupported(m, what);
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
    cb3 cb;
    acm_inst *m;
    if (!instanceName) instanceName = "";
    if (!acm_fmi_token_matches(token)) {
        if (logMessage)
            logMessage(env, fmi3Error, "logStatusError", "fmi3Instantiate: the instantiation "
                       "token does not match this FMU's modelDescription.xml");
        return NULL;
    }
    cb.log = logMessage;
    m = acm_fmi_new(instanceName, 3, is_cs, logger3, env, &cb, sizeof cb, calloc, free,
                    loggingOn ? 1 : 0);
    if (!m && logMessage) logMessage(env, fmi3Error, "logStatusError", "out of memory");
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
    acm_inst *m = acm_fmi_instance(instance, 3);
    if (m) acm_fmi_free_instance(m);
}

FMI3_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance instance,
        fmi3Boolean toleranceDefined, fmi3Float64 tolerance, fmi3Float64 startTime,
        fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    CHECK("fmi3EnterInitializationMode", ACM_S_BIT(ACM_S_INSTANTIATED));
    if (acm_fmi_setup_experiment(m, "fmi3EnterInitializationMode", toleranceDefined,
                                 tolerance, startTime, stopTimeDefined, stopTime))
        return done(m, ACM_ERROR);
    acm_fmi_enter_initialization(m);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    CHECK("fmi3ExitInitializationMode", ACM_S_BIT(ACM_S_INIT));
    return done(m, acm_fmi_exit_initialization(m));
}

FMI3_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    CHECK("fmi3EnterEventMode", ACM_S_BIT(ACM_S_EVENT) | ACM_S_BIT(ACM_S_CONT));
    if (m->is_cs) return unsupported(m, "fmi3EnterEventMode (Co-Simulation without event mode)");
    m->state = ACM_S_EVENT;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3Terminate(fmi3Instance instance)
{
    CHECK("fmi3Terminate", ACM_TERMINABLE);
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

/* FMI 3 passes the size of the value array: with scalar variables only it is nvr */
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

/* the getters and setters of the types the model has (kind: ACM_VALUES_*, how the array
 * holds the values); setters only where values may be set */
static fmi3Status get_values(fmi3Instance instance, const char *fn,
                             const fmi3ValueReference vr[], size_t nvr, void *values,
                             size_t nValues, int kind)
{
    GET(fn);
    if (check_counts(m, fn, nvr, nValues, vr, values)) return fmi3Error;
    return done(m, acm_fmi_get_values(m, vr, nvr, values, kind));
}

static fmi3Status set_values(fmi3Instance instance, const char *fn,
                             const fmi3ValueReference vr[], size_t nvr, const void *values,
                             size_t nValues, int kind)
{
    CHECK(fn, ACM_SETTABLE);
    if (check_counts(m, fn, nvr, nValues, vr, values)) return fmi3Error;
    return done(m, acm_fmi_set_values(m, vr, nvr, values, kind));
}

/* ACM_VALUES_INT reads and writes int arrays */
typedef char acm_int32_is_int[sizeof(fmi3Int32) == sizeof(int) ? 1 : -1];

#define VALUE_ACCESSORS(GETTER, SETTER, T, KIND)                                              \
    FMI3_EXPORT fmi3Status GETTER(fmi3Instance instance, const fmi3ValueReference vr[],      \
                                  size_t nvr, T values[], size_t nValues)                    \
    {                                                                                        \
        return get_values(instance, #GETTER, vr, nvr, values, nValues, KIND);                \
    }                                                                                        \
    FMI3_EXPORT fmi3Status SETTER(fmi3Instance instance, const fmi3ValueReference vr[],      \
                                  size_t nvr, const T values[], size_t nValues)              \
    {                                                                                        \
        return set_values(instance, #SETTER, vr, nvr, values, nValues, KIND);                \
    }

VALUE_ACCESSORS(fmi3GetFloat64, fmi3SetFloat64, fmi3Float64, ACM_VALUES_FLOAT64)
VALUE_ACCESSORS(fmi3GetInt32, fmi3SetInt32, fmi3Int32, ACM_VALUES_INT)
VALUE_ACCESSORS(fmi3GetBoolean, fmi3SetBoolean, fmi3Boolean, ACM_VALUES_BOOL)

/* types the model never has: any non-empty access is an invalid value reference */
static fmi3Status no_variables(fmi3Instance instance, const char *fn,
                               const fmi3ValueReference vr[], size_t nvr)
{
    GET(fn);
    if (nvr == 0) return fmi3OK;
    acm_log(m, ACM_ERROR, "logStatusError", "%s: the model has no variables of this type "
            "(value reference %u)", fn, vr ? (unsigned)vr[0] : 0u);
    return done(m, ACM_ERROR);
}

#define NO_VARIABLES(GETTER, SETTER, T)                                                       \
    FMI3_EXPORT fmi3Status GETTER(fmi3Instance instance, const fmi3ValueReference vr[],      \
                                  size_t nvr, T values[], size_t nValues)                    \
    {                                                                                        \
        (void)values; (void)nValues;                                                         \
        return no_variables(instance, #GETTER, vr, nvr);                                     \
    }                                                                                        \
    FMI3_EXPORT fmi3Status SETTER(fmi3Instance instance, const fmi3ValueReference vr[],      \
                                  size_t nvr, const T values[], size_t nValues)              \
    {                                                                                        \
        (void)values; (void)nValues;                                                         \
        return no_variables(instance, #SETTER, vr, nvr);                                     \
    }

NO_VARIABLES(fmi3GetFloat32, fmi3SetFloat32, fmi3Float32)
NO_VARIABLES(fmi3GetInt8, fmi3SetInt8, fmi3Int8)
NO_VARIABLES(fmi3GetUInt8, fmi3SetUInt8, fmi3UInt8)
NO_VARIABLES(fmi3GetInt16, fmi3SetInt16, fmi3Int16)
NO_VARIABLES(fmi3GetUInt16, fmi3SetUInt16, fmi3UInt16)
NO_VARIABLES(fmi3GetUInt32, fmi3SetUInt32, fmi3UInt32)
NO_VARIABLES(fmi3GetInt64, fmi3SetInt64, fmi3Int64)
NO_VARIABLES(fmi3GetUInt64, fmi3SetUInt64, fmi3UInt64)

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
    CHECK("fmi3SetString", ACM_SETTABLE);
    if (check_counts(m, "fmi3SetString", nvr, nValues, vr, values)) return fmi3Error;
    return done(m, acm_fmi_set_string(m, vr, nvr));
}

FMI3_EXPORT fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, size_t valueSizes[], fmi3Binary values[],
                                     size_t nValues)
{
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    return refuse_values(instance, nvr, "fmi3GetBinary (no Binary variables)");
}

FMI3_EXPORT fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, const size_t valueSizes[],
                                     const fmi3Binary values[], size_t nValues)
{
    (void)vr; (void)valueSizes; (void)values; (void)nValues;
    return refuse_values(instance, nvr, "fmi3SetBinary (no Binary variables)");
}

FMI3_EXPORT fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, fmi3Clock values[])
{
    (void)vr; (void)values;
    return refuse_values(instance, nvr, "fmi3GetClock (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, const fmi3Clock values[])
{
    (void)vr; (void)values;
    return refuse_values(instance, nvr, "fmi3SetClock (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
        fmi3ValueReference valueReference, size_t *nDependencies)
{
    (void)valueReference; (void)nDependencies;
    return refuse(instance, "fmi3GetNumberOfVariableDependencies (the dependencies are in "
                            "modelDescription.xml)");
}

FMI3_EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance instance,
        fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
        fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
        fmi3DependencyKind dependencyKinds[], size_t nDependencies)
{
    (void)dependent; (void)elementIndicesOfDependent; (void)independents;
    (void)elementIndicesOfIndependents; (void)dependencyKinds; (void)nDependencies;
    return refuse(instance, "fmi3GetVariableDependencies (the dependencies are in "
                            "modelDescription.xml)");
}

/* --- FMU state ------------------------------------------------------------------------------ */

FMI3_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    CHECK("fmi3GetFMUState", ACM_SETTABLE | ACM_S_BIT(ACM_S_TERMINATED));
    return done(m, acm_fmi_get_fmu_state(m, "fmi3GetFMUState", FMUState));
}

FMI3_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    GET("fmi3SetFMUState");
    return done(m, acm_fmi_set_fmu_state(m, "fmi3SetFMUState", FMUState));
}

FMI3_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    GET("fmi3FreeFMUState");
    acm_fmi_free_fmu_state(m, FMUState);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                                  size_t *size)
{
    GET("fmi3SerializedFMUStateSize");
    return done(m, acm_fmi_serialized_fmu_state_size(m, "fmi3SerializedFMUStateSize",
                                                     FMUState, size));
}

FMI3_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                             fmi3Byte serializedState[], size_t size)
{
    GET("fmi3SerializeFMUState");
    return done(m, acm_fmi_serialize_fmu_state(m, "fmi3SerializeFMUState", FMUState,
                                               serializedState, size));
}

FMI3_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance instance,
                                               const fmi3Byte serializedState[], size_t size,
                                               fmi3FMUState *FMUState)
{
    GET("fmi3DeserializeFMUState");
    return done(m, acm_fmi_deserialize_fmu_state(m, "fmi3DeserializeFMUState",
                                                 serializedState, size, FMUState));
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
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed;
    (void)sensitivity; (void)nSensitivity;
    return refuse(instance, "fmi3GetAdjointDerivative (providesAdjointDerivatives=false)");
}

FMI3_EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    return refuse(instance, "fmi3EnterConfigurationMode (no structural parameters)");
}

FMI3_EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    return refuse(instance, "fmi3ExitConfigurationMode (no structural parameters)");
}

/* clocks: the model has none */

FMI3_EXPORT fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, fmi3Float64 intervals[],
        fmi3IntervalQualifier qualifiers[])
{
    (void)vr; (void)nvr; (void)intervals; (void)qualifiers;
    return refuse(instance, "fmi3GetIntervalDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetIntervalFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
        fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
{
    (void)vr; (void)nvr; (void)counters; (void)resolutions; (void)qualifiers;
    return refuse(instance, "fmi3GetIntervalFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                           size_t nvr, fmi3Float64 shifts[])
{
    (void)vr; (void)nvr; (void)shifts;
    return refuse(instance, "fmi3GetShiftDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3GetShiftFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
        fmi3UInt64 resolutions[])
{
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(instance, "fmi3GetShiftFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 intervals[])
{
    (void)vr; (void)nvr; (void)intervals;
    return refuse(instance, "fmi3SetIntervalDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetIntervalFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 counters[],
        const fmi3UInt64 resolutions[])
{
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(instance, "fmi3SetIntervalFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                           size_t nvr, const fmi3Float64 shifts[])
{
    (void)vr; (void)nvr; (void)shifts;
    return refuse(instance, "fmi3SetShiftDecimal (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3SetShiftFraction(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3UInt64 counters[],
        const fmi3UInt64 resolutions[])
{
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    return refuse(instance, "fmi3SetShiftFraction (no clocks)");
}

FMI3_EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    return refuse(instance, "fmi3EvaluateDiscreteStates (providesEvaluateDiscreteStates=false)");
}

FMI3_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance,
        fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation,
        fmi3Boolean *nominalsOfContinuousStatesChanged,
        fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
        fmi3Float64 *nextEventTime)
{
    int changed, term, te_defined;
    CHECK("fmi3UpdateDiscreteStates", ACM_S_BIT(ACM_S_EVENT));
    if (!discreteStatesNeedUpdate || !terminateSimulation || !nominalsOfContinuousStatesChanged
        || !valuesOfContinuousStatesChanged || !nextEventTimeDefined || !nextEventTime)
        return done(m, acm_fmi_null_argument(m, "fmi3UpdateDiscreteStates"));
    if (acm_fmi_update_discrete_states(m, &changed, &term, &te_defined, nextEventTime))
        return done(m, ACM_ERROR);
    *discreteStatesNeedUpdate = false;
    *terminateSimulation = term != 0;
    *nominalsOfContinuousStatesChanged = false;
    *valuesOfContinuousStatesChanged = changed != 0;
    *nextEventTimeDefined = te_defined != 0;
    return fmi3OK;
}

/* --- Model Exchange ----------------------------------------------------------------------------- */

FMI3_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    CHECK("fmi3EnterContinuousTimeMode", ACM_S_BIT(ACM_S_EVENT));
    m->state = ACM_S_CONT;
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
        fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *enterEventMode,
        fmi3Boolean *terminateSimulation)
{
    CHECK("fmi3CompletedIntegratorStep", ACM_S_BIT(ACM_S_CONT));
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation)
        return done(m, acm_fmi_null_argument(m, "fmi3CompletedIntegratorStep"));
    *enterEventMode = false;
    *terminateSimulation = false;
    if (acm_check_asserts(m)) return done(m, ACM_ERROR);
    return fmi3OK;
}

FMI3_EXPORT fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time)
{
    CHECK("fmi3SetTime", ACM_S_BIT(ACM_S_EVENT) | ACM_S_BIT(ACM_S_CONT));
    return done(m, acm_fmi_set_time(m, "fmi3SetTime", time));
}

FMI3_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance instance,
                                               const fmi3Float64 continuousStates[],
                                               size_t nContinuousStates)
{
    CHECK("fmi3SetContinuousStates", ACM_S_BIT(ACM_S_CONT) | ACM_S_BIT(ACM_S_EVENT));
    return done(m, acm_fmi_set_continuous_states(m, "fmi3SetContinuousStates",
                                                 continuousStates, nContinuousStates));
}

FMI3_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance,
                                                         fmi3Float64 derivatives[],
                                                         size_t nContinuousStates)
{
    CHECK("fmi3GetContinuousStateDerivatives", ACM_EVAL_STATES);
    return done(m, acm_fmi_get_derivatives(m, "fmi3GetContinuousStateDerivatives",
                                           derivatives, nContinuousStates));
}

FMI3_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance instance,
                                              fmi3Float64 eventIndicators[],
                                              size_t nEventIndicators)
{
    CHECK("fmi3GetEventIndicators", ACM_EVAL_STATES);
    return done(m, acm_fmi_get_event_indicators(m, "fmi3GetEventIndicators", eventIndicators,
                                                nEventIndicators));
}

FMI3_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance instance,
                                               fmi3Float64 continuousStates[],
                                               size_t nContinuousStates)
{
    CHECK("fmi3GetContinuousStates", ACM_EVAL_STATES);
    return done(m, acm_fmi_get_continuous_states(m, "fmi3GetContinuousStates",
                                                 continuousStates, nContinuousStates));
}

FMI3_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance,
                                                         fmi3Float64 nominals[],
                                                         size_t nContinuousStates)
{
    GET("fmi3GetNominalsOfContinuousStates");
    return done(m, acm_fmi_get_nominals(m, "fmi3GetNominalsOfContinuousStates", nominals,
                                        nContinuousStates));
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
    return refuse(instance, "fmi3EnterStepMode (no event mode in Co-Simulation)");
}

FMI3_EXPORT fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance,
        const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 orders[],
        fmi3Float64 values[], size_t nValues)
{
    (void)vr; (void)orders; (void)values; (void)nValues;
    return refuse_values(instance, nvr,
                         "fmi3GetOutputDerivatives (maxOutputDerivativeOrder=0)");
}

FMI3_EXPORT fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
        fmi3Float64 communicationStepSize,
        fmi3Boolean noSetFMUStatePriorToCurrentCommunicationPoint,
        fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
        fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    int term, st;
    CHECK("fmi3DoStep", ACM_S_BIT(ACM_S_STEP));
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return done(m, acm_fmi_null_argument(m, "fmi3DoStep"));
    *eventHandlingNeeded = false;
    *earlyReturn = false;
    *terminateSimulation = false;
    st = acm_fmi_do_step(m, "fmi3DoStep", currentCommunicationPoint, communicationStepSize,
                         &term);
    *lastSuccessfulTime = m->last_successful_time;
    if (st) return done(m, st);
    if (term) {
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
    (void)clockReference; (void)activationTime;
    return refuse(instance, "fmi3ActivateModelPartition (no Scheduled Execution)");
}
