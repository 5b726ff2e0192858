/* The batch core in compiled code: loops over N samples of the numpy core's functions, one
   call per batch (hexamodel._compiled.batch binds them; the numpy functions are the reference).

   Every function reads the platform's constants (the layout HB_* below, packed by
   hexamodel._compiled.batch.platform_constants) and contiguous arrays of N samples (poses, rates,
   accelerations, forces (N, 6); Jacobians (N, 6, 6)), and writes arrays of the same form.
   The arithmetic follows the numpy core's term for term (the same products and sums in the
   same order), so the two agree to rounding. Where numpy's result for a sample depends on
   the whole batch or on LAPACK's handling of an exactly singular matrix or a non-finite SVD,
   the function does not guess: it returns how many such samples it met, and the caller
   redoes the call in numpy. */
#ifndef HEXA_BATCH_H
#define HEXA_BATCH_H

#include <stddef.h>

#define HB_BASE 0          /* 18: base joints b_i, base frame [m] */
#define HB_TOP 18          /* 18: platform joints a_i, platform frame [m] */
#define HB_MASS 36         /* payload mass [kg] */
#define HB_INERTIA 37      /* 9: inertia tensor about the centre of mass, platform axes [kg m^2] */
#define HB_PRODUCTS 46     /* 1 if the payload has products of inertia, else 0 */
#define HB_COM 47          /* 3: centre of mass, platform frame [m] */
#define HB_GRAVITY 50      /* [m/s^2] */
#define HB_LEGS 51         /* 6: cylinder mass, com, inertia; piston mass, com, inertia */
#define HB_MASSLESS 57     /* 1 if the legs are massless, else 0 */
#define HB_FRICTION 58     /* 3: viscous [N s/m], Coulomb [N], smoothing speed [m/s] */
#define HB_BASE_AXES 61    /* 18: base joints' mounting axes, base frame, unit */
#define HB_TOP_AXES 79     /* 18: platform joints' mounting axes, platform frame, unit */
#define HB_SCALE 97        /* platform joint-circle radius [m] */
#define HB_CONSTANTS 98

int hexa_batch_constants(void);

/* Leg lengths, speeds and accelerations (lengths, speeds, accelerations may each be NULL;
   rate and acceleration may be NULL for zero). */
void hexa_batch_legs(const double *c, size_t n, const double *pose, const double *rate,
                     const double *acceleration, double *lengths, double *speeds,
                     double *accelerations);

/* The pose Jacobian (twist = 0) or the twist Jacobian (twist = 1), (N, 6, 6). */
void hexa_batch_jacobian(const double *c, size_t n, const double *pose, int twist,
                         double *jacobian);

/* Joint angles [rad] and their cosines at the base and platform joints (any may be NULL). */
void hexa_batch_joint_angles(const double *c, size_t n, const double *pose, double *base,
                             double *top, double *base_cosine, double *top_cosine);

/* det of the twist Jacobian (analysis.singularities); returns the samples it could not take
   (a non-finite Jacobian: numpy decides there). */
size_t hexa_batch_determinant(const double *c, size_t n, const double *pose, double *det);

/* Condition numbers of the scaled twist Jacobian; returns the samples it could not take
   (a non-finite Jacobian: numpy's SVD fails or warns there). */
size_t hexa_batch_condition(const double *c, size_t n, const double *pose, double scale,
                            double *condition);

/* Actuator forces [N] (legs: the legs' inertia and weight; friction: the actuators');
   returns the samples whose Jacobian is exactly singular (their forces are left NaN). */
size_t hexa_batch_inverse_dynamics(const double *c, size_t n, const double *pose,
                                   const double *rate, const double *acceleration, int legs,
                                   int friction, double *forces);

