/* The batch core in compiled code (see hexa_batch.h): the numpy core's kinematics and
   dynamics (hexamodel.kinematics, hexamodel.dynamics), one sample at a time inside a loop over
   the batch. Each helper names the numpy function it follows; the products and sums are
   mostly written in numpy's order, and where they are not (a reciprocal multiplied instead of
   a division, LU solves of our own for LAPACK's), the results still agree to rounding, which
   is what tests/test_batch_core.py holds them to. What a state's geometry gives (rotation,
   arms, lengths, directions, moment arms) is computed once and shared by every quantity of
   that state. */

#include "hexa_batch.h"
#include "hexa_eigen.h"

#include <math.h>
#include <string.h>

/* A matrix as read-only, for a parameter declared const (C before C2X does not convert
   double (*)[3] to const double (*)[3] silently). */
#define RO3(a) ((const double(*)[3])(a))
#define RO6(a) ((const double(*)[6])(a))
#define RO7(a) ((const double(*)[7])(a))
#define RO66(a) ((const double(*)[6][6])(a))

int hexa_batch_constants(void) { return HB_CONSTANTS; }

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* y = M v */
static void matvec3(const double m[3][3], const double v[3], double y[3])
{
    for (int i = 0; i < 3; ++i)
        y[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
}

/* y = M^T v */
static void matvec3_t(const double m[3][3], const double v[3], double y[3])
{
    for (int i = 0; i < 3; ++i)
        y[i] = m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2];
}

/* The kinematic state of one sample (hexamodel.kinematics.platform_motion.PlatformMotion). */
typedef struct {
    double cp, sp, cy, sy; /* cos and sin of pitch and yaw */
    double R[3][3], E[3][3];
    double arm[6][3], length[6], u[6][3], moment[6][3]; /* moment: arm x u */
    double v[3], a[3], omega[3], alpha[3];
    double jv[6][3], ja[6][3], speed[6], acceleration[6];
    double I[3][3]; /* the payload's inertia about its centre of mass, base axes (dynamics) */
} motion;

/* kinematics.rotation.rotation_matrices (keeps the cosines and sines of pitch and yaw) */
static void rotation(const double angles[3], motion *m)
{
    const double cr = cos(angles[0]), cp = cos(angles[1]), cy = cos(angles[2]);
    const double sr = sin(angles[0]), sp = sin(angles[1]), sy = sin(angles[2]);
    double (*R)[3] = m->R;
    m->cp = cp;
    m->sp = sp;
    m->cy = cy;
    m->sy = sy;
    R[0][0] = cy * cp;
    R[0][1] = cy * sp * sr - sy * cr;
    R[0][2] = cy * sp * cr + sy * sr;
    R[1][0] = sy * cp;
    R[1][1] = sy * sp * sr + cy * cr;
    R[1][2] = sy * sp * cr - cy * sr;
    R[2][0] = -sp;
    R[2][1] = cp * sr;
    R[2][2] = cp * cr;
}

/* kinematics.rotation.euler_rate_matrices, from the angles' cosines and sines in m */
static void rate_matrix(motion *m)
{
    const double cp = m->cp, cy = m->cy, sp = m->sp, sy = m->sy;
    double (*E)[3] = m->E;
    E[0][0] = cy * cp;
    E[0][1] = -sy;
    E[0][2] = 0.0;
    E[1][0] = sy * cp;
    E[1][1] = cy;
    E[1][2] = 0.0;
    E[2][0] = -sp;
    E[2][1] = 0.0;
    E[2][2] = 1.0;
}

/* The leg lengths alone (kinematics.legs.inverse_kinematics). */
static void lengths_of(const double *c, const double pose[6], motion *m, double *lengths)
{
    rotation(pose + 3, m);
    for (int i = 0; i < 6; ++i) {
        const double *a = c + HB_TOP + 3 * i, *b = c + HB_BASE + 3 * i;
        double leg[3];
        for (int r = 0; r < 3; ++r)
            leg[r] = pose[r] + (a[0] * m->R[r][0] + a[1] * m->R[r][1] + a[2] * m->R[r][2]) -
                     b[r];
        lengths[i] = sqrt(leg[0] * leg[0] + leg[1] * leg[1] + leg[2] * leg[2]);
    }
}

/* kinematics.legs.leg_geometry */
static void geometry(const double *c, const double pose[6], motion *m)
{
    rotation(pose + 3, m);
    for (int i = 0; i < 6; ++i) {
        const double *a = c + HB_TOP + 3 * i, *b = c + HB_BASE + 3 * i;
        double leg[3];
        for (int r = 0; r < 3; ++r) {
            m->arm[i][r] = a[0] * m->R[r][0] + a[1] * m->R[r][1] + a[2] * m->R[r][2];
            leg[r] = pose[r] + m->arm[i][r] - b[r];
        }
        m->length[i] = sqrt(leg[0] * leg[0] + leg[1] * leg[1] + leg[2] * leg[2]);
        for (int r = 0; r < 3; ++r)
            m->u[i][r] = leg[r] / m->length[i];
        cross(m->arm[i], m->u[i], m->moment[i]);
    }
}

/* The rate-dependent part of kinematics.platform_motion.platform_motion, on the geometry and
   rate matrix in m; rate, acceleration NULL for zero. */
