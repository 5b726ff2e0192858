/* The condition number of a 6x6 matrix from its rows' Gram matrix G = rows rows^T: the square
   root of the ratio of G's extreme eigenvalues (as StepModel does with LAPACK; relative error
   about eps * condition^2). Shared by the single-sample step (hexastep.c) and the batch core
   (hexa_batch.c), inlined into both: hexa_gram_condition.

   G is reduced to tridiagonal form T by Householder reflections (hexa_gram_tridiagonal). Only
   T's two extreme eigenvalues are needed, so they are found as the outermost roots of its
   characteristic polynomial (hexa_extremes), by Laguerre's iteration from outside the spectrum
   (Gershgorin's bounds): for a polynomial whose roots are all real, an iterate outside them
   moves monotonically to the nearest root without passing it, cubically for a simple root.
   The three-term recurrence gives p(x) = det(T - xI), p' and p'' at once, and its sign changes
   count the eigenvalues below x (Sturm), which keeps every iterate honest. A symmetric platform
   has pairs of equal or nearly equal singular values, where plain Laguerre slows to linear
   convergence: the smallest eigenvalue is approached with the step for a double root, and when
   that step lands between the pair (the count says so) the iteration turns round and takes the
   nearest root from above, then checks by a count just beyond it that nothing lies further out.
   About ten evaluations of the recurrence in all, against some forty-five steps of the full
   QR iteration.

   Where the iteration does not settle (not seen in tests; a safeguard), the eigenvalues are
   found by implicit QR steps with Wilkinson shifts, written as a resumable run (hexa_eigen:
   hexa_eigen_start, then hexa_eigen_advance until it returns 0, one short unit of work per
   call). */
#ifndef HEXA_EIGEN_H
#define HEXA_EIGEN_H

#include <math.h>

/* Rows of doubles as read-only (C before C2X does not add const to a pointer to arrays). */
#define RO_ROWS(a) ((const double(*)[6])(a))

/* One Householder reflection of each of count symmetric matrices g (in lockstep, so that
   their independent chains of sqrt and division overlap): column k below the subdiagonal onto
   e[k]. Called with k = 0..3 and count as constants, so that the loops unroll. A column
   already zero (v^T v = 0) is left as it is: its update is by zero. */
static inline void hexa_householder(double g[][6][6], double e[][6], const int k,
                                    const int count)
{
    double v[2][6], p[2][6], twice[2], vp[2];
    for (int m = 0; m < count; ++m) {
        double norm2 = 0.0;
        for (int i = k + 1; i < 6; ++i) {
            v[m][i] = g[m][i][k];
            norm2 += v[m][i] * v[m][i];
        }
        const double norm = sqrt(norm2), head = v[m][k + 1];
        const double alpha = head > 0.0 ? -norm : norm;
        const double vv = 2.0 * norm * (norm + fabs(head));  /* v^T v once v[k+1] -= alpha */
        e[m][k] = vv == 0.0 ? head : alpha;
        v[m][k + 1] = head - alpha;
        twice[m] = vv == 0.0 ? 0.0 : 2.0 / vv;
    }
    /* g <- H g H on the trailing block, H = I - 2 v v^T / (v^T v):
       p = 2 g v / vv, q = p - (v^T p / vv) v, g <- g - v q^T - q v^T. */
    for (int m = 0; m < count; ++m) {
        vp[m] = 0.0;
        for (int i = k + 1; i < 6; ++i) {
            double sum = 0.0;
            for (int j = k + 1; j < 6; ++j)
                sum += g[m][i][j] * v[m][j];
            p[m][i] = twice[m] * sum;
            vp[m] += v[m][i] * p[m][i];
        }
    }
    for (int m = 0; m < count; ++m) {
        const double factor = 0.5 * twice[m] * vp[m];
        for (int i = k + 1; i < 6; ++i)
            p[m][i] -= factor * v[m][i];
        for (int i = k + 1; i < 6; ++i)
            for (int j = i; j < 6; ++j)
                g[m][j][i] = g[m][i][j] = g[m][i][j] - (v[m][i] * p[m][j] + p[m][i] * v[m][j]);
    }
}

/* G = rows rows^T of count matrices as tridiagonals: diagonal d, off-diagonal e[0..4]
   (e[5] unused). */
