/* FMI 2.0 Co-Simulation interface, shared by every model folder of fmus/ (glue only:
 * the model is behind model_api.h; the FMU's identity is in the generated fmu_config.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmu_config.h"
#include "model_api.h"

typedef enum { M_INSTANTIATED, M_INIT, M_STEP, M_TERMINATED, M_ERROR } Mode;

typedef struct {
    ModelState s;
    Mode mode;
    fmi2CallbackFunctions cb;
    char name[128];
    fmi2Boolean logging;
    double t_start;
} Instance;

/* An FMU state: the model state, the instance's mode and start time (so a state taken before
 * initialisation restores an instance that is not initialised) and the instantiation token
 * (a state of another FMU or build is refused). */
typedef struct {
    char token[64];
    Mode mode;
    double t_start;
    ModelState s;
} FmuState;

static void logmsg(Instance *c, fmi2Status st, const char *cat, const char *fmt, ...) {
    if (!c->cb.logger || (st == fmi2OK && !c->logging)) return;
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    c->cb.logger(c->cb.componentEnvironment, c->name, st, cat, "%s", buf);
}

static fmi2Status fail(Instance *c, const char *fmt, const char *what) {
    c->mode = M_ERROR;
    logmsg(c, fmi2Error, "logStatusError", fmt, what);
    return fmi2Error;
}

static fmi2Status bad_vr(Instance *c, const char *fn, fmi2ValueReference vr) {
    char buf[160];
    snprintf(buf, sizeof buf, "%s: value reference %u is unknown or not settable", fn, (unsigned)vr);
    return fail(c, "%s", buf);
}

/* Storage of vr for a setter, or NULL (with the error logged) if it may not be set now. */
static void *settable(Instance *c, const char *fn, fmi2ValueReference vr, VarType type) {
    VarKind kind;
    void *p = model_variable(&c->s, vr, type, &kind);
    if (!p && type == VAR_INT) p = model_variable(&c->s, vr, VAR_ENUM, &kind);  /* fmi2: Enumeration as Integer */
    if (!p || kind == VAR_OUTPUT || kind == VAR_CONSTANT) { bad_vr(c, fn, vr); return NULL; }
    if (kind == VAR_PARAMETER && c->mode != M_INSTANTIATED && c->mode != M_INIT) {
        char buf[160];
        snprintf(buf, sizeof buf, "%s: value reference %u is a parameter, fixed after initialisation", fn,
                 (unsigned)vr);
        fail(c, "%s", buf);
        return NULL;
    }
    return p;
}