static void rates_of(const double *rate, const double *acceleration, motion *m)
{
    static const double zero[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    const double *qd = rate ? rate : zero, *qdd = acceleration ? acceleration : zero;
    const double cp = m->cp, cy = m->cy, sp = m->sp, sy = m->sy;
    const double dp = qd[4], dy = qd[5];
    const double dE[3][3] = {
        {-sy * cp * dy - cy * sp * dp, -cy * dy, 0.0},
        {cy * cp * dy - sy * sp * dp, -sy * dy, 0.0},
        {-cp * dp, 0.0, 0.0}};
    double e_acc[3], de_rate[3];
    matvec3(RO3(m->E), qd + 3, m->omega);
    matvec3(RO3(m->E), qdd + 3, e_acc);
    matvec3(dE, qd + 3, de_rate);
    for (int r = 0; r < 3; ++r) {
        m->alpha[r] = e_acc[r] + de_rate[r];
        m->v[r] = qd[r];
        m->a[r] = qdd[r];
    }
    for (int i = 0; i < 6; ++i) {
        double w_arm[3], a_arm[3], ww_arm[3];
        cross(m->omega, m->arm[i], w_arm);
        cross(m->alpha, m->arm[i], a_arm);
        cross(m->omega, w_arm, ww_arm);
        for (int r = 0; r < 3; ++r) {
            m->jv[i][r] = qd[r] + w_arm[r];
            m->ja[i][r] = qdd[r] + a_arm[r] + ww_arm[r];
        }
        const double l_dot = dot3(m->u[i], m->jv[i]);
        m->speed[i] = l_dot;
        m->acceleration[i] = (dot3(m->jv[i], m->jv[i]) - l_dot * l_dot) / m->length[i] +
                             dot3(m->u[i], m->ja[i]);
    }
}

/* kinematics.platform_motion.platform_motion; rate, acceleration NULL for zero. */
static void kinematics(const double *c, const double pose[6], const double *rate,
                       const double *acceleration, motion *m)
{
    geometry(c, pose, m);
    rate_matrix(m);
    rates_of(rate, acceleration, m);
}

static void world_inertia(const double *c, const double R[3][3], double I[3][3]);

/* kinematics, and the payload's inertia at the pose: what the dynamics read. */
static void dynamics_of(const double *c, const double pose[6], const double *rate,
                        const double *acceleration, motion *m)
{
    kinematics(c, pose, rate, acceleration, m);
    world_inertia(c, RO3(m->R), m->I);
}

/* Rows [u_i, (R a_i) x u_i] (twist) or [u_i, ((R a_i) x u_i) E] (pose). */
static void jacobian_rows(const motion *m, int twist, double J[6][6])
{
    for (int i = 0; i < 6; ++i) {
        const double *moment = m->moment[i];
        for (int r = 0; r < 3; ++r)
            J[i][r] = m->u[i][r];
        if (twist)
            for (int r = 0; r < 3; ++r)
                J[i][3 + r] = moment[r];
        else
            for (int r = 0; r < 3; ++r)
                J[i][3 + r] = moment[0] * m->E[0][r] + moment[1] * m->E[1][r] +
                              moment[2] * m->E[2][r];
    }
}

/* The transpose of jacobian_rows, J^T (columns: the legs), into the first six columns of an
   augmented system a (see solve6). */
static void jacobian_columns(const motion *m, int twist, double a[6][7])
{
    for (int i = 0; i < 6; ++i) {
        const double *moment = m->moment[i];
        for (int r = 0; r < 3; ++r)
            a[r][i] = m->u[i][r];
        if (twist)
            for (int r = 0; r < 3; ++r)
                a[3 + r][i] = moment[r];
        else
            for (int r = 0; r < 3; ++r)
                a[3 + r][i] = moment[0] * m->E[0][r] + moment[1] * m->E[1][r] +
                              moment[2] * m->E[2][r];
    }
}

/* Partial pivoting: the row in k..5 whose entry in column k is the first largest in
   magnitude (as LAPACK's getrf). column points at row 0's entry in column k; rows are
   stride doubles apart. */
static int pivot_row(const double *column, int stride, int k)
{
    int p = k;
    double largest = fabs(column[k * stride]);
    for (int i = k + 1; i < 6; ++i)
        if (fabs(column[i * stride]) > largest) {
            largest = fabs(column[i * stride]);
            p = i;
        }
    return p;
}

/* One step of the elimination: the pivot of column k (the first largest magnitude, as
   LAPACK's getrf) swapped into row k, then the rows below reduced by it (multipliers by the
   pivot's reciprocal, as its getf2), on columns k+1.. only: column k below the pivot and the
   columns left of it are never read again. Called with k = 0..5 as constants, so that each
   call's loops unroll. Returns the pivot's reciprocal, or 0 where the pivot is exactly zero. */
static inline double eliminate(double a[6][7], const int k)
{
    const int p = pivot_row(&a[0][k], 7, k);
    if (a[p][k] == 0.0)
        return 0.0;
    if (p != k)
        for (int j = k; j < 7; ++j) {
            const double t = a[k][j];
            a[k][j] = a[p][j];
            a[p][j] = t;
        }
    const double inverse = 1.0 / a[k][k];
    for (int i = k + 1; i < 6; ++i) {
        const double factor = a[i][k] * inverse;
        for (int j = k + 1; j < 7; ++j)
            a[i][j] -= factor * a[k][j];
    }
    return inverse;
}

/* Solve the augmented system a = [A | b] (6 x 7, overwritten) for x by Gaussian elimination
   with partial pivoting (eliminate) and back substitution by the pivots' reciprocals. Returns
   1 where a pivot is exactly zero (x is then NaN: numpy's solve refuses such a matrix),
   else 0. */
static int solve6(double a[6][7], double x[6])
{
    double inverse[6];
    if ((inverse[0] = eliminate(a, 0)) == 0.0 || (inverse[1] = eliminate(a, 1)) == 0.0
        || (inverse[2] = eliminate(a, 2)) == 0.0 || (inverse[3] = eliminate(a, 3)) == 0.0
        || (inverse[4] = eliminate(a, 4)) == 0.0 || (inverse[5] = eliminate(a, 5)) == 0.0) {
        for (int i = 0; i < 6; ++i)
            x[i] = NAN;
        return 1;
    }
    for (int i = 5; i >= 0; --i) {
        double sum = a[i][6];
        for (int j = i + 1; j < 6; ++j)
            sum -= a[i][j] * x[j];
        x[i] = sum * inverse[i];
    }
    return 0;
}

/* dynamics.payload.world_inertia */
static void world_inertia(const double *c, const double R[3][3], double I[3][3])
{
    const double *tensor = c + HB_INERTIA;
    if (c[HB_PRODUCTS] == 0.0) {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                I[i][j] = R[i][0] * tensor[0] * R[j][0] + R[i][1] * tensor[4] * R[j][1] +
                          R[i][2] * tensor[8] * R[j][2];
        return;
    }
    double T[3][3];
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
            T[i][k] = R[i][0] * tensor[k] + R[i][1] * tensor[3 + k] + R[i][2] * tensor[6 + k];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            I[i][j] = T[i][0] * R[j][0] + T[i][1] * R[j][1] + T[i][2] * R[j][2];
}

/* dynamics.payload.payload_wrench: [F; r x F + N] about o, base frame. */
static void payload_wrench(const double *c, const motion *m, double wrench[6])
{
    double r[3], ar[3], wr[3], wwr[3], force[3], Ia[3], Iw[3], wIw[3], rF[3];
    matvec3(m->R, c + HB_COM, r);
    cross(m->alpha, r, ar);
    cross(m->omega, r, wr);
    cross(m->omega, wr, wwr);
    const double gravity[3] = {0.0, 0.0, -c[HB_GRAVITY]};
    for (int k = 0; k < 3; ++k)
        force[k] = c[HB_MASS] * (m->a[k] + ar[k] + wwr[k] - gravity[k]);
    matvec3(m->I, m->alpha, Ia);
    matvec3(m->I, m->omega, Iw);
    cross(m->omega, Iw, wIw);
    cross(r, force, rF);
    for (int k = 0; k < 3; ++k) {
        wrench[k] = force[k];
        wrench[3 + k] = rF[k] + (Ia[k] + wIw[k]);
    }
}

/* dynamics.legs.leg_joint_forces and joint_wrench: the legs' wrench about o. */
static void leg_wrench(const double *c, const motion *m, double wrench[6])
{
    const double m1 = c[HB_LEGS], e1 = c[HB_LEGS + 1], I1 = c[HB_LEGS + 2];
    const double m2 = c[HB_LEGS + 3], e2 = c[HB_LEGS + 4], I2 = c[HB_LEGS + 5];
    const double gravity[3] = {0.0, 0.0, -c[HB_GRAVITY]};
    const double inertia = I1 + I2;
    double force[3] = {0.0, 0.0, 0.0}, moment[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 6; ++i) {
        const double per_l = 1.0 / m->length[i], l_dot = m->speed[i];
        const double l_ddot = m->acceleration[i];
        double u_dot[3], u_ddot[3], cylinder[3], piston[3], transverse[3], f[3], arm_f[3];
        for (int k = 0; k < 3; ++k)
            u_dot[k] = (m->jv[i][k] - l_dot * m->u[i][k]) * per_l;
        for (int k = 0; k < 3; ++k)
            u_ddot[k] = (m->ja[i][k] - l_ddot * m->u[i][k] - 2.0 * l_dot * u_dot[k]) * per_l;
        for (int k = 0; k < 3; ++k) {
            cylinder[k] = m1 * (e1 * u_ddot[k] - gravity[k]);
            piston[k] = m2 * (m->ja[i][k] - e2 * u_ddot[k] - gravity[k]);
            transverse[k] = (e1 * cylinder[k] - e2 * piston[k] + inertia * u_ddot[k]) * per_l;
        }
        const double along = dot3(m->u[i], transverse);
        for (int k = 0; k < 3; ++k)
            f[k] = piston[k] + (transverse[k] - m->u[i][k] * along);
        cross(m->arm[i], f, arm_f);
        for (int k = 0; k < 3; ++k) {
            force[k] += f[k];
            moment[k] += arm_f[k];
        }
    }
    for (int k = 0; k < 3; ++k) {
        wrench[k] = force[k];
        wrench[3 + k] = moment[k];
    }
}

static int has_friction(const double *c)
{
    return c[HB_FRICTION] > 0.0 || c[HB_FRICTION + 1] > 0.0;
}

/* tanh(x) from one exp (libm's tanh, by expm1, costs twice as much): within 2.3e-16 of it
   absolutely (not relatively near 0, where the friction's Coulomb force it scales is then
   some 1e-14 N off, far inside the agreement with numpy); +-1 at +-inf, NaN for NaN. */
static double smooth_sign(double x)
{
    const double e = exp(-2.0 * fabs(x));
    return copysign((1.0 - e) / (1.0 + e), x);
}

/* dynamics.friction.friction_forces */
static double friction_force(const double *c, double speed)
{
    return c[HB_FRICTION] * speed + c[HB_FRICTION + 1] * smooth_sign(speed / c[HB_FRICTION + 2]);
}

/* dynamics.legs.inverse_dynamics for one sample; returns 1 if J is exactly singular. */
static int forces_of(const double *c, const motion *m, int legs, int friction,
                     double tau[6])
{
    double wrench[6], a[6][7];
    payload_wrench(c, m, wrench);
    if (legs && c[HB_MASSLESS] == 0.0) {
        double extra[6];
        leg_wrench(c, m, extra);
        for (int k = 0; k < 6; ++k)
            wrench[k] += extra[k];
    }
    jacobian_columns(m, 1, a);
    for (int r = 0; r < 6; ++r)
        a[r][6] = wrench[r];
    const int singular = solve6(a, tau);
    if (friction && has_friction(c))
        for (int i = 0; i < 6; ++i)
            tau[i] += friction_force(c, m->speed[i]);
    return singular;
}

/* atan2(sine, cosine) for the sine and cosine of the angle between two unit vectors
   (|u x n| >= 0, u . n), as kinematics.legs._angle_between. Up to 45 degrees (sine <= cosine)
   asin(sine) is as accurate (the vectors' norms are 1 to rounding, so sine is the sine to a
   few units in the last place, and asin's condition there is at most 1.3) and costs a third
   of atan2; beyond it, and for NaN, atan2. */
static double joint_angle(double sine, double cosine)
{
    return sine <= cosine ? asin(sine) : atan2(sine, cosine);
}

/* kinematics.legs.joint_angles_of for one sample. */
static void angles_of(const double *c, const motion *m, double base[6], double top[6],
                      double base_cosine[6], double top_cosine[6])
{
    for (int i = 0; i < 6; ++i) {
        const double *nb = c + HB_BASE_AXES + 3 * i, *np_ = c + HB_TOP_AXES + 3 * i;
        double nt[3], s[3];
        for (int r = 0; r < 3; ++r)
            nt[r] = np_[0] * m->R[r][0] + np_[1] * m->R[r][1] + np_[2] * m->R[r][2];
        double cosine = dot3(m->u[i], nb);
        cross(m->u[i], nb, s);
        base[i] = joint_angle(sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]), cosine);
        base_cosine[i] = cosine;
        cosine = dot3(m->u[i], nt);
        cross(m->u[i], nt, s);
        top[i] = joint_angle(sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]), cosine);
        top_cosine[i] = cosine;
    }
}

