/* FMI 3.0 Co-Simulation interface, shared by every model folder of fmus/ (glue only: the
 * model is behind model_api.h, the FMU's identity in the generated fmu_config.h). The same
 * model source also builds the FMI 2.0 FMU (fmi2Functions.c). Model Exchange, Scheduled
 * Execution, event mode, clocks and the other FMI 3 types are not provided: those calls
 * return fmi3Error with a message. */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "fmu_config.h"
#include "model_api.h"

typedef enum { M_INSTANTIATED, M_INIT, M_STEP, M_TERMINATED, M_ERROR } Mode;

typedef struct {
    ModelState s;
    Mode mode;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback log;
    char name[128];
    fmi3Boolean logging;
} Instance;

/* An FMU state: the model state, the instance's mode (so a state taken before initialisation
 * restores an instance that is not initialised) and the instantiation token (a state of
 * another FMU or build is refused). */
typedef struct {
    char token[64];
    Mode mode;
    ModelState s;
} FmuState;

static void logmsg(Instance *c, fmi3Status st, const char *cat, const char *fmt, ...) {
    if (!c->log || (st == fmi3OK && !c->logging)) return;
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->log(c->env, st, cat, buf);
}

static fmi3Status fail(Instance *c, const char *msg) {
    c->mode = M_ERROR;
    logmsg(c, fmi3Error, "logStatusError", "%s", msg);
    return fmi3Error;
}

static fmi3Status bad_vr(Instance *c, const char *fn, fmi3ValueReference vr) {
    char buf[160];
    snprintf(buf, sizeof buf, "%s: value reference %u is unknown or not settable", fn, (unsigned)vr);
    return fail(c, buf);
}

/* A call this FMU does not provide (its model description does not claim it). */
#define NOT_PROVIDED(fn) do { return fail((Instance *)instance, #fn ": not provided by " MODEL_IDENTIFIER_STR); } while (0)

static void *settable(Instance *c, const char *fn, fmi3ValueReference vr, VarType type) {
    VarKind kind;
    void *p = model_variable(&c->s, vr, type, &kind);
    if (!p || kind == VAR_OUTPUT || kind == VAR_CONSTANT) { bad_vr(c, fn, vr); return NULL; }
    if (kind == VAR_PARAMETER && c->mode != M_INSTANTIATED && c->mode != M_INIT) {
        char buf[160];
        snprintf(buf, sizeof buf, "%s: value reference %u is a parameter, fixed after initialisation", fn,
                 (unsigned)vr);
        fail(c, buf);
        return NULL;
    }
    return p;
}

/* ---- life cycle ---------------------------------------------------------------- */

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    (void)nCategories; (void)categories;
    ((Instance *)instance)->logging = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath; (void)visible; (void)earlyReturnAllowed; (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables; (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                                   MODEL_IDENTIFIER_STR " has no event mode (hasEventMode is false)");
        return NULL;
    }
    if (!instantiationToken || strcmp(instantiationToken, INSTANTIATION_TOKEN) != 0) {
        if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                                   "instantiation token does not match this binary's " INSTANTIATION_TOKEN);
        return NULL;
    }
    Instance *c = (Instance *)calloc(1, sizeof(Instance));
    if (!c) return NULL;
    c->env = instanceEnvironment;
    c->log = logMessage;
    c->logging = loggingOn;
    snprintf(c->name, sizeof c->name, "%s", instanceName ? instanceName : MODEL_IDENTIFIER_STR);
    fmu_set_start_values(&c->s);
    c->mode = M_INSTANTIATED;
    return c;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               MODEL_IDENTIFIER_STR " supports Co-Simulation only");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                               MODEL_IDENTIFIER_STR " supports Co-Simulation only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) { free(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    Instance *c = (Instance *)instance;
    if (c->mode != M_INSTANTIATED) return fail(c, "fmi3EnterInitializationMode: wrong state");
    c->s.time = startTime;  /* model_initialize sets it again from the same value */
    c->mode = M_INIT;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Instance *c = (Instance *)instance;
    char buf[256], msg2[300];
    if (c->mode != M_INIT) return fail(c, "fmi3ExitInitializationMode: wrong state");
    const char *msg = model_check_parameters(&c->s, buf, sizeof buf);
    if (!msg) msg = fmu_check_bounds(&c->s, buf, sizeof buf);
    if (!msg) msg = model_check_inputs(&c->s, buf, sizeof buf);
    if (msg) {
        snprintf(msg2, sizeof msg2, "invalid value: %s", msg);
        return fail(c, msg2);
    }
    model_initialize(&c->s, model_time(&c->s));
    c->mode = M_STEP;
    return fmi3OK;
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) { NOT_PROVIDED(fmi3EnterEventMode); }

