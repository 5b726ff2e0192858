/* A minimal FMI 2.0 co-simulation host in C (Linux: dlopen; Windows: LoadLibrary), no Python.

   Usage: host LIBRARY GUID STEPS MODE_VR MODE INPUTS REALS INTEGERS BOOLEANS
     INPUTS   comma-separated vr:offset:amplitude; input i at step k is
              offset + amplitude wave((1 + 0.3 i) t), t = k 1e-3 s
     REALS, INTEGERS, BOOLEANS  comma-separated output value references
   Sets the Integer parameter MODE_VR to MODE, steps STEPS times (at STEPS/2 it saves the
   state, serialises, deserialises and restores it, and checks that a NaN input fails a step),
   and prints "status S", the checksum of every output at every step and the final outputs
   as the hex bits of their doubles (comparable between platforms). Exit status 0 on success. */
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define HOST_OWN_LOGGER
#include "host_support.h"

#define MAX_VARIABLES 64

static void logger(fmi2ComponentEnvironment environment, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)environment;
    char text[2048];
    va_list arguments;
    va_start(arguments, message);
    vsnprintf(text, sizeof text, message, arguments);
    va_end(arguments);
    printf("log %s %d %s: %s\n", name, (int)status, category, text);
}

static size_t parse_list(const char *text, unsigned vr[], double offset[], double amplitude[])
{
    size_t n = 0;
    const char *p = text;
    while (*p && n < MAX_VARIABLES) {
        char *end;
        vr[n] = (unsigned)strtoul(p, &end, 10);
        if (offset && *end == ':')
            offset[n] = strtod(end + 1, &end);
        if (amplitude && *end == ':')
            amplitude[n] = strtod(end + 1, &end);
        ++n;
        p = *end == ',' ? end + 1 : end + strlen(end);
    }
    return n;
}

/* A smooth-ish periodic wave in [-1, 1] from + - * and fmod only: the same bits on every
   platform (sin is not: C libraries round it differently). */
static double wave(double x)
{
    const double u = fmod(x, 2.0);
    return u < 1.0 ? 4.0 * u * (1.0 - u) : -4.0 * (u - 1.0) * (2.0 - u);
}

static uint64_t bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