/* The 2-norm condition number of a 6x6 matrix by one-sided Jacobi rotations of its rows
   (singular values to high relative accuracy, as LAPACK's). Returns 1 if it is not finite. */
static int condition_of(const double J[6][6], double *condition)
{
    double a[6][6];
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            if (!isfinite(J[i][j]))
                return 1;
            a[i][j] = J[i][j];
        }
    for (int sweep = 0; sweep < 60; ++sweep) {
        int rotated = 0;
        for (int p = 0; p < 5; ++p)
            for (int q = p + 1; q < 6; ++q) {
                double alpha = 0.0, beta = 0.0, gamma = 0.0;
                for (int k = 0; k < 6; ++k) {
                    alpha += a[p][k] * a[p][k];
                    beta += a[q][k] * a[q][k];
                    gamma += a[p][k] * a[q][k];
                }
                if (!(alpha > 0.0 && beta > 0.0))
                    continue;
                if (gamma == 0.0 || fabs(gamma) <= 1e-15 * sqrt(alpha * beta))
                    continue;
                rotated = 1;
                const double zeta = (beta - alpha) / (2.0 * gamma);
                const double t = (zeta >= 0.0 ? 1.0 : -1.0) /
                                 (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                const double cs = 1.0 / sqrt(1.0 + t * t), sn = cs * t;
                for (int k = 0; k < 6; ++k) {
                    const double x = a[p][k], y = a[q][k];
                    a[p][k] = cs * x - sn * y;
                    a[q][k] = sn * x + cs * y;
                }
            }
        if (!rotated)
            break;
    }
    double largest = 0.0, smallest = INFINITY;
    for (int i = 0; i < 6; ++i) {
        const double sigma = sqrt(dot3(a[i], a[i]) + dot3(a[i] + 3, a[i] + 3));
        largest = sigma > largest ? sigma : largest;
        smallest = sigma < smallest ? sigma : smallest;
    }
    *condition = largest / smallest;
    return 0;
}

