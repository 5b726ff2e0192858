/* The FMU's step (fmu_src/HexaPlatform.py's exit_initialization_mode and do_step) in C. */
#include "hexa_model.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hexa_config.h"
#include "hexa_format.h"
#include "hexa_model_state.h"

static const char *const input_names[HEXA_POSE_INPUTS] = {
    "pose.x", "pose.y", "pose.z", "pose.roll", "pose.pitch", "pose.yaw",
    "vel.x", "vel.y", "vel.z", "vel.roll", "vel.pitch", "vel.yaw",
    "acc.x", "acc.y", "acc.z", "acc.roll", "acc.pitch", "acc.yaw",
};

static const char *const aircraft_names[HEXA_AIRCRAFT_INPUTS] = {
    "aircraft.f_x", "aircraft.f_y", "aircraft.f_z", "aircraft.p", "aircraft.q", "aircraft.r",
};

size_t hexa_model_size(void)
{
    return sizeof(hexa_model);
}

static int is_flag(int value)
{
    return value == 0 || value == 1;
}

const char *hexa_model_state_problem(const unsigned char *bytes)
{
    hexa_model *model = malloc(sizeof *model); /* a copy: the bytes need not be aligned */
    if (model == NULL)
        return "out of memory";
    memcpy(model, bytes, sizeof *model);
    const hexa_estimator *e = &model->estimator;
    const char *problem = NULL;
    if (!is_flag(model->ready) || !is_flag(model->derivatives_from_inputs)
        || !is_flag(model->input_mode))
        problem = "its model's mode or flags are out of range";
    else if (memchr(model->failure, '\0', sizeof model->failure) == NULL)
        problem = "its model's message is not terminated";
    else if (e->count < 0 || e->count > HEXA_WINDOW || e->newest < -1
             || e->newest >= HEXA_WINDOW || e->equal_steps < 0 || !is_flag(e->steady))
        problem = "its estimator's ring index or count is out of range";
    else if (model->cueing.foh_next < 0 || model->cueing.foh_next >= HEXA_FOH_CACHE)
        problem = "its washout's discretisation cache index is out of range";
    free(model);
    return problem;
}

static void set_message(char *message, size_t size, const char *text)
{
    if (message != NULL && size > 0) {
        message[0] = '\0';
        hexa_append(message, size, "%s", text);
    }
}

/* The legs at a pose relative to neutral; writes outputs->legs and limits_ok. */
static int evaluate(const hexa_model *model, const double pose[6], const double rate[6],
                    const double acceleration[6], hexa_outputs *outputs)
{
    double state[HEXASTEP_STATE];
    for (int k = 0; k < 6; ++k) {
        state[k] = pose[k];
        state[6 + k] = rate[k];
        state[12 + k] = acceleration[k];
    }
    state[18] = model->neutral_height;
    const int ok = hexastep_evaluate(model->constants, state, outputs->legs);
    outputs->limits_ok = ok;
    return ok;
}

static int list_not_finite(const double *values, const char *const *names, int count,
                           char *text, size_t size);

static int fail_init(hexa_model *model, hexa_outputs *outputs, char *message, size_t size)
{
    set_message(message, size, model->failure);
    *outputs = (hexa_outputs){.limits_ok = 1}; /* the slave's outputs keep their start values */
    return -1;
}

