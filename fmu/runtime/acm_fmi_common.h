/* acausal FMU runtime: the part of the FMI interface that FMI 2 and FMI 3 share.
 *
 * acm_fmi2.c and acm_fmi3.c implement the FMI API of their version on acm_engine.c. What the
 * two versions do alike lives here, once; the wrappers call it. See acm_fmi_common.c for
 * which part lives where.
 *
 * Conventions of these functions:
 *  - they take the instance and, where they log, the name of the calling FMI function
 *    (fn, e.g. "fmi2GetFMUstate"), which begins each message;
 *  - they return an ACM_ status (the numbers of fmi2Status / fmi3Status) and log their
 *    errors, like the engine; they do not set the error state: the wrapper's done() does,
 *    for every status it returns, and maps the status to its own type;
 *  - they do not check the interface state: the wrapper does (its CHECK macro, with the
 *    masks below) before it calls them.
 */
#ifndef ACM_FMI_COMMON_H
#define ACM_FMI_COMMON_H

#include <stddef.h>
#include "acm_engine.h"

/* sets of interface states, for acm_fmi_bad_state */
#define ACM_S_BIT(s) (1u << (s))
#define ACM_AFTER_INIT (ACM_S_BIT(ACM_S_EVENT) | ACM_S_BIT(ACM_S_CONT) | \
                        ACM_S_BIT(ACM_S_STEP) | ACM_S_BIT(ACM_S_TERMINATED))
/* where values may be set */
#define ACM_SETTABLE (ACM_S_BIT(ACM_S_INSTANTIATED) | ACM_S_BIT(ACM_S_INIT) | \
                      ACM_S_BIT(ACM_S_EVENT) | ACM_S_BIT(ACM_S_CONT) | ACM_S_BIT(ACM_S_STEP))
/* where the model is evaluated (states, derivatives, event indicators) */
#define ACM_EVAL_STATES (ACM_S_BIT(ACM_S_INIT) | ACM_AFTER_INIT)
/* where fmiXTerminate is allowed */
#define ACM_TERMINABLE (ACM_S_BIT(ACM_S_EVENT) | ACM_S_BIT(ACM_S_CONT) | \
                        ACM_S_BIT(ACM_S_STEP) | ACM_S_BIT(ACM_S_INIT))

/* --- instances ------------------------------------------------------------------------------ */

/* the instance behind an FMI handle, or NULL when it is none of this FMI version */
acm_inst *acm_fmi_instance(void *handle, int fmi_version);

/* nonzero when token is this FMU's GUID / instantiation token */
int acm_fmi_token_matches(const char *token);

/* a new instance; it keeps a copy (allocated with calloc_fn) of the importer's callback
 * data, cb_size bytes at callbacks, in m->cb for the logger. NULL when out of memory. */
acm_inst *acm_fmi_new(const char *name, int fmi_version, int is_cs, acm_logfn log, void *env,
                      const void *callbacks, size_t cb_size,
                      void *(*calloc_fn)(size_t, size_t), void (*free_fn)(void *),
                      int logging_on);

/* frees the instance and its copy of the callback data */
void acm_fmi_free_instance(acm_inst *m);

/* logs and returns nonzero when the interface state is not in allowed (ACM_S_BIT set) */
int acm_fmi_bad_state(acm_inst *m, const char *fn, unsigned allowed);

/* logs "fn: NULL argument"; returns ACM_ERROR */
int acm_fmi_null_argument(acm_inst *m, const char *fn);

/* --- initialisation ------------------------------------------------------------------------- */

/* tolerance, start and stop time (fmi2SetupExperiment, fmi3EnterInitializationMode) */
int acm_fmi_setup_experiment(acm_inst *m, const char *fn, int tolerance_defined,
                             double tolerance, double start_time, int stop_time_defined,
                             double stop_time);
void acm_fmi_enter_initialization(acm_inst *m);
/* initialises (unless done already) and enters event mode (ME) or step mode (CS) */
int acm_fmi_exit_initialization(acm_inst *m);

/* --- values by value reference -------------------------------------------------------------- */

/* how the importer's array holds the values (the variables' type follows from it) */
enum {
    ACM_VALUES_FLOAT64,     /* double: Real / Float64 variables */
    ACM_VALUES_INT,         /* int: Integer / Int32 variables (fmi2Integer, fmi3Int32) */
    ACM_VALUES_INT_BOOL,    /* int 0 or 1: Boolean variables as fmi2Boolean */
    ACM_VALUES_BOOL         /* C99 bool: Boolean variables as fmi3Boolean */
};
int acm_fmi_get_values(acm_inst *m, const unsigned *vr, size_t nvr, void *values, int kind);
int acm_fmi_set_values(acm_inst *m, const unsigned *vr, size_t nvr, const void *values,
                       int kind);
/* String variables are constants: a set is an error (after the value reference is checked) */
int acm_fmi_set_string(acm_inst *m, const unsigned *vr, size_t nvr);

/* --- Model Exchange ------------------------------------------------------------------------- */

/* the event iteration of fmi2NewDiscreteStates / fmi3UpdateDiscreteStates (unless the
 * initialisation has just done it); tells whether the values of the states changed, whether
 * the model terminated, and the next time event (*next_time 0 when there is none) */
int acm_fmi_update_discrete_states(acm_inst *m, int *values_changed, int *terminate,
                                   int *next_time_defined, double *next_time);
int acm_fmi_set_time(acm_inst *m, const char *fn, double time);
int acm_fmi_set_continuous_states(acm_inst *m, const char *fn, const double *x, size_t nx);
int acm_fmi_get_continuous_states(acm_inst *m, const char *fn, double *x, size_t nx);
int acm_fmi_get_derivatives(acm_inst *m, const char *fn, double *dx, size_t nx);
int acm_fmi_get_event_indicators(acm_inst *m, const char *fn, double *ei, size_t ni);
int acm_fmi_get_nominals(acm_inst *m, const char *fn, double *nominals, size_t nx);

/* --- Co-Simulation -------------------------------------------------------------------------- */

/* one communication step; *terminate (and m->terminated) set when the model terminated */
int acm_fmi_do_step(acm_inst *m, const char *fn, double current_time, double step_size,
                    int *terminate);

/* --- FMU state ------------------------------------------------------------------------------ */

/* *state: NULL or a state of an earlier call, which is reused (FMI's semantics) */
int acm_fmi_get_fmu_state(acm_inst *m, const char *fn, void **state);
int acm_fmi_set_fmu_state(acm_inst *m, const char *fn, void *state);
void acm_fmi_free_fmu_state(acm_inst *m, void **state);
int acm_fmi_serialized_fmu_state_size(acm_inst *m, const char *fn, void *state, size_t *size);
int acm_fmi_serialize_fmu_state(acm_inst *m, const char *fn, void *state, void *bytes,
                                size_t size);
int acm_fmi_deserialize_fmu_state(acm_inst *m, const char *fn, const void *bytes, size_t size,
                                  void **state);

#endif