/* ---- life cycle ---------------------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)location; (void)visible;
    if (!cb || !cb->allocateMemory || !cb->freeMemory) return NULL;
    if (type != fmi2CoSimulation) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                                   "%s supports Co-Simulation only", MODEL_IDENTIFIER_STR);
        return NULL;
    }
    if (!guid || strcmp(guid, INSTANTIATION_TOKEN) != 0) {
        if (cb->logger) cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                                   "GUID %s does not match this binary's %s", guid ? guid : "(null)",
                                   INSTANTIATION_TOKEN);
        return NULL;
    }
    Instance *c = (Instance *)cb->allocateMemory(1, sizeof(Instance));
    if (!c) return NULL;
    c->cb = *cb;
    snprintf(c->name, sizeof c->name, "%s", name ? name : MODEL_IDENTIFIER_STR);
    c->logging = loggingOn;
    fmu_set_start_values(&c->s);
    c->mode = M_INSTANTIATED;
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (c) c->cb.freeMemory(c);
}

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n; (void)cats;
    ((Instance *)comp)->logging = on;
    return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real tStart,
                               fmi2Boolean stopDefined, fmi2Real tStop) {
    (void)tolDefined; (void)tol; (void)stopDefined; (void)tStop;
    Instance *c = (Instance *)comp;
    if (c->mode != M_INSTANTIATED) return fail(c, "%s", "fmi2SetupExperiment is allowed only after instantiation");
    c->t_start = tStart;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (c->mode != M_INSTANTIATED) return fail(c, "%s", "fmi2EnterInitializationMode: wrong state");
    c->mode = M_INIT;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    char buf[256];
    if (c->mode != M_INIT) return fail(c, "%s", "fmi2ExitInitializationMode: wrong state");
    const char *msg = model_check_parameters(&c->s, buf, sizeof buf);
    if (!msg) msg = fmu_check_bounds(&c->s, buf, sizeof buf);
    if (!msg) msg = model_check_inputs(&c->s, buf, sizeof buf);
    if (msg) return fail(c, "invalid value: %s", msg);
    model_initialize(&c->s, c->t_start);
    c->mode = M_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    ((Instance *)comp)->mode = M_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    fmu_set_start_values(&c->s);
    c->t_start = 0.0;
    c->mode = M_INSTANTIATED;
    return fmi2OK;
}

/* ---- getters and setters ------------------------------------------------------- */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Instance *c = (Instance *)comp;
    VarKind kind;
    for (size_t k = 0; k < n; k++) {
        double *p = (double *)model_variable(&c->s, vr[k], VAR_REAL, &kind);
        if (!p) return bad_vr(c, "fmi2GetReal", vr[k]);
        value[k] = *p;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Instance *c = (Instance *)comp;
    for (size_t k = 0; k < n; k++) {
        double *p = (double *)settable(c, "fmi2SetReal", vr[k], VAR_REAL);
        if (!p) return fmi2Error;
        *p = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
    Instance *c = (Instance *)comp;
    VarKind kind;
    for (size_t k = 0; k < n; k++) {
        int *p = (int *)model_variable(&c->s, vr[k], VAR_INT, &kind);
        if (!p) p = (int *)model_variable(&c->s, vr[k], VAR_ENUM, &kind);
        if (!p) return bad_vr(c, "fmi2GetInteger", vr[k]);
        value[k] = *p;
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]) {
    Instance *c = (Instance *)comp;
    for (size_t k = 0; k < n; k++) {
        int *p = (int *)settable(c, "fmi2SetInteger", vr[k], VAR_INT);
        if (!p) return fmi2Error;
        *p = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
    Instance *c = (Instance *)comp;
    VarKind kind;
    for (size_t k = 0; k < n; k++) {
        bool *p = (bool *)model_variable(&c->s, vr[k], VAR_BOOL, &kind);
        if (!p) return bad_vr(c, "fmi2GetBoolean", vr[k]);
        value[k] = *p ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]) {
    Instance *c = (Instance *)comp;
    for (size_t k = 0; k < n; k++) {
        bool *p = (bool *)settable(c, "fmi2SetBoolean", vr[k], VAR_BOOL);
        if (!p) return fmi2Error;
        *p = value[k] != fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
    (void)value;
    return n == 0 ? fmi2OK : bad_vr((Instance *)comp, "fmi2GetString", vr[0]);
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String value[]) {
    (void)value;
    return n == 0 ? fmi2OK : bad_vr((Instance *)comp, "fmi2SetString", vr[0]);
}

/* ---- FMU state: ModelState is plain data, so a copy is a snapshot --------------- */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (c->mode == M_ERROR) return fail(c, "%s", "fmi2GetFMUstate: the instance is in error (reset it first)");
    if (!*state) *state = c->cb.allocateMemory(1, sizeof(FmuState));
    if (!*state) return fail(c, "%s", "fmi2GetFMUstate: out of memory");
    FmuState *f = (FmuState *)*state;
    memset(f->token, 0, sizeof f->token);
    snprintf(f->token, sizeof f->token, "%s", INSTANTIATION_TOKEN);
    f->mode = c->mode;
    f->t_start = c->t_start;
    memcpy(&f->s, &c->s, sizeof(ModelState));
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    Instance *c = (Instance *)comp;
    const FmuState *f = (const FmuState *)state;
    if (!f) return fail(c, "%s", "fmi2SetFMUstate: no state");
    if (strncmp(f->token, INSTANTIATION_TOKEN, sizeof f->token) != 0)
        return fail(c, "%s", "fmi2SetFMUstate: the state belongs to another FMU (instantiation token differs)");
    memcpy(&c->s, &f->s, sizeof(ModelState));
    c->mode = f->mode;   /* e.g. a state of Instantiated mode restores an instance to initialise */
    c->t_start = f->t_start;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (state && *state) { c->cb.freeMemory(*state); *state = NULL; }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    (void)comp; (void)state;
    *size = sizeof(FmuState);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    if (size < sizeof(FmuState)) return fail((Instance *)comp, "%s", "fmi2SerializeFMUstate: buffer too small");
    memcpy(bytes, state, sizeof(FmuState));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (size != sizeof(FmuState)) return fail(c, "%s", "fmi2DeSerializeFMUstate: wrong size");
    const FmuState *f = (const FmuState *)(const void *)bytes;
    if (strncmp(f->token, INSTANTIATION_TOKEN, sizeof f->token) != 0)
        return fail(c, "%s", "fmi2DeSerializeFMUstate: the state belongs to another FMU (instantiation token differs)");
    if (!*state) *state = c->cb.allocateMemory(1, sizeof(FmuState));
    if (!*state) return fail(c, "%s", "fmi2DeSerializeFMUstate: out of memory");
    memcpy(*state, bytes, sizeof(FmuState));
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real du[],
                                        fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)du; (void)dz;
    return fail((Instance *)comp, "%s", "fmi2GetDirectionalDerivative: not provided (see modelDescription)");
}

/* ---- co-simulation ------------------------------------------------------------- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)order; (void)value;
    return n == 0 ? fmi2OK : fail((Instance *)comp, "%s", "fmi2SetRealInputDerivatives: canInterpolateInputs is false");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)order; (void)value;
    return n == 0 ? fmi2OK : fail((Instance *)comp, "%s", "fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    (void)noSetPrior;
    Instance *c = (Instance *)comp;
    char buf[256];
    if (c->mode != M_STEP) return fail(c, "%s", "fmi2DoStep: not initialised (or in error)");
    if (!(isfinite(h) && h > 0.0)) return fail(c, "%s", "fmi2DoStep: step size must be > 0 s");
    double now = model_time(&c->s);
    if (fabs(t - now) > 1e-9 * (1.0 + fabs(t))) {
        snprintf(buf, sizeof buf, "fmi2DoStep: communication point %.9g s differs from the FMU time %.9g s", t, now);
        return fail(c, "%s", buf);
    }
    const char *msg = model_check_inputs(&c->s, buf, sizeof buf);
    if (msg) return fail(c, "%s", msg);
    if (model_do_step(&c->s, h, buf, sizeof buf) != 0) return fail(c, "%s", buf);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component comp) {
    return fail((Instance *)comp, "%s", "fmi2CancelStep: doStep is synchronous");
}

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value) {
    (void)comp; (void)s;
    *value = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    Instance *c = (Instance *)comp;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = model_time(&c->s);
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value) {
    (void)comp; (void)s; (void)value;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)comp;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value) {
    (void)comp; (void)s; (void)value;
    return fmi2Discard;
}
