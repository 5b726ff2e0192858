/* hexa_model.h: the whole single-sample step of the HexaPlatform FMU in C, no Python.

   Contract between the C step library (the C files of step/) and the FMI entry points (fmi/).
   Slot orders are those of hexamodel's variable table (hexamodel.fmi.variables.VARIABLES):
     platform[]  : hexamodel.PARAMETERS order (34 Reals: base.radius ... gravity)
     washout[]   : hexamodel.model.washout_parameters.WASHOUT_PARAMETERS order (29 Reals)
     pose_inputs : pose.x..yaw, vel.x..yaw, acc.x..yaw (18), relative to neutral
     aircraft    : aircraft.f_x, f_y, f_z, p, q, r (6), aircraft body axes
     legs[]      : leg.length[1..6], leg.velocity[1..6], leg.force[1..6], jacobian.condition
     cueing[]    : command.x..yaw (6), cue.f_x, f_y, f_z, p, q, r (6)

   A hexa_model holds plain data only (no pointers, no heap): copying the struct with memcpy
   is a complete FMU state (fmi2GetFMUstate / serialisation). */
#ifndef HEXA_MODEL_H
#define HEXA_MODEL_H

#include <stddef.h>

#define HEXA_PLATFORM_PARAMETERS 34
#define HEXA_WASHOUT_PARAMETERS 29
#define HEXA_POSE_INPUTS 18
#define HEXA_AIRCRAFT_INPUTS 6
#define HEXA_LEG_OUTPUTS 19
#define HEXA_CUEING_OUTPUTS 12
#define HEXA_MESSAGE_SIZE 512

typedef struct {
    double platform[HEXA_PLATFORM_PARAMETERS];
    double washout[HEXA_WASHOUT_PARAMETERS];
    int input_mode;              /* 0: pose inputs; 1: aircraft motion through the washout */
    int derivatives_from_inputs; /* 0/1: use vel.*, acc.* (1) or estimate them causally (0) */
} hexa_config;

typedef struct {
    double pose_inputs[HEXA_POSE_INPUTS];
    double aircraft[HEXA_AIRCRAFT_INPUTS];
} hexa_inputs;

typedef struct {
    double legs[HEXA_LEG_OUTPUTS];
    double cueing[HEXA_CUEING_OUTPUTS];
    int limits_ok;   /* limits.ok */
    int violations;  /* limits.violations: steps so far with limits_ok false */
    int limited;     /* cueing.limited */
} hexa_outputs;

/* The model's whole state; its members are the library's business (defined in the .c side by
   including hexa_model_state.h), but its size is fixed and it contains no pointers. */
typedef struct hexa_model hexa_model;
size_t hexa_model_size(void);

/* Why the hexa_model_size() bytes at `bytes` (a restored state's, say) are no state this
   library could have made, or NULL if they could be one: every index and count inside its
   range, every flag 0 or 1, the message NUL-terminated, so a crafted state (one whose checksum
   is right) can make no step read or write outside the model. */
const char *hexa_model_state_problem(const unsigned char *bytes);

/* Validate `config` (every check the Python core makes, the washout's in both modes, the
   message naming the parameter and why, e.g. "actuator.max_length = 1.5 m is below
   actuator.min_length = 1.606 m") and the inputs this mode uses (finite, as a step checks
   them), set the model up and compute the outputs after initialisation exactly as the
   pythonfmu slave does after exitInitializationMode: pose mode: the legs at the initial
   inputs (rates zero unless derivatives_from_inputs); input_mode 1: the platform at rest at
   neutral, cues of an aircraft at rest. Returns 0, or -1 with `message` (NUL-terminated, at
   most `size` bytes) set. */
int hexa_model_init(hexa_model *model, const hexa_config *config, const hexa_inputs *inputs,
                    hexa_outputs *outputs, char *message, size_t size);

/* One communication step doStep(t, h), the pythonfmu slave's semantics: pose mode evaluates
   the legs at the inputs of time t (derivatives from the inputs or from the causal estimator);
   input_mode 1 feeds the washout the aircraft inputs at t with the sample spacing h, then the
   safety layer, the cues and the legs along the command. (FMI's rules on t and h are the FMI
   layer's to check.) limits.violations counts in 64 bits and is reported saturated at
   INT_MAX. A NaN or infinite value in an input that this mode uses fails the
   step (returns -1, message naming the input(s), their values and t; the state is unchanged).
   Returns 0 on success. */
int hexa_model_step(hexa_model *model, double t, double h, const hexa_inputs *inputs,
                    hexa_outputs *outputs, char *message, size_t size);

#endif