static inline void hexa_gram_tridiagonal(const double rows[][6][6], double d[][6],
                                         double e[][6], const int count)
{
    double g[2][6][6];
    for (int m = 0; m < count; ++m)
        for (int i = 0; i < 6; ++i)
            for (int j = i; j < 6; ++j) {
                double sum = 0.0;
                for (int k = 0; k < 6; ++k)
                    sum += rows[m][i][k] * rows[m][j][k];
                g[m][i][j] = g[m][j][i] = sum;
            }
    hexa_householder(g, e, 0, count);
    hexa_householder(g, e, 1, count);
    hexa_householder(g, e, 2, count);
    hexa_householder(g, e, 3, count);
    for (int m = 0; m < count; ++m) {
        e[m][4] = g[m][5][4];
        e[m][5] = 0.0;
        for (int i = 0; i < 6; ++i)
            d[m][i] = g[m][i][i];
    }
}

/* One run of the implicit QR iteration on the tridiagonal (d, e): the unreduced block lo..hi
   at the bottom of what is left, the next rotation k of the current sweep (-1: none begun),
   the sweep's bulge (x, z). */
typedef struct {
    double d[6], e[6], x, z;
    int hi, lo, k, iteration, failed;
} hexa_eigen;

static inline void hexa_eigen_start(hexa_eigen *s)
{
    s->hi = 5;
    s->lo = 0;
    s->k = -1;
    s->iteration = 0;
    s->failed = 0;
    s->x = s->z = 0.0;
}

/* One unit of work: the checks that begin an iteration (deflating what has converged) and
   the sweep's shift, or one rotation of the sweep. Returns 0 once every eigenvalue is found
   (or the run failed: a NaN, or no convergence), else 1. */
static inline int hexa_eigen_advance(hexa_eigen *s)
{
    double *d = s->d, *e = s->e;
    if (s->k < 0) {
        for (;;) { /* a deflation is an iteration of its own */
            if (s->hi <= 0)
                return 0;
            if (s->iteration > 200 || d[s->hi] != d[s->hi]) {
                s->failed = 1;
                return 0;
            }
            ++s->iteration;
            for (int i = 0; i < s->hi; ++i)
                if (fabs(e[i]) <= 2.220446049250313e-16 * (fabs(d[i]) + fabs(d[i + 1])))
                    e[i] = 0.0;
            if (e[s->hi - 1] != 0.0)
                break;
            --s->hi;
        }
        const int hi = s->hi;
        int lo = hi - 1;
        while (lo > 0 && e[lo - 1] != 0.0)
            --lo;
        /* Wilkinson shift: the eigenvalue of the trailing 2x2 nearer its last entry. */
        const double delta = 0.5 * (d[hi - 1] - d[hi]), off = e[hi - 1];
        const double root = sqrt(delta * delta + off * off);
        const double mu = d[hi] - off * off / (delta + (delta >= 0.0 ? root : -root));
        s->x = d[lo] - mu;
        s->z = e[lo];
        s->lo = s->k = lo;
        return 1;
    }
    /* The rotation of rows and columns k, k+1 that zeroes z below x. */
    const int k = s->k, hi = s->hi;
    const double x = s->x, z = s->z;
    const double r = sqrt(x * x + z * z);
    const double c = r > 0.0 ? x / r : 1.0, sn = r > 0.0 ? z / r : 0.0;
    if (k > s->lo)
        e[k - 1] = r;
    const double a = d[k], b = e[k], cc = d[k + 1];
    d[k] = c * c * a + 2.0 * c * sn * b + sn * sn * cc;
    d[k + 1] = sn * sn * a - 2.0 * c * sn * b + c * c * cc;
    e[k] = c * sn * (cc - a) + (c * c - sn * sn) * b;
    if (k < hi - 1) {
        s->z = sn * e[k + 1]; /* the bulge at (k + 2, k) */
        e[k + 1] *= c;
        s->x = e[k];
    }
    s->k = k + 1 < hi ? k + 1 : -1;
    return 1;
}

/* The condition number of a finished run: NaN if it failed, infinity for a singular G. */
static inline double hexa_eigen_condition(const hexa_eigen *s)
{
    if (s->failed)
        return NAN;
    double largest = s->d[0], smallest = s->d[0];
    for (int i = 1; i < 6; ++i) {
        if (s->d[i] > largest)
            largest = s->d[i];
        if (s->d[i] < smallest)
            smallest = s->d[i];
    }
    return smallest > 0.0 ? sqrt(largest / smallest) : INFINITY;
}

