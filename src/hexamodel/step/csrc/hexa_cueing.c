#include "hexa_cueing.h"

#include <math.h>
#include <string.h>

#include "hexa_format.h"

/* The filter is eight independent single-input blocks (washout._continuous's A is block
   diagonal and input k drives block k only): translational x, y, z (order 3: the 2nd-order
   high-pass times the 1st-order washout, integrated twice), rotational roll, pitch, yaw
   (order 2) and the tilt low-passes of roll and pitch (order 2). The exact first-order hold of
   the whole system is that of each block, so each block's augmented matrix (order + 2) is
   exponentiated instead of the 35 x 35 one: the same matrices to rounding, at a cost that
   allows recomputing them whenever the step changes. */

static int order(int block)
{
    return block < 3 ? 3 : 2;
}

size_t hexa_cueing_size(void)
{
    return sizeof(hexa_cueing);
}

void hexa_expm(int n, const double *matrix, double *result)
{
    double norm = 0.0;
    for (int j = 0; j < n; ++j) {
        double column = 0.0;
        for (int i = 0; i < n; ++i)
            column += fabs(matrix[i * n + j]);
        norm = column > norm ? column : norm;
    }
    int squarings = norm > 0.25 ? (int)ceil(log2(norm / 0.25)) : 0;
    squarings = squarings > 0 ? squarings : 0;
    const double divisor = ldexp(1.0, squarings);
    double scaled[25], term[25], product[25];
    for (int k = 0; k < n * n; ++k) {
        scaled[k] = matrix[k] / divisor;
        term[k] = result[k] = k % (n + 1) == 0 ? 1.0 : 0.0;
    }
    /* With ||scaled|| <= 1/4, 18 terms leave a truncation error below 1e-27. */
    for (int degree = 1; degree <= 18; ++degree) {
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double sum = 0.0;
                for (int k = 0; k < n; ++k)
                    sum += term[i * n + k] * scaled[k * n + j];
                product[i * n + j] = sum / degree;
            }
        for (int k = 0; k < n * n; ++k) {
            term[k] = product[k];
            result[k] += term[k];
        }
    }
    for (int s = 0; s < squarings; ++s) {
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double sum = 0.0;
                for (int k = 0; k < n; ++k)
                    sum += result[i * n + k] * result[k * n + j];
                product[i * n + j] = sum;
            }
        memcpy(result, product, sizeof(double) * (size_t)(n * n));
    }
}

/* _linear.first_order_hold of every block at step dt: exp([[A h, B h, 0], [0, 0, 1], [0, 0, 0]])
   holds Phi, Gamma0 and Gamma1. */
static void discretise(const hexa_cueing *c, double dt, hexa_foh *foh)
{
    foh->dt = dt;
    for (int block = 0; block < HEXA_BLOCKS; ++block) {
        const int n = order(block), m = n + 2;
        double augmented[25] = {0.0}, exponential[25];
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j)
                augmented[i * m + j] = c->a[block][i][j] * dt;
            augmented[i * m + n] = c->b[block][i] * dt;
        }
        augmented[n * m + n + 1] = 1.0;
        hexa_expm(m, augmented, exponential);
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j)
                foh->phi[block][i][j] = i < n && j < n ? exponential[i * m + j] : 0.0;
            foh->gamma0[block][i] = i < n ? exponential[i * m + n] : 0.0;
            foh->gamma1[block][i] = i < n ? exponential[i * m + n + 1] : 0.0;
        }
    }
}

/* Steps within this relative difference share a discretisation: a host whose step drifts in
   its last bits (a difference of accumulated times) does not pay for the matrix exponentials
   every step; the matrices change by about |A| dt times as much (below 1e-11 relative).
   hexamodel.cueing.washout.DISCRETISATION_TOLERANCE is the same; 0 keys on the exact step. */
#ifndef HEXA_FOH_TOLERANCE
#define HEXA_FOH_TOLERANCE 1e-9
#endif

