/* arm_dynamics: rigid-body dynamics of a serial arm with a joint-torque controller, torque
 * saturation at each motor's peak and a motor speed check (README.md has the equations).
 *
 * This folder holds the model only; the FMI 2.0 and 3.0 interfaces are the shared glue of
 * fmus/common (model_api.h is the contract), and the start values of each arm's FMU come
 * from the generated start_values.h.
 *
 * The hand-written C knows no arm. M(q, p), h(q, qd, p) = C(q, qd) qd + g(q, p) and g(q, p)
 * (arm_dynamics_terms) and the tool pose (arm_dynamics_pose) are C code that CasADi generates
 * per arm from the pipeline's own RNEA and kinematics (pipeline/fmu/dynamics/codegen.py);
 * arm_dynamics_arm.h, generated with them, gives N_JOINTS and N_DESIGN. The design vector p,
 * the motors (gear, rotor inertia, friction, peak torque, speed), the controller and its
 * gains are FMU parameters.
 */
#ifndef ARM_DYNAMICS_MODEL_H
#define ARM_DYNAMICS_MODEL_H

#include <stdbool.h>

#include "arm_dynamics_arm.h"   /* generated: ARM_NAME, N_JOINTS, N_DESIGN */

#define N_POSE 12                                    /* tool position (3), rotation column by column (9) */
#define N_P_ALLOC (N_DESIGN > 0 ? N_DESIGN : 1)      /* C has no zero-length arrays */

/* Controllers (parameter `controller`). */
enum { CTRL_PASSIVE = 0, CTRL_COMPUTED_TORQUE = 1, CTRL_PD_GRAVITY = 2 };

/* Value references: 100 * group + joint index (0-based), or 100 * group + entry. */
enum {
    G_SCALAR = 0,                                        /* 0 controller, 1 h_max, 99 time */
    G_Q_REF = 1, G_QD_REF = 2, G_QDD_REF = 3,            /* inputs */
    G_Q = 4, G_QD = 5, G_QDD = 6,                        /* outputs */
    G_TAU = 7, G_TAU_CMD = 8, G_LOAD = 9, G_MOTOR_TORQUE = 10, G_MOTOR_SPEED = 11, G_SAT_TIME = 12,
    G_TAU_SAT = 13, G_SPEED_LIMIT = 14,                  /* Boolean outputs */
    G_OMEGA = 20, G_ZETA = 21, G_TAU_PEAK = 22, G_MAX_SPEED = 23, G_GEAR = 24, G_ROTOR = 25,
    G_VISCOUS = 26, G_COULOMB = 27, G_Q0 = 28, G_QD0 = 29, /* parameters per joint */
    G_DESIGN = 30,                                       /* design vector p */
    G_POSE = 40                                          /* tool pose outputs */
};
enum { VR_CONTROLLER = 0, VR_H_MAX = 1, VR_TIME = 99 };

/* Everything that defines the simulation state; get/set FMU state copies it whole. */
typedef struct {
    /* parameters */
    int controller;
    double h_max, p[N_P_ALLOC];
    double omega[N_JOINTS], zeta[N_JOINTS], tau_peak[N_JOINTS], max_speed[N_JOINTS], gear[N_JOINTS],
        rotor[N_JOINTS], viscous[N_JOINTS], coulomb[N_JOINTS], q0[N_JOINTS], qd0[N_JOINTS];
    /* constant gains of the PD + gravity controller: M_ii(q_start) [kg m^2 or kg] */
    double pd_inertia[N_JOINTS];
    /* inputs (held as a second-order Taylor expansion over a communication step) */
    double q_ref[N_JOINTS], qd_ref[N_JOINTS], qdd_ref[N_JOINTS];
    /* continuous states and outputs */
    double time, q[N_JOINTS], qd[N_JOINTS], qdd[N_JOINTS];
    double tau[N_JOINTS], tau_cmd[N_JOINTS], motor_torque[N_JOINTS], motor_speed[N_JOINTS];
    double load[N_JOINTS];       /* largest |tau_cmd| / tau_peak over the last step */
    double sat_time[N_JOINTS];   /* first time the torque saturated since initialisation, -1 never */
    double pose[N_POSE];
    /* raised if the condition held at any internal sub-step boundary of the last doStep */
    bool tau_sat[N_JOINTS], speed_limit[N_JOINTS];
} ModelState;

/* The model at one state: accelerations, applied and commanded torques, saturation side
 * (-1 at -tau_peak, +1 at +tau_peak, 0 free). */
typedef struct {
    double qdd[N_JOINTS], tau[N_JOINTS], tau_cmd[N_JOINTS];
    int sat[N_JOINTS];
} Evaluation;

/* Evaluate the controller and the forward dynamics at (q, qd), `dt` seconds into the current
 * communication step; 0 on success, -1 if M(q) is not positive definite (message in buf). */
int arm_evaluate(const ModelState *s, double dt, const double *q, const double *qd, Evaluation *e,
                 char *buf, int len);

/* The FMI glue's interface (model_variable, model_clear, model_check_parameters,
 * model_check_inputs, model_initialize, model_do_step, model_time) is declared in
 * fmus/common/model_api.h. */

#endif