/* p(x) = det(T - xI) of the tridiagonal (d, b = the off-diagonal squared) by the three-term
   recurrence, with S = p'/p and H = S^2 - p''/p = sum 1 / (x - lambda)^2; *below: how many
   eigenvalues lie below x (the sign changes of the leading minors). Returns 0 if p(x) = 0. */
static inline int hexa_characteristic(const double d[6], const double b[5], double x,
                                      double *S, double *H, int *below)
{
    double p2 = 0.0, p1 = 1.0, q2 = 0.0, q1 = 0.0, r2 = 0.0, r1 = 0.0;
    int changes = 0;
    for (int k = 0; k < 6; ++k) {
        const double a = d[k] - x, bk = k > 0 ? b[k - 1] : 0.0;
        const double p = a * p1 - bk * p2;
        const double q = a * q1 - p1 - bk * q2;
        const double r = a * r1 - 2.0 * q1 - bk * r2;
        changes += (p < 0.0) != (p1 < 0.0);
        p2 = p1;
        p1 = p;
        q2 = q1;
        q1 = q;
        r2 = r1;
        r1 = r;
    }
    *below = changes;
    if (p1 == 0.0)
        return 0;
    const double inverse = 1.0 / p1;
    *S = q1 * inverse;
    *H = *S * *S - r1 * inverse;
    return 1;
}

/* One extreme eigenvalue's search. x: the next point; want: how many eigenvalues must lie
   below it; up: it moves up (else down); double_step: it takes the step for a double root;
   turned: it crossed into a pair and approaches the extreme from the inside. */
typedef struct {
    double x, safe, last, tolerance;
    int want, up, double_step, turned, state;
} hexa_extreme;

enum { HEXA_RUNNING, HEXA_FOUND, HEXA_FAILED, HEXA_CHECK_BEYOND, HEXA_CHECK_BACK };

#define HEXA_EPSILON 2.220446049250313e-16

/* One evaluation of the recurrence and what follows from it. */
static inline void hexa_extreme_advance(hexa_extreme *s, const double d[6], const double b[5])
{
    double S = 0.0, H = 0.0;
    int below;
    if (s->state == HEXA_CHECK_BEYOND) {  /* nothing within tolerance beyond the limit */
        hexa_characteristic(d, b, s->up ? s->x + s->tolerance : s->x - s->tolerance, &S, &H,
                            &below);
        s->state = below == s->want + (s->up ? 1 : -1) ? HEXA_FOUND : HEXA_FAILED;
        return;
    }
    if (s->state == HEXA_CHECK_BACK) {    /* crossed it by rounding: within tolerance back? */
        const double back = s->up ? s->x - s->tolerance : s->x + s->tolerance;
        hexa_characteristic(d, b, back, &S, &H, &below);
        s->state = below == s->want ? HEXA_FOUND : HEXA_FAILED;
        s->x = 0.5 * (s->x + back);
        return;
    }
    const int nonzero = hexa_characteristic(d, b, s->x, &S, &H, &below);
    if (below != s->want) {
        const int next = below == s->want + (s->up ? 1 : -1);
        if (s->double_step && next) {     /* between the extreme and its neighbour */
            s->want = below;
            s->up = !s->up;
            s->double_step = 0;
            s->turned = 1;
            s->last = INFINITY;
        } else if (s->double_step) {      /* past more than one: the single step from before */
            s->double_step = 0;
            s->x = s->safe;
            return;
        } else {
            s->state = next ? HEXA_CHECK_BACK : HEXA_FAILED;
            return;
        }
    }
    if (!nonzero) {                       /* x is an eigenvalue: the extreme unless turned */
        s->state = s->turned ? HEXA_FAILED : HEXA_FOUND;
        return;
    }
    if (!(fabs(S) < INFINITY) || !(H == H)) {
        s->state = HEXA_FAILED;
        return;
    }
    double spread = 6.0 * H - S * S;
    spread = spread > 0.0 ? spread : 0.0;
    const double root = sqrt(5.0 * spread);
    const double step = 6.0 / (s->up ? S - root : S + root);
    /* Done when the step is rounding, or when it is small and the last one showed cubic
       convergence (the next would change nothing). */
    if (fabs(step) <= 4.0 * HEXA_EPSILON * fabs(s->x)
        || (!s->double_step && fabs(step) <= 1e-8 * fabs(s->x) && s->last < INFINITY
            && fabs(step) <= 1e-3 * s->last)) {
        s->x -= step;
        s->state = s->turned ? HEXA_CHECK_BEYOND : HEXA_FOUND;
        return;
    }
    s->last = fabs(step);
    s->safe = s->x - step;
    if (s->double_step) {
        const double pair = sqrt(2.0 * spread);
        s->x -= 6.0 / (s->up ? S - pair : S + pair);
    } else
        s->x = s->safe;
}

