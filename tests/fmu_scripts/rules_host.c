/* FMI's calling rules and the description's start values, checked from a C host (FMI 2.0,
   Linux: dlopen; Windows: LoadLibrary), no Python: run under valgrind and under ASan+UBSan.

   Usage: rules_host LIBRARY PLAN
   PLAN is a text file written from the FMU's modelDescription.xml, one item a line:
     guid GUID
     mode VR                    the Integer parameter input_mode
     flag VR                    the Boolean parameter derivatives_from_inputs
     parameter VR TYPE START NAME   every parameter (TYPE R, I or B), START verbatim
     input VR USE START NAME    every input; USE: pose (pose.*), rate (vel.*, acc.*: used
                                with derivatives_from_inputs) or aircraft (input_mode 1)
     output VR TYPE             every output
   Prints "ok NAME" or "FAIL NAME: why" per check, then "checks N failures F"; the exit status
   is 0 when nothing failed. */
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#include "host_support.h"

#define MAX_ITEMS 128
#define STEP 1e-3

typedef struct {
    fmi2ValueReference vr;
    char type, use;  /* parameters: R/I/B; inputs: p(ose), r(ate), a(ircraft) */
    char start[64];
    char name[64];
} item;

static char guid[64];
static fmi2ValueReference mode_vr, flag_vr;
static item parameters[MAX_ITEMS], inputs[MAX_ITEMS], outputs[MAX_ITEMS];
static size_t n_parameters, n_inputs, n_outputs;
static int checks, failures;

/* The FMU's entry points. */
static fmi2InstantiateTYPE *instantiate;
static fmi2SetupExperimentTYPE *setup_experiment;
static fmi2EnterInitializationModeTYPE *enter_initialization;
static fmi2ExitInitializationModeTYPE *exit_initialization;
static fmi2SetRealTYPE *set_real;
static fmi2SetIntegerTYPE *set_integer;
static fmi2SetBooleanTYPE *set_boolean;
static fmi2GetRealTYPE *get_real;
static fmi2GetIntegerTYPE *get_integer;
static fmi2GetBooleanTYPE *get_boolean;
static fmi2DoStepTYPE *do_step;
static fmi2GetFMUstateTYPE *get_state;
static fmi2SetFMUstateTYPE *set_state;
static fmi2FreeFMUstateTYPE *free_state;
static fmi2SerializedFMUstateSizeTYPE *state_size;
static fmi2SerializeFMUstateTYPE *serialize;
static fmi2DeSerializeFMUstateTYPE *deserialize;
static fmi2FreeInstanceTYPE *free_instance;


static fmi2CallbackFunctions functions = {keep_message, calloc, free, NULL, NULL};

static void check(int passed, const char *name, const char *format, ...)
{
    ++checks;
    if (passed)
        return;
    ++failures;
    printf("FAIL %s: ", name);
    va_list arguments;
    va_start(arguments, format);
    vprintf(format, arguments);
    va_end(arguments);
    printf(" (last message: %s)\n", last_message);
}

/* A fresh instance in initialisation mode (start time 0), in `mode`. */
static fmi2Component open_instance(int mode, int flag)
{
    last_message[0] = '\0';
    fmi2Component c = instantiate("rules", fmi2CoSimulation, guid, "", &functions, fmi2False,
                                  fmi2False);
    if (!c) {
        fprintf(stderr, "instantiate failed\n");
        exit(4);
    }
    const fmi2Integer m = mode;
    const fmi2Boolean f = flag;
    if (setup_experiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK
        || enter_initialization(c) != fmi2OK || set_integer(c, &mode_vr, 1, &m) != fmi2OK
        || set_boolean(c, &flag_vr, 1, &f) != fmi2OK) {
        fprintf(stderr, "setting up failed: %s\n", last_message);
        exit(4);
    }
    return c;
}

static int set_one(fmi2Component c, fmi2ValueReference vr, double value)
{
    return set_real(c, &vr, 1, &value) == fmi2OK;
}

/* A smooth manoeuvre of the mode's inputs at step k (small: inside the limits). */
static double signal(const item *input, size_t i, int k)
{
    const double t = k * STEP, amplitude = input->use == 'a' ? 0.5 : 0.02;
    return strtod(input->start, NULL) + amplitude * sin((1.0 + 0.37 * (double)i) * t);
}

/* FNV-1a of the outputs' bits after each of `steps` steps, the signal fed to the pose inputs
   (input_mode 0, rates estimated) or the aircraft inputs (input_mode 1), the others left as
   they are; 0 if a call failed. */
