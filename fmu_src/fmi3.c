/* fmi3.c: the FMI 3.0 co-simulation entry points of HexaPlatformC3 over hexa_fmu.c.

   Every function of the FMI 3.0 API is exported (the standard asks it of every FMU); those of
   model exchange, scheduled execution, event mode, clocks and derivatives return fmi3Error.
   Every function accepts a NULL instance (fmi3Error, nothing logged: there is no logger to
   reach). Every variable is a scalar; `time` (HEXA_TIME_VR) is the independent variable. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "hexa_fmu.h"
#include "hexa_variables.h"

typedef struct {
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
    hexa_fmu *fmu;
} instance;

#define FMU(c) (((instance *)(c))->fmu)
#define STATUS(call) ((fmi3Status)(call))

static void log_message(const hexa_fmu *fmu, hexa_status status, const char *category,
                        const char *message)
{
    const instance *self = fmu->host;
    self->log(self->environment, (fmi3Status)status, category, message);
}

static void *allocate(void *host, size_t count, size_t size)
{
    (void)host;
    return calloc(count, size);
}

static void release(void *host, void *block)
{
    (void)host;
    free(block);
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    if (!c)
        return fmi3Error;
    return STATUS(hexa_fmu_set_debug_logging(FMU(c), __func__, loggingOn, nCategories,
                                             categories));
}

/* -- creation and life cycle ------------------------------------------------------------ */

static void refuse_instance(fmi3InstanceEnvironment environment, fmi3LogMessageCallback log,
                            const char *function, const char *problem)
{
    if (log) {
        char text[HEXA_MESSAGE_SIZE];
        snprintf(text, sizeof text, "%s: %s", function, problem);
        log(environment, fmi3Error, hexa_log_categories[HEXA_LOG_STATUS_ERROR], text);
    }
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)resourcePath; /* the model needs no resources */
    (void)visible;
    (void)earlyReturnAllowed; /* steps never return early */
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate; /* providesIntermediateUpdate is false */
    const char *problem =
        !instanceName || !*instanceName ? "no instance name"
        : !instantiationToken || strcmp(instantiationToken, HEXA_FMI3_TOKEN) != 0
            ? "the instantiation token is not that of this FMU's model description"
        : eventModeUsed ? "this FMU has no event mode (hasEventMode is false)"
                        : NULL;
    if (problem) {
        refuse_instance(instanceEnvironment, logMessage, __func__, problem);
        return NULL;
    }
    instance *self = calloc(1, sizeof *self);
    if (!self)
        return NULL;
    self->environment = instanceEnvironment;
    self->log = logMessage;
    self->fmu = hexa_fmu_new(instanceName, HEXA_FMI3_TOKEN, allocate, release,
                             logMessage ? log_message : NULL, self, loggingOn, HEXA_TIME_VR);
    if (!self->fmu) {
        free(self);
        return NULL;
    }
    return self;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName,
                                          fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible,
        (void)loggingOn;
    refuse_instance(instanceEnvironment, logMessage, __func__,
                    "this FMU offers co-simulation only");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible,
        (void)loggingOn, (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    refuse_instance(instanceEnvironment, logMessage, __func__,
                    "this FMU offers co-simulation only");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance c)
{
    if (!c)
        return;
    hexa_fmu_free(FMU(c));
    free(c);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    (void)toleranceDefined; /* a step has no tolerance and no end */
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    return c ? STATUS(hexa_fmu_enter_initialization(FMU(c), __func__, startTime)) : fmi3Error;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance c)
{
    return c ? STATUS(hexa_fmu_exit_initialization(FMU(c), __func__)) : fmi3Error;
}

fmi3Status fmi3Terminate(fmi3Instance c)
{
    return c ? STATUS(hexa_fmu_terminate(FMU(c), __func__)) : fmi3Error;
}

fmi3Status fmi3Reset(fmi3Instance c)
{
    return c ? STATUS(hexa_fmu_reset(FMU(c), __func__)) : fmi3Error;
}

fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!c)
        return fmi3Error;
    const hexa_status status = hexa_fmu_do_step(FMU(c), __func__, currentCommunicationPoint,
                                                communicationStepSize);
    if (eventHandlingNeeded)
        *eventHandlingNeeded = fmi3False;
    if (terminateSimulation)
        *terminateSimulation = fmi3False;
    if (earlyReturn)
        *earlyReturn = fmi3False;
    if (lastSuccessfulTime)
        *lastSuccessfulTime = FMU(c)->data.time;
    return STATUS(status);
}

/* -- variables: hexa_fmu.c's table-driven get and set ---------------------------------- */

/* The table's value arrays are FMI 3.0's: Float64 double, Int32 int32_t, Boolean bool. */
typedef char fmi3_value_reference_is_unsigned[sizeof(fmi3ValueReference) == sizeof(unsigned)
                                              ? 1 : -1];
typedef char fmi3_boolean_is_bool[sizeof(fmi3Boolean) == sizeof(_Bool) ? 1 : -1];

#define REFERENCES(vr) ((const unsigned *)(vr))
#define GET(type, kind)                                                                   \
    fmi3Status fmi3Get##type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,  \
                             fmi3##type values[], size_t nValues)                         \
    {                                                                                     \
        return c ? STATUS(hexa_fmu_get(FMU(c), __func__, kind, REFERENCES(vr), nvr,       \
                                       values, nValues))                                  \
                 : fmi3Error;                                                             \
    }
#define SET(type, kind)                                                                   \
    fmi3Status fmi3Set##type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,  \
                             const fmi3##type values[], size_t nValues)                   \
    {                                                                                     \
        return c ? STATUS(hexa_fmu_set(FMU(c), __func__, kind, REFERENCES(vr), nvr,       \
                                       values, nValues))                                  \
                 : fmi3Error;                                                             \
    }

GET(Float64, HEXA_VALUES_FLOAT64)
GET(Int32, HEXA_VALUES_INT32)
GET(Boolean, HEXA_VALUES_BOOL)
SET(Float64, HEXA_VALUES_FLOAT64)
SET(Int32, HEXA_VALUES_INT32)
SET(Boolean, HEXA_VALUES_BOOL)

/* The types this FMU has no variable of: an empty call succeeds, any other is an error. */
#define NO_VARIABLES(type)                                                                  \
    fmi3Status fmi3Get##type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,   \
                             fmi3##type values[], size_t nValues)                         \
    {                                                                                     \
        (void)vr, (void)values, (void)nValues;                                            \
        return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 0, nvr, #type))         \
                 : fmi3Error;                                                             \
    }                                                                                     \
    fmi3Status fmi3Set##type(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,   \
                             const fmi3##type values[], size_t nValues)                   \
    {                                                                                     \
        (void)vr, (void)values, (void)nValues;                                            \
        return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 1, nvr, #type))         \
                 : fmi3Error;                                                             \
    }

NO_VARIABLES(Float32)
NO_VARIABLES(Int8)
NO_VARIABLES(UInt8)
NO_VARIABLES(Int16)
NO_VARIABLES(UInt16)
NO_VARIABLES(UInt32)
NO_VARIABLES(Int64)
NO_VARIABLES(UInt64)
NO_VARIABLES(String)

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues)
{
    (void)vr, (void)valueSizes, (void)values, (void)nValues;
    return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 0, nvr, "Binary")) : fmi3Error;
}

fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
{
    (void)vr, (void)valueSizes, (void)values, (void)nValues;
    return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 1, nvr, "Binary")) : fmi3Error;
}

fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Clock values[])
{
    (void)vr, (void)values;
    return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 0, nvr, "Clock")) : fmi3Error;
}

fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Clock values[])
{
    (void)vr, (void)values;
    return c ? STATUS(hexa_fmu_no_variables(FMU(c), __func__, 1, nvr, "Clock")) : fmi3Error;
}

/* -- FMU states ------------------------------------------------------------------------- */

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *FMUState)
{
    return c ? STATUS(hexa_fmu_get_state(FMU(c), __func__, FMUState)) : fmi3Error;
}

fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState FMUState)
{
    return c ? STATUS(hexa_fmu_set_state(FMU(c), __func__, FMUState)) : fmi3Error;
}

fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *FMUState)
{
    return c ? STATUS(hexa_fmu_free_state(FMU(c), __func__, FMUState)) : fmi3Error;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState FMUState, size_t *size)
{
    (void)FMUState; /* every state has the same size */
    if (!c || !size)
        return fmi3Error;
    *size = hexa_fmu_state_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size)
{
    return c ? STATUS(hexa_fmu_serialize_state(FMU(c), __func__, FMUState, serializedState,
                                               size))
             : fmi3Error;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState)
{
    return c ? STATUS(hexa_fmu_deserialize_state(FMU(c), __func__, serializedState, size,
                                                 FMUState))
             : fmi3Error;
}

/* -- what this FMU does not provide ----------------------------------------------------- */

static fmi3Status unsupported(fmi3Instance c, const char *function, const char *why)
{
    if (c)
        hexa_fmu_log(FMU(c), HEXA_ERROR, function, "not supported: %s", why);
    return fmi3Error;
}

#define NO_EVENT_MODE "this FMU has no event mode"
#define NO_CLOCKS "this FMU has no clocks"
#define CO_SIMULATION_ONLY "this FMU offers co-simulation only"

fmi3Status fmi3EnterEventMode(fmi3Instance c)
{
    return unsupported(c, __func__, NO_EVENT_MODE);
}

fmi3Status fmi3EnterStepMode(fmi3Instance c) { return unsupported(c, __func__, NO_EVENT_MODE); }

fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c)
{
    return unsupported(c, __func__, NO_EVENT_MODE);
}

fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime)
{
    (void)discreteStatesNeedUpdate, (void)terminateSimulation,
        (void)nominalsOfContinuousStatesChanged, (void)valuesOfContinuousStatesChanged,
        (void)nextEventTimeDefined, (void)nextEventTime;
    return unsupported(c, __func__, NO_EVENT_MODE);
}

fmi3Status fmi3EnterConfigurationMode(fmi3Instance c)
{
    return unsupported(c, __func__, "this FMU has no structural parameters");
}

fmi3Status fmi3ExitConfigurationMode(fmi3Instance c)
{
    return unsupported(c, __func__, "this FMU has no structural parameters");
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies)
{
    (void)valueReference, (void)nDependencies;
    return unsupported(c, __func__, "the model structure declares no dependencies");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies)
{
    (void)dependent, (void)elementIndicesOfDependent, (void)independents,
        (void)elementIndicesOfIndependents, (void)dependencyKinds, (void)nDependencies;
    return unsupported(c, __func__, "the model structure declares no dependencies");
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
        (void)sensitivity, (void)nSensitivity;
    return unsupported(c, __func__, "providesDirectionalDerivatives is false");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity)
{
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
        (void)sensitivity, (void)nSensitivity;
    return unsupported(c, __func__, "providesAdjointDerivatives is false");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues;
    return unsupported(c, __func__, "maxOutputDerivativeOrder is 0");
}

fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)intervals, (void)qualifiers;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                               fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[])
{
    (void)vr, (void)nvr, (void)intervals;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[])
{
    (void)vr, (void)nvr, (void)shifts;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return unsupported(c, __func__, NO_CLOCKS);
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference, (void)activationTime;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c)
{
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time)
{
    (void)time;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates, (void)nContinuousStates;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 derivatives[],
                                             size_t nContinuousStates)
{
    (void)derivatives, (void)nContinuousStates;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 eventIndicators[],
                                  size_t nEventIndicators)
{
    (void)eventIndicators, (void)nEventIndicators;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 continuousStates[],
                                   size_t nContinuousStates)
{
    (void)continuousStates, (void)nContinuousStates;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[],
                                             size_t nContinuousStates)
{
    (void)nominals, (void)nContinuousStates;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *nEventIndicators)
{
    (void)nEventIndicators;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}

fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *nContinuousStates)
{
    (void)nContinuousStates;
    return unsupported(c, __func__, CO_SIMULATION_ONLY);
}
