/* FMI 2.0 Co-Simulation interface of arm_servo (glue only; the model is in model.c). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "model.h"

#ifndef INSTANTIATION_TOKEN
#error "compile with -DINSTANTIATION_TOKEN=\"{guid}\" (the build writes the same GUID into modelDescription.xml)"
#endif

typedef enum { M_INSTANTIATED, M_INIT, M_STEP, M_TERMINATED, M_ERROR } Mode;

typedef struct {
    ModelState s;
    Mode mode;
    fmi2CallbackFunctions cb;
    char name[128];
    fmi2Boolean logging;
    double t_start;
} Instance;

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
    char buf[128];
    snprintf(buf, sizeof buf, "%s: value reference %u is unknown or not settable", fn, (unsigned)vr);
    return fail(c, "%s", buf);
}

/* ---- value references -> storage ------------------------------------------------ */

static double *real_ptr(ModelState *s, fmi2ValueReference vr, int *settable_in_step) {
    unsigned g = vr / 100, i = vr % 100;
    *settable_in_step = 0;
    if (g == G_SCALAR) {
        if (i == VR_TOOL_D) return &s->tool_d;
        if (i == VR_H_MAX) return &s->h_max;
        return NULL;
    }
    if (g == G_POSE) return i < N_POSE ? &s->pose[i] : NULL;
    if (i >= N_MAX) return NULL;
    switch (g) {
    case G_Q_REF: *settable_in_step = 1; return &s->q_ref[i];
    case G_QD_REF: *settable_in_step = 1; return &s->qd_ref[i];
    case G_QDD_REF: *settable_in_step = 1; return &s->qdd_ref[i];
    case G_Q: return &s->q[i];
    case G_QD: return &s->qd[i];
    case G_QDD: return &s->qdd[i];
    case G_A: return &s->a[i];
    case G_ALPHA: return &s->alpha[i];
    case G_D: return &s->d[i];
    case G_THETA: return &s->theta[i];
    case G_LOWER: return &s->lower[i];
    case G_UPPER: return &s->upper[i];
    case G_KP: return &s->kp[i];
    case G_KV: return &s->kv[i];
    case G_VMAX: return &s->v_max[i];
    case G_AMAX: return &s->a_max[i];
    case G_Q0: return &s->q0[i];
    case G_QD0: return &s->qd0[i];
    default: return NULL;
    }
}

static int is_output(fmi2ValueReference vr) {
    unsigned g = vr / 100;
    return g == G_Q || g == G_QD || g == G_QDD || g == G_POSE || g == G_POS_FLAG || g == G_VEL_FLAG ||
           g == G_ACC_FLAG;
}

static int *int_ptr(ModelState *s, fmi2ValueReference vr) {
    if (vr == VR_N_JOINTS) return &s->n;
    if (vr == VR_CONVENTION) return &s->convention;
    if (vr / 100 == G_TYPE && vr % 100 < N_MAX) return &s->type[vr % 100];
    return NULL;
}

static bool *bool_ptr(ModelState *s, fmi2ValueReference vr) {
    unsigned g = vr / 100, i = vr % 100;
    if (i >= N_MAX) return NULL;
    if (g == G_POS_FLAG) return &s->pos_flag[i];
    if (g == G_VEL_FLAG) return &s->vel_flag[i];
    if (g == G_ACC_FLAG) return &s->acc_flag[i];
    return NULL;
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
                                   "arm_servo supports Co-Simulation only");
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
    snprintf(c->name, sizeof c->name, "%s", name ? name : "arm_servo");
    c->logging = loggingOn;
    set_defaults(&c->s);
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
    const char *msg = check_parameters(&c->s, buf, sizeof buf);
    if (!msg) msg = check_inputs(&c->s, buf, sizeof buf);
    if (msg) return fail(c, "invalid value: %s", msg);
    initialize_state(&c->s, c->t_start);
    c->mode = M_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    c->mode = M_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    set_defaults(&c->s);
    c->t_start = 0.0;
    c->mode = M_INSTANTIATED;
    return fmi2OK;
}

