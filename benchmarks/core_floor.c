#define _POSIX_C_SOURCE 199309L
/* benchmarks/core_floor.c (compiled and run by benchmarks/core_throughput.py): the plain C
   floor of the batch core. Straightforward loops over N samples of the default platform
   (constants and poses read from the files the script writes), with none of the library's
   generality: inverse kinematics, and the seed model's inverse dynamics (massless legs, no
   friction, principal axes) by J^T tau = wrench with Gaussian elimination. Prints samples/s. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* c: base joints (18), platform joints (18), mass, Ixx, Iyy, Izz, gravity, centre of mass
   (3) */
static void ik(const double *c, const double *q, double *l)
{
    const double cr = cos(q[3]), sr = sin(q[3]), cp = cos(q[4]), sp = sin(q[4]);
    const double cy = cos(q[5]), sy = sin(q[5]);
    const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                            {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                            {-sp, cp * sr, cp * cr}};
    for (int i = 0; i < 6; ++i) {
        const double *a = c + 18 + 3 * i, *b = c + 3 * i;
        double s = 0.0;
        for (int r = 0; r < 3; ++r) {
            const double d = q[r] + R[r][0] * a[0] + R[r][1] * a[1] + R[r][2] * a[2] - b[r];
            s += d * d;
        }
        l[i] = sqrt(s);
    }
}