/* Below this condition number the Gram matrix's eigenvalues (hexa_eigen.h, fast; relative
   error about eps * condition^2) are as good as an SVD's to 1e-13; above it, Jacobi. */
#define HB_GRAM_CONDITION 30.0

/* The twist Jacobian with its moment columns divided by scale (kinematics.conditioning). */
static void scaled_twist(const motion *m, double scale, double J[6][6])
{
    jacobian_rows(m, 1, J);
    for (int i = 0; i < 6; ++i)
        for (int r = 3; r < 6; ++r)
            J[i][r] /= scale;
}

/* The condition numbers of count (1 or 2, a constant) scaled twist Jacobians (hexa_eigen.h,
   two at once cost little more than one); at or above HB_GRAM_CONDITION, one-sided Jacobi.
   Returns how many Jacobians are not finite (numpy's SVD decides there; their condition is
   then NaN). */
static inline int conditions_of_twist(const double J[][6][6], double *condition,
                                      const int count)
{
    double quick[2];
    int refused = 0;
    hexa_gram_conditions(J, quick, count);
    for (int m = 0; m < count; ++m) {
        if (quick[m] < HB_GRAM_CONDITION)
            condition[m] = quick[m];
        else if (condition_of(J[m], condition + m)) {
            condition[m] = NAN;
            ++refused;
        }
    }
    return refused;
}

/* The condition numbers of the count (1 or 2) Jacobians J, the constant count chosen here. */
static int conditions_of(const double J[][6][6], double *condition, size_t count)
{
    return count == 2 ? conditions_of_twist(J, condition, 2)
                      : conditions_of_twist(J, condition, 1);
}

void hexa_batch_legs(const double *c, size_t n, const double *pose, const double *rate,
                     const double *acceleration, double *lengths, double *speeds,
                     double *accelerations)
{
    motion m;
    for (size_t s = 0; s < n; ++s) {
        if (speeds == NULL && accelerations == NULL) {
            if (lengths)
                lengths_of(c, pose + 6 * s, &m, lengths + 6 * s);
            continue;
        }
        kinematics(c, pose + 6 * s, rate ? rate + 6 * s : NULL,
                   acceleration ? acceleration + 6 * s : NULL, &m);
        for (int i = 0; i < 6; ++i) {
            if (lengths)
                lengths[6 * s + i] = m.length[i];
            if (speeds)
                speeds[6 * s + i] = m.speed[i];
            if (accelerations)
                accelerations[6 * s + i] = m.acceleration[i];
        }
    }
}

void hexa_batch_jacobian(const double *c, size_t n, const double *pose, int twist,
                         double *jacobian)
{
    motion m;
    for (size_t s = 0; s < n; ++s) {
        geometry(c, pose + 6 * s, &m);
        rate_matrix(&m);
        jacobian_rows(&m, twist, (double(*)[6])(jacobian + 36 * s));
    }
}

/* det of a 6x6 matrix by Gaussian elimination with partial pivoting (as LAPACK's getrf, which
   numpy's det calls): the pivots' product, its sign flipped at each row exchange. */
static double determinant_of(const double J[6][6])
{
    double a[6][6];
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            a[i][j] = J[i][j];
    double det = 1.0;
    for (int k = 0; k < 6; ++k) {
        const int p = pivot_row(&a[0][k], 6, k);
        if (a[p][k] == 0.0)
            return 0.0;
        if (p != k) {
            for (int j = 0; j < 6; ++j) {
                const double t = a[k][j];
                a[k][j] = a[p][j];
                a[p][j] = t;
            }
            det = -det;
        }
        det *= a[k][k];
        const double inverse = 1.0 / a[k][k];
        for (int i = k + 1; i < 6; ++i) {
            const double factor = a[i][k] * inverse;
            for (int j = k + 1; j < 6; ++j)
                a[i][j] -= factor * a[k][j];
        }
    }
    return det;
}

size_t hexa_batch_determinant(const double *c, size_t n, const double *pose, double *det)
{
    motion m;
    size_t refused = 0;
    for (size_t s = 0; s < n; ++s) {
        double J[6][6];
        int finite = 1;
        geometry(c, pose + 6 * s, &m);
        rate_matrix(&m);
        jacobian_rows(&m, 1, J);
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j)
                finite &= isfinite(J[i][j]) != 0;
        det[s] = finite ? determinant_of(RO6(J)) : NAN;
        refused += (size_t)!finite;
    }
    return refused;
}

void hexa_batch_joint_angles(const double *c, size_t n, const double *pose, double *base,
                             double *top, double *base_cosine, double *top_cosine)
{
    motion m;
    for (size_t s = 0; s < n; ++s) {
        geometry(c, pose + 6 * s, &m);
        angles_of(c, &m, base + 6 * s, top + 6 * s, base_cosine + 6 * s, top_cosine + 6 * s);
    }
}