/* The discretisation at dt: from the cache, else computed into the oldest slot. */
static const hexa_foh *matrices(hexa_cueing *c, double dt)
{
    for (int k = 0; k < HEXA_FOH_CACHE; ++k)
        if (fabs(c->foh[k].dt - dt) <= HEXA_FOH_TOLERANCE * dt)
            return &c->foh[k];
    hexa_foh *slot = &c->foh[c->foh_next];
    c->foh_next = (c->foh_next + 1) % HEXA_FOH_CACHE;
    discretise(c, dt, slot);
    return slot;
}

void hexa_cueing_reset(hexa_cueing *c)
{
    memset(c->x, 0, sizeof c->x);
    memset(c->input, 0, sizeof c->input);
    memset(c->tilt, 0, sizeof c->tilt);
}

void hexa_cueing_init(hexa_cueing *c, const hexa_platform *platform,
                      const double w[HEXA_W_COUNT])
{
    memset(c, 0, sizeof *c);
    for (int axis = 0; axis < 3; ++axis) {
        const double omega = w[HEXA_W_BREAK_X + axis], zeta = w[HEXA_W_DAMPING_X + axis];
        const double wr = w[HEXA_W_RETURN_X + axis];
        const double a2 = 2 * zeta * omega + wr, a1 = omega * omega + 2 * zeta * omega * wr;
        const double a0 = omega * omega * wr;
        c->a[axis][0][1] = c->a[axis][1][2] = 1.0;
        c->a[axis][2][0] = -a0;
        c->a[axis][2][1] = -a1;
        c->a[axis][2][2] = -a2;
        c->b[axis][2] = 1.0;
    }
    for (int j = 0; j < 3; ++j) {
        const double omega = w[HEXA_W_BREAK_ROLL + j], zeta = w[HEXA_W_DAMPING_ROLL + j];
        const double stiffness = -omega * omega, damping = -2 * zeta * omega;
        c->a[3 + j][0][1] = 1.0;
        c->a[3 + j][1][0] = stiffness;
        c->a[3 + j][1][1] = damping;
        c->b[3 + j][1] = 1.0;
        /* Rate s^2/d(s) = [stiffness, damping] x + u; its derivative: stiffness angle +
           damping rate + du/dt (washout._continuous's Ca, Da). */
        c->rot_vel[j][0] = stiffness;
        c->rot_vel[j][1] = damping;
        c->rot_acc[j][0] = damping * stiffness;
        c->rot_acc[j][1] = stiffness + damping * damping;
        c->rot_acc[j][2] = damping;
    }
    const double wt = w[HEXA_W_TILT_BREAK], zt = w[HEXA_W_TILT_DAMPING];
    for (int k = 0; k < 2; ++k) {
        c->a[6 + k][0][1] = 1.0;
        c->a[6 + k][1][0] = -wt * wt;
        c->a[6 + k][1][1] = -2 * zt * wt;
        c->b[6 + k][1] = wt * wt;
    }
    c->tilt_acc[0] = -wt * wt;
    c->tilt_acc[1] = -2 * zt * wt;
    for (int k = 0; k < 3; ++k) {
        c->force_gain[k] = w[HEXA_W_GAIN_X + k];
        c->rate_gain[k] = w[HEXA_W_GAIN_ROLL + k];
        c->station[k] = w[HEXA_W_PILOT_X + k];
    }
    c->gravity = platform->gravity;
    c->rest_z = c->force_gain[2] * c->gravity;
    /* The combined tilt limit: the horizontal specific force gravity can stand in for. */
    c->tilt_bound = c->gravity * sin(w[HEXA_W_TILT_LIMIT]);
    c->tilt_rate_limit = w[HEXA_W_TILT_RATE_LIMIT];
    memcpy(c->base, platform->base, sizeof c->base);
    memcpy(c->arm, platform->arm, sizeof c->arm);
    c->neutral_height = platform->neutral_height;
    c->low = platform->min_length + w[HEXA_W_STROKE_MARGIN];
    c->high = platform->max_length - w[HEXA_W_STROKE_MARGIN];
    c->max_velocity = platform->max_velocity;
    memcpy(c->joint_axes, platform->joint_axes, sizeof c->joint_axes);
    memcpy(c->joint_cosines, platform->joint_cosines, sizeof c->joint_cosines);
    hexa_cueing_reset(c);
}

