/* The condition number of a 6x6 matrix from its rows' Gram matrix G = rows rows^T: the square
   root of the ratio of G's extreme eigenvalues (as StepModel does with LAPACK; relative error
   about eps * condition^2). Shared by the single-sample step (hexastep.c) and the batch core
   (hexa_batch.c), inlined into both.

   G is reduced to tridiagonal form by Householder reflections (hexa_gram_tridiagonal), whose
   eigenvalues implicit QR steps with Wilkinson shifts then find. The QR iteration is written
   as a resumable run (hexa_eigen: hexa_eigen_start, then hexa_eigen_advance until it returns
   0, one short unit of work per call), so that a batch can advance two samples' runs in turn:
   each rotation waits on the one before it (a square root and a division), and two
   independent runs fill each other's waits. */
#ifndef HEXA_EIGEN_H
#define HEXA_EIGEN_H

#include <math.h>

/* G = rows rows^T as tridiagonal: diagonal d, off-diagonal e[0..4] (e[5] unused). */
static inline void hexa_gram_tridiagonal(const double rows[6][6], double d[6], double e[6])
{
    double g[6][6];
    for (int i = 0; i < 6; ++i)
        for (int j = i; j < 6; ++j) {
            double sum = 0.0;
            for (int k = 0; k < 6; ++k)
                sum += rows[i][k] * rows[j][k];
            g[i][j] = g[j][i] = sum;
        }
    for (int i = 0; i < 6; ++i)
        e[i] = 0.0;
    /* Householder: column k below the subdiagonal reflected onto e[k] = alpha. */
    for (int k = 0; k < 4; ++k) {
        double v[6], norm = 0.0;
        for (int i = k + 1; i < 6; ++i) {
            v[i] = g[i][k];
            norm += v[i] * v[i];
        }
        norm = sqrt(norm);
        const double alpha = v[k + 1] > 0.0 ? -norm : norm;
        v[k + 1] -= alpha;
        double vv = 0.0;
        for (int i = k + 1; i < 6; ++i)
            vv += v[i] * v[i];
        e[k] = alpha;
        if (vv == 0.0) {
            e[k] = g[k + 1][k];
            continue;
        }
        /* A <- H A H on the trailing block, H = I - 2 v v^T / (v^T v):
           p = 2 A v / vv, q = p - (v^T p / vv) v, A <- A - v q^T - q v^T. */
        double p[6], vp = 0.0;
        for (int i = k + 1; i < 6; ++i) {
            double sum = 0.0;
            for (int j = k + 1; j < 6; ++j)
                sum += g[i][j] * v[j];
            p[i] = 2.0 * sum / vv;
            vp += v[i] * p[i];
        }
        const double factor = vp / vv;
        for (int i = k + 1; i < 6; ++i)
            p[i] -= factor * v[i];
        for (int i = k + 1; i < 6; ++i)
            for (int j = k + 1; j < 6; ++j)
                g[i][j] -= v[i] * p[j] + p[i] * v[j];
    }
    e[4] = g[5][4];
    for (int i = 0; i < 6; ++i)
        d[i] = g[i][i];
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

#endif