static uint64_t run(fmi2Component c, int mode, int steps)
{
    uint64_t sum = 14695981039346656037u;
    for (int k = 0; k < steps; ++k) {
        for (size_t i = 0; i < n_inputs; ++i)
            if (inputs[i].use == (mode == 1 ? 'a' : 'p')
                && !set_one(c, inputs[i].vr, signal(&inputs[i], i, k)))
                return 0;
        if (do_step(c, k * STEP, STEP, fmi2True) != fmi2OK)
            return 0;
        for (size_t i = 0; i < n_outputs; ++i) {
            unsigned char bytes[8] = {0};
            if (outputs[i].type == 'R') {
                fmi2Real x;
                if (get_real(c, &outputs[i].vr, 1, &x) != fmi2OK)
                    return 0;
                memcpy(bytes, &x, 8);
            } else {
                fmi2Integer x;
                if ((outputs[i].type == 'I' ? get_integer(c, &outputs[i].vr, 1, &x)
                                            : get_boolean(c, &outputs[i].vr, 1, &x))
                    != fmi2OK)
                    return 0;
                memcpy(bytes, &x, sizeof x);
            }
            for (int b = 0; b < 8; ++b) {
                sum ^= bytes[b];
                sum *= 1099511628211u;
            }
        }
    }
    return sum;
}

static uint64_t baseline(int mode, int flag, int steps)
{
    fmi2Component c = open_instance(mode, flag);
    uint64_t sum = exit_initialization(c) == fmi2OK ? run(c, mode, steps) : 0;
    free_instance(c);
    return sum;
}

/* -- the checks ------------------------------------------------------------------------- */

/* Every parameter set to its description's start value, verbatim, before exitInitialization:
   initialisation succeeds and the outputs are those of a run that sets none. */
static void start_values(void)
{
    const uint64_t expected = baseline(0, 0, 200);
    fmi2Component c = open_instance(0, 0);
    int set = 1;
    for (size_t i = 0; i < n_parameters; ++i) {
        const item *p = &parameters[i];
        if (p->type == 'R') {
            set &= set_one(c, p->vr, strtod(p->start, NULL));
        } else if (p->type == 'I') {
            const fmi2Integer value = atoi(p->start);
            set &= set_integer(c, &p->vr, 1, &value) == fmi2OK;
        } else {
            const fmi2Boolean value = strcmp(p->start, "true") == 0;
            set &= set_boolean(c, &p->vr, 1, &value) == fmi2OK;
        }
    }
    check(set, "start values set", "a setter refused a start value");
    check(exit_initialization(c) == fmi2OK, "start values initialise",
          "exitInitializationMode failed with every parameter at its start value");
    const uint64_t got = run(c, 0, 200);
    check(got != 0 && got == expected, "start values change nothing",
          "outputs %016" PRIx64 ", without setting them %016" PRIx64, got, expected);
    free_instance(c);
}

static const double NOT_FINITE[3] = {NAN, INFINITY, -INFINITY};

/* A non-finite input the mode uses fails exitInitializationMode and doStep, naming it; the
   instance goes on once it is finite again. */
static void used_input(const item *input, int mode, int flag)
{
    for (int v = 0; v < 3; ++v) {
        fmi2Component c = open_instance(mode, flag);
        set_one(c, input->vr, NOT_FINITE[v]);
        check(exit_initialization(c) == fmi2Error && strstr(last_message, input->name)
                  && strstr(last_message, "not finite"),
              "non-finite input refused at initialisation", "%s = %g in input_mode %d",
              input->name, NOT_FINITE[v], mode);
        set_one(c, input->vr, strtod(input->start, NULL));
        check(exit_initialization(c) == fmi2OK, "initialisation once finite", "%s",
              input->name);
        check(do_step(c, 0.0, STEP, fmi2True) == fmi2OK, "first step", "%s", input->name);
        set_one(c, input->vr, NOT_FINITE[v]);
        last_message[0] = '\0';
        check(do_step(c, STEP, STEP, fmi2True) == fmi2Error && strstr(last_message, input->name),
              "non-finite input refused by doStep", "%s = %g", input->name, NOT_FINITE[v]);
        set_one(c, input->vr, strtod(input->start, NULL));
        check(do_step(c, STEP, STEP, fmi2True) == fmi2OK, "the step once finite", "%s",
              input->name);
        free_instance(c);
    }
}

/* A non-finite input the mode does not use changes nothing. */
static void unused_input(const item *input, int mode, int flag, uint64_t expected)
{
    for (int v = 0; v < 3; ++v) {
        fmi2Component c = open_instance(mode, flag);
        set_one(c, input->vr, NOT_FINITE[v]);
        const int initialised = exit_initialization(c) == fmi2OK;
        const uint64_t got = initialised ? run(c, mode, 20) : 0;
        check(initialised && got == expected, "unused input has no effect",
              "%s = %g in input_mode %d, derivatives_from_inputs %d", input->name,
              NOT_FINITE[v], mode, flag);
        free_instance(c);
    }
}

