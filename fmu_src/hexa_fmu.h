/* hexa_fmu.h: what the FMI 2.0 and 3.0 entry points (fmi2.c, fmi3.c) share.

   One instance of the HexaPlatform FMU over the step library (hexa_model.h): its life-cycle
   phase, its variables by value reference (hexa_variables.h, generated from the variable
   table) with one table-driven get/set for every FMI type, initialisation, the step and
   FMI's calling rules, logging and the FMU state.

   Errors never change the phase (as the Modelica Reference FMUs): a call in the wrong phase,
   a refused value, a failed initialisation (the instance stays in initialisation mode, its
   parameters still settable) or a failed step (the model keeps its state) returns
   HEXA_ERROR with a logged message, and the instance stays usable.

   The calling rules: doStep(t, h) needs h > 0 and finite and t equal to the previous step's
   end t_prev + h_prev (the start time at the first step) within HEXA_TIME_TOLERANCE times
   max(|t_prev + h_prev|, h); exitInitializationMode refuses a non-finite input of the mode.

   The FMU state is a block holding a header (format version, sizes, instantiation token, a
   checksum of the rest) and the instance's data; its serialised form is the block itself. A
   block whose header or checksum does not match is refused. */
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
    double time;          /* the current communication point: where the next step starts */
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
    unsigned time_reference; /* FMI 3.0's independent variable; HEXA_NO_TIME in FMI 2.0 */
    char message[HEXA_MESSAGE_SIZE];
};

/* A new instance in the phase instantiated with the start values, or NULL (allocation).
   `host` is the FMI layer's per-instance data, passed back to the three functions;
   `time_reference` the value reference that reads the time (HEXA_NO_TIME: none). */
#define HEXA_NO_TIME 0xFFFFFFFFu
hexa_fmu *hexa_fmu_new(const char *name, const char *token, hexa_allocate_function *allocate,
                       hexa_release_function *release, hexa_log_function *log, void *host,
                       int logging_on, unsigned time_reference);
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

/* How an FMI version's value arrays hold each type (what fmi2Get/SetReal and the others and
   fmi3Get/SetFloat64 and the others pass): the value's C type, and the variables it reaches. */
typedef enum {
    HEXA_VALUES_FLOAT64,     /* double: the Real variables */
    HEXA_VALUES_INT32,       /* int32_t (fmi2Integer, fmi3Int32): the Integer variables */
    HEXA_VALUES_INT_BOOLEAN, /* int (fmi2Boolean): the Boolean variables */
    HEXA_VALUES_BOOL,        /* _Bool (fmi3Boolean): the Boolean variables */
    HEXA_VALUE_KINDS
} hexa_value_kind;

/* Get or set `count` values at the value references `vr` (as one FMI call: the phase, the
   arrays, each reference's type and causality checked; `values_count` values for `count`
   references, which must be equal: every variable is a scalar). In initialisation mode the
   outputs are computed for the values set so far; setting a parameter in step mode or an
   output is refused. The first refused reference ends the call with HEXA_ERROR. */
hexa_status hexa_fmu_get(hexa_fmu *fmu, const char *function, hexa_value_kind kind,
                         const unsigned vr[], size_t count, void *values, size_t values_count);
hexa_status hexa_fmu_set(hexa_fmu *fmu, const char *function, hexa_value_kind kind,
                         const unsigned vr[], size_t count, const void *values,
                         size_t values_count);
/* The same for a type the FMU has no variable of (`type` names it): only an empty call
   succeeds. */
hexa_status hexa_fmu_no_variables(hexa_fmu *fmu, const char *function, int set, size_t count,
                                  const char *type);

/* FMU states: blocks of hexa_fmu_state_size() bytes, which are also their serialised form.
   get reuses *state when it is not NULL; set and deserialise check the header and the
   checksum. */
size_t hexa_fmu_state_size(void);
hexa_status hexa_fmu_get_state(hexa_fmu *fmu, const char *function, void **state);
hexa_status hexa_fmu_set_state(hexa_fmu *fmu, const char *function, const void *state);
hexa_status hexa_fmu_free_state(hexa_fmu *fmu, const char *function, void **state);
hexa_status hexa_fmu_serialize_state(hexa_fmu *fmu, const char *function, const void *state,
                                     unsigned char *bytes, size_t size);
hexa_status hexa_fmu_deserialize_state(hexa_fmu *fmu, const char *function,
                                       const unsigned char *bytes, size_t size, void **state);

#endif
