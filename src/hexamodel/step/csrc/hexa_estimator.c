#include "hexa_estimator.h"

#include <math.h>

#include "hexa_format.h"

/* Steps differing by less than this many times eps |t| are equal: the rounding of times
   such as t0 + k h (estimation._ROUNDING). */
#define ROUNDING (8 * 2.220446049250313e-16)

/* The ring index `steps` after `index`, computed wide: no overflow even for the indices of
   a state restored from outside. */
static int ring(int index, long long steps)
{
    const long long at = ((long long)index + steps) % HEXA_WINDOW;
    return (int)(at < 0 ? at + HEXA_WINDOW : at);
}

size_t hexa_estimator_size(void)
{
    return sizeof(hexa_estimator);
}

void hexa_estimator_init(hexa_estimator *e)
{
    *e = (hexa_estimator){0};
    e->last = NAN;
    e->newest = -1;
    e->step = NAN;
    e->uniform_step = NAN;
}

void hexa_derivative_weights(int n, const double *offsets, int degree,
                             double weights[2][HEXA_WINDOW])
{
    /* The least-squares fit of the Vandermonde matrix of offsets / span is its pseudo-inverse,
       R^-1 Q^T from a Householder QR (numpy takes an SVD: the same matrix to rounding). */
    const int p = degree + 1;
    double span = 0.0;
    for (int i = 0; i < n; ++i)
        span = fabs(offsets[i]) > span ? fabs(offsets[i]) : span;
    double v[HEXA_WINDOW][4], qt[HEXA_WINDOW][HEXA_WINDOW];
    for (int i = 0; i < n; ++i) {
        const double scaled = offsets[i] / span;
        double power = 1.0;
        for (int j = 0; j < p; ++j) {
            v[i][j] = power;
            power *= scaled;
        }
        for (int j = 0; j < n; ++j)
            qt[i][j] = i == j ? 1.0 : 0.0;
    }
    for (int k = 0; k < p; ++k) {
        double norm = 0.0, h[HEXA_WINDOW];
        for (int i = k; i < n; ++i)
            norm += v[i][k] * v[i][k];
        norm = sqrt(norm);
        const double alpha = v[k][k] > 0.0 ? -norm : norm;
        for (int i = k; i < n; ++i)
            h[i] = v[i][k];
        h[k] -= alpha;
        double hh = 0.0;
        for (int i = k; i < n; ++i)
            hh += h[i] * h[i];
        /* Reflect the remaining columns of V and the rows of Q^T: x <- x - 2 h (h.x) / hh. */
        for (int j = k; j < p; ++j) {
            double dot = 0.0;
            for (int i = k; i < n; ++i)
                dot += h[i] * v[i][j];
            const double factor = 2.0 * dot / hh;
            for (int i = k; i < n; ++i)
                v[i][j] -= factor * h[i];
        }
        for (int j = 0; j < n; ++j) {
            double dot = 0.0;
            for (int i = k; i < n; ++i)
                dot += h[i] * qt[i][j];
            const double factor = 2.0 * dot / hh;
            for (int i = k; i < n; ++i)
                qt[i][j] -= factor * h[i];
        }
    }
    double fit[4][HEXA_WINDOW];
    for (int j = 0; j < n; ++j)
        for (int r = p - 1; r >= 0; --r) {
            double sum = qt[r][j];
            for (int c = r + 1; c < p; ++c)
                sum -= v[r][c] * fit[c][j];
            fit[r][j] = sum / v[r][r];
        }
    for (int j = 0; j < HEXA_WINDOW; ++j) {
        weights[0][j] = j < n ? fit[1][j] / span : 0.0;
        weights[1][j] = j < n && degree >= 2 ? 2.0 * fit[2][j] / (span * span) : 0.0;
    }
}

/* The weights of a full window of equal steps, one set per ring index of the newest sample. */
static void prepare_uniform(hexa_estimator *e, double step)
{
    double offsets[HEXA_WINDOW], ordered[2][HEXA_WINDOW];
    for (int k = 0; k < HEXA_WINDOW; ++k)
        offsets[k] = step * (double)(k + 1 - HEXA_WINDOW);
    hexa_derivative_weights(HEXA_WINDOW, offsets, HEXA_DEGREE, ordered);
    for (int newest = 0; newest < HEXA_WINDOW; ++newest)
        for (int k = 0; k < HEXA_WINDOW; ++k) {
            const int row = ring(newest, 1 + k - HEXA_WINDOW);
            e->uniform_weights[newest][0][row] = ordered[0][k];
            e->uniform_weights[newest][1][row] = ordered[1][k];
        }
    e->uniform_step = step;
}

