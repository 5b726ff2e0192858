#define _POSIX_C_SOURCE 199309L
/* benchmarks/cueing_drift_loop.c (run by benchmarks/cueing_drift.py): the cost of a motion-
   cueing step of hexa_model_step (input_mode 1, default platform and washout, 1 kHz) when the
   host passes a constant step, and when its step changes in the last bits at every step (up
   to 8 units in the last place either way, a fixed pseudo-random sequence). Prints the best
   of ROUNDS interleaved rounds of STEPS steps, in microseconds a step, for each, and how many
   distinct step sizes the drifting one has. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "hexa_config.h"
#include "hexa_model.h"

enum { STEPS = 200000, ROUNDS = 5 };
#define H 1e-3

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Microseconds a step along the flight, the step sizes given. */
static double run(const double *steps, const hexa_inputs *samples)
{
    hexa_config config;
    hexa_platform_defaults(config.platform);
    hexa_washout_defaults(config.washout);
    config.input_mode = 1;
    config.derivatives_from_inputs = 0;
    hexa_model *model = malloc(hexa_model_size());
    hexa_outputs out;
    char message[HEXA_MESSAGE_SIZE];
    if (model == NULL || hexa_model_init(model, &config, &samples[0], &out, message,
                                         sizeof message))
        exit(1);
    const double start = now();
    for (long k = 0; k < STEPS; ++k)
        if (hexa_model_step(model, (double)k * H, steps[k], &samples[k], &out, message,
                            sizeof message) != 0)
            exit(1);
    const double seconds = now() - start;
    free(model);
    return 1e6 * seconds / STEPS;
}

int main(void)
{
    static double constant[STEPS], drifting[STEPS];
    static hexa_inputs samples[STEPS];
    const double ulp = nextafter(H, 1.0) - H;
    unsigned long state = 12345u;
    int seen[17] = {0}, distinct = 0;
    for (long k = 0; k < STEPS; ++k) {
        constant[k] = H;
        state = (state * 1103515245u + 12345u) % 2147483648u;
        const int offset = (int)(state >> 16) % 17 - 8;
        drifting[k] = H + offset * ulp;
        distinct += !seen[offset + 8];
        seen[offset + 8] = 1;
        const double t = (double)k * H;
        for (int j = 0; j < 3; ++j) {
            samples[k].aircraft[j] = 4.0 * sin(1.3 * t + j) - (j == 2 ? 9.80665 : 0.0);
            samples[k].aircraft[3 + j] = 0.4 * sin(0.7 * t + j);
        }
    }
    double best[2] = {INFINITY, INFINITY};
    for (int round = 0; round < ROUNDS; ++round) { /* interleaved */
        const double a = run(constant, samples), b = run(drifting, samples);
        best[0] = a < best[0] ? a : best[0];
        best[1] = b < best[1] ? b : best[1];
    }
    printf("%.3f %.3f %d\n", best[0], best[1], distinct);
    return 0;
}