int hexa_cueing_setup(hexa_cueing *c, const double platform[HEXA_P_COUNT],
                      const double washout[HEXA_W_COUNT], char *message, size_t size)
{
    hexa_platform setup;
    char reason[HEXA_MESSAGE_BUFFER];
    if (hexa_platform_setup(&setup, platform, reason, sizeof reason) != 0) {
        if (message != NULL && size > 0)
            message[0] = '\0';
        hexa_append(message, size, "impossible platform: %s", reason);
        return -1;
    }
    if (hexa_washout_check(washout, &setup, reason, sizeof reason) != 0) {
        if (message != NULL && size > 0)
            message[0] = '\0';
        hexa_append(message, size, "bad washout parameter: %s", reason);
        return -1;
    }
    hexa_cueing_init(c, &setup, washout);
    return 0;
}

/* Rotation R = Rz(yaw) Ry(pitch) Rx(roll) and the Euler-rate matrix E (rotation.py). */
typedef struct {
    double r[9], e[9]; /* row-major */
    double cp, sp, cy, sy;
} attitude;

static void attitude_of(attitude *at, double roll, double pitch, double yaw)
{
    const double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch);
    const double cy = cos(yaw), sy = sin(yaw);
    at->r[0] = cy * cp;
    at->r[1] = cy * sp * sr - sy * cr;
    at->r[2] = cy * sp * cr + sy * sr;
    at->r[3] = sy * cp;
    at->r[4] = sy * sp * sr + cy * cr;
    at->r[5] = sy * sp * cr - cy * sr;
    at->r[6] = -sp;
    at->r[7] = cp * sr;
    at->r[8] = cp * cr;
    at->e[0] = cy * cp;
    at->e[1] = -sy;
    at->e[2] = 0.0;
    at->e[3] = sy * cp;
    at->e[4] = cy;
    at->e[5] = 0.0;
    at->e[6] = -sp;
    at->e[7] = 0.0;
    at->e[8] = 1.0;
    at->cp = cp;
    at->sp = sp;
    at->cy = cy;
    at->sy = sy;
}

