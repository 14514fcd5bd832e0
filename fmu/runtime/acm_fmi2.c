/* acausal FMU runtime: the FMI 2.0 interface (Model Exchange and Co-Simulation).
 *
 * The types and signatures are declared here from the FMI 2.0.4 specification (section 2.1);
 * the standard's header files are not needed.
 *
 * The work both FMI versions share (values, events, states, FMU state, ...) is in
 * acm_fmi_common.c; this file holds the FMI 2 types and functions and what only FMI 2 has.
 */
#include <stdlib.h>
#include "acm_fmi_common.h"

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

/* set the error state on errors */
static fmi2Status done(acm_inst *m, int status)
{
    if (status >= ACM_ERROR) m->state = ACM_S_ERROR;
    return (fmi2Status)status;
}

#define GET(fn) acm_inst *m = acm_fmi_instance(c, 2); if (!m) return fmi2Error
#define CHECK(fn, allowed) GET(fn); if (acm_fmi_bad_state(m, fn, allowed)) return done(m, ACM_ERROR)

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

/* before an instance exists, errors go straight to the importer's logger */
static void instantiate_error(const fmi2CallbackFunctions *functions, fmi2String instanceName,
                              const char *message)
{
    if (functions->logger)
        functions->logger(functions->componentEnvironment, instanceName, fmi2Error,
                          "logStatusError", message);
}

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                                          fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                          const fmi2CallbackFunctions *functions,
                                          fmi2Boolean visible, fmi2Boolean loggingOn)
{
    void *(*al)(size_t, size_t) = calloc;
    void (*fr)(void *) = free;
    acm_inst *m;
    (void)fmuResourceLocation; (void)visible;
    if (!functions) return NULL;
    if (functions->allocateMemory && functions->freeMemory) {
        al = functions->allocateMemory;
        fr = functions->freeMemory;
    }
    if (!instanceName) instanceName = "";
    if (fmuType != fmi2ModelExchange && fmuType != fmi2CoSimulation) {
        instantiate_error(functions, instanceName, "fmi2Instantiate: invalid fmuType");
        return NULL;
    }
    if (!acm_fmi_token_matches(fmuGUID)) {
        instantiate_error(functions, instanceName, "fmi2Instantiate: the GUID does not match "
                          "this FMU's modelDescription.xml");
        return NULL;
    }
    m = acm_fmi_new(instanceName, 2, fmuType == fmi2CoSimulation, logger2,
                    functions->componentEnvironment, functions, sizeof *functions, al, fr,
                    loggingOn ? 1 : 0);
    if (!m) instantiate_error(functions, instanceName, "fmi2Instantiate: out of memory");
    return m;
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component c)
{
    acm_inst *m = acm_fmi_instance(c, 2);
    if (m) acm_fmi_free_instance(m);
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                                           fmi2Real tolerance, fmi2Real startTime,
                                           fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    CHECK("fmi2SetupExperiment", ACM_S_BIT(ACM_S_INSTANTIATED));
    return done(m, acm_fmi_setup_experiment(m, "fmi2SetupExperiment", toleranceDefined,
                                            tolerance, startTime, stopTimeDefined, stopTime));
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    CHECK("fmi2EnterInitializationMode", ACM_S_BIT(ACM_S_INSTANTIATED));
    acm_fmi_enter_initialization(m);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    CHECK("fmi2ExitInitializationMode", ACM_S_BIT(ACM_S_INIT));
    return done(m, acm_fmi_exit_initialization(m));
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    CHECK("fmi2Terminate", ACM_TERMINABLE);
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

FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   fmi2Real value[])
{
    GET("fmi2GetReal");
    return done(m, acm_fmi_get_values(m, vr, nvr, value, ACM_VALUES_FLOAT64));
}

FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, fmi2Integer value[])
{
    GET("fmi2GetInteger");
    return done(m, acm_fmi_get_values(m, vr, nvr, value, ACM_VALUES_INT));
}

FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, fmi2Boolean value[])
{
    GET("fmi2GetBoolean");
    return done(m, acm_fmi_get_values(m, vr, nvr, value, ACM_VALUES_INT_BOOL));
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
    CHECK("fmi2SetReal", ACM_SETTABLE);
    return done(m, acm_fmi_set_values(m, vr, nvr, value, ACM_VALUES_FLOAT64));
}

FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, const fmi2Integer value[])
{
    CHECK("fmi2SetInteger", ACM_SETTABLE);
    return done(m, acm_fmi_set_values(m, vr, nvr, value, ACM_VALUES_INT));
}

FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t nvr, const fmi2Boolean value[])
{
    CHECK("fmi2SetBoolean", ACM_SETTABLE);
    return done(m, acm_fmi_set_values(m, vr, nvr, value, ACM_VALUES_INT_BOOL));
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[],
                                     size_t nvr, const fmi2String value[])
{
    CHECK("fmi2SetString", ACM_SETTABLE);
    (void)value;
    return done(m, acm_fmi_set_string(m, vr, nvr));
}

/* --- FMU state ------------------------------------------------------------------------------- */

FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    CHECK("fmi2GetFMUstate", ACM_SETTABLE | ACM_S_BIT(ACM_S_TERMINATED));
    return done(m, acm_fmi_get_fmu_state(m, "fmi2GetFMUstate", FMUstate));
}

FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    GET("fmi2SetFMUstate");
    return done(m, acm_fmi_set_fmu_state(m, "fmi2SetFMUstate", FMUstate));
}

FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    GET("fmi2FreeFMUstate");
    acm_fmi_free_fmu_state(m, FMUstate);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate,
                                                  size_t *size)
{
    GET("fmi2SerializedFMUstateSize");
    return done(m, acm_fmi_serialized_fmu_state_size(m, "fmi2SerializedFMUstateSize",
                                                     FMUstate, size));
}

FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                             fmi2Byte serializedState[], size_t size)
{
    GET("fmi2SerializeFMUstate");
    return done(m, acm_fmi_serialize_fmu_state(m, "fmi2SerializeFMUstate", FMUstate,
                                               serializedState, size));
}

FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                               size_t size, fmi2FMUstate *FMUstate)
{
    GET("fmi2DeSerializeFMUstate");
    return done(m, acm_fmi_deserialize_fmu_state(m, "fmi2DeSerializeFMUstate",
                                                 serializedState, size, FMUstate));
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
    CHECK("fmi2EnterEventMode", ACM_S_BIT(ACM_S_EVENT) | ACM_S_BIT(ACM_S_CONT));
    if (m->is_cs) return done(m, (acm_log(m, ACM_ERROR, "logStatusError",
                                          "fmi2EnterEventMode: not a Model Exchange instance"),
                                  ACM_ERROR));
    m->state = ACM_S_EVENT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    int changed, term, te_defined;
    double te;
    CHECK("fmi2NewDiscreteStates", ACM_S_BIT(ACM_S_EVENT));
    if (!info) {
        acm_log(m, ACM_ERROR, "logStatusError", "fmi2NewDiscreteStates: NULL eventInfo");
        return done(m, ACM_ERROR);
    }
    if (acm_fmi_update_discrete_states(m, &changed, &term, &te_defined, &te))
        return done(m, ACM_ERROR);
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = term ? fmi2True : fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = changed ? fmi2True : fmi2False;
    info->nextEventTimeDefined = te_defined ? fmi2True : fmi2False;
    info->nextEventTime = te;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    CHECK("fmi2EnterContinuousTimeMode", ACM_S_BIT(ACM_S_EVENT));
    m->state = ACM_S_CONT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                                   fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi2Boolean *enterEventMode,
                                                   fmi2Boolean *terminateSimulation)
{
    CHECK("fmi2CompletedIntegratorStep", ACM_S_BIT(ACM_S_CONT));
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!enterEventMode || !terminateSimulation)
        return done(m, acm_fmi_null_argument(m, "fmi2CompletedIntegratorStep"));
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    if (acm_check_asserts(m)) return done(m, ACM_ERROR);
    return fmi2OK;
}

/* FMI 2 allows setting the time before the initialisation too (it is then the start time) */
FMI2_EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    CHECK("fmi2SetTime", ACM_S_BIT(ACM_S_EVENT) | ACM_S_BIT(ACM_S_CONT) |
                             ACM_S_BIT(ACM_S_INSTANTIATED) | ACM_S_BIT(ACM_S_INIT));
    return done(m, acm_fmi_set_time(m, "fmi2SetTime", time));
}

