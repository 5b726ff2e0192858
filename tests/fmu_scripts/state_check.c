/* A crafted FMU state, one whose checksum is right but whose contents no FMU could have
   written (a ring index, a count, a cache index, a flag out of range; a message without its
   NUL), is refused by fmi2DeSerializeFMUstate with a message, and restoring the intact state
   still works. White box: it knows the state's layout from the FMU's own headers (build it
   with -I the FMU's sources/), loads the FMU's binary like any host, and runs under valgrind
   and ASan+UBSan, where reading or writing outside the model would be a finding.

   Usage: state_check LIBRARY GUID
   Prints "ok NAME" or "FAIL NAME: why" per check, then "checks N failures F"; the exit status
   is 0 when nothing failed. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "hexa_fmu.h"
#include "host_support.h"
#include "hexa_model_state.h"

#define HEADER_SIZE 72           /* hexa_fmu.c's state_header */
#define CHECKSUM_OFFSET 64       /* its last member, FNV-1a 64 of the payload */
#define MODEL_OFFSET (HEADER_SIZE + sizeof(hexa_data))

static int checks, failures;

static void check(int good, const char *name, const char *detail)
{
    ++checks;
    if (good) {
        printf("ok %s\n", name);
    } else {
        ++failures;
        printf("FAIL %s: %s\n", name, detail);
    }
}

static uint64_t fnv1a(const unsigned char *bytes, size_t size)
{
    uint64_t sum = 14695981039346656037u;
    for (size_t i = 0; i < size; ++i) {
        sum ^= bytes[i];
        sum *= 1099511628211u;
    }
    return sum;
}

/* `bytes` with its checksum made right again after a change of its payload. */
static void reseal(unsigned char *bytes, size_t size)
{
    const uint64_t sum = fnv1a(bytes + HEADER_SIZE, size - HEADER_SIZE);
    memcpy(bytes + CHECKSUM_OFFSET, &sum, sizeof sum);
}

static void put_int(unsigned char *bytes, size_t offset, int value)
{
    memcpy(bytes + offset, &value, sizeof value);
}

#define MODEL(member) (MODEL_OFFSET + offsetof(hexa_model, member))

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: state_check LIBRARY GUID\n");
        return 2;
    }
    void *library = OPEN(argv[1]);
    if (!library) {
        fprintf(stderr, "cannot load %s\n", argv[1]);
        return 3;
    }
#define LOAD(variable, name)                                                               \
    name##TYPE *variable = (name##TYPE *)SYMBOL(library, #name);                            \
    if (!variable) {                                                                       \
        fprintf(stderr, "missing %s\n", #name);                                            \
        return 3;                                                                          \
    }
    LOAD(instantiate, fmi2Instantiate)
    LOAD(setup_experiment, fmi2SetupExperiment)
    LOAD(enter_initialization, fmi2EnterInitializationMode)
    LOAD(exit_initialization, fmi2ExitInitializationMode)
    LOAD(do_step, fmi2DoStep)
    LOAD(get_state, fmi2GetFMUstate)
    LOAD(set_state, fmi2SetFMUstate)
    LOAD(free_state, fmi2FreeFMUstate)
    LOAD(state_size, fmi2SerializedFMUstateSize)
    LOAD(serialize, fmi2SerializeFMUstate)
    LOAD(deserialize, fmi2DeSerializeFMUstate)
    LOAD(free_instance, fmi2FreeInstance)

    const fmi2CallbackFunctions functions = {keep_message, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("state", fmi2CoSimulation, argv[2], "", &functions, fmi2False,
                                  fmi2False);
    if (!c || setup_experiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK
        || enter_initialization(c) != fmi2OK || exit_initialization(c) != fmi2OK) {
        fprintf(stderr, "setting up failed: %s\n", last_message);
        return 4;
    }
    for (int k = 0; k < 20; ++k) /* pose mode, estimated rates: the estimator's ring fills */
        do_step(c, 1e-3 * k, 1e-3, fmi2True);
    fmi2FMUstate state = NULL;
    size_t size = 0;
    get_state(c, &state);
    state_size(c, state, &size);
    unsigned char *bytes = malloc(size), *copy = malloc(size);
    serialize(c, state, (fmi2Byte *)bytes, size);
    check(size == MODEL_OFFSET + sizeof(hexa_model), "the layout is the headers'",
          "size differs");

    struct { const char *name; size_t offset; int value; } crafted[] = {
        {"estimator ring index past the window", MODEL(estimator.newest), HEXA_WINDOW},
        {"estimator ring index far away", MODEL(estimator.newest), 1 << 30},
        {"estimator ring index below -1", MODEL(estimator.newest), -2},
        {"estimator count negative", MODEL(estimator.count), -1},
        {"estimator count past the window", MODEL(estimator.count), HEXA_WINDOW + 1},
        {"estimator steady flag", MODEL(estimator.steady), 2},
        {"estimator equal steps negative", MODEL(estimator.equal_steps), -1},
        {"washout cache index", MODEL(cueing.foh_next), HEXA_FOH_CACHE},
        {"washout cache index negative", MODEL(cueing.foh_next), -1},
        {"input mode", MODEL(input_mode), 2},
        {"ready flag", MODEL(ready), 7},
        {"outputs flag", HEADER_SIZE + offsetof(hexa_data, outputs_current), 2},
    };
    for (size_t k = 0; k < sizeof crafted / sizeof *crafted; ++k) {
        memcpy(copy, bytes, size);
        put_int(copy, crafted[k].offset, crafted[k].value);
        reseal(copy, size);
        fmi2FMUstate restored = NULL;
        last_message[0] = '\0';
        const int refused = deserialize(c, (fmi2Byte *)copy, size, &restored) == fmi2Error
                            && strstr(last_message, "out of range") != NULL;
        check(refused, crafted[k].name, last_message[0] ? last_message : "accepted");
        if (!refused && restored) {
            set_state(c, restored); /* what a host would do next: valgrind/ASan watch it */
            do_step(c, 0.02, 1e-3, fmi2True);
            free_state(c, &restored);
        }
    }
    memcpy(copy, bytes, size);
    memset(copy + MODEL(failure), 'x', sizeof(((hexa_model *)0)->failure));
    reseal(copy, size);
    fmi2FMUstate unterminated = NULL;
    check(deserialize(c, (fmi2Byte *)copy, size, &unterminated) == fmi2Error
              && strstr(last_message, "not terminated") != NULL,
          "model message without its NUL", last_message);
    fmi2FMUstate intact = NULL;
    check(deserialize(c, (fmi2Byte *)bytes, size, &intact) == fmi2OK
              && set_state(c, intact) == fmi2OK && do_step(c, 0.02, 1e-3, fmi2True) == fmi2OK,
          "the intact state restores and steps on", last_message);
    free_state(c, &intact);
    free_state(c, &state);
    free_instance(c);
    free(bytes);
    free(copy);
    CLOSE(library);
    printf("checks %d failures %d\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