size_t hexa_batch_condition(const double *c, size_t n, const double *pose, double scale,
                            double *condition)
{
    motion m;
    size_t refused = 0;
    for (size_t s = 0; s < n; s += 2) {   /* in pairs: see conditions_of */
        const size_t count = n - s < 2 ? n - s : 2;
        double J[2][6][6];
        for (size_t k = 0; k < count; ++k) {
            geometry(c, pose + 6 * (s + k), &m);
            scaled_twist(&m, scale, J[k]);
        }
        refused += (size_t)conditions_of(RO66(J), condition + s, count);
    }
    return refused;
}

size_t hexa_batch_inverse_dynamics(const double *c, size_t n, const double *pose,
                                   const double *rate, const double *acceleration, int legs,
                                   int friction, double *forces)
{
    motion m;
    size_t singular = 0;
    for (size_t s = 0; s < n; ++s) {
        dynamics_of(c, pose + 6 * s, rate + 6 * s, acceleration + 6 * s, &m);
        singular += (size_t)forces_of(c, &m, legs, friction, forces + 6 * s);
    }
    return singular;
}

/* step.contract.within_limits for one sample, its comparisons as written there (NaN fails
   every one): limits = min and max length, max speed, max force, max condition, the cos of
   the base and platform joints' angle limits (-2: none). */
static void limits_of(const double limits[7], const double lengths[6], const double speeds[6],
                      const double forces[6], double condition, const double base_cosine[6],
                      const double top_cosine[6], unsigned char stroke[6],
                      unsigned char speed[6], unsigned char force[6], unsigned char joint[6],
                      unsigned char *singular)
{
    for (int i = 0; i < 6; ++i) {
        stroke[i] = lengths[i] >= limits[0] && lengths[i] <= limits[1];
        speed[i] = fabs(speeds[i]) <= limits[2];
        force[i] = fabs(forces[i]) <= limits[3];
        joint[i] = base_cosine[i] >= limits[5] && top_cosine[i] >= limits[6];
    }
    *singular = !(condition <= limits[4]);
}

size_t hexa_batch_simulate(const double *c, size_t n, const double *pose, const double *rate,
                           const double *acceleration, double scale, double *lengths,
                           double *speeds, double *accelerations, double *forces,
                           double *condition, double *base, double *top,
                           double *base_cosine, double *top_cosine, const double *limits,
                           unsigned char *stroke, unsigned char *speed, unsigned char *force,
                           unsigned char *joint, unsigned char *singular)
{
    motion m;
    size_t refused = 0;
    for (size_t s = 0; s < n; s += 2) {   /* in pairs: see conditions_of */
        const size_t count = n - s < 2 ? n - s : 2;
        double J[2][6][6];
        /* The joints' cosines are needed only by the limit rule: written out when asked. */
        double cosines[2][2][6];
        for (size_t k = 0; k < count; ++k) {
            const size_t t = s + k;
            dynamics_of(c, pose + 6 * t, rate + 6 * t, acceleration + 6 * t, &m);
            for (int i = 0; i < 6; ++i) {
                lengths[6 * t + i] = m.length[i];
                speeds[6 * t + i] = m.speed[i];
                accelerations[6 * t + i] = m.acceleration[i];
            }
            refused += (size_t)forces_of(c, &m, 1, 1, forces + 6 * t);
            scaled_twist(&m, scale, J[k]);
            angles_of(c, &m, base + 6 * t, top + 6 * t, cosines[k][0], cosines[k][1]);
            for (int i = 0; base_cosine && i < 6; ++i) {
                base_cosine[6 * t + i] = cosines[k][0][i];
                top_cosine[6 * t + i] = cosines[k][1][i];
            }
        }
        refused += (size_t)conditions_of(RO66(J), condition + s, count);
        for (size_t k = 0; limits && k < count; ++k) {
            const size_t t = s + k;
            limits_of(limits, lengths + 6 * t, speeds + 6 * t, forces + 6 * t, condition[t],
                      cosines[k][0], cosines[k][1], stroke + 6 * t, speed + 6 * t,
                      force + 6 * t, joint + 6 * t, singular + t);
        }
    }
    return refused;
}

/* dynamics.legs.generalized_forces: Q of the payload and (legs) the legs, pose coordinates. */
static void generalized_forces(const double *c, const motion *m, int legs, double Q[6])
{
    double wrench[6];
    payload_wrench(c, m, wrench);
    for (int k = 0; k < 3; ++k)
        Q[k] = wrench[k];
    matvec3_t(m->E, wrench + 3, Q + 3);
    if (legs) {
        double extra[6], angular[3];
        if (c[HB_MASSLESS] == 0.0)
            leg_wrench(c, m, extra);
        else
            for (int k = 0; k < 6; ++k)
                extra[k] = 0.0;
        matvec3_t(m->E, extra + 3, angular);
        for (int k = 0; k < 3; ++k) {
            Q[k] += extra[k];
            Q[3 + k] += angular[k];
        }
    }
}

/* generalized_forces of m's geometry at rest (every rate and acceleration zero: the weights
   alone, the same values the general form gives there). */
static void rest_forces(const double *c, const motion *m, int legs, double Q[6])
{
    const double g = c[HB_GRAVITY];
    double r[3], force[3] = {0.0, 0.0, c[HB_MASS] * g}, moment[3];
    matvec3(m->R, c + HB_COM, r);
    cross(r, force, moment);
    for (int k = 0; k < 3; ++k)
        Q[k] = force[k];
    matvec3_t(m->E, moment, Q + 3);
    if (!legs || c[HB_MASSLESS] != 0.0)
        return;
    const double m1 = c[HB_LEGS], e1 = c[HB_LEGS + 1], m2 = c[HB_LEGS + 3];
    const double e2 = c[HB_LEGS + 4];
    /* u'' = 0: the cylinder's and the piston's forces are their weights */
    const double cylinder = m1 * g, piston = m2 * g;
    const double lever = e1 * cylinder - e2 * piston;
    double total[3] = {0.0, 0.0, 0.0}, turning[3] = {0.0, 0.0, 0.0}, angular[3];
    for (int i = 0; i < 6; ++i) {
        const double *u = m->u[i];
        const double transverse = lever * (1.0 / m->length[i]); /* along z */
        const double along = u[2] * transverse;
        double f[3], arm_f[3];
        f[0] = -(u[0] * along);
        f[1] = -(u[1] * along);
        f[2] = piston + (transverse - u[2] * along);
        cross(m->arm[i], f, arm_f);
        for (int k = 0; k < 3; ++k) {
            total[k] += f[k];
            turning[k] += arm_f[k];
        }
    }
    matvec3_t(m->E, turning, angular);
    for (int k = 0; k < 3; ++k) {
        Q[k] += total[k];
        Q[3 + k] += angular[k];
    }
}