fmi3Status fmi3Terminate(fmi3Instance instance) {
    ((Instance *)instance)->mode = M_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    Instance *c = (Instance *)instance;
    fmu_set_start_values(&c->s);
    c->mode = M_INSTANTIATED;
    return fmi3OK;
}

/* ---- getters and setters ------------------------------------------------------- */

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    Instance *c = (Instance *)instance;
    VarKind kind;
    if (nValues != nvr) return fail(c, "fmi3GetFloat64: arm variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        double *p = (double *)model_variable(&c->s, vr[k], VAR_REAL, &kind);
        if (!p) return bad_vr(c, "fmi3GetFloat64", vr[k]);
        values[k] = *p;
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    Instance *c = (Instance *)instance;
    if (nValues != nvr) return fail(c, "fmi3SetFloat64: variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        double *p = (double *)settable(c, "fmi3SetFloat64", vr[k], VAR_REAL);
        if (!p) return fmi3Error;
        *p = values[k];
    }
    return fmi3OK;
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[],
                        size_t nValues) {
    Instance *c = (Instance *)instance;
    VarKind kind;
    if (nValues != nvr) return fail(c, "fmi3GetInt32: variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        int *p = (int *)model_variable(&c->s, vr[k], VAR_INT, &kind);
        if (!p) return bad_vr(c, "fmi3GetInt32", vr[k]);
        values[k] = (fmi3Int32)*p;
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[],
                        size_t nValues) {
    Instance *c = (Instance *)instance;
    if (nValues != nvr) return fail(c, "fmi3SetInt32: variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        int *p = (int *)settable(c, "fmi3SetInt32", vr[k], VAR_INT);
        if (!p) return fmi3Error;
        *p = (int)values[k];
    }
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Boolean values[],
                          size_t nValues) {
    Instance *c = (Instance *)instance;
    VarKind kind;
    if (nValues != nvr) return fail(c, "fmi3GetBoolean: variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        bool *p = (bool *)model_variable(&c->s, vr[k], VAR_BOOL, &kind);
        if (!p) return bad_vr(c, "fmi3GetBoolean", vr[k]);
        values[k] = *p;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues) {
    Instance *c = (Instance *)instance;
    if (nValues != nvr) return fail(c, "fmi3SetBoolean: variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        bool *p = (bool *)settable(c, "fmi3SetBoolean", vr[k], VAR_BOOL);
        if (!p) return fmi3Error;
        *p = values[k];
    }
    return fmi3OK;
}

/* Enumerations are read and written as Int64 in FMI 3.0. */
fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Int64 values[],
                        size_t nValues) {
    Instance *c = (Instance *)instance;
    VarKind kind;
    if (nValues != nvr) return fail(c, "fmi3GetInt64: variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        int *p = (int *)model_variable(&c->s, vr[k], VAR_ENUM, &kind);
        if (!p) return bad_vr(c, "fmi3GetInt64", vr[k]);
        values[k] = (fmi3Int64)*p;
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int64 values[],
                        size_t nValues) {
    Instance *c = (Instance *)instance;
    if (nValues != nvr) return fail(c, "fmi3SetInt64: variables are scalars (nValues != nValueReferences)");
    for (size_t k = 0; k < nvr; k++) {
        int *p = (int *)settable(c, "fmi3SetInt64", vr[k], VAR_ENUM);
        if (!p) return fmi3Error;
        if (values[k] < -2147483647 - 1 || values[k] > 2147483647) {
            char buf[160];
            snprintf(buf, sizeof buf, "fmi3SetInt64: value %lld of value reference %u is out of range",
                     (long long)values[k], (unsigned)vr[k]);
            return fail(c, buf);
        }
        *p = (int)values[k];
    }
    return fmi3OK;
}

/* The model has no variables of these types: any value reference is unknown. */
#define NO_SUCH_TYPE(fn, T, CONST)                                                                      \
    fmi3Status fn(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, CONST T values[],  \
                  size_t nValues) {                                                                     \
        (void)values; (void)nValues;                                                                    \
        return nvr == 0 ? fmi3OK : bad_vr((Instance *)instance, #fn, vr[0]);                            \
    }
NO_SUCH_TYPE(fmi3GetFloat32, fmi3Float32, )
NO_SUCH_TYPE(fmi3GetInt8, fmi3Int8, )
NO_SUCH_TYPE(fmi3GetUInt8, fmi3UInt8, )
NO_SUCH_TYPE(fmi3GetInt16, fmi3Int16, )
NO_SUCH_TYPE(fmi3GetUInt16, fmi3UInt16, )
NO_SUCH_TYPE(fmi3GetUInt32, fmi3UInt32, )
NO_SUCH_TYPE(fmi3GetUInt64, fmi3UInt64, )
NO_SUCH_TYPE(fmi3GetString, fmi3String, )
NO_SUCH_TYPE(fmi3SetFloat32, fmi3Float32, const)
NO_SUCH_TYPE(fmi3SetInt8, fmi3Int8, const)
NO_SUCH_TYPE(fmi3SetUInt8, fmi3UInt8, const)
NO_SUCH_TYPE(fmi3SetInt16, fmi3Int16, const)
NO_SUCH_TYPE(fmi3SetUInt16, fmi3UInt16, const)
NO_SUCH_TYPE(fmi3SetUInt32, fmi3UInt32, const)
NO_SUCH_TYPE(fmi3SetUInt64, fmi3UInt64, const)
NO_SUCH_TYPE(fmi3SetString, fmi3String, const)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    (void)valueSizes; (void)values; (void)nValues;
    return nvr == 0 ? fmi3OK : bad_vr((Instance *)instance, "fmi3GetBinary", vr[0]);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    (void)valueSizes; (void)values; (void)nValues;
    return nvr == 0 ? fmi3OK : bad_vr((Instance *)instance, "fmi3SetBinary", vr[0]);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    (void)values;
    return nvr == 0 ? fmi3OK : bad_vr((Instance *)instance, "fmi3GetClock", vr[0]);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    (void)values;
    return nvr == 0 ? fmi3OK : bad_vr((Instance *)instance, "fmi3SetClock", vr[0]);
}

/* ---- variable dependencies: declared in the model description ------------------- */

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference; (void)nDependencies;
    NOT_PROVIDED(fmi3GetNumberOfVariableDependencies);
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent; (void)elementIndicesOfDependent; (void)independents; (void)elementIndicesOfIndependents;
    (void)dependencyKinds; (void)nDependencies;
    NOT_PROVIDED(fmi3GetVariableDependencies);
}

/* ---- FMU state: ModelState is plain data, so a copy is a snapshot --------------- */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state) {
    Instance *c = (Instance *)instance;
    if (c->mode == M_ERROR) return fail(c, "fmi3GetFMUState: the instance is in error (reset it first)");
    if (!*state) *state = malloc(sizeof(FmuState));
    if (!*state) return fail(c, "fmi3GetFMUState: out of memory");
    FmuState *f = (FmuState *)*state;
    memset(f->token, 0, sizeof f->token);
    snprintf(f->token, sizeof f->token, "%s", INSTANTIATION_TOKEN);
    f->mode = c->mode;
    memcpy(&f->s, &c->s, sizeof(ModelState));
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state) {
    Instance *c = (Instance *)instance;
    const FmuState *f = (const FmuState *)state;
    if (!f) return fail(c, "fmi3SetFMUState: no state");
    if (strncmp(f->token, INSTANTIATION_TOKEN, sizeof f->token) != 0)
        return fail(c, "fmi3SetFMUState: the state belongs to another FMU (instantiation token differs)");
    memcpy(&c->s, &f->s, sizeof(ModelState));
    c->mode = f->mode;   /* e.g. a state of Instantiated mode restores an instance to initialise */
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state) {
    (void)instance;
    if (state && *state) { free(*state); *state = NULL; }
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size) {
    (void)instance; (void)state;
    *size = sizeof(FmuState);
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state, fmi3Byte serializedState[],
                                 size_t size) {
    if (size < sizeof(FmuState)) return fail((Instance *)instance, "fmi3SerializeFMUState: buffer too small");
    memcpy(serializedState, state, sizeof(FmuState));
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *state) {
    Instance *c = (Instance *)instance;
    if (size != sizeof(FmuState)) return fail(c, "fmi3DeserializeFMUState: wrong size");
    const FmuState *f = (const FmuState *)(const void *)serializedState;
    if (strncmp(f->token, INSTANTIATION_TOKEN, sizeof f->token) != 0)
        return fail(c, "fmi3DeserializeFMUState: the state belongs to another FMU (instantiation token differs)");
    if (!*state) *state = malloc(sizeof(FmuState));
    if (!*state) return fail(c, "fmi3DeserializeFMUState: out of memory");
    memcpy(*state, serializedState, sizeof(FmuState));
    return fmi3OK;
}

