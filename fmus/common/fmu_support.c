/* Start values and min/max bounds of the FMU (shared by the FMI 2 and FMI 3 glue), the
 * substep count of a doStep and the input check of the arm models' joint references. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "model_api.h"
#include "start_values.h"   /* generated per FMU by pipeline/fmu/build.py */

void fmu_set_start_values(ModelState *s) {
    model_clear(s);
    for (size_t k = 0; k < sizeof START_VALUES / sizeof START_VALUES[0]; k++) {
        const StartValue *v = &START_VALUES[k];
        VarKind kind;
        void *p = model_variable(s, v->vr, v->type, &kind);
        if (!p) continue;  /* cannot happen: the build writes only the model's variables */
        if (v->type == VAR_REAL) *(double *)p = v->r;
        else if (v->type == VAR_INT || v->type == VAR_ENUM) *(int *)p = v->i;
        else *(bool *)p = v->i != 0;
    }
}

const char *fmu_check_joint_references(int n, const double *q_ref, const double *qd_ref, const double *qdd_ref,
                                       double t, char *buf, int len) {
    const char *names[3] = {"q", "qd", "qdd"};
    const double *v[3] = {q_ref, qd_ref, qdd_ref};
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) {
            if (!isfinite(v[k][i])) {
                snprintf(buf, len, "input %s%d_ref = %g is not finite at t = %g s", names[k], i + 1, v[k][i], t);
                return buf;
            }
        }
    }
    return NULL;
}

const char *fmu_check_bounds(ModelState *s, char *buf, int len) {
    for (size_t k = 0; k < sizeof BOUNDS / sizeof BOUNDS[0]; k++) {
        const Bound *b = &BOUNDS[k];
        VarKind kind;
        const double *p = (const double *)model_variable(s, b->vr, VAR_REAL, &kind);
        if (!p) continue;  /* cannot happen: the build writes only the model's variables */
        if (!(*p >= b->min && *p <= b->max)) {  /* also refuses NaN */
            snprintf(buf, len, "%s = %.15g is outside [%.15g, %.15g] (min, max of the model description)",
                     b->name, *p, b->min, b->max);
            return buf;
        }
    }
    return NULL;
}

int fmu_substeps(double h, double h_max, char *buf, int len) {
    double m = ceil(h / h_max - 1e-9);  /* double: no overflow for any h / h_max */
    if (!(m <= FMU_MAX_SUBSTEPS)) {
        snprintf(buf, len, "a communication step of %.9g s needs %.6g internal steps of h_max = %.9g s, more than "
                 "the work budget of %.0f per doStep; use shorter communication steps (at most %.9g s)", h, m,
                 h_max, FMU_MAX_SUBSTEPS, FMU_MAX_SUBSTEPS * h_max);
        return -1;
    }
    return m < 1.0 ? 1 : (int)m;
}
