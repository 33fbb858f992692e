/* arm_servo: joint-level servo model of a serial arm (see README.md for the equations).
 *
 * This folder holds the model only; the FMI 2.0 and 3.0 interfaces are the shared glue
 * of fmus/common (model_api.h is the contract), and the start values of each arm's FMU
 * come from the generated fmu_config.h.
 *
 * One source serves any arm file: the DH table, joint types, DH convention, servo gains
 * and limits are FMU parameters; the tool pose comes from arm_servo_fk(), C code that
 * CasADi generates from the pipeline's kinematics (pipeline/fmu/servo/codegen.py).
 */
#ifndef ARM_SERVO_MODEL_H
#define ARM_SERVO_MODEL_H

#include <stdbool.h>

#define N_MAX 8          /* joints the generated FK accepts; unused rows are identity */
#define N_POSE 12        /* tool position (3) and rotation matrix column by column (9) */

/* Value references: 100 * group + joint index (0-based), or 100 * group + entry. */
enum {
    G_SCALAR = 0,   /* 0 n_joints, 1 convention, 2 tool_d, 3 h_max */
    G_Q_REF = 1, G_QD_REF = 2, G_QDD_REF = 3,           /* inputs */
    G_Q = 4, G_QD = 5, G_QDD = 6,                       /* outputs */
    G_POS_FLAG = 7, G_VEL_FLAG = 8, G_ACC_FLAG = 9,     /* Boolean outputs */
    G_TYPE = 10, G_A = 11, G_ALPHA = 12, G_D = 13, G_THETA = 14,
    G_LOWER = 15, G_UPPER = 16, G_KP = 17, G_KV = 18, G_VMAX = 19, G_AMAX = 20,
    G_Q0 = 21, G_QD0 = 22,                              /* parameters */
    G_POSE = 30                                         /* tool pose outputs */
};
enum { VR_N_JOINTS = 0, VR_CONVENTION = 1, VR_TOOL_D = 2, VR_H_MAX = 3, VR_TIME = 99 };

/* Everything that defines the simulation state; get/set FMU state copies it whole. */
typedef struct {
    /* parameters */
    int n, convention, type[N_MAX];
    double a[N_MAX], alpha[N_MAX], d[N_MAX], theta[N_MAX];
    double lower[N_MAX], upper[N_MAX], kp[N_MAX], kv[N_MAX], v_max[N_MAX], a_max[N_MAX];
    double q0[N_MAX], qd0[N_MAX], tool_d, h_max;
    /* inputs (held as a second-order Taylor expansion over a communication step) */
    double q_ref[N_MAX], qd_ref[N_MAX], qdd_ref[N_MAX];
    /* continuous states and outputs */
    double time, q[N_MAX], qd[N_MAX], qdd[N_MAX], pose[N_POSE];
    /* limit flags: raised if the condition held at any internal step of the last doStep */
    bool pos_flag[N_MAX], vel_flag[N_MAX], acc_flag[N_MAX];
} ModelState;

/* Joint acceleration [rad/s^2 or m/s^2] of joint i at state (q, qd) for reference
 * (r, rd, rdd); *v_sat and *a_sat report whether the velocity command and the
 * acceleration were saturated. */
double servo_acceleration(const ModelState *s, int i, double q, double qd, double r, double rd,
                          double rdd, bool *v_sat, bool *a_sat);

/* The FMI glue's interface (model_variable, model_clear, model_check_parameters,
 * model_check_inputs, model_initialize, model_do_step, model_time) is declared in
 * fmus/common/model_api.h. */

#endif