/* The weights applied to the ring, oldest ring index first (the Python's summation order). */
static void weighted(const hexa_estimator *e, double rate[6], double acceleration[6])
{
    const double (*w)[HEXA_WINDOW] = e->uniform_weights[e->newest];
    for (int axis = 0; axis < 6; ++axis) {
        double r = 0.0, a = 0.0;
        for (int k = 0; k < HEXA_WINDOW; ++k) {
            r += w[0][k] * e->poses[k][axis];
            a += w[1][k] * e->poses[k][axis];
        }
        rate[axis] = r;
        acceleration[axis] = a;
    }
}

static void store(hexa_estimator *e, double time, const double pose[6])
{
    for (int axis = 0; axis < 6; ++axis)
        e->poses[e->newest][axis] = pose[axis];
    e->ring_times[e->newest] = e->last = time;
}

static int update_general(hexa_estimator *e, double time, const double pose[6], double rate[6],
                          double acceleration[6], char *message, size_t size)
{
    e->steady = 0;
    const double slack = 1e-12 * (fabs(time) > 1.0 ? fabs(time) : 1.0);
    if (e->count > 0 && time <= e->times[e->count - 1] + slack) {
        if (time < e->times[e->count - 1] - slack) {
            char a[32], b[32];
            hexa_format_real(a, time);
            hexa_format_real(b, e->times[e->count - 1]);
            hexa_append(message, size, "time %s s is before the previous sample %s s", a, b);
            return -1;
        }
        e->count -= 1; /* the repeated time replaces the newest sample */
        e->newest = ring(e->newest, -1);
        e->step = NAN;
        e->equal_steps = 0;
    }
    e->newest = ring(e->newest, 1);
    store(e, time, pose);
    if (e->count == HEXA_WINDOW) {
        for (int k = 1; k < HEXA_WINDOW; ++k)
            e->times[k - 1] = e->times[k];
        e->count -= 1;
    }
    e->times[e->count++] = time;
    const int count = e->count;
    if (count == 1) {
        for (int axis = 0; axis < 6; ++axis)
            rate[axis] = acceleration[axis] = 0.0;
        return 0;
    }
    const double step = e->times[count - 1] - e->times[count - 2];
    const double scaled = 1e-9 * step, rounded = ROUNDING * fabs(time);
    const double tolerance = scaled > rounded ? scaled : rounded;
    if (fabs(step - e->step) <= tolerance) {
        e->equal_steps += 1;
    } else {
        e->step = step;
        e->equal_steps = 1;
    }
    if (count == HEXA_WINDOW && e->equal_steps >= HEXA_WINDOW - 1) {
        if (!(fabs(step - e->uniform_step) <= tolerance))
            prepare_uniform(e, step);
        e->steady = 1;
        e->tolerance = 1e-9 * step;
        weighted(e, rate, acceleration);
        return 0;
    }
    double offsets[HEXA_WINDOW], weights[2][HEXA_WINDOW];
    for (int k = 0; k < count; ++k)
        offsets[k] = e->times[k] - e->times[count - 1];
    hexa_derivative_weights(count, offsets, count - 1 < HEXA_DEGREE ? count - 1 : HEXA_DEGREE,
                            weights);
    for (int axis = 0; axis < 6; ++axis) {
        double r = 0.0, a = 0.0;
        for (int k = 0; k < count; ++k) {
            const double value = e->poses[ring(e->newest, 1 + k - (long long)count)][axis];
            r += weights[0][k] * value;
            a += weights[1][k] * value;
        }
        rate[axis] = r;
        acceleration[axis] = a;
    }
    return 0;
}

int hexa_estimator_update(hexa_estimator *e, double time, const double pose[6], double rate[6],
                          double acceleration[6], char *message, size_t size)
{
    if (e->steady) {
        const double offset = time - e->last - e->step;
        if (fabs(offset) <= e->tolerance || fabs(offset) <= ROUNDING * fabs(time)) {
            /* A full window of equal steps continues: precomputed weights, ring only. */
            e->newest = ring(e->newest, 1);
            store(e, time, pose);
            weighted(e, rate, acceleration);
            return 0;
        }
        /* Leave the steady state: the time-ordered times again, from the ring. */
        for (int k = 0; k < HEXA_WINDOW; ++k)
            e->times[k] = e->ring_times[ring(e->newest, 1 + k - HEXA_WINDOW)];
        e->count = HEXA_WINDOW;
        e->steady = 0;
    }
    return update_general(e, time, pose, rate, acceleration, message, size);
}