/* The two searches of a tridiagonal (d, e[0..4]), started from outside its spectrum
   (Gershgorin's bounds); b: the off-diagonal squared. */
static inline void hexa_extremes_start(const double d[6], const double e[6], double b[5],
                                       hexa_extreme *small, hexa_extreme *large)
{
    double lower = 0.0, upper = 0.0;
    for (int i = 0; i < 5; ++i)
        b[i] = e[i] * e[i];
    for (int i = 0; i < 6; ++i) {
        const double radius = (i > 0 ? fabs(e[i - 1]) : 0.0) + (i < 5 ? fabs(e[i]) : 0.0);
        const double high = d[i] + radius, low = d[i] - radius;
        upper = i == 0 || high > upper ? high : upper;
        lower = i == 0 || low < lower ? low : lower;
    }
    const double tolerance = 4.0 * HEXA_EPSILON * upper;
    /* G is positive semi-definite: 0 bounds it below. The largest eigenvalue is taken with
       the single step (it is simple for the platforms seen), the smallest with the double. */
    const double start = lower > 0.0 ? lower : 0.0;
    *small = (hexa_extreme){start, start, INFINITY, tolerance, 0, 1, 1, 0, HEXA_RUNNING};
    *large = (hexa_extreme){upper, upper, INFINITY, tolerance, 6, 0, 0, 0, HEXA_RUNNING};
}

static inline int hexa_extreme_running(const hexa_extreme *s)
{
    return s->state != HEXA_FOUND && s->state != HEXA_FAILED;
}

/* The square root of the ratio of each of count tridiagonals' (d, e[0..4]) extreme
   eigenvalues (infinity if the smallest is not positive), or NaN if its search does not
   settle. The 2 * count searches advance together, one evaluation each a round, so that
   their chains overlap. */
static inline void hexa_extremes_condition(const double d[][6], const double e[][6],
                                           double condition[], const int count)
{
    double b[2][5];
    hexa_extreme search[2][2];   /* [matrix][smallest, largest] */
    for (int m = 0; m < count; ++m)
        hexa_extremes_start(d[m], e[m], b[m], &search[m][0], &search[m][1]);
    for (int evaluations = 0; evaluations < 40; ++evaluations) {
        int running = 0;
        for (int m = 0; m < count; ++m)
            for (int j = 0; j < 2; ++j)
                if (hexa_extreme_running(&search[m][j])) {
                    running = 1;
                    hexa_extreme_advance(&search[m][j], d[m], b[m]);
                }
        if (!running)
            break;
    }
    for (int m = 0; m < count; ++m) {
        const hexa_extreme *small = &search[m][0], *large = &search[m][1];
        condition[m] = small->state != HEXA_FOUND || large->state != HEXA_FOUND ? NAN
                       : small->x > 0.0 ? sqrt(large->x / small->x) : INFINITY;
    }
}

/* The condition numbers of count (1 or 2) 6x6 matrices given by their rows (NaN where they
   are not finite); two at once cost little more than one. */
static inline void hexa_gram_conditions(const double rows[][6][6], double condition[],
                                        const int count)
{
    hexa_eigen run[2];
    double d[2][6], e[2][6];
    hexa_gram_tridiagonal(rows, d, e, count);
    hexa_extremes_condition(RO_ROWS(d), RO_ROWS(e), condition, count);
    for (int m = 0; m < count; ++m) {
        if (condition[m] == condition[m])
            continue;
        for (int i = 0; i < 6; ++i) {
            run[m].d[i] = d[m][i];
            run[m].e[i] = e[m][i];
        }
        hexa_eigen_start(&run[m]);
        while (hexa_eigen_advance(&run[m]))
            ;
        condition[m] = hexa_eigen_condition(&run[m]);
    }
}

/* The condition number of the 6x6 matrix with these rows (NaN where they are not finite). */
static inline double hexa_gram_condition(const double rows[6][6])
{
    double condition;
    hexa_gram_conditions((const double(*)[6][6])rows, &condition, 1);
    return condition;
}

#endif