static void seed_id(const double *c, const double *q, const double *qd, const double *qdd,
                    double *tau)
{
    const double cr = cos(q[3]), sr = sin(q[3]), cp = cos(q[4]), sp = sin(q[4]);
    const double cy = cos(q[5]), sy = sin(q[5]);
    const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                            {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                            {-sp, cp * sr, cp * cr}};
    const double E[3][3] = {{cy * cp, -sy, 0}, {sy * cp, cy, 0}, {-sp, 0, 1}};
    const double dE[3][3] = {{-sy * cp * qd[5] - cy * sp * qd[4], -cy * qd[5], 0},
                             {cy * cp * qd[5] - sy * sp * qd[4], -sy * qd[5], 0},
                             {-cp * qd[4], 0, 0}};
    double w[3], al[3], A[6][7];
    for (int r = 0; r < 3; ++r) {
        w[r] = E[r][0] * qd[3] + E[r][1] * qd[4] + E[r][2] * qd[5];
        al[r] = E[r][0] * qdd[3] + E[r][1] * qdd[4] + E[r][2] * qdd[5] + dE[r][0] * qd[3] +
                dE[r][1] * qd[4];
    }
    double I[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            I[i][j] = R[i][0] * c[37] * R[j][0] + R[i][1] * c[38] * R[j][1] +
                      R[i][2] * c[39] * R[j][2];
    double Ia[3], Iw[3];
    for (int r = 0; r < 3; ++r) {
        Ia[r] = I[r][0] * al[0] + I[r][1] * al[1] + I[r][2] * al[2];
        Iw[r] = I[r][0] * w[0] + I[r][1] * w[1] + I[r][2] * w[2];
    }
    double r[3], ar[3], wr[3], F[3];
    for (int k = 0; k < 3; ++k)
        r[k] = R[k][0] * c[41] + R[k][1] * c[42] + R[k][2] * c[43];
    ar[0] = al[1] * r[2] - al[2] * r[1], ar[1] = al[2] * r[0] - al[0] * r[2];
    ar[2] = al[0] * r[1] - al[1] * r[0];
    wr[0] = w[1] * r[2] - w[2] * r[1], wr[1] = w[2] * r[0] - w[0] * r[2];
    wr[2] = w[0] * r[1] - w[1] * r[0];
    F[0] = c[36] * (qdd[0] + ar[0] + w[1] * wr[2] - w[2] * wr[1]);
    F[1] = c[36] * (qdd[1] + ar[1] + w[2] * wr[0] - w[0] * wr[2]);
    F[2] = c[36] * (qdd[2] + ar[2] + w[0] * wr[1] - w[1] * wr[0] + c[40]);
    const double wrench[6] = {F[0], F[1], F[2],
                              r[1] * F[2] - r[2] * F[1] + Ia[0] + w[1] * Iw[2] - w[2] * Iw[1],
                              r[2] * F[0] - r[0] * F[2] + Ia[1] + w[2] * Iw[0] - w[0] * Iw[2],
                              r[0] * F[1] - r[1] * F[0] + Ia[2] + w[0] * Iw[1] - w[1] * Iw[0]};
    for (int i = 0; i < 6; ++i) {
        const double *a = c + 18 + 3 * i, *b = c + 3 * i;
        double arm[3], d[3], s = 0.0;
        for (int r = 0; r < 3; ++r) {
            arm[r] = R[r][0] * a[0] + R[r][1] * a[1] + R[r][2] * a[2];
            d[r] = q[r] + arm[r] - b[r];
            s += d[r] * d[r];
        }
        const double inv = 1.0 / sqrt(s);
        for (int r = 0; r < 3; ++r)
            d[r] *= inv;
        /* column i of J^T: [u; arm x u] */
        A[0][i] = d[0], A[1][i] = d[1], A[2][i] = d[2];
        A[3][i] = arm[1] * d[2] - arm[2] * d[1];
        A[4][i] = arm[2] * d[0] - arm[0] * d[2];
        A[5][i] = arm[0] * d[1] - arm[1] * d[0];
    }
    for (int i = 0; i < 6; ++i)
        A[i][6] = wrench[i];
    for (int k = 0; k < 6; ++k) {
        int p = k;
        for (int i = k + 1; i < 6; ++i)
            if (fabs(A[i][k]) > fabs(A[p][k]))
                p = i;
        for (int j = k; j < 7; ++j) {
            const double t = A[k][j];
            A[k][j] = A[p][j];
            A[p][j] = t;
        }
        for (int i = k + 1; i < 6; ++i) {
            const double f = A[i][k] / A[k][k];
            for (int j = k; j < 7; ++j)
                A[i][j] -= f * A[k][j];
        }
    }
    for (int i = 5; i >= 0; --i) {
        double s = A[i][6];
        for (int j = i + 1; j < 6; ++j)
            s -= A[i][j] * tau[j];
        tau[i] = s / A[i][i];
    }
}

int main(int argc, char **argv)
{
    if (argc != 4)
        return 2;
    const long n = atol(argv[3]);
    double c[44];
    double *q = malloc(sizeof(double) * 18 * (size_t)n), *out = malloc(sizeof(double) * 6 * (size_t)n);
    FILE *f = fopen(argv[1], "rb");
    if (!f || fread(c, sizeof c[0], 44, f) != 44)
        return 1;
    fclose(f);
    f = fopen(argv[2], "rb");
    if (!f || fread(q, sizeof(double), 18 * (size_t)n, f) != 18 * (size_t)n)
        return 1;
    fclose(f);
    double best_ik = 0.0, best_id = 0.0, check = 0.0;
    for (int repeat = 0; repeat < 5; ++repeat) {
        double t = now();
        for (long s = 0; s < n; ++s)
            ik(c, q + 18 * s, out + 6 * s);
        double rate = (double)n / (now() - t);
        best_ik = rate > best_ik ? rate : best_ik;
        check += out[0];
        t = now();
        for (long s = 0; s < n; ++s)
            seed_id(c, q + 18 * s, q + 18 * s + 6, q + 18 * s + 12, out + 6 * s);
        rate = (double)n / (now() - t);
        best_id = rate > best_id ? rate : best_id;
        check += out[0];
    }
    /* the last run's forces, for the script to check against the core */
    f = fopen(argv[2], "ab");
    fwrite(out, sizeof(double), 6 * (size_t)n, f);
    fclose(f);
    printf("%.0f %.0f %.17g\n", best_ik, best_id, check);
    return 0;
}