int hexa_model_init(hexa_model *model, const hexa_config *config, const hexa_inputs *inputs,
                    hexa_outputs *outputs, char *message, size_t size)
{
    memset(model, 0, sizeof *model); /* padding too: copies compare equal byte for byte */
    char reason[HEXA_MESSAGE_BUFFER] = "";
    hexa_platform platform;
    if (hexa_platform_setup(&platform, config->platform, reason, sizeof reason) != 0) {
        hexa_append(model->failure, sizeof model->failure,
                    "initialisation failed: impossible platform: %s", reason);
        return fail_init(model, outputs, message, size);
    }
    if (config->input_mode != 0 && config->input_mode != 1) {
        hexa_append(model->failure, sizeof model->failure, "initialisation failed: "
                    "input_mode = %d (0 = pose inputs, 1 = aircraft motion)",
                    config->input_mode);
        return fail_init(model, outputs, message, size);
    }
    /* Every parameter is checked whatever the mode (the washout's too in pose mode). */
    if (hexa_washout_check(config->washout, &platform, reason, sizeof reason) != 0) {
        hexa_append(model->failure, sizeof model->failure,
                    "initialisation failed: bad washout parameter: %s", reason);
        return fail_init(model, outputs, message, size);
    }
    /* The inputs this mode uses, as a step checks them. */
    const int cueing = config->input_mode == 1;
    const int used = cueing ? HEXA_AIRCRAFT_INPUTS
                            : config->derivatives_from_inputs ? HEXA_POSE_INPUTS : 6;
    if (list_not_finite(cueing ? inputs->aircraft : inputs->pose_inputs,
                        cueing ? aircraft_names : input_names, used, reason, sizeof reason)
        > 0) {
        hexa_append(model->failure, sizeof model->failure,
                    "initialisation failed: input not finite: %s", reason);
        return fail_init(model, outputs, message, size);
    }
    if (cueing)
        hexa_cueing_init(&model->cueing, &platform, config->washout);
    model->ready = 1;
    model->input_mode = config->input_mode;
    model->derivatives_from_inputs = config->derivatives_from_inputs != 0;
    memcpy(model->constants, platform.constants, sizeof model->constants);
    model->neutral_height = platform.neutral_height;
    model->gravity = platform.gravity;
    hexa_estimator_init(&model->estimator);
    set_message(message, size, "");
    static const double zeros[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    *outputs = (hexa_outputs){.violations = 0};
    if (model->input_mode == 1) { /* at rest at neutral, the cues of an aircraft at rest */
        evaluate(model, zeros, zeros, zeros, outputs);
        outputs->cueing[8] = -model->gravity;
    } else if (model->derivatives_from_inputs) {
        const double *in = inputs->pose_inputs;
        evaluate(model, in, in + 6, in + 12, outputs);
    } else {
        evaluate(model, inputs->pose_inputs, zeros, zeros, outputs);
    }
    return 0;
}

/* "name = value, ..." of the values that are not finite; 0 if there are none. */
static int list_not_finite(const double *values, const char *const *names, int count,
                           char *text, size_t size)
{
    int bad = 0;
    text[0] = '\0';
    for (int k = 0; k < count; ++k)
        if (!isfinite(values[k])) {
            char value[32];
            hexa_format_real(value, values[k]);
            hexa_append(text, size, "%s%s = %s", bad ? ", " : "", names[k], value);
            ++bad;
        }
    return bad;
}

static int step_failed(char *message, size_t size, double t, const char *reason)
{
    char time[32];
    hexa_format_real(time, t);
    if (message != NULL && size > 0) {
        message[0] = '\0';
        hexa_append(message, size, "doStep at t = %s s failed: %s", time, reason);
    }
    return -1;
}

/* The count is unsigned 64-bit (no overflow in any run); the FMI Integer shows it saturated
   at INT_MAX (2^31 - 1 steps: 25 days at 1 kHz). */
static void count_violation(hexa_model *model, hexa_outputs *outputs, int ok)
{
    if (!ok && model->violations < UINT64_MAX)
        model->violations += 1;
    outputs->violations = model->violations > (uint64_t)INT_MAX ? INT_MAX
                                                                : (int)model->violations;
}

static int step_pose(hexa_model *model, double t, const hexa_inputs *inputs,
                     hexa_outputs *outputs, char *message, size_t size)
{
    const double *in = inputs->pose_inputs;
    char text[HEXA_MESSAGE_BUFFER];
    const int used = model->derivatives_from_inputs ? HEXA_POSE_INPUTS : 6;
    if (list_not_finite(in, input_names, used, text, sizeof text) > 0) {
        char reason[HEXA_MESSAGE_BUFFER + 32] = "input not finite: ";
        hexa_append(reason, sizeof reason, "%s", text);
        return step_failed(message, size, t, reason);
    }
    double rate[6], acceleration[6];
    if (model->derivatives_from_inputs) {
        memcpy(rate, in + 6, sizeof rate);
        memcpy(acceleration, in + 12, sizeof acceleration);
    } else if (hexa_estimator_update(&model->estimator, t, in, rate, acceleration, text,
                                     sizeof text) != 0) {
        return step_failed(message, size, t, text);
    }
    const int ok = evaluate(model, in, rate, acceleration, outputs);
    memset(outputs->cueing, 0, sizeof outputs->cueing);
    outputs->limited = 0;
    count_violation(model, outputs, ok);
    return 0;
}

static int step_cueing(hexa_model *model, double t, double h, const hexa_inputs *inputs,
                       hexa_outputs *outputs, char *message, size_t size)
{
    char text[HEXA_MESSAGE_BUFFER];
    if (list_not_finite(inputs->aircraft, aircraft_names, HEXA_AIRCRAFT_INPUTS, text,
                        sizeof text) > 0) {
        char reason[HEXA_MESSAGE_BUFFER + 32] = "input not finite: ";
        hexa_append(reason, sizeof reason, "%s", text);
        return step_failed(message, size, t, reason);
    }
    /* The washout's sample spacing is the communication step the host passes (not a
       difference of times, which depends on how the host accumulates them). */
    const double dt = h;
    hexa_cueing_result result;
    if (hexa_cueing_step(&model->cueing, inputs->aircraft, dt, &result) != 0) {
        char value[32];
        hexa_format_real(value, dt);
        text[0] = '\0';
        hexa_append(text, sizeof text, "dt must be %s, got %s",
                    isfinite(dt) ? "positive" : "finite", value);
        return step_failed(message, size, t, text);
    }
    const int ok = evaluate(model, result.command, result.command + 6, result.command + 12,
                            outputs);
    memcpy(outputs->cueing, result.command, 6 * sizeof(double));
    memcpy(outputs->cueing + 6, result.cue, sizeof result.cue);
    outputs->limited = result.limited;
    count_violation(model, outputs, ok);
    return 0;
}

int hexa_model_step(hexa_model *model, double t, double h, const hexa_inputs *inputs,
                    hexa_outputs *outputs, char *message, size_t size)
{
    if (!model->ready) {
        char time[32];
        hexa_format_real(time, t);
        if (message != NULL && size > 0) {
            message[0] = '\0';
            hexa_append(message, size, "doStep at t = %s s refused: %s", time, model->failure);
        }
        return -1;
    }
    set_message(message, size, "");
    if (model->input_mode == 1)
        return step_cueing(model, t, h, inputs, outputs, message, size);
    return step_pose(model, t, inputs, outputs, message, size);
}