/* C = A B for 3x3. */
static void mul3(const double A[3][3], const double B[3][3], double C[3][3])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}

static void skew(const double v[3], double S[3][3])
{
    S[0][0] = 0.0;
    S[0][1] = -v[2];
    S[0][2] = v[1];
    S[1][0] = v[2];
    S[1][1] = 0.0;
    S[1][2] = -v[0];
    S[2][0] = -v[1];
    S[2][1] = v[0];
    S[2][2] = 0.0;
}

static void transpose3(const double A[3][3], double T[3][3])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            T[i][j] = A[j][i];
}

/* dynamics.payload.payload_mass_matrix, plus (legs) dynamics.legs._leg_mass_matrix, into the
   first six columns of M; Jt: the pose Jacobian's transpose (jacobian_columns). */
static void mass_matrix(const double *c, const motion *m, const double Jt[6][7], int legs,
                        double M[6][7])
{
    const double mass = c[HB_MASS];
    double r[3], S[3][3], Et[3][3], X[3][3], Y[3][3];
    const double(*I)[3] = m->I;
    matvec3(m->R, c + HB_COM, r);
    skew(r, S);
    transpose3(m->E, Et);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            M[i][j] = 0.0;
    for (int i = 0; i < 3; ++i)
        M[i][i] = mass;
    double mS[3][3], nS[3][3], mEt[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            nS[i][j] = -mass * S[i][j];
            mS[i][j] = mass * S[i][j];
            mEt[i][j] = mass * Et[i][j];
        }
    mul3(RO3(nS), RO3(m->E), X);
    mul3(RO3(mEt), RO3(S), Y);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            M[i][3 + j] = X[i][j];
            M[3 + i][j] = Y[i][j];
        }
    double mSS[3][3], inner[3][3], left[3][3], block[3][3];
    mul3(RO3(mS), RO3(S), mSS);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            inner[i][j] = I[i][j] - mSS[i][j];
    mul3(RO3(Et), RO3(inner), left);
    mul3(RO3(left), RO3(m->E), block);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            M[3 + i][3 + j] = block[i][j];
    if (!legs)
        return;
    const double m1 = c[HB_LEGS], e1 = c[HB_LEGS + 1], I1 = c[HB_LEGS + 2];
    const double m2 = c[HB_LEGS + 3], e2 = c[HB_LEGS + 4], I2 = c[HB_LEGS + 5];
    const double constant = m1 * (e1 * e1);
    double k[6], weighted[6][3], first[3] = {0.0, 0.0, 0.0}, second[3][3], total = 0.0;
    for (int i = 0; i < 6; ++i) {
        const double l = m->length[i], d = l - e2;
        k[i] = (constant + m2 * (d * d) + I1 + I2) / (l * l);
        for (int a = 0; a < 3; ++a)
            weighted[i][a] = k[i] * m->arm[i][a];
    }
    for (int i = 0; i < 6; ++i)
        for (int a = 0; a < 3; ++a)
            first[a] += weighted[i][a];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double sum = 0.0;
            for (int i = 0; i < 6; ++i)
                sum += weighted[i][a] * m->arm[i][b];
            second[a][b] = sum;
        }
    const double spread = second[0][0] + second[1][1] + second[2][2];
    for (int i = 0; i < 6; ++i)
        total += k[i];
    double P[6][6] = {{0.0}};
    double F[3][3], nF[3][3];
    skew(first, F);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            nF[i][j] = -F[i][j];
    for (int i = 0; i < 3; ++i)
        P[i][i] = total;
    mul3(RO3(nF), RO3(m->E), X);
    mul3(RO3(Et), RO3(F), Y);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            P[i][3 + j] = X[i][j];
            P[3 + i][j] = Y[i][j];
            inner[i][j] = (i == j ? spread : 0.0) - second[i][j];
        }
    mul3(RO3(Et), RO3(inner), left);
    mul3(RO3(left), RO3(m->E), block);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            P[3 + i][3 + j] = block[i][j];
    /* J^T diag(m_2 - k) J, summed over the legs in order, a row of J at a time */
    double J[6][6], JWJ[6][6] = {{0.0}};
    for (int i = 0; i < 6; ++i)
        for (int b = 0; b < 6; ++b)
            J[i][b] = Jt[b][i];
    for (int a = 0; a < 6; ++a)
        for (int i = 0; i < 6; ++i) {
            const double row_weight = Jt[a][i] * (m2 - k[i]);
            for (int b = 0; b < 6; ++b)
                JWJ[a][b] += row_weight * J[i][b];
        }
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b)
            M[a][b] += P[a][b] + JWJ[a][b];
}

/* dynamics.forward.pose_accelerations for one sample at m's kinematics (its rates set) under
   the actuator forces tau; Jt: the pose Jacobian's transpose. Returns 1 if the mass matrix is
   exactly singular. */
static int accelerations_at(const double *c, const motion *m, const double Jt[6][7],
                            const double tau[6], int legs, int friction, double qdd[6])
{
    double bias[6], net[6], a[6][7];
    generalized_forces(c, m, legs, bias);
    for (int i = 0; i < 6; ++i)
        net[i] = friction ? tau[i] - friction_force(c, m->speed[i]) : tau[i];
    mass_matrix(c, m, Jt, legs, a);
    for (int r = 0; r < 6; ++r) {
        double sum = 0.0;
        for (int j = 0; j < 6; ++j)
            sum += Jt[r][j] * net[j];
        a[r][6] = sum - bias[r];
    }
    return solve6(a, qdd);
}

size_t hexa_batch_pose_accelerations(const double *c, size_t n, const double *pose,
                                     const double *rate, const double *forces, int legs,
                                     int friction, double *pose_acceleration)
{
    size_t singular = 0;
    motion m;
    double Jt[6][7];
    for (size_t s = 0; s < n; ++s) {
        dynamics_of(c, pose + 6 * s, rate + 6 * s, NULL, &m);
        jacobian_columns(&m, 0, Jt);
        singular += (size_t)accelerations_at(c, &m, RO7(Jt), forces + 6 * s, legs, friction,
                                             pose_acceleration + 6 * s);
    }
    return singular;
}

