/* The interface between the shared FMI glue (fmi2Functions.c, fmi3Functions.c,
 * fmu_support.c in this folder) and one model folder (fmus/<model>/model.c).
 *
 * A model folder provides model.h, which defines its ModelState struct (plain data:
 * the glue copies it whole for get/set/serialize FMU state), and model.c, which
 * implements the functions below. The build generates two headers per FMU:
 * fmu_config.h (MODEL_IDENTIFIER_STR, INSTANTIATION_TOKEN) and start_values.h (the
 * start value of every variable, the same values as modelDescription.xml), so the
 * shipped sources compile as they are and an FMU needs no start value set.
 */
#ifndef FMU_MODEL_API_H
#define FMU_MODEL_API_H

#include <stdbool.h>

#include "model.h"

/* VAR_ENUM: an Enumeration variable (an int in the model; FMI 2 reads and writes it with
 * fmi2Get/SetInteger, FMI 3 with fmi3Get/SetInt64). */
typedef enum { VAR_REAL, VAR_INT, VAR_BOOL, VAR_ENUM } VarType;

/* What the importer may do with a variable. */
typedef enum {
    VAR_PARAMETER,   /* set before initialisation ends, then fixed */
    VAR_INPUT,       /* set at any time */
    VAR_OUTPUT,      /* read only */
    VAR_CONSTANT     /* read only: a structural setting of the FMU (variability "constant") */
} VarKind;

/* Work bounds of one doStep, the same for every model of fmus/ (README of each model):
 * a communication step needs ceil(h / h_max) internal steps, computed in double precision;
 * more than FMU_MAX_SUBSTEPS are refused with a message (not run, and never an int overflow),
 * and h_max below FMU_H_MAX_FLOOR [s] is refused at initialisation. */
#define FMU_MAX_SUBSTEPS 100000.0
#define FMU_H_MAX_FLOOR 1e-9

/* The number of internal steps of a doStep of h [s] at internal step h_max [s] (>= 1), or -1
 * with a message in buf when it exceeds FMU_MAX_SUBSTEPS. */
int fmu_substeps(double h, double h_max, char *buf, int len);

/* A start value of start_values.h: value reference, type and value (ints and Booleans in
 * `i`, reals in `r`). */
typedef struct {
    unsigned vr;
    VarType type;
    int i;
    double r;
} StartValue;

/* The min/max attributes of a Real parameter of the model description (start_values.h):
 * checked by fmu_check_bounds when initialisation ends. */
typedef struct {
    unsigned vr;
    const char *name;
    double min, max;
} Bound;

/* Storage of variable `vr` of `type` in `s` (double *, int * or bool *) and its kind, or
 * NULL if the model has no such variable. */
void *model_variable(ModelState *s, unsigned vr, VarType type, VarKind *kind);

/* Clear everything in `s` (the glue then applies the start values). */
void model_clear(ModelState *s);

/* NULL when all parameters are valid, else a message in buf naming the parameter. */
const char *model_check_parameters(const ModelState *s, char *buf, int len);

/* NULL when all inputs are valid, else a message in buf naming the input and time. */
const char *model_check_inputs(const ModelState *s, char *buf, int len);

/* Initialise the states at time t0 [s] and compute the outputs there. */
void model_initialize(ModelState *s, double t0);

/* Advance by h [s]; 0 on success, -1 if the state became invalid (message in buf). */
int model_do_step(ModelState *s, double h, char *buf, int len);

/* The model's current time [s]. */
double model_time(const ModelState *s);

/* The glue's start-value helper (fmu_support.c): clear `s`, then write every start
 * value of fmu_config.h into it. */
void fmu_set_start_values(ModelState *s);

/* NULL when every Real parameter lies in its [min, max] of the model description, else a
 * message in buf naming the variable, its value and the allowed range. */
const char *fmu_check_bounds(ModelState *s, char *buf, int len);

/* For the arm models' model_check_inputs (fmu_support.c): NULL when the references q_ref,
 * qd_ref, qdd_ref of joints 1..n are finite, else a message in buf naming the input and the
 * time t [s], e.g. "input qd2_ref = nan is not finite at t = 0.2 s". */
const char *fmu_check_joint_references(int n, const double *q_ref, const double *qd_ref, const double *qdd_ref,
                                       double t, char *buf, int len);

#endif