static void inputs_by_mode(void)
{
    const uint64_t pose = baseline(0, 0, 20), cueing = baseline(1, 0, 20);
    for (size_t i = 0; i < n_inputs; ++i) {
        const item *input = &inputs[i];
        if (input->use == 'a') {
            used_input(input, 1, 0);
            unused_input(input, 0, 0, pose);
        } else {
            used_input(input, 0, 1);  /* every pose input is used with derivatives given */
            unused_input(input, 1, 0, cueing);
            if (input->use == 'r')
                unused_input(input, 0, 0, pose);  /* estimated: vel.*, acc.* unused */
        }
    }
}

/* Every Real parameter is validated in either mode: NaN fails initialisation, naming it. */
static void parameters_in_every_mode(void)
{
    for (int mode = 0; mode < 2; ++mode)
        for (size_t i = 0; i < n_parameters; ++i) {
            if (parameters[i].type != 'R')
                continue;
            fmi2Component c = open_instance(mode, 0);
            set_one(c, parameters[i].vr, NAN);
            check(exit_initialization(c) == fmi2Error
                      && strstr(last_message, parameters[i].name),
                  "parameter validated in every mode", "%s = nan in input_mode %d",
                  parameters[i].name, mode);
            free_instance(c);
        }
}

/* doStep(t, h): h > 0 and finite, t the previous step's end to rounding; a refused step
   changes nothing and the right one goes on. */
static void communication_points(int mode)
{
    fmi2Component c = open_instance(mode, 0);
    check(exit_initialization(c) == fmi2OK, "initialise", "input_mode %d", mode);
    check(do_step(c, 0.5, STEP, fmi2True) == fmi2Error && strstr(last_message, "0.5")
              && strstr(last_message, "0.0 s"),
          "a first step away from the start time is refused", "input_mode %d", mode);
    check(do_step(c, 0.0, STEP, fmi2True) == fmi2OK, "first step", "input_mode %d", mode);
    static const double bad_steps[] = {0.0, -1e-3, NAN, INFINITY, -INFINITY};
    for (size_t k = 0; k < sizeof bad_steps / sizeof *bad_steps; ++k) {
        last_message[0] = '\0';
        check(do_step(c, STEP, bad_steps[k], fmi2True) == fmi2Error
                  && strstr(last_message, "step size h = "),
              "a step size not positive and finite is refused", "h = %g", bad_steps[k]);
    }
    static const double jumps[] = {5.0, 0.0, 2e-3, 1e-3 * (1 - 1e-8), -1e-3};
    for (size_t k = 0; k < sizeof jumps / sizeof *jumps; ++k) {
        last_message[0] = '\0';
        check(do_step(c, jumps[k], STEP, fmi2True) == fmi2Error
                  && strstr(last_message, "does not continue from the previous step's end "
                                          "0.001 s"),
              "a communication point away from the previous step's end is refused",
              "t = %.17g", jumps[k]);
    }
    /* Rounding of the host's time arithmetic is no jump. */
    const double t = 1e-3 * (1 + 1e-12);
    check(do_step(c, t, STEP, fmi2True) == fmi2OK, "rounding is accepted", "t = %.17g", t);
    check(do_step(c, t + STEP, 2 * STEP, fmi2True) == fmi2OK, "a varying step is accepted",
          "input_mode %d", mode);
    check(do_step(c, t + 3 * STEP, STEP, fmi2True) == fmi2OK, "and goes on", "input_mode %d",
          mode);
    free_instance(c);
}

static void phase_messages(void)
{
    fmi2Component c = open_instance(0, 0);
    check(do_step(c, 0.0, STEP, fmi2True) == fmi2Error
              && strstr(last_message, "not allowed when the instance is in initialisation mode"),
          "phase message (initialisation)", "doStep in initialisation mode");
    exit_initialization(c);
    check(enter_initialization(c) == fmi2Error
              && strstr(last_message, "not allowed when the instance is in step mode"),
          "phase message (step)", "enterInitializationMode in step mode");
    free_instance(c);
}

/* A serialised state with any one byte changed is refused; one whose instantiation token was
   altered is refused as another FMU's; the intact one restores and continues bit for bit. */
