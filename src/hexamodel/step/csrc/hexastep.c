/* One sample of the platform's legs in compiled code: hexamodel.step.python_kernel.StepModel in C.

   The same mathematics as StepModel._evaluate, term for term (see step/python_kernel.py for the
   derivations); hexamodel.step.native loads this file's shared library with ctypes and checks
   it against the batched core before using it. Stateless: every call reads the platform's
   constants and one state and writes one result, so any number of instances may share it.

   constants[HEXASTEP_CONSTANTS], in the order of hexamodel.step.contract.pack_constants (the
   offsets HX_* of hexastep.h):
     0-35   per leg: base joint b (3), platform joint a in the platform frame (3)         [m]
     36     payload mass [kg]; 37-42 its inertia tensor xx yy zz xy xz yz [kg m^2] (the
            entries: xy = -Ixy); 43-45 its centre of mass [m]
     46     gravity [m/s^2]; 47 platform scale (joint-circle radius) [m]
     48-52  leg terms m_2, m_2 e_2, K, (m_1 e_1 - m_2 e_2) g, m_2 g; 53 legs have mass (0/1)
     54-56  viscous [N s/m], Coulomb friction [N], smoothing velocity [m/s]; 57 friction (0/1)
     58-62  limits: min and max length [m], max speed [m/s], max force [N], max condition
     63-98  per leg: base joint axis n_B (base frame), platform joint axis n_P (platform
            frame), unit vectors; 99-100 cos of the base and platform joints' angle limits
            (-2: no limit)
   state[19]: pose [x y z roll pitch yaw], its rate, its acceleration, height added to z [m]
   out[19]:   6 lengths [m], 6 speeds [m/s], 6 forces [N], the condition number
   Returns 1 when every leg is within its limits (stroke, speed, force, joint angles) and the
   pose is not near-singular, else 0. */

#include "hexastep.h"
#include "hexa_eigen.h"

#include <math.h>

#define HEXA_LAYOUT 3

int hexastep_constants(void) { return HEXASTEP_CONSTANTS; }

int hexastep_layout(void) { return HEXA_LAYOUT; }

/* The condition number of the 6x6 matrix with these rows (hexa_eigen.h). */
double hexastep_condition_of_rows(const double rows[6][6])
{
    return hexa_gram_condition(rows);
}

/* Solve sum_i x_i rows[i] = rhs (the transpose of `rows` times x) by Gaussian elimination
   with partial pivoting; NaN where a pivot is exactly zero (as numpy's solve, which refuses). */
static void solve_transposed(const double rows[6][6], const double rhs[6], double x[6])
{
    double a[6][7];
    for (int j = 0; j < 6; ++j) {
        for (int i = 0; i < 6; ++i)
            a[j][i] = rows[i][j];
        a[j][6] = rhs[j];
    }
    for (int col = 0; col < 6; ++col) {
        int pivot = col;
        for (int r = col + 1; r < 6; ++r)
            if (fabs(a[r][col]) > fabs(a[pivot][col]))
                pivot = r;
        if (a[pivot][col] == 0.0) {
            for (int i = 0; i < 6; ++i)
                x[i] = NAN;
            return;
        }
        if (pivot != col)
            for (int k = col; k < 7; ++k) {
                double swap = a[col][k];
                a[col][k] = a[pivot][k];
                a[pivot][k] = swap;
            }
        for (int r = col + 1; r < 6; ++r) {
            double factor = a[r][col] / a[col][col];
            for (int k = col; k < 7; ++k)
                a[r][k] -= factor * a[col][k];
        }
    }
    for (int r = 5; r >= 0; --r) {
        double sum = a[r][6];
        for (int k = r + 1; k < 6; ++k)
            sum -= a[r][k] * x[k];
        x[r] = sum / a[r][r];
    }
}