/* ---- not provided (the model description does not claim them) ------------------ */

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    NOT_PROVIDED(fmi3GetDirectionalDerivative);
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns; (void)nUnknowns; (void)knowns; (void)nKnowns; (void)seed; (void)nSeed; (void)sensitivity;
    (void)nSensitivity;
    NOT_PROVIDED(fmi3GetAdjointDerivative);
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) { NOT_PROVIDED(fmi3EnterConfigurationMode); }
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) { NOT_PROVIDED(fmi3ExitConfigurationMode); }

fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) {
    (void)vr; (void)nvr; (void)intervals; (void)qualifiers;
    NOT_PROVIDED(fmi3GetIntervalDecimal);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions; (void)qualifiers;
    NOT_PROVIDED(fmi3GetIntervalFraction);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[]) {
    (void)vr; (void)nvr; (void)shifts;
    NOT_PROVIDED(fmi3GetShiftDecimal);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3GetShiftFraction);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[]) {
    (void)vr; (void)nvr; (void)intervals;
    NOT_PROVIDED(fmi3SetIntervalDecimal);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3SetIntervalFraction);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[]) {
    (void)vr; (void)nvr; (void)shifts;
    NOT_PROVIDED(fmi3SetShiftDecimal);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr; (void)nvr; (void)counters; (void)resolutions;
    NOT_PROVIDED(fmi3SetShiftFraction);
}

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) { NOT_PROVIDED(fmi3EvaluateDiscreteStates); }

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    (void)discreteStatesNeedUpdate; (void)terminateSimulation; (void)nominalsOfContinuousStatesChanged;
    (void)valuesOfContinuousStatesChanged; (void)nextEventTimeDefined; (void)nextEventTime;
    NOT_PROVIDED(fmi3UpdateDiscreteStates);
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) { NOT_PROVIDED(fmi3EnterContinuousTimeMode); }

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint; (void)enterEventMode; (void)terminateSimulation;
    NOT_PROVIDED(fmi3CompletedIntegratorStep);
}

fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    (void)time;
    NOT_PROVIDED(fmi3SetTime);
}

fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t nx) {
    (void)x; (void)nx;
    NOT_PROVIDED(fmi3SetContinuousStates);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[], size_t nx) {
    (void)dx; (void)nx;
    NOT_PROVIDED(fmi3GetContinuousStateDerivatives);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 z[], size_t nz) {
    (void)z; (void)nz;
    NOT_PROVIDED(fmi3GetEventIndicators);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t nx) {
    (void)x; (void)nx;
    NOT_PROVIDED(fmi3GetContinuousStates);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nx) {
    (void)nominals; (void)nx;
    NOT_PROVIDED(fmi3GetNominalsOfContinuousStates);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nz) {
    (void)nz;
    NOT_PROVIDED(fmi3GetNumberOfEventIndicators);
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nx) {
    (void)nx;
    NOT_PROVIDED(fmi3GetNumberOfContinuousStates);
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference; (void)activationTime;
    NOT_PROVIDED(fmi3ActivateModelPartition);
}

/* ---- co-simulation ------------------------------------------------------------- */

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    Instance *c = (Instance *)instance;
    /* Without event mode, leaving initialisation enters step mode directly. */
    return c->mode == M_STEP ? fmi3OK : fail(c, "fmi3EnterStepMode: wrong state");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr; (void)orders; (void)values; (void)nValues;
    return nvr == 0 ? fmi3OK : fail((Instance *)instance, "fmi3GetOutputDerivatives: maxOutputDerivativeOrder is 0");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *c = (Instance *)instance;
    char buf[256];
    *eventHandlingNeeded = fmi3False;
    *terminateSimulation = fmi3False;
    *earlyReturn = fmi3False;
    *lastSuccessfulTime = model_time(&c->s);
    if (c->mode != M_STEP) return fail(c, "fmi3DoStep: not initialised (or in error)");
    if (!(isfinite(h) && h > 0.0)) return fail(c, "fmi3DoStep: step size must be > 0 s");
    double now = model_time(&c->s);
    if (fabs(t - now) > 1e-9 * (1.0 + fabs(t))) {
        snprintf(buf, sizeof buf, "fmi3DoStep: communication point %.9g s differs from the FMU time %.9g s", t, now);
        return fail(c, buf);
    }
    const char *msg = model_check_inputs(&c->s, buf, sizeof buf);
    if (msg) return fail(c, msg);
    if (model_do_step(&c->s, h, buf, sizeof buf) != 0) return fail(c, buf);
    *lastSuccessfulTime = model_time(&c->s);
    return fmi3OK;
}
