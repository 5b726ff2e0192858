/* hexa_fmu.h: what the FMI 2.0 and 3.0 entry points (fmi2.c, fmi3.c) share.

   One instance of the HexaPlatform FMU over the step library (hexa_model.h): its life-cycle
   phase, its variables by value reference (hexa_variables.h, generated from the variable
   table), initialisation, the step, logging and the FMU state.

   Errors never change the phase (as the Modelica Reference FMUs): a call in the wrong phase,
   a refused value, a failed initialisation (the instance stays in initialisation mode, its
   parameters still settable) or a failed step (the model keeps its state) returns
   HEXA_ERROR with a logged message, and the instance stays usable.

   The FMU state is a block holding a header (format version, sizes, instantiation token)
   and the instance's data; its serialised form is the block itself. */
#ifndef HEXA_FMU_H
#define HEXA_FMU_H

#include <stddef.h>

#include "hexa_model.h"

/* The values of fmi2Status and fmi3Status alike. */
typedef enum { HEXA_OK = 0, HEXA_WARNING = 1, HEXA_DISCARD = 2, HEXA_ERROR = 3 } hexa_status;

typedef enum {
    HEXA_PHASE_INSTANTIATED,
    HEXA_PHASE_INITIALIZATION,
    HEXA_PHASE_STEP,
    HEXA_PHASE_TERMINATED
} hexa_phase;

typedef struct hexa_fmu hexa_fmu;

/* The importer's memory functions (calloc- and free-like), given the instance's `host`. */
typedef void *hexa_allocate_function(void *host, size_t count, size_t size);
typedef void hexa_release_function(void *host, void *block);

/* Passes one message on to the importer's logger (the FMI layer's business). */
typedef void hexa_log_function(const hexa_fmu *fmu, hexa_status status, const char *category,
                               const char *message);

/* Everything a state holds (plain data: copied as it is). */
typedef struct {
    int phase;
    int outputs_current;  /* initialisation mode: the outputs belong to the current values */
    double time;          /* the current communication point */
    hexa_config config;
    hexa_inputs inputs;
    hexa_outputs outputs;
} hexa_data;

struct hexa_fmu {
    hexa_data data;
    hexa_model *model;
    char *name;
    const char *token;  /* the instantiation token states carry */
    hexa_allocate_function *allocate;
    hexa_release_function *release;
    hexa_log_function *log;
    void *host;           /* the FMI layer's per-instance data (its callbacks) */
    unsigned categories;  /* bit k: hexa_log_categories[k] enabled */
    char message[HEXA_MESSAGE_SIZE];
};

/* A new instance in the phase instantiated with the start values, or NULL (allocation).
   `host` is the FMI layer's per-instance data, passed back to the three functions. */
hexa_fmu *hexa_fmu_new(const char *name, const char *token, hexa_allocate_function *allocate,
                       hexa_release_function *release, hexa_log_function *log, void *host,
                       int logging_on);
void hexa_fmu_free(hexa_fmu *fmu);

/* Logging: errors reach the logger always, other messages when logging is on and their
   category enabled. `function` names the FMI function the message is about. */
void hexa_fmu_log(const hexa_fmu *fmu, hexa_status status, const char *function,
                  const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
hexa_status hexa_fmu_set_debug_logging(hexa_fmu *fmu, const char *function, int on,
                                       size_t count, const char *const categories[]);

/* HEXA_OK if the instance is in one of the phases of `allowed` (bit 1 << phase), else an
   error naming `function`. */
hexa_status hexa_fmu_check_phase(hexa_fmu *fmu, const char *function, unsigned allowed);
#define HEXA_IN(phase) (1u << (phase))
#define HEXA_ANY_PHASE 0xFu

hexa_status hexa_fmu_enter_initialization(hexa_fmu *fmu, const char *function,
                                          double start_time);
hexa_status hexa_fmu_exit_initialization(hexa_fmu *fmu, const char *function);
hexa_status hexa_fmu_do_step(hexa_fmu *fmu, const char *function, double time, double step);
hexa_status hexa_fmu_terminate(hexa_fmu *fmu, const char *function);
hexa_status hexa_fmu_reset(hexa_fmu *fmu, const char *function);

/* Variable access, one value reference at a time, after hexa_fmu_check_get/set for the
   call. A Boolean is 0 or 1. */
hexa_status hexa_fmu_check_get(hexa_fmu *fmu, const char *function);
hexa_status hexa_fmu_check_set(hexa_fmu *fmu, const char *function);
hexa_status hexa_fmu_get_real(hexa_fmu *fmu, const char *function, unsigned vr, double *value);
hexa_status hexa_fmu_get_integer(hexa_fmu *fmu, const char *function, unsigned vr, int *value);
hexa_status hexa_fmu_get_boolean(hexa_fmu *fmu, const char *function, unsigned vr, int *value);
hexa_status hexa_fmu_set_real(hexa_fmu *fmu, const char *function, unsigned vr, double value);
hexa_status hexa_fmu_set_integer(hexa_fmu *fmu, const char *function, unsigned vr, int value);
hexa_status hexa_fmu_set_boolean(hexa_fmu *fmu, const char *function, unsigned vr, int value);

/* FMU states: blocks of hexa_fmu_state_size() bytes, which are also their serialised form.
   get reuses *state when it is not NULL. */
size_t hexa_fmu_state_size(void);
hexa_status hexa_fmu_get_state(hexa_fmu *fmu, const char *function, void **state);
hexa_status hexa_fmu_set_state(hexa_fmu *fmu, const char *function, const void *state);
hexa_status hexa_fmu_free_state(hexa_fmu *fmu, const char *function, void **state);
hexa_status hexa_fmu_serialize_state(hexa_fmu *fmu, const char *function, const void *state,
                                     unsigned char *bytes, size_t size);
hexa_status hexa_fmu_deserialize_state(hexa_fmu *fmu, const char *function,
                                       const unsigned char *bytes, size_t size, void **state);

#endif