/* One stage of the servo loop at the state (q, qd): the servo's forces tau
   (dynamics.control.PDGravity: the static forces at rest, plus stiffness and damping on the
   leg lengths and speeds towards the reference's) and the plant's q'' under them. The
   geometry at q serves both. Returns 1 if a matrix was exactly singular. */
static int servo_stage(const double *c, const double *servo, int legs, int friction,
                       const double q[6], const double qd[6], const double reference_length[6],
                       const double reference_speed[6], double tau[6], double qdd[6])
{
    motion m;
    double Jt[6][7], a[6][7], Q[6], gravity[6];
    geometry(c, q, &m);
    rate_matrix(&m);
    world_inertia(c, RO3(m.R), m.I);
    jacobian_columns(&m, 0, Jt);
    rest_forces(c, &m, servo[2] != 0.0, Q);
    memcpy(a, Jt, sizeof a);
    for (int r = 0; r < 6; ++r)
        a[r][6] = Q[r];
    int singular = solve6(a, gravity);
    for (int i = 0; i < 6; ++i) {
        double leg_rate = 0.0;
        for (int j = 0; j < 6; ++j)
            leg_rate += Jt[j][i] * qd[j];
        tau[i] = gravity[i] + servo[0] * (reference_length[i] - m.length[i]) +
                 servo[1] * (reference_speed[i] - leg_rate);
    }
    rates_of(qd, NULL, &m);
    singular |= accelerations_at(c, &m, RO7(Jt), tau, legs, friction, qdd);
    return singular;
}

size_t hexa_batch_servo_step(const double *c, size_t n, const double *reference_lengths,
                             const double *reference_speeds, const double *servo, int legs,
                             int friction, double dt, int method, double *pose, double *rate,
                             double *forces)
{
    size_t singular = 0;
    const double half = 0.5 * dt, sixth = dt / 6.0;
    for (size_t s = 0; s < n; ++s) {
        double *q = pose + 6 * s, *qd = rate + 6 * s, *tau = forces + 6 * s;
        const double *length[3], *speed[3];
        for (int k = 0; k < 3; ++k) {
            length[k] = reference_lengths + 6 * (k * n + s);
            speed[k] = reference_speeds + 6 * (k * n + s);
        }
        double k1v[6], k2q[6], k2v[6], k3q[6], k3v[6], k4q[6], k4v[6], x[6], xd[6], t[6];
        int bad = servo_stage(c, servo, legs, friction, q, qd, length[0], speed[0], tau, k1v);
        if (method == 1) {
            for (int i = 0; i < 6; ++i) {
                qd[i] = qd[i] + dt * k1v[i];
                q[i] = q[i] + dt * qd[i];
            }
            singular += (size_t)bad;
            continue;
        }
        for (int i = 0; i < 6; ++i) {
            x[i] = q[i] + half * qd[i];
            xd[i] = qd[i] + half * k1v[i];
        }
        memcpy(k2q, xd, sizeof k2q);
        bad |= servo_stage(c, servo, legs, friction, x, xd, length[1], speed[1], t, k2v);
        for (int i = 0; i < 6; ++i) {
            x[i] = q[i] + half * k2q[i];
            xd[i] = qd[i] + half * k2v[i];
        }
        memcpy(k3q, xd, sizeof k3q);
        bad |= servo_stage(c, servo, legs, friction, x, xd, length[1], speed[1], t, k3v);
        for (int i = 0; i < 6; ++i) {
            x[i] = q[i] + dt * k3q[i];
            xd[i] = qd[i] + dt * k3v[i];
        }
        memcpy(k4q, xd, sizeof k4q);
        bad |= servo_stage(c, servo, legs, friction, x, xd, length[2], speed[2], t, k4v);
        for (int i = 0; i < 6; ++i) {
            const double q_new = q[i] + sixth * (qd[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            const double v_new =
                qd[i] + sixth * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
            q[i] = q_new;
            qd[i] = v_new;
        }
        singular += (size_t)bad;
    }
    return singular;
}

/* Newton-Raphson from pose (in: the start, out: the last iterate) for one sample, as
   kinematics.forward._newton; returns 1 if a step met an exactly singular Jacobian. */
static int newton(const double *c, const double lengths[6], double pose[6], double tolerance,
                  int max_iterations, double max_angle_step, int *converged,
                  long *iterations, double *residual)
{
    motion m;
    *converged = 0;
    *iterations = 0;
    *residual = INFINITY;
    for (int iteration = 0; iteration <= max_iterations; ++iteration) {
        double error[6], res = 0.0;
        int nan = 0;
        geometry(c, pose, &m);
        for (int i = 0; i < 6; ++i) {
            error[i] = m.length[i] - lengths[i];
            const double e = fabs(error[i]);
            if (isnan(e))
                nan = 1;
            else if (e > res)
                res = e;
        }
        if (nan)
            res = NAN;
        *residual = res;
        if (res <= tolerance) {
            *converged = 1;
            return 0;
        }
        if (!isfinite(res) || iteration == max_iterations)
            return 0;
        double a[6][7], step[6];
        rate_matrix(&m);
        for (int i = 0; i < 6; ++i) {
            const double *moment = m.moment[i];
            for (int r = 0; r < 3; ++r) {
                a[i][r] = m.u[i][r];
                a[i][3 + r] = moment[0] * m.E[0][r] + moment[1] * m.E[1][r] +
                              moment[2] * m.E[2][r];
            }
            a[i][6] = error[i];
        }
        if (solve6(a, step))
            return 1;
        double largest = 0.0;
        int step_nan = 0;
        for (int i = 3; i < 6; ++i) {
            const double size = fabs(step[i]);
            if (isnan(size))
                step_nan = 1;
            else if (size > largest)
                largest = size;
        }
        double scale;
        if (step_nan)
            scale = NAN;
        else {
            scale = max_angle_step / (largest > 1e-300 ? largest : 1e-300);
            scale = (scale < 1.0 || isnan(scale)) ? scale : 1.0;
        }
        for (int i = 0; i < 6; ++i)
            pose[i] -= step[i] * scale;
        *iterations += 1;
    }
    return 0;
}

size_t hexa_batch_forward_kinematics(const double *c, size_t n, const double *lengths,
                                     const double *guess, double tolerance,
                                     int max_iterations, double max_angle_step,
                                     int continuation, double *pose, int *converged,
                                     long *iterations, double *residual)
{
    size_t singular = 0;
    for (size_t s = 0; s < n; ++s) {
        memcpy(pose + 6 * s, guess + 6 * s, 6 * sizeof(double));
        singular += (size_t)newton(c, lengths + 6 * s, pose + 6 * s, tolerance,
                                   max_iterations, max_angle_step, converged + s,
                                   iterations + s, residual + s);
    }
    if (continuation && n > 1) {
        /* Retry each failure from the closest earlier converged sample (retries that
           converge serve the later ones). */
        long last = -1;
        for (size_t s = 0; s < n; ++s) {
            if (converged[s]) {
                last = (long)s;
                continue;
            }
            if (last < 0)
                continue;
            double warm[6];
            int ok;
            long more;
            memcpy(warm, pose + 6 * last, sizeof warm);
            singular += (size_t)newton(c, lengths + 6 * s, warm, tolerance, max_iterations,
                                       max_angle_step, &ok, &more, residual + s);
            memcpy(pose + 6 * s, warm, sizeof warm);
            converged[s] = ok;
            iterations[s] += more;
            if (ok)
                last = (long)s;
        }
    }
    for (size_t s = 0; s < n; ++s)
        if (!converged[s])
            for (int i = 0; i < 6; ++i)
                pose[6 * s + i] = NAN;
    return singular;
}

/* model.geometry.segment_distances for one pair: the distance between the closest points of
   the segments p1-q1 and p2-q2 (the same clamping, in the same order). */
static double segment_distance(const double p1[3], const double q1[3], const double p2[3],
                               const double q2[3])
{
    double d1[3], d2[3], r[3];
    for (int k = 0; k < 3; ++k) {
        d1[k] = q1[k] - p1[k];
        d2[k] = q2[k] - p2[k];
        r[k] = p1[k] - p2[k];
    }
    const double a = dot3(d1, d1), e = dot3(d2, d2), f = dot3(d2, r), c = dot3(d1, r);
    const double b = dot3(d1, d2), denom = a * e - b * b;
    double s = 0.0; /* parallel lines take s = 0 */
    if (denom > 1e-12 * a * e) {
        s = (b * f - c * e) / denom;
        s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s); /* as np.clip: NaN stays NaN */
    }
    const double t = (b * s + f) / e;
    const double t_clamped = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    if (t != t_clamped) {
        s = (t_clamped * b - c) / a;
        s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    }
    double gap = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double between = (p1[k] + s * d1[k]) - (p2[k] + t_clamped * d2[k]);
        gap += between * between;
    }
    return sqrt(gap);
}