/* Everything hexamodel.analysis.simulate needs in one pass: lengths, speeds, accelerations,
   forces (legs and friction), condition number (scale), joint angles and (where base_cosine
   and top_cosine are not NULL) their cosines, and the limit rule (hexamodel.step.contract.within_limits) where limits is not NULL: limits = min
   and max length [m], max speed [m/s], max force [N], max condition, cos of the base and
   platform joints' angle limits (-2: none); stroke, speed, force, joint (N, 6) and singular
   (N) out, 0/1 bytes. Returns the samples inverse_dynamics or condition would hand back. */
size_t hexa_batch_simulate(const double *c, size_t n, const double *pose, const double *rate,
                           const double *acceleration, double scale, double *lengths,
                           double *speeds, double *accelerations, double *forces,
                           double *condition, double *base, double *top,
                           double *base_cosine, double *top_cosine, const double *limits,
                           unsigned char *stroke, unsigned char *speed, unsigned char *force,
                           unsigned char *joint, unsigned char *singular);

/* Pose accelerations from the equations of motion under actuator forces; returns the
   samples whose mass matrix is exactly singular. */
size_t hexa_batch_pose_accelerations(const double *c, size_t n, const double *pose,
                                     const double *rate, const double *forces, int legs,
                                     int friction, double *pose_acceleration);

/* Forward kinematics by Newton-Raphson, as hexamodel.kinematics.forward: guess (N, 6) start
   poses; pose (N, 6) out (NaN where not converged), converged (N), iterations (N), residual
   (N). Returns the samples where a Newton step met an exactly singular Jacobian (numpy's
   pseudo-inverse of the whole batch then). */
size_t hexa_batch_forward_kinematics(const double *c, size_t n, const double *lengths,
                                     const double *guess, double tolerance,
                                     int max_iterations, double max_angle_step,
                                     int continuation, double *pose, int *converged,
                                     long *iterations, double *residual);

/* One fixed step of the platform under the leg servo (hexamodel.dynamics.control.PDGravity)
   for N runs: RK4 (method 0) or semi-implicit Euler (1). reference_lengths, reference_speeds
   (3, N, 6): the leg lengths and speeds of the servo's reference at t, t + dt/2, t + dt
   (Euler reads only the first); servo = stiffness, damping, gravity compensation with the
   legs (0/1); legs, friction: the plant. pose, rate (N, 6) in and out; forces (N, 6): the
   servo's forces at the start state. Returns the samples that met an exactly singular
   matrix. */
size_t hexa_batch_servo_step(const double *c, size_t n, const double *reference_lengths,
                             const double *reference_speeds, const double *servo, int legs,
                             int friction, double dt, int method, double *pose, double *rate,
                             double *forces);

/* The smallest distance [m] between the axes of the leg pairs (pair: 2 * pairs leg indices),
   as segments from the base joints to the platform joints, at each pose; NaN where a distance
   is NaN (hexamodel.analysis.workspace.leg_clearances). */
void hexa_batch_clearance(const double *c, size_t n, const double *pose, int pairs,
                          const int *pair, double *clearance);

/* hexamodel.analysis.workspace.reachability: per pose, every leg within [low, high]
   (within_stroke), and also (reachable) every joint within its angle limit where joints is
   set and, where interference is set, every leg pair at least diameter apart. limits: low,
   high [m], the base and platform joints' cosine limits, joints (0/1), interference (0/1),
   diameter [m]. */
void hexa_batch_reachability(const double *c, size_t n, const double *pose,
                             const double *limits, int pairs, const int *pair,
                             unsigned char *within_stroke, unsigned char *reachable);

/* The perception filters' loop: one second-order channel (x' = A x + B u, y = C x + D u,
   discretised by a first-order hold: phi (2x2), gamma0, gamma1 (2)) over n samples of three
   axes, from the state x0 (2, 3); u, y (n, 3). */
void hexa_batch_filter(const double *phi, const double *gamma0, const double *gamma1,
                       const double *c_row, double d, const double *x0, size_t n,
                       const double *u, double *y);

#endif