/* A row-major 3 x 3 matrix times a vector. */
static void matvec(const double m[9], const double v[3], double out[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = m[3 * i] * v[0] + m[3 * i + 1] * v[1] + m[3 * i + 2] * v[2];
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* safety._feasible: every leg within the stroke less the margin, within its speed and within
   its joints' angle limits, for a pose and velocity relative to neutral (the core's inverse
   kinematics, l' = J q' and u . n >= cos(limit) at both joints). */
static int feasible(const hexa_cueing *c, const double pose[6], const double velocity[6])
{
    attitude at;
    attitude_of(&at, pose[3], pose[4], pose[5]);
    const double position[3] = {pose[0], pose[1], pose[2] + c->neutral_height};
    for (int leg = 0; leg < 6; ++leg) {
        double arm[3], u[3], moment[3];
        matvec(at.r, c->arm[leg], arm);
        double sum = 0.0;
        for (int k = 0; k < 3; ++k) {
            u[k] = (position[k] + arm[k]) - c->base[leg][k];
            sum += u[k] * u[k];
        }
        const double length = sqrt(sum);
        for (int k = 0; k < 3; ++k)
            u[k] /= length;
        cross(arm, u, moment);
        double speed = u[0] * velocity[0] + u[1] * velocity[1] + u[2] * velocity[2];
        for (int col = 0; col < 3; ++col)
            speed += (moment[0] * at.e[col] + moment[1] * at.e[3 + col]
                      + moment[2] * at.e[6 + col]) * velocity[3 + col];
        if (!(length >= c->low && length <= c->high && fabs(speed) <= c->max_velocity))
            return 0;
        if (c->joint_cosines[0] > -1.5 || c->joint_cosines[1] > -1.5) {
            double top[3];
            matvec(at.r, c->joint_axes[leg], top);
            const double *n = c->joint_axes[leg];
            const double base = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
            const double platform = u[0] * top[0] + u[1] * top[1] + u[2] * top[2];
            if (!(base >= c->joint_cosines[0] && platform >= c->joint_cosines[1]))
                return 0;
        }
    }
    return 1;
}

double hexa_cueing_limit(const hexa_cueing *c, const double demand[18], double command[18])
{
    double scale = 1.0;
    if (!feasible(c, demand, demand + 6)) {
        /* The neutral pose at rest is feasible: bisect on [0, 1] for the largest feasible
           factor (safety.limit_command). */
        double low = 0.0, high = 1.0;
        for (int iteration = 0; iteration < HEXA_BISECTIONS; ++iteration) {
            const double middle = 0.5 * (low + high);
            double pose[6], velocity[6];
            for (int k = 0; k < 6; ++k) {
                pose[k] = middle * demand[k];
                velocity[k] = middle * demand[6 + k];
            }
            if (feasible(c, pose, velocity))
                low = middle;
            else
                high = middle;
        }
        scale = low;
    }
    for (int k = 0; k < 18; ++k)
        command[k] = demand[k] * scale;
    return scale;
}

void hexa_cueing_cues(const hexa_cueing *c, const double command[18], double cue[6])
{
    const double *rates = command + 9, *angular = command + 15;
    attitude at;
    attitude_of(&at, command[3], command[4], command[5]);
    const double dp = rates[1], dy = rates[2];
    const double de[9] = {
        -at.sy * at.cp * dy - at.cy * at.sp * dp, -at.cy * dy, 0.0,
        at.cy * at.cp * dy - at.sy * at.sp * dp, -at.sy * dy, 0.0,
        -at.cp * dp, 0.0, 0.0,
    };
    double omega[3], alpha[3], turn[3], arm[3];
    matvec(at.e, rates, omega);
    matvec(at.e, angular, alpha);
    matvec(de, rates, turn);
    for (int k = 0; k < 3; ++k)
        alpha[k] += turn[k];
    matvec(at.r, c->station, arm);
    /* The head accelerates at a + alpha x r + omega x (omega x r); less gravity (0, 0, -g)
       and in the platform's axes, that is the specific force felt. */
    double spin[3], centripetal[3], tangential[3], force[3];
    cross(alpha, arm, tangential);
    cross(omega, arm, spin);
    cross(omega, spin, centripetal);
    for (int k = 0; k < 3; ++k)
        force[k] = command[12 + k] + tangential[k] + centripetal[k];
    force[2] += c->gravity;
    for (int k = 0; k < 3; ++k) {
        const double *column = at.r + k; /* R^T: the platform's axes */
        cue[k] = column[0] * force[0] + column[3] * force[1] + column[6] * force[2];
        cue[3 + k] = column[0] * omega[0] + column[3] * omega[1] + column[6] * omega[2];
    }
    /* Platform frame to aircraft body axes: the half turn about x. */
    cue[1] = -cue[1];
    cue[2] = -cue[2];
    cue[4] = -cue[4];
    cue[5] = -cue[5];
}

/* The platform roll and pitch at which gravity gives the scaled force's x and y, the
   combined tilt (the cab's z axis from vertical) limited, keeping its direction. */
static void tilt_target(const hexa_cueing *c, double fx, double fy, double target[2])
{
    const double g = c->gravity;
    if (g == 0.0) {
        target[0] = target[1] = 0.0;
        return;
    }
    const double h = hypot(fx, fy), bound = c->tilt_bound;
    if (h > bound) {
        fx = fx * bound / h;
        fy = fy * bound / h;
    }
    const double pitch = -asin(fx / g);
    double sine = fy / (g * cos(pitch));
    sine = sine < -1.0 ? -1.0 : (sine > 1.0 ? 1.0 : sine);
    target[0] = asin(sine);
    target[1] = pitch;
}

/* WashoutFilter.step: the washout's command (pose, velocity, acceleration) at this sample. */
static void washout(hexa_cueing *c, const double aircraft[6], double dt, double demand[18])
{
    /* Aircraft body axes to the platform frame: (x, -y, -z), forces and rates alike. */
    const double force[3] = {aircraft[0], -aircraft[1], -aircraft[2]};
    const double rate[3] = {aircraft[3], -aircraft[4], -aircraft[5]};
    double scaled[3], target[2], u[HEXA_BLOCKS];
    for (int k = 0; k < 3; ++k)
        scaled[k] = c->force_gain[k] * force[k];
    tilt_target(c, scaled[0], scaled[1], target);
    const double limit = c->tilt_rate_limit * dt;
    for (int k = 0; k < 2; ++k) {
        double change = target[k] - c->tilt[k];
        change = change < -limit ? -limit : (change > limit ? limit : change);
        c->tilt[k] = c->tilt[k] + change;
    }
    u[0] = scaled[0];
    u[1] = scaled[1];
    u[2] = scaled[2] - c->rest_z; /* gravity removed: zero for an aircraft at rest */
    for (int k = 0; k < 3; ++k)
        u[3 + k] = c->rate_gain[k] * rate[k];
    u[6] = c->tilt[0];
    u[7] = c->tilt[1];
    const hexa_foh *foh = matrices(c, dt);
    double slope[HEXA_BLOCKS];
    for (int block = 0; block < HEXA_BLOCKS; ++block) {
        const int n = order(block);
        const double previous = c->input[block], change = u[block] - previous;
        double next[3];
        for (int i = 0; i < n; ++i) {
            double sum = 0.0;
            for (int j = 0; j < n; ++j)
                sum += foh->phi[block][i][j] * c->x[block][j];
            next[i] = sum + foh->gamma0[block][i] * previous + foh->gamma1[block][i] * change;
        }
        for (int i = 0; i < n; ++i)
            c->x[block][i] = next[i];
        slope[block] = change / dt;
        c->input[block] = u[block];
    }
    double *pose = demand, *velocity = demand + 6, *acceleration = demand + 12;
    for (int axis = 0; axis < 3; ++axis) {
        const double *x = c->x[axis];
        pose[axis] = x[1];
        velocity[axis] = x[2];
        acceleration[axis] = (c->a[axis][2][0] * x[0] + c->a[axis][2][1] * x[1]
                              + c->a[axis][2][2] * x[2]) + u[axis];
    }
    for (int j = 0; j < 3; ++j) {
        const double *x = c->x[3 + j];
        double angle = x[1];
        double rate_out = c->rot_vel[j][0] * x[0] + c->rot_vel[j][1] * x[1];
        double turn = c->rot_acc[j][0] * x[0] + c->rot_acc[j][1] * x[1];
        double direct = c->rot_acc[j][2] * u[3 + j];
        if (j < 2) { /* roll and pitch add their tilt channel */
            const double *t = c->x[6 + j];
            angle += t[0];
            rate_out += t[1];
            turn += c->tilt_acc[0] * t[0] + c->tilt_acc[1] * t[1];
            direct += c->b[6 + j][1] * u[6 + j];
        }
        pose[3 + j] = angle;
        velocity[3 + j] = rate_out + u[3 + j];
        acceleration[3 + j] = turn + direct + slope[3 + j];
    }
}

int hexa_cueing_step(hexa_cueing *c, const double aircraft[6], double dt,
                     hexa_cueing_result *result)
{
    if (!(dt > 0.0) || !isfinite(dt))
        return -1;
    washout(c, aircraft, dt, result->demand);
    result->scale = hexa_cueing_limit(c, result->demand, result->command);
    result->limited = result->scale < 1.0;
    hexa_cueing_cues(c, result->command, result->cue);
    return 0;
}

int hexa_cueing_run(hexa_cueing *c, size_t n, const double *force, const double *rate,
                    double dt, double *demand, double *command, double *scale,
                    unsigned char *limited, double *cue)
{
    if (!(dt > 0.0) || !isfinite(dt))
        return -1;
    for (size_t k = 0; k < n; ++k) {
        const double aircraft[6] = {force[3 * k], force[3 * k + 1], force[3 * k + 2],
                                    rate[3 * k], rate[3 * k + 1], rate[3 * k + 2]};
        hexa_cueing_result r;
        hexa_cueing_step(c, aircraft, dt, &r);
        if (demand != NULL)
            memcpy(demand + 18 * k, r.demand, sizeof r.demand);
        if (command != NULL)
            memcpy(command + 18 * k, r.command, sizeof r.command);
        if (scale != NULL)
            scale[k] = r.scale;
        if (limited != NULL)
            limited[k] = (unsigned char)r.limited;
        if (cue != NULL)
            memcpy(cue + 6 * k, r.cue, sizeof r.cue);
    }
    return 0;
}