/* analysis.workspace.leg_clearances at one geometry: the smallest distance between the axes
   of the leg pairs given (NaN if any is NaN, as numpy's min). */
static double clearance_of(const double *c, const double pose[6], const motion *m, int pairs,
                           const int *pair)
{
    double top[6][3], smallest = INFINITY;
    for (int i = 0; i < 6; ++i)
        for (int k = 0; k < 3; ++k)
            top[i][k] = pose[k] + m->arm[i][k];
    for (int j = 0; j < pairs; ++j) {
        const int i1 = pair[2 * j], i2 = pair[2 * j + 1];
        const double gap = segment_distance(c + HB_BASE + 3 * i1, top[i1],
                                            c + HB_BASE + 3 * i2, top[i2]);
        if (isnan(gap))
            return NAN;
        smallest = gap < smallest ? gap : smallest;
    }
    return smallest;
}

void hexa_batch_clearance(const double *c, size_t n, const double *pose, int pairs,
                          const int *pair, double *clearance)
{
    motion m;
    for (size_t s = 0; s < n; ++s) {
        geometry(c, pose + 6 * s, &m);
        clearance[s] = clearance_of(c, pose + 6 * s, &m, pairs, pair);
    }
}

void hexa_batch_reachability(const double *c, size_t n, const double *pose,
                             const double *limits, int pairs, const int *pair,
                             unsigned char *within_stroke, unsigned char *reachable)
{
    const double low = limits[0], high = limits[1], base_cosine = limits[2];
    const double top_cosine = limits[3], diameter = limits[6];
    const int joints = limits[4] != 0.0, interference = limits[5] != 0.0;
    motion m;
    for (size_t s = 0; s < n; ++s) {
        const double *q = pose + 6 * s;
        geometry(c, q, &m);
        int ok = 1;
        for (int i = 0; i < 6; ++i)
            ok &= m.length[i] >= low && m.length[i] <= high;
        within_stroke[s] = (unsigned char)ok;
        if (ok && joints) {
            double base[6], top[6], base_cos[6], top_cos[6];
            angles_of(c, &m, base, top, base_cos, top_cos);
            for (int i = 0; i < 6; ++i)
                ok &= base_cos[i] >= base_cosine && top_cos[i] >= top_cosine;
        }
        if (ok && interference)
            ok = clearance_of(c, q, &m, pairs, pair) >= diameter;
        reachable[s] = (unsigned char)ok;
    }
}

void hexa_batch_filter(const double *phi, const double *gamma0, const double *gamma1,
                       const double *c_row, double d, const double *x0, size_t n,
                       const double *u, double *y)
{
    double x[2][3];
    memcpy(x, x0, sizeof x);
    for (int j = 0; j < 3; ++j)
        y[j] = (c_row[0] * x[0][j] + c_row[1] * x[1][j]) + d * u[j];
    for (size_t k = 1; k < n; ++k) {
        const double *now = u + 3 * k, *before = now - 3;
        for (int j = 0; j < 3; ++j) {
            const double change = now[j] - before[j];
            const double x0_new = phi[0] * x[0][j] + phi[1] * x[1][j] + gamma0[0] * before[j] +
                                  gamma1[0] * change;
            const double x1_new = phi[2] * x[0][j] + phi[3] * x[1][j] + gamma0[1] * before[j] +
                                  gamma1[1] * change;
            x[0][j] = x0_new;
            x[1][j] = x1_new;
            y[3 * k + j] = (c_row[0] * x0_new + c_row[1] * x1_new) + d * now[j];
        }
    }
}
