/* fmi2.c: the FMI 2.0 co-simulation entry points of HexaPlatformC over hexa_fmu.c.

   Every function accepts a NULL instance (fmi2Error, nothing logged: there is no logger to
   reach). Memory comes from the importer's allocateMemory/freeMemory. */
#include <string.h>

#include "fmi2Functions.h"
#include "hexa_fmu.h"
#include "hexa_variables.h"

typedef struct {
    fmi2CallbackFunctions functions; /* a copy: the importer's struct may not outlive the call */
    hexa_fmu *fmu;
} instance;

#define FMU(c) (((instance *)(c))->fmu)
#define STATUS(call) ((fmi2Status)(call))

/* fmi2CallbackLogger formats its message printf-like: a '%' is doubled. */
static void log_message(const hexa_fmu *fmu, hexa_status status, const char *category,
                        const char *message)
{
    const instance *self = fmu->host;
    char text[4 * HEXA_MESSAGE_SIZE];
    size_t n = 0;
    for (const char *c = message; *c && n + 2 < sizeof text; ++c) {
        if (*c == '%')
            text[n++] = '%';
        text[n++] = *c;
    }
    text[n] = '\0';
    self->functions.logger(self->functions.componentEnvironment, fmu->name, (fmi2Status)status,
                           category, text);
}

static void *allocate(void *host, size_t count, size_t size)
{
    return ((instance *)host)->functions.allocateMemory(count, size);
}

static void release(void *host, void *block)
{
    ((instance *)host)->functions.freeMemory(block);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    if (!c)
        return fmi2Error;
    return STATUS(hexa_fmu_set_debug_logging(FMU(c), __func__, loggingOn, nCategories,
                                             categories));
}

/* -- creation and life cycle ------------------------------------------------------------ */

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    (void)fmuResourceLocation; /* the model needs no resources */
    (void)visible;
    if (!functions || !functions->allocateMemory || !functions->freeMemory)
        return NULL;
    const char *name = instanceName ? instanceName : "";
    const char *problem = !instanceName || !*instanceName ? "no instance name"
                          : fmuType != fmi2CoSimulation ? "this FMU offers co-simulation only"
                          : !fmuGUID || strcmp(fmuGUID, HEXA_FMI2_GUID) != 0
                              ? "the GUID is not that of this FMU's model description"
                              : NULL;
    if (problem) {
        if (functions->logger)
            functions->logger(functions->componentEnvironment, name, fmi2Error,
                              hexa_log_categories[HEXA_LOG_STATUS_ERROR],
                              "fmi2Instantiate: %s", problem);
        return NULL;
    }
    instance *self = functions->allocateMemory(1, sizeof *self);
    if (!self)
        return NULL;
    self->functions = *functions;
    self->fmu = hexa_fmu_new(name, HEXA_FMI2_GUID, allocate, release,
                             functions->logger ? log_message : NULL, self, loggingOn,
                             HEXA_NO_TIME);
    if (!self->fmu) {
        functions->freeMemory(self);
        return NULL;
    }
    return self;
}

void fmi2FreeInstance(fmi2Component c)
{
    if (!c)
        return;
    instance *self = c;
    fmi2CallbackFreeMemory release_memory = self->functions.freeMemory;
    hexa_fmu_free(self->fmu);
    release_memory(self);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    (void)toleranceDefined; /* a step has no tolerance and no end */
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (!c)
        return fmi2Error;
    hexa_fmu *fmu = FMU(c);
    if (hexa_fmu_check_phase(fmu, __func__, HEXA_IN(HEXA_PHASE_INSTANTIATED)) != HEXA_OK)
        return fmi2Error;
    fmu->data.time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    return c ? STATUS(hexa_fmu_enter_initialization(FMU(c), __func__, FMU(c)->data.time))
             : fmi2Error;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    return c ? STATUS(hexa_fmu_exit_initialization(FMU(c), __func__)) : fmi2Error;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    return c ? STATUS(hexa_fmu_terminate(FMU(c), __func__)) : fmi2Error;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    return c ? STATUS(hexa_fmu_reset(FMU(c), __func__)) : fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    return c ? STATUS(hexa_fmu_do_step(FMU(c), __func__, currentCommunicationPoint,
                                       communicationStepSize))
             : fmi2Error;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    if (!c)
        return fmi2Error;
    hexa_fmu_log(FMU(c), HEXA_ERROR, __func__, "steps are synchronous: nothing to cancel");
    return fmi2Error;
}