#define LOAD(type, name)                                                                   \
    type name = (type)SYMBOL(library, #name);                                              \
    if (!name) {                                                                           \
        fprintf(stderr, "missing %s\n", #name);                                            \
        return 3;                                                                          \
    }

int main(int argc, char **argv)
{
    if (argc != 10) {
        fprintf(stderr, "usage: see the source\n");
        return 2;
    }
    void *library = OPEN(argv[1]);
    if (!library) {
        fprintf(stderr, "cannot load %s\n", argv[1]);
        return 3;
    }
    LOAD(fmi2InstantiateTYPE *, fmi2Instantiate)
    LOAD(fmi2SetupExperimentTYPE *, fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationModeTYPE *, fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationModeTYPE *, fmi2ExitInitializationMode)
    LOAD(fmi2SetRealTYPE *, fmi2SetReal)
    LOAD(fmi2SetIntegerTYPE *, fmi2SetInteger)
    LOAD(fmi2GetRealTYPE *, fmi2GetReal)
    LOAD(fmi2GetIntegerTYPE *, fmi2GetInteger)
    LOAD(fmi2GetBooleanTYPE *, fmi2GetBoolean)
    LOAD(fmi2DoStepTYPE *, fmi2DoStep)
    LOAD(fmi2GetFMUstateTYPE *, fmi2GetFMUstate)
    LOAD(fmi2SetFMUstateTYPE *, fmi2SetFMUstate)
    LOAD(fmi2FreeFMUstateTYPE *, fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSizeTYPE *, fmi2SerializedFMUstateSize)
    LOAD(fmi2SerializeFMUstateTYPE *, fmi2SerializeFMUstate)
    LOAD(fmi2DeSerializeFMUstateTYPE *, fmi2DeSerializeFMUstate)
    LOAD(fmi2TerminateTYPE *, fmi2Terminate)
    LOAD(fmi2FreeInstanceTYPE *, fmi2FreeInstance)

    const int steps = atoi(argv[3]);
    const fmi2ValueReference mode_vr = (fmi2ValueReference)atoi(argv[4]);
    const fmi2Integer mode = atoi(argv[5]);
    unsigned inputs[MAX_VARIABLES], reals[MAX_VARIABLES], integers[MAX_VARIABLES],
        booleans[MAX_VARIABLES];
    double offset[MAX_VARIABLES] = {0}, amplitude[MAX_VARIABLES] = {0};
    const size_t n_inputs = parse_list(argv[6], inputs, offset, amplitude);
    const size_t n_reals = parse_list(argv[7], reals, NULL, NULL);
    const size_t n_integers = parse_list(argv[8], integers, NULL, NULL);
    const size_t n_booleans = parse_list(argv[9], booleans, NULL, NULL);

    fmi2CallbackFunctions functions = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("host", fmi2CoSimulation, argv[2], "", &functions,
                                      fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "instantiate failed\n");
        return 4;
    }
    int failures = 0;
    failures += fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK;
    failures += fmi2EnterInitializationMode(c) != fmi2OK;
    failures += fmi2SetInteger(c, &mode_vr, 1, &mode) != fmi2OK;
    failures += fmi2ExitInitializationMode(c) != fmi2OK;

    double values[MAX_VARIABLES], real_out[MAX_VARIABLES];
    fmi2Integer integer_out[MAX_VARIABLES];
    fmi2Boolean boolean_out[MAX_VARIABLES];
    uint64_t checksum = 0;
    for (int k = 0; k < steps && failures == 0; ++k) {
        const double t = k * 1e-3;
        for (size_t i = 0; i < n_inputs; ++i)
            values[i] = offset[i] + amplitude[i] * wave((1.0 + 0.3 * (double)i) * t);
        failures += fmi2SetReal(c, inputs, n_inputs, values) != fmi2OK;
        if (k == steps / 2) {
            /* A NaN input fails the step; the instance goes on with finite ones. */
            const double nan = NAN;
            failures += fmi2SetReal(c, inputs, 1, &nan) != fmi2OK;
            failures += fmi2DoStep(c, t, 1e-3, fmi2True) != fmi2Error;
            failures += fmi2SetReal(c, inputs, n_inputs, values) != fmi2OK;
            /* A state through its serialised form, restored at once: nothing changes. */
            fmi2FMUstate state = NULL, copy = NULL;
            size_t size = 0;
            failures += fmi2GetFMUstate(c, &state) != fmi2OK;
            failures += fmi2SerializedFMUstateSize(c, state, &size) != fmi2OK;
            fmi2Byte *bytes = malloc(size);
            failures += fmi2SerializeFMUstate(c, state, bytes, size) != fmi2OK;
            failures += fmi2DeSerializeFMUstate(c, bytes, size, &copy) != fmi2OK;
            failures += fmi2SetFMUstate(c, copy) != fmi2OK;
            free(bytes);
            failures += fmi2FreeFMUstate(c, &state) != fmi2OK;
            failures += fmi2FreeFMUstate(c, &copy) != fmi2OK;
        }
        failures += fmi2DoStep(c, t, 1e-3, fmi2True) != fmi2OK;
        failures += fmi2GetReal(c, reals, n_reals, real_out) != fmi2OK;
        failures += fmi2GetInteger(c, integers, n_integers, integer_out) != fmi2OK;
        failures += fmi2GetBoolean(c, booleans, n_booleans, boolean_out) != fmi2OK;
        for (size_t i = 0; i < n_reals; ++i)
            checksum = checksum * 1000003u + bits(real_out[i]);
        for (size_t i = 0; i < n_integers; ++i)
            checksum = checksum * 1000003u + (uint64_t)integer_out[i];
        for (size_t i = 0; i < n_booleans; ++i)
            checksum = checksum * 1000003u + (uint64_t)boolean_out[i];
    }
    failures += fmi2Terminate(c) != fmi2OK;
    fmi2FreeInstance(c);
    CLOSE(library);
    printf("status %d\nchecksum %016" PRIx64 "\noutputs", failures, checksum);
    for (size_t i = 0; i < n_reals; ++i)
        printf(" %016" PRIx64, bits(real_out[i]));
    for (size_t i = 0; i < n_integers; ++i)
        printf(" %d", (int)integer_out[i]);
    for (size_t i = 0; i < n_booleans; ++i)
        printf(" %d", (int)boolean_out[i]);
    printf("\n");
    return failures == 0 ? 0 : 1;
}