FMI2_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    CHECK("fmi2SetContinuousStates", ACM_S_BIT(ACM_S_CONT) | ACM_S_BIT(ACM_S_EVENT));
    return done(m, acm_fmi_set_continuous_states(m, "fmi2SetContinuousStates", x, nx));
}

FMI2_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    CHECK("fmi2GetDerivatives", ACM_EVAL_STATES);
    return done(m, acm_fmi_get_derivatives(m, "fmi2GetDerivatives", derivatives, nx));
}

FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[],
                                              size_t ni)
{
    CHECK("fmi2GetEventIndicators", ACM_EVAL_STATES);
    return done(m, acm_fmi_get_event_indicators(m, "fmi2GetEventIndicators", eventIndicators,
                                                ni));
}

FMI2_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    CHECK("fmi2GetContinuousStates", ACM_EVAL_STATES);
    return done(m, acm_fmi_get_continuous_states(m, "fmi2GetContinuousStates", x, nx));
}

FMI2_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[],
                                                         size_t nx)
{
    GET("fmi2GetNominalsOfContinuousStates");
    return done(m, acm_fmi_get_nominals(m, "fmi2GetNominalsOfContinuousStates", x_nominal,
                                        nx));
}

/* --- Co-Simulation ------------------------------------------------------------------------------ */

/* the input and output derivatives the FMU does not provide: an error unless nvr is 0 */
static fmi2Status refuse_derivatives(fmi2Component c, size_t nvr, const char *message)
{
    GET(message);
    if (nvr == 0) return fmi2OK;
    acm_log(m, ACM_ERROR, "logStatusError", "%s", message);
    return done(m, ACM_ERROR);
}

FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[],
        const fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    return refuse_derivatives(c, nvr, "fmi2SetRealInputDerivatives: the FMU cannot "
                              "interpolate inputs (canInterpolateInputs=false)");
}

FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[], fmi2Real value[])
{
    (void)vr; (void)order; (void)value;
    return refuse_derivatives(c, nvr, "fmi2GetRealOutputDerivatives: not provided "
                              "(maxOutputDerivativeOrder=0)");
}

/* after the model terminated, every step is discarded */
FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize,
                                  fmi2Boolean noSetFMUStatePriorToCurrentCommunicationPoint)
{
    int term, st;
    CHECK("fmi2DoStep", ACM_S_BIT(ACM_S_STEP));
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (m->terminated) {
        acm_log(m, ACM_DISCARD, "logStatusDiscard", "fmi2DoStep: the model terminated at t = %g",
                m->last_successful_time);
        return fmi2Discard;
    }
    st = acm_fmi_do_step(m, "fmi2DoStep", currentCommunicationPoint, communicationStepSize,
                         &term);
    if (st) return done(m, st);
    return term ? fmi2Discard : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c)
{
    GET("fmi2CancelStep");
    acm_log(m, ACM_ERROR, "logStatusError", "fmi2CancelStep: doStep never returns fmi2Pending");
    return done(m, ACM_ERROR);
}

/* each status getter answers one kind of status: logs and returns nonzero for others */
static int bad_status_kind(acm_inst *m, const char *fn, const void *value, fmi2StatusKind s,
                           fmi2StatusKind supported)
{
    if (value && s == supported) return 0;
    acm_log(m, ACM_ERROR, "logStatusError", "%s: unsupported status kind", fn);
    return 1;
}

FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    GET("fmi2GetStatus");
    if (bad_status_kind(m, "fmi2GetStatus", value, s, fmi2DoStepStatus)) return fmi2Error;
    *value = m->terminated ? fmi2Discard : fmi2OK;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    GET("fmi2GetRealStatus");
    if (bad_status_kind(m, "fmi2GetRealStatus", value, s, fmi2LastSuccessfulTime))
        return fmi2Error;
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
    if (bad_status_kind(m, "fmi2GetBooleanStatus", value, s, fmi2Terminated)) return fmi2Error;
    *value = m->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s,
                                           fmi2String *value)
{
    GET("fmi2GetStringStatus");
    if (bad_status_kind(m, "fmi2GetStringStatus", value, s, fmi2PendingStatus))
        return fmi2Error;
    *value = "";
    return fmi2OK;
}
