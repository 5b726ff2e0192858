/* The step library on the extremes a restored state can hold (run under UBSan and valgrind):
   limits.violations near its ends, counted in 64 bits and reported as the FMI Integer
   saturated at INT_MAX (2^31 - 1 steps is 25 days at 1 kHz, too long to run), and the causal
   estimator's ring index at INT_MAX, all without an overflow. Built with the step library's
   sources; it sets them through the model's internal state (hexa_model_state.h), as a
   restored FMU state would. Prints one line per check and exits 0 when all hold. */
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hexa_config.h"
#include "hexa_model.h"
#include "hexa_model_state.h"

static int failures;

/* One step at a pose beyond the stroke (0.5 m heave): the limits break. */
static void violating_step(hexa_model *model, int k, uint64_t expected_count, int expected)
{
    hexa_inputs inputs;
    memset(&inputs, 0, sizeof inputs);
    inputs.pose_inputs[2] = 0.5;
    hexa_outputs outputs;
    char message[HEXA_MESSAGE_SIZE];
    const int status = hexa_model_step(model, 1e-3 * k, 1e-3, &inputs, &outputs, message,
                                       sizeof message);
    const int good = status == 0 && !outputs.limits_ok && outputs.violations == expected
                     && model->violations == expected_count;
    printf("%s step %d: violations %d, count %llu\n", good ? "ok" : "FAIL", k,
           outputs.violations, (unsigned long long)model->violations);
    failures += !good;
}

int main(void)
{
    static hexa_model model;
    hexa_config config;
    hexa_platform_defaults(config.platform);
    hexa_washout_defaults(config.washout);
    config.input_mode = 0;
    config.derivatives_from_inputs = 1;
    hexa_inputs inputs;
    memset(&inputs, 0, sizeof inputs);
    hexa_outputs outputs;
    char message[HEXA_MESSAGE_SIZE];
    if (hexa_model_init(&model, &config, &inputs, &outputs, message, sizeof message) != 0) {
        printf("FAIL init: %s\n", message);
        return 1;
    }
    const uint64_t near = (uint64_t)INT_MAX - 1;
    model.violations = near;
    violating_step(&model, 0, near + 1, INT_MAX);
    violating_step(&model, 1, near + 2, INT_MAX);  /* beyond an int: saturated */
    violating_step(&model, 2, near + 3, INT_MAX);
    model.violations = UINT64_MAX - 1;
    violating_step(&model, 3, UINT64_MAX, INT_MAX);
    violating_step(&model, 4, UINT64_MAX, INT_MAX);  /* the count itself stops too */

    /* The estimator (estimated rates) in its steady state, its ring index at INT_MAX: the
       next sample's index wraps into the ring without overflowing. */
    config.derivatives_from_inputs = 0;
    if (hexa_model_init(&model, &config, &inputs, &outputs, message, sizeof message) != 0)
        return 1;
    for (int k = 0; k < 10; ++k)
        hexa_model_step(&model, 1e-3 * k, 1e-3, &inputs, &outputs, message, sizeof message);
    model.estimator.newest = INT_MAX;
    const int status = hexa_model_step(&model, 1e-2, 1e-3, &inputs, &outputs, message,
                                       sizeof message);
    const int good = status == 0 && model.estimator.steady && model.estimator.newest >= 0
                     && model.estimator.newest < HEXA_WINDOW;
    printf("%s ring index after INT_MAX: %d\n", good ? "ok" : "FAIL", model.estimator.newest);
    failures += !good;
    return failures == 0 ? 0 : 1;
}