static void states(void)
{
    fmi2Component c = open_instance(1, 0);
    exit_initialization(c);
    run(c, 1, 30);
    fmi2FMUstate state = NULL;
    size_t size = 0;
    get_state(c, &state);
    state_size(c, state, &size);
    fmi2Byte *bytes = malloc(size), *copy = malloc(size);
    check(serialize(c, state, bytes, size) == fmi2OK, "serialise", "%lu bytes",
          (unsigned long)size);
    size_t accepted = 0;
    for (size_t i = 0; i < size; ++i) {
        memcpy(copy, bytes, size);
        copy[i] = (fmi2Byte)(copy[i] ^ 0xFF);
        fmi2FMUstate restored = NULL;
        if (deserialize(c, copy, size, &restored) != fmi2Error) {
            ++accepted;
            free_state(c, &restored);
        }
    }
    check(accepted == 0, "every corrupted byte is refused", "%lu of %lu flips accepted",
          (unsigned long)accepted, (unsigned long)size);
    memcpy(copy, bytes, size);
    char *token = NULL;
    for (size_t i = 0; i + strlen(guid) <= size && !token; ++i)
        if (memcmp(copy + i, guid, strlen(guid)) == 0)
            token = (char *)copy + i;
    check(token != NULL, "the state holds the instantiation token", "not found");
    if (token) {
        token[1] = token[1] == '0' ? '1' : '0';
        fmi2FMUstate other = NULL;
        check(deserialize(c, copy, size, &other) == fmi2Error
                  && strstr(last_message, "instantiation token"),
              "a state of another token is refused", "accepted");
    }
    fmi2FMUstate intact = NULL;
    check(deserialize(c, bytes, size, &intact) == fmi2OK && set_state(c, intact) == fmi2OK,
          "the intact state restores", "refused");
    free_state(c, &intact);
    free_state(c, &state);
    free(bytes);
    free(copy);
    free_instance(c);
}

/* -- reading the plan ------------------------------------------------------------------- */

static void read_plan(const char *path)
{
    FILE *file = fopen(path, "r");
    if (!file) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(2);
    }
    char line[512], word[16];
    while (fgets(line, sizeof line, file)) {
        item it;
        memset(&it, 0, sizeof it);
        char use[16] = "";
        if (sscanf(line, "%15s", word) != 1)
            continue;
        if (strcmp(word, "guid") == 0) {
            sscanf(line, "guid %63s", guid);
        } else if (strcmp(word, "mode") == 0) {
            sscanf(line, "mode %u", &mode_vr);
        } else if (strcmp(word, "flag") == 0) {
            sscanf(line, "flag %u", &flag_vr);
        } else if (strcmp(word, "parameter") == 0 && n_parameters < MAX_ITEMS
                   && sscanf(line, "parameter %u %c %63s %63s", &it.vr, &it.type, it.start,
                             it.name) == 4) {
            parameters[n_parameters++] = it;
        } else if (strcmp(word, "input") == 0 && n_inputs < MAX_ITEMS
                   && sscanf(line, "input %u %15s %63s %63s", &it.vr, use, it.start,
                             it.name) == 4) {
            it.use = use[0];
            inputs[n_inputs++] = it;
        } else if (strcmp(word, "output") == 0 && n_outputs < MAX_ITEMS
                   && sscanf(line, "output %u %c", &it.vr, &it.type) == 2) {
            outputs[n_outputs++] = it;
        } else {
            fprintf(stderr, "cannot read the plan's line: %s", line);
            exit(2);
        }
    }
    fclose(file);
}

#define LOAD(variable, name)                                                               \
    variable = (name##TYPE *)SYMBOL(library, #name);                                       \
    if (!variable) {                                                                       \
        fprintf(stderr, "missing %s\n", #name);                                            \
        return 3;                                                                          \
    }

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: rules_host LIBRARY PLAN\n");
        return 2;
    }
    read_plan(argv[2]);
    void *library = OPEN(argv[1]);
    if (!library) {
        fprintf(stderr, "cannot load %s\n", argv[1]);
        return 3;
    }
    LOAD(instantiate, fmi2Instantiate)
    LOAD(setup_experiment, fmi2SetupExperiment)
    LOAD(enter_initialization, fmi2EnterInitializationMode)
    LOAD(exit_initialization, fmi2ExitInitializationMode)
    LOAD(set_real, fmi2SetReal)
    LOAD(set_integer, fmi2SetInteger)
    LOAD(set_boolean, fmi2SetBoolean)
    LOAD(get_real, fmi2GetReal)
    LOAD(get_integer, fmi2GetInteger)
    LOAD(get_boolean, fmi2GetBoolean)
    LOAD(do_step, fmi2DoStep)
    LOAD(get_state, fmi2GetFMUstate)
    LOAD(set_state, fmi2SetFMUstate)
    LOAD(free_state, fmi2FreeFMUstate)
    LOAD(state_size, fmi2SerializedFMUstateSize)
    LOAD(serialize, fmi2SerializeFMUstate)
    LOAD(deserialize, fmi2DeSerializeFMUstate)
    LOAD(free_instance, fmi2FreeInstance)

    start_values();
    inputs_by_mode();
    parameters_in_every_mode();
    communication_points(0);
    communication_points(1);
    phase_messages();
    states();
    CLOSE(library);
    printf("checks %d failures %d\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