/* -- variables: hexa_fmu.c's table-driven get and set ---------------------------------- */

#define GET(type, kind)                                                                     \
    fmi2Status fmi2Get##type(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,   \
                             fmi2##type value[])                                            \
    {                                                                                       \
        return c ? STATUS(hexa_fmu_get(FMU(c), __func__, kind, vr, nvr, value, nvr))        \
                 : fmi2Error;                                                               \
    }
#define SET(type, kind)                                                                     \
    fmi2Status fmi2Set##type(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,   \
                             const fmi2##type value[])                                      \
    {                                                                                       \
        return c ? STATUS(hexa_fmu_set(FMU(c), __func__, kind, vr, nvr, value, nvr))        \
                 : fmi2Error;                                                               \
    }

/* fmi2Integer is the table's int32_t, fmi2Boolean an int. */
typedef char fmi2_integer_is_int32[sizeof(fmi2Integer) == 4 ? 1 : -1];
typedef char fmi2_value_reference_is_unsigned[sizeof(fmi2ValueReference) == sizeof(unsigned)
                                              ? 1 : -1];

GET(Real, HEXA_VALUES_FLOAT64)
GET(Integer, HEXA_VALUES_INT32)
GET(Boolean, HEXA_VALUES_INT_BOOLEAN)
SET(Real, HEXA_VALUES_FLOAT64)
SET(Integer, HEXA_VALUES_INT32)
SET(Boolean, HEXA_VALUES_INT_BOOLEAN)

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    (void)vr, (void)value;
    return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 0, nvr, "string")) : fmi2Error;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    (void)vr, (void)value;
    return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 1, nvr, "string")) : fmi2Error;
}

/* -- FMU states ------------------------------------------------------------------------- */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    return c ? STATUS(hexa_fmu_get_state(FMU(c), __func__, FMUstate)) : fmi2Error;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    return c ? STATUS(hexa_fmu_set_state(FMU(c), __func__, FMUstate)) : fmi2Error;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate)
{
    return c ? STATUS(hexa_fmu_free_state(FMU(c), __func__, FMUstate)) : fmi2Error;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size)
{
    (void)FMUstate; /* every state has the same size */
    if (!c || !size)
        return fmi2Error;
    *size = hexa_fmu_state_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size)
{
    return c ? STATUS(hexa_fmu_serialize_state(FMU(c), __func__, FMUstate,
                                               (unsigned char *)serializedState, size))
             : fmi2Error;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *FMUstate)
{
    return c ? STATUS(hexa_fmu_deserialize_state(FMU(c), __func__,
                                                 (const unsigned char *)serializedState, size,
                                                 FMUstate))
             : fmi2Error;
}

/* -- what this FMU does not provide ----------------------------------------------------- */

static fmi2Status unsupported(fmi2Component c, const char *function, const char *why)
{
    if (c)
        hexa_fmu_log(FMU(c), HEXA_ERROR, function, "not supported: %s", why);
    return fmi2Error;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown,
        (void)dvUnknown;
    return unsupported(c, __func__, "providesDirectionalDerivative is false");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, __func__, "canInterpolateInputs is false");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, __func__, "maxOutputDerivativeOrder is 0");
}

/* Steps are synchronous: only the last successful time is a status worth asking. */
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    (void)s, (void)value;
    return c ? fmi2Discard : fmi2Error;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (!c || !value)
        return fmi2Error;
    if (s != fmi2LastSuccessfulTime)
        return fmi2Discard;
    *value = FMU(c)->data.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s, (void)value;
    return c ? fmi2Discard : fmi2Error;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    if (!c || !value)
        return fmi2Error;
    if (s != fmi2Terminated)
        return fmi2Discard;
    *value = fmi2False; /* the FMU never asks to end the simulation */
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s, (void)value;
    return c ? fmi2Discard : fmi2Error;
}