/* ---- getters and setters ------------------------------------------------------- */

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Instance *c = (Instance *)comp;
    int step;
    for (size_t k = 0; k < n; k++) {
        double *p = real_ptr(&c->s, vr[k], &step);
        if (!p) return bad_vr(c, "fmi2GetReal", vr[k]);
        value[k] = *p;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Instance *c = (Instance *)comp;
    int step;
    for (size_t k = 0; k < n; k++) {
        double *p = real_ptr(&c->s, vr[k], &step);
        if (!p || is_output(vr[k])) return bad_vr(c, "fmi2SetReal", vr[k]);
        if (c->mode == M_STEP && !step) return fail(c, "%s", "fmi2SetReal: parameters are fixed after initialisation");
        *p = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
    Instance *c = (Instance *)comp;
    for (size_t k = 0; k < n; k++) {
        int *p = int_ptr(&c->s, vr[k]);
        if (!p) return bad_vr(c, "fmi2GetInteger", vr[k]);
        value[k] = *p;
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]) {
    Instance *c = (Instance *)comp;
    if (c->mode != M_INSTANTIATED && c->mode != M_INIT)
        return fail(c, "%s", "fmi2SetInteger: integer parameters are fixed after initialisation");
    for (size_t k = 0; k < n; k++) {
        int *p = int_ptr(&c->s, vr[k]);
        if (!p) return bad_vr(c, "fmi2SetInteger", vr[k]);
        *p = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
    Instance *c = (Instance *)comp;
    for (size_t k = 0; k < n; k++) {
        bool *p = bool_ptr(&c->s, vr[k]);
        if (!p) return bad_vr(c, "fmi2GetBoolean", vr[k]);
        value[k] = *p ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]) {
    (void)vr; (void)value;
    return n == 0 ? fmi2OK : fail((Instance *)comp, "%s", "fmi2SetBoolean: arm_servo has no Boolean inputs");
}

fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
    (void)vr; (void)value;
    return n == 0 ? fmi2OK : fail((Instance *)comp, "%s", "fmi2GetString: arm_servo has no String variables");
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String value[]) {
    (void)vr; (void)value;
    return n == 0 ? fmi2OK : fail((Instance *)comp, "%s", "fmi2SetString: arm_servo has no String variables");
}

/* ---- FMU state: the ModelState struct is plain data, so a copy is a snapshot ------ */

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (!*state) *state = c->cb.allocateMemory(1, sizeof(ModelState));
    if (!*state) return fail(c, "%s", "fmi2GetFMUstate: out of memory");
    memcpy(*state, &c->s, sizeof(ModelState));
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    Instance *c = (Instance *)comp;
    memcpy(&c->s, state, sizeof(ModelState));
    c->mode = M_STEP;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (state && *state) { c->cb.freeMemory(*state); *state = NULL; }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    (void)comp; (void)state;
    *size = sizeof(ModelState);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    if (size < sizeof(ModelState)) return fail((Instance *)comp, "%s", "fmi2SerializeFMUstate: buffer too small");
    memcpy(bytes, state, sizeof(ModelState));
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    Instance *c = (Instance *)comp;
    if (size != sizeof(ModelState)) return fail(c, "%s", "fmi2DeSerializeFMUstate: wrong size");
    if (!*state) *state = c->cb.allocateMemory(1, sizeof(ModelState));
    if (!*state) return fail(c, "%s", "fmi2DeSerializeFMUstate: out of memory");
    memcpy(*state, bytes, sizeof(ModelState));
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
    /* The reference's derivatives are inputs themselves (qd_ref, qdd_ref). */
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
    if (fabs(t - c->s.time) > 1e-9 * (1.0 + fabs(t))) {
        snprintf(buf, sizeof buf, "fmi2DoStep: communication point %.9g s differs from the FMU time %.9g s", t,
                 c->s.time);
        return fail(c, "%s", buf);
    }
    const char *msg = check_inputs(&c->s, buf, sizeof buf);
    if (msg) return fail(c, "%s", msg);
    if (do_step(&c->s, h) != 0) {
        snprintf(buf, sizeof buf, "state became non-finite in the step from t = %.9g s", t);
        return fail(c, "%s", buf);
    }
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
    *value = c->s.time;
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
