/* Start values of the FMU (shared by the FMI 2 and FMI 3 glue) and the input check of the
 * arm models' joint references. */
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
        else if (v->type == VAR_INT) *(int *)p = v->i;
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