int hexastep_evaluate(const double *constants, const double *state, double *out)
{
    const double x = state[0], y = state[1], z = state[2] + state[18];
    const double roll = state[3], pitch = state[4], yaw = state[5];
    const double vx = state[6], vy = state[7], vz = state[8];
    const double droll = state[9], dpitch = state[10], dyaw = state[11];
    const double ax = state[12], ay = state[13], az = state[14];
    const double ddroll = state[15], ddpitch = state[16], ddyaw = state[17];
    const double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch);
    const double cy = cos(yaw), sy = sin(yaw);
    const double r00 = cy * cp, r01 = cy * sp * sr - sy * cr, r02 = cy * sp * cr + sy * sr;
    const double r10 = sy * cp, r11 = sy * sp * sr + cy * cr, r12 = sy * sp * cr - cy * sr;
    const double r20 = -sp, r21 = cp * sr, r22 = cp * cr;
    /* omega = E q'_angles and alpha = E q''_angles + E' q'_angles (rotation.py). */
    const double wx = cy * cp * droll - sy * dpitch;
    const double wy = sy * cp * droll + cy * dpitch;
    const double wz = -sp * droll + dyaw;
    const double alx = cy * cp * ddroll - sy * ddpitch
        + (-sy * cp * dyaw - cy * sp * dpitch) * droll - cy * dyaw * dpitch;
    const double aly = sy * cp * ddroll + cy * ddpitch
        + (cy * cp * dyaw - sy * sp * dpitch) * droll - sy * dyaw * dpitch;
    const double alz = -sp * ddroll + ddyaw - cp * dpitch * droll;

    const double scale = constants[HX_SCALE], inverse_scale = 1.0 / scale;
    const int massive = constants[HX_LEGS_HAVE_MASS] != 0.0;
    const double m2 = constants[HX_LEG_TERMS], m2e2 = constants[HX_LEG_TERMS + 1];
    const double k = constants[HX_LEG_TERMS + 2];
    const double lift = constants[HX_LEG_TERMS + 3], weight2 = constants[HX_LEG_TERMS + 4];
    double rows[6][6], along[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double lfx = 0.0, lfy = 0.0, lfz = 0.0, lmx = 0.0, lmy = 0.0, lmz = 0.0;
    for (int leg = 0; leg < 6; ++leg) {
        const double *joint = constants + HX_JOINTS + 6 * leg;
        const double px = joint[3], py = joint[4], pz = joint[5];
        const double ex = r00 * px + r01 * py + r02 * pz;
        const double ey = r10 * px + r11 * py + r12 * pz;
        const double ez = r20 * px + r21 * py + r22 * pz;
        const double sx = x + ex - joint[0], sy_ = y + ey - joint[1], sz = z + ez - joint[2];
        const double length = sqrt(sx * sx + sy_ * sy_ + sz * sz);
        const double inverse = 1.0 / length;
        const double ux = sx * inverse, uy = sy_ * inverse, uz = sz * inverse;
        out[leg] = length;
        rows[leg][0] = ux;
        rows[leg][1] = uy;
        rows[leg][2] = uz;
        rows[leg][3] = (ey * uz - ez * uy) * inverse_scale;
        rows[leg][4] = (ez * ux - ex * uz) * inverse_scale;
        rows[leg][5] = (ex * uy - ey * ux) * inverse_scale;
        if (massive) {
            /* Platform joint velocity and acceleration, v + w x e and a + al x e + w x (w x e). */
            const double oex = wy * ez - wz * ey, oey = wz * ex - wx * ez, oez = wx * ey - wy * ex;
            const double sdx = vx + oex, sdy = vy + oey, sdz = vz + oez;
            const double sddx = ax + (aly * ez - alz * ey) + (wy * oez - wz * oey);
            const double sddy = ay + (alz * ex - alx * ez) + (wz * oex - wx * oez);
            const double sddz = az + (alx * ey - aly * ex) + (wx * oey - wy * oex);
            const double ld = ux * sdx + uy * sdy + uz * sdz;
            const double along_acceleration = ux * sddx + uy * sddy + uz * sddz;
            const double spin = (sdx * sdx + sdy * sdy + sdz * sdz - ld * ld) * inverse;
            const double rate_ratio = ld * inverse;
            const double stiff = k * inverse - m2e2, soft = stiff - m2e2;
            const double alpha = m2 + soft * inverse;
            const double beta = -2.0 * rate_ratio * stiff * inverse;
            const double gamma = lift * inverse + weight2;
            along[leg] = (m2e2 * spin - soft * along_acceleration - lift * uz) * inverse
                - beta * ld;
            const double fx = alpha * sddx + beta * sdx;
            const double fy = alpha * sddy + beta * sdy;
            const double fz = alpha * sddz + beta * sdz + gamma;
            lfx += fx;
            lfy += fy;
            lfz += fz;
            lmx += ey * fz - ez * fy;
            lmy += ez * fx - ex * fz;
            lmz += ex * fy - ey * fx;
        }
    }

    /* Payload wrench (dynamics.payload_generalized_forces): r = R c. */
    const double cx = constants[HX_COM], cy_ = constants[HX_COM + 1], cz = constants[HX_COM + 2];
    const double rx = r00 * cx + r01 * cy_ + r02 * cz;
    const double ry = r10 * cx + r11 * cy_ + r12 * cz;
    const double rz = r20 * cx + r21 * cy_ + r22 * cz;
    const double wrx = wy * rz - wz * ry, wry = wz * rx - wx * rz, wrz = wx * ry - wy * rx;
    const double acx = ax + (aly * rz - alz * ry) + (wy * wrz - wz * wry);
    const double acy = ay + (alz * rx - alx * rz) + (wz * wrx - wx * wrz);
    const double acz = az + (alx * ry - aly * rx) + (wx * wry - wy * wrx);
    const double m = constants[HX_MASS];
    double fx = m * acx, fy = m * acy, fz = m * (acz + constants[HX_GRAVITY]);
    /* N = R (I alpha_b + omega_b x I omega_b) in the platform frame, I the whole tensor. */
    const double ixx = constants[HX_INERTIA], iyy = constants[HX_INERTIA + 1];
    const double izz = constants[HX_INERTIA + 2], ixy = constants[HX_INERTIA + 3];
    const double ixz = constants[HX_INERTIA + 4], iyz = constants[HX_INERTIA + 5];
    const double wbx = r00 * wx + r10 * wy + r20 * wz;
    const double wby = r01 * wx + r11 * wy + r21 * wz;
    const double wbz = r02 * wx + r12 * wy + r22 * wz;
    const double abx = r00 * alx + r10 * aly + r20 * alz;
    const double aby = r01 * alx + r11 * aly + r21 * alz;
    const double abz = r02 * alx + r12 * aly + r22 * alz;
    const double hx = ixx * wbx + ixy * wby + ixz * wbz;
    const double hy = ixy * wbx + iyy * wby + iyz * wbz;
    const double hz = ixz * wbx + iyz * wby + izz * wbz;
    const double nbx = (ixx * abx + ixy * aby + ixz * abz) + (wby * hz - wbz * hy);
    const double nby = (ixy * abx + iyy * aby + iyz * abz) + (wbz * hx - wbx * hz);
    const double nbz = (ixz * abx + iyz * aby + izz * abz) + (wbx * hy - wby * hx);
    const double nx = r00 * nbx + r01 * nby + r02 * nbz;
    const double ny = r10 * nbx + r11 * nby + r12 * nbz;
    const double nz = r20 * nbx + r21 * nby + r22 * nbz;
    double mx = ry * fz - rz * fy + nx, my = rz * fx - rx * fz + ny, mz = rx * fy - ry * fx + nz;
    if (massive) {
        fx += lfx;
        fy += lfy;
        fz += lfz;
        mx += lmx;
        my += lmy;
        mz += lmz;
    }

    /* Leg speeds u_i . v + m_i . omega, from the scaled rows and the scaled twist. */
    const double twist[6] = {vx, vy, vz, wx * scale, wy * scale, wz * scale};
    for (int leg = 0; leg < 6; ++leg) {
        double speed = 0.0;
        for (int c = 0; c < 6; ++c)
            speed += rows[leg][c] * twist[c];
        out[6 + leg] = speed;
    }
    /* sum_i tau_i [u_i; m_i / scale] = [F; M / scale] */
    const double wrench[6] = {fx, fy, fz, mx * inverse_scale, my * inverse_scale,
                              mz * inverse_scale};
    double forces[6];
    solve_transposed((const double (*)[6])rows, wrench, forces);
    const double condition = hexastep_condition_of_rows((const double (*)[6])rows);

    const int friction = constants[HX_HAS_FRICTION] != 0.0;
    const double viscous = constants[HX_FRICTION], coulomb = constants[HX_FRICTION + 1];
    const double smoothing = constants[HX_FRICTION + 2];
    for (int leg = 0; leg < 6; ++leg) {
        double force = forces[leg] + along[leg];
        if (friction) {
            const double speed = out[6 + leg];
            force += viscous * speed + coulomb * tanh(speed / smoothing);
        }
        out[12 + leg] = force;
    }
    out[18] = condition;

    const double low = constants[HX_LIMITS], high = constants[HX_LIMITS + 1];
    const double max_speed = constants[HX_LIMITS + 2], max_force = constants[HX_LIMITS + 3];
    if (!(condition <= constants[HX_LIMITS + 4]))
        return 0;
    for (int leg = 0; leg < 6; ++leg) {
        const double length = out[leg], speed = out[6 + leg], force = out[12 + leg];
        if (!(length >= low && length <= high && speed >= -max_speed && speed <= max_speed
              && force >= -max_force && force <= max_force))
            return 0;
    }
    /* Joint angles: u . n_B >= cos(base limit) and u . (R n_P) >= cos(platform limit). */
    const double base_limit = constants[HX_JOINT_LIMITS];
    const double top_limit = constants[HX_JOINT_LIMITS + 1];
    if (base_limit > -1.5 || top_limit > -1.5)
        for (int leg = 0; leg < 6; ++leg) {
            const double *n = constants + HX_JOINT_AXES + 6 * leg;
            const double ux = rows[leg][0], uy = rows[leg][1], uz = rows[leg][2];
            const double base = ux * n[0] + uy * n[1] + uz * n[2];
            const double top = ux * (r00 * n[3] + r01 * n[4] + r02 * n[5])
                + uy * (r10 * n[3] + r11 * n[4] + r12 * n[5])
                + uz * (r20 * n[3] + r21 * n[4] + r22 * n[5]);
            if (!(base >= base_limit && top >= top_limit))
                return 0;
        }
    return 1;
}
