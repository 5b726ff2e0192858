/* The members of hexa_model (hexa_model.h): plain data only, so memcpy copies an instance. */
#ifndef HEXA_MODEL_STATE_H
#define HEXA_MODEL_STATE_H

#include <stdint.h>

#include "hexa_cueing.h"
#include "hexa_estimator.h"
#include "hexa_model.h"
#include "hexastep.h"

struct hexa_model {
    int ready;                         /* initialised without error */
    char failure[HEXA_MESSAGE_SIZE];   /* else why: every step is refused with it */
    int input_mode, derivatives_from_inputs;
    double constants[HEXASTEP_CONSTANTS];
    double neutral_height, gravity;
    uint64_t violations;               /* steps so far with the limits broken */
    hexa_estimator estimator;          /* pose mode without derivative inputs */
    hexa_cueing cueing;                /* input_mode 1 */
};

#endif
