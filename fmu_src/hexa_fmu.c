/* hexa_fmu.c: one HexaPlatform FMU instance over the step library (see hexa_fmu.h). */
#include "hexa_fmu.h"

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hexa_format.h"
#include "hexa_variables.h"

/* The generated table and the step library must agree on every group's size. */
#define HEXA_SAME(a, b) typedef char hexa_same_##a[(HEXA_COUNT_##a) == (b) ? 1 : -1]
HEXA_SAME(PARAMETER, HEXA_PLATFORM_PARAMETERS);
HEXA_SAME(WASHOUT, HEXA_WASHOUT_PARAMETERS);
HEXA_SAME(INPUT, HEXA_POSE_INPUTS);
HEXA_SAME(AIRCRAFT, HEXA_AIRCRAFT_INPUTS);
HEXA_SAME(OUTPUT, HEXA_LEG_OUTPUTS);
HEXA_SAME(CUEING, HEXA_CUEING_OUTPUTS);
HEXA_SAME(FLAG, 1);
HEXA_SAME(MODE, 1);
HEXA_SAME(STATUS, 2);
HEXA_SAME(CUEING_STATUS, 1);
/* An FMI Integer is a 32-bit int (fmi2Integer, fmi3Int32): values are read and written so. */
typedef char hexa_int_is_32_bits[sizeof(int) == 4 && INT_MAX == 2147483647 ? 1 : -1];

#define ALL_CATEGORIES ((1u << HEXA_LOG_CATEGORIES) - 1u)

/* -- logging ---------------------------------------------------------------------------- */

void hexa_fmu_log(const hexa_fmu *fmu, hexa_status status, const char *function,
                  const char *format, ...)
{
    const int category = status == HEXA_ERROR     ? HEXA_LOG_STATUS_ERROR
                         : status == HEXA_WARNING ? HEXA_LOG_STATUS_WARNING
                                                  : HEXA_LOG_INFO;
    if (!fmu->log || (status != HEXA_ERROR && !(fmu->categories & (1u << category))))
        return;
    char text[2 * HEXA_MESSAGE_SIZE];
    int length = snprintf(text, sizeof text, "%s: ", function);
    if (length < 0 || (size_t)length >= sizeof text)
        length = 0;
    va_list arguments;
    va_start(arguments, format);
    vsnprintf(text + length, sizeof text - (size_t)length, format, arguments);
    va_end(arguments);
    fmu->log(fmu, status, hexa_log_categories[category], text);
}

hexa_status hexa_fmu_set_debug_logging(hexa_fmu *fmu, const char *function, int on,
                                       size_t count, const char *const categories[])
{
    if (count == 0) {
        fmu->categories = on ? ALL_CATEGORIES : 0u;
        return HEXA_OK;
    }
    if (!categories) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "%lu categories but no array",
                     (unsigned long)count);
        return HEXA_ERROR;
    }
    unsigned bits = 0u;
    for (size_t i = 0; i < count; ++i) {
        int k = 0;
        while (k < HEXA_LOG_CATEGORIES
               && !(categories[i] && strcmp(categories[i], hexa_log_categories[k]) == 0))
            ++k;
        if (k == HEXA_LOG_CATEGORIES) {
            hexa_fmu_log(fmu, HEXA_ERROR, function, "unknown log category \"%s\"",
                         categories[i] ? categories[i] : "(null)");
            return HEXA_ERROR;
        }
        bits |= k == HEXA_LOG_ALL ? ALL_CATEGORIES : 1u << k;
    }
    fmu->categories = on ? fmu->categories | bits : fmu->categories & ~bits;
    return HEXA_OK;
}

/* -- life cycle ------------------------------------------------------------------------- */

/* The phases as "the instance is ...", "state restored (...)" say them. */
static const char *const PHASE_NAMES[] = {"instantiated", "in initialisation mode",
                                          "in step mode", "terminated"};

hexa_status hexa_fmu_check_phase(hexa_fmu *fmu, const char *function, unsigned allowed)
{
    if (allowed & HEXA_IN(fmu->data.phase))
        return HEXA_OK;
    hexa_fmu_log(fmu, HEXA_ERROR, function, "not allowed when the instance is %s",
                 PHASE_NAMES[fmu->data.phase]);
    return HEXA_ERROR;
}

static int is_parameter(const hexa_variable *v)
{
    return v->group == HEXA_GROUP_PARAMETER || v->group == HEXA_GROUP_FLAG
           || v->group == HEXA_GROUP_MODE || v->group == HEXA_GROUP_WASHOUT;
}

static int is_input(const hexa_variable *v)
{
    return v->group == HEXA_GROUP_INPUT || v->group == HEXA_GROUP_AIRCRAFT;
}

/* Where a variable lives (the generator checks each (group, type) pair has a place here). */
static double *real_cell(hexa_data *data, const hexa_variable *v)
{
    switch (v->group) {
    case HEXA_GROUP_PARAMETER: return &data->config.platform[v->slot];
    case HEXA_GROUP_WASHOUT: return &data->config.washout[v->slot];
    case HEXA_GROUP_INPUT: return &data->inputs.pose_inputs[v->slot];
    case HEXA_GROUP_AIRCRAFT: return &data->inputs.aircraft[v->slot];
    case HEXA_GROUP_OUTPUT: return &data->outputs.legs[v->slot];
    default: return &data->outputs.cueing[v->slot];
    }
}

static int *int_cell(hexa_data *data, const hexa_variable *v) /* Integers and Booleans */
{
    switch (v->group) {
    case HEXA_GROUP_FLAG: return &data->config.derivatives_from_inputs;
    case HEXA_GROUP_MODE: return &data->config.input_mode;
    case HEXA_GROUP_STATUS: return v->slot == 0 ? &data->outputs.limits_ok
                                                : &data->outputs.violations;
    default: return &data->outputs.limited;
    }
}

static void set_start_values(hexa_fmu *fmu, double start_time)
{
    memset(&fmu->data, 0, sizeof fmu->data);
    fmu->data.phase = HEXA_PHASE_INSTANTIATED;
    fmu->data.time = start_time;
    for (unsigned vr = 0; vr < HEXA_VARIABLES; ++vr) {
        const hexa_variable *v = &hexa_variables[vr];
        if (!is_parameter(v) && !is_input(v))
            continue;
        if (v->type == HEXA_REAL)
            *real_cell(&fmu->data, v) = v->start;
        else
            *int_cell(&fmu->data, v) = (int)v->start;
    }
}

hexa_fmu *hexa_fmu_new(const char *name, const char *token, hexa_allocate_function *allocate,
                       hexa_release_function *release, hexa_log_function *log, void *host,
                       int logging_on, unsigned time_reference)
{
    hexa_fmu *fmu = allocate(host, 1, sizeof *fmu);
    if (!fmu)
        return NULL;
    fmu->allocate = allocate;
    fmu->release = release;
    fmu->token = token;
    fmu->log = log;
    fmu->host = host;
    fmu->categories = logging_on ? ALL_CATEGORIES : 0u;
    fmu->time_reference = time_reference;
    fmu->model = allocate(host, 1, hexa_model_size());
    fmu->name = allocate(host, strlen(name) + 1, 1);
    if (!fmu->model || !fmu->name) {
        hexa_fmu_free(fmu);
        return NULL;
    }
    strcpy(fmu->name, name);
    set_start_values(fmu, 0.0);
    return fmu;
}

void hexa_fmu_free(hexa_fmu *fmu)
{
    if (!fmu)
        return;
    fmu->release(fmu->host, fmu->model);
    fmu->release(fmu->host, fmu->name);
    fmu->release(fmu->host, fmu);
}

/* Sets the model up for the current values (hexa_model_init checks them all, input_mode
   too): the outputs after initialisation. A failure is logged as `context` (may be "") and
   the library's reason. */
static hexa_status initialise(hexa_fmu *fmu, const char *function, const char *context)
{
    hexa_data *data = &fmu->data;
    hexa_outputs outputs;
    memset(&outputs, 0, sizeof outputs); /* its padding too: a state's checksum covers it */
    fmu->message[0] = '\0';
    if (hexa_model_init(fmu->model, &data->config, &data->inputs, &outputs, fmu->message,
                        sizeof fmu->message)
        != 0) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "%s%s", context, fmu->message);
        return HEXA_ERROR;
    }
    data->outputs = outputs;
    data->outputs_current = 1;
    return HEXA_OK;
}

hexa_status hexa_fmu_enter_initialization(hexa_fmu *fmu, const char *function,
                                          double start_time)
{
    if (hexa_fmu_check_phase(fmu, function, HEXA_IN(HEXA_PHASE_INSTANTIATED)) != HEXA_OK)
        return HEXA_ERROR;
    if (!isfinite(start_time)) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "start time %g is not finite", start_time);
        return HEXA_ERROR;
    }
    fmu->data.time = start_time;
    fmu->data.phase = HEXA_PHASE_INITIALIZATION;
    fmu->data.outputs_current = 0;
    return HEXA_OK;
}

hexa_status hexa_fmu_exit_initialization(hexa_fmu *fmu, const char *function)
{
    if (hexa_fmu_check_phase(fmu, function, HEXA_IN(HEXA_PHASE_INITIALIZATION)) != HEXA_OK)
        return HEXA_ERROR;
    if (!fmu->data.outputs_current
        && initialise(fmu, function, "") != HEXA_OK)
        return HEXA_ERROR;
    fmu->data.phase = HEXA_PHASE_STEP;
    hexa_fmu_log(fmu, HEXA_OK, function, "initialised: input_mode %d, derivatives_from_inputs %d",
                 fmu->data.config.input_mode, fmu->data.config.derivatives_from_inputs);
    return HEXA_OK;
}

/* Why doStep(t, h) breaks FMI's calling rules here (the text after "refused: "), or NULL:
   h must be positive and finite, t the previous step's end (data.time, the start time at
   the first step) to HEXA_TIME_TOLERANCE relative. hexamodel.step.contract's
   communication_problem says the same. */
static const char *communication_problem(hexa_fmu *fmu, double t, double h, char *reason,
                                         size_t size)
{
    char a[32], b[32], tolerance[32];
    reason[0] = '\0';
    if (!(isfinite(h) && h > 0.0)) {
        hexa_format_real(a, h);
        hexa_append(reason, size, "the communication step size h = %s s is not positive and "
                    "finite", a);
        return reason;
    }
    const double expected = fmu->data.time;
    const double scale = fabs(expected) > h ? fabs(expected) : h;
    if (!(fabs(t - expected) <= HEXA_TIME_TOLERANCE * scale)) {
        hexa_format_real(a, t);
        hexa_format_real(b, expected);
        hexa_format_real(tolerance, HEXA_TIME_TOLERANCE);
        hexa_append(reason, size, "t = %s s does not continue from the previous step's end "
                    "%s s (t must be the previous t + h, to %s relative)", a, b, tolerance);
        return reason;
    }
    return NULL;
}

hexa_status hexa_fmu_do_step(hexa_fmu *fmu, const char *function, double time, double step)
{
    if (fmu->data.phase != HEXA_PHASE_STEP)
        return hexa_fmu_check_phase(fmu, function, HEXA_IN(HEXA_PHASE_STEP));
    char reason[HEXA_MESSAGE_SIZE];
    if (communication_problem(fmu, time, step, reason, sizeof reason)) {
        char t[32];
        hexa_format_real(t, time);
        hexa_fmu_log(fmu, HEXA_ERROR, function, "doStep at t = %s s refused: %s", t, reason);
        return HEXA_ERROR;
    }
    hexa_outputs outputs; /* the instance's are left as they were if the step fails */
    memset(&outputs, 0, sizeof outputs);
    if (hexa_model_step(fmu->model, time, step, &fmu->data.inputs, &outputs, fmu->message,
                        sizeof fmu->message)
        != 0) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "%s", fmu->message);
        return HEXA_ERROR;
    }
    fmu->data.outputs = outputs;
    fmu->data.time = time + step;
    return HEXA_OK;
}

hexa_status hexa_fmu_terminate(hexa_fmu *fmu, const char *function)
{
    if (hexa_fmu_check_phase(fmu, function, HEXA_IN(HEXA_PHASE_STEP)) != HEXA_OK)
        return HEXA_ERROR;
    fmu->data.phase = HEXA_PHASE_TERMINATED;
    return HEXA_OK;
}

hexa_status hexa_fmu_reset(hexa_fmu *fmu, const char *function)
{
    set_start_values(fmu, 0.0);
    hexa_fmu_log(fmu, HEXA_OK, function, "reset to the start values");
    return HEXA_OK;
}

/* -- variables: one table-driven get and set for every FMI type ------------------------ */

static const char *const TYPE_NAMES[] = {"real", "integer", "Boolean"};

/* The variables each kind of value array reaches (load and store convert the elements). */
static const unsigned char VALUE_TYPES[HEXA_VALUE_KINDS] = {
    [HEXA_VALUES_FLOAT64] = HEXA_REAL,
    [HEXA_VALUES_INT32] = HEXA_INTEGER,
    [HEXA_VALUES_INT_BOOLEAN] = HEXA_BOOLEAN,
    [HEXA_VALUES_BOOL] = HEXA_BOOLEAN,
};

/* The phases each direction is allowed in. */
#define GET_PHASES (HEXA_IN(HEXA_PHASE_INITIALIZATION) | HEXA_IN(HEXA_PHASE_STEP) \
                    | HEXA_IN(HEXA_PHASE_TERMINATED))
#define SET_PHASES (HEXA_IN(HEXA_PHASE_INSTANTIATED) | HEXA_IN(HEXA_PHASE_INITIALIZATION) \
                    | HEXA_IN(HEXA_PHASE_STEP))

/* The checks of every get/set call: phase, arrays, one value per reference. */
static hexa_status check_call(hexa_fmu *fmu, const char *function, int set, size_t count,
                              const void *vr, const void *values, size_t values_count)
{
    if (hexa_fmu_check_phase(fmu, function, set ? SET_PHASES : GET_PHASES) != HEXA_OK)
        return HEXA_ERROR;
    if (count > 0 && (!vr || !values)) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "NULL value reference or value array");
        return HEXA_ERROR;
    }
    if (values_count != count) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "%lu values for %lu value references (every "
                     "variable is a scalar)", (unsigned long)values_count, (unsigned long)count);
        return HEXA_ERROR;
    }
    return HEXA_OK;
}

static const hexa_variable *lookup(hexa_fmu *fmu, const char *function, unsigned vr, int type)
{
    if (vr >= HEXA_VARIABLES) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "no variable has value reference %u", vr);
        return NULL;
    }
    const hexa_variable *v = &hexa_variables[vr];
    if (v->type != type) {
        hexa_fmu_log(fmu, HEXA_ERROR, function,
                     "%s (value reference %u) is a %s variable, not a %s one", v->name, vr,
                     TYPE_NAMES[v->type], TYPE_NAMES[type]);
        return NULL;
    }
    return v;
}

/* The variable to read; in initialisation mode, outputs are computed for the values set so
   far (they are InitialUnknowns). */
static const hexa_variable *readable(hexa_fmu *fmu, const char *function, unsigned vr,
                                     int type)
{
    const hexa_variable *v = lookup(fmu, function, vr, type);
    if (v && fmu->data.phase == HEXA_PHASE_INITIALIZATION && !fmu->data.outputs_current
        && !is_parameter(v) && !is_input(v)
        && initialise(fmu, function, "the outputs cannot be computed: ") != HEXA_OK)
        return NULL;
    return v;
}

/* The variable to write, if this phase lets it be. */
static const hexa_variable *writable(hexa_fmu *fmu, const char *function, unsigned vr,
                                     int type)
{
    const hexa_variable *v = lookup(fmu, function, vr, type);
    if (!v)
        return NULL;
    if (!is_parameter(v) && !is_input(v)) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "%s (value reference %u) is an output: it "
                     "cannot be set", v->name, vr);
        return NULL;
    }
    if (is_parameter(v) && fmu->data.phase == HEXA_PHASE_STEP) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "parameter %s is fixed: setting it after "
                     "initialisation is refused (it keeps its value)", v->name);
        return NULL;
    }
    fmu->data.outputs_current = 0;
    return v;
}

/* Element i of a value array of `kind`, as a double (every value of this FMU fits one). */
static double load(const void *values, hexa_value_kind kind, size_t i)
{
    switch (kind) {
    case HEXA_VALUES_FLOAT64: return ((const double *)values)[i];
    case HEXA_VALUES_INT32: return ((const int32_t *)values)[i];
    case HEXA_VALUES_INT_BOOLEAN: return ((const int *)values)[i] != 0;
    default: return ((const _Bool *)values)[i];
    }
}

static void store(void *values, hexa_value_kind kind, size_t i, double value)
{
    switch (kind) {
    case HEXA_VALUES_FLOAT64: ((double *)values)[i] = value; break;
    case HEXA_VALUES_INT32: ((int32_t *)values)[i] = (int32_t)value; break;
    case HEXA_VALUES_INT_BOOLEAN: ((int *)values)[i] = value != 0.0; break;
    default: ((_Bool *)values)[i] = value != 0.0; break;
    }
}

hexa_status hexa_fmu_get(hexa_fmu *fmu, const char *function, hexa_value_kind kind,
                         const unsigned vr[], size_t count, void *values, size_t values_count)
{
    if (check_call(fmu, function, 0, count, vr, values, values_count) != HEXA_OK)
        return HEXA_ERROR;
    const int type = VALUE_TYPES[kind];
    for (size_t i = 0; i < count; ++i) {
        if (type == HEXA_REAL && vr[i] == fmu->time_reference) {
            store(values, kind, i, fmu->data.time);
            continue;
        }
        const hexa_variable *v = readable(fmu, function, vr[i], type);
        if (!v)
            return HEXA_ERROR;
        store(values, kind, i, type == HEXA_REAL ? *real_cell(&fmu->data, v)
                                                 : (double)*int_cell(&fmu->data, v));
    }
    return HEXA_OK;
}

hexa_status hexa_fmu_set(hexa_fmu *fmu, const char *function, hexa_value_kind kind,
                         const unsigned vr[], size_t count, const void *values,
                         size_t values_count)
{
    if (check_call(fmu, function, 1, count, vr, values, values_count) != HEXA_OK)
        return HEXA_ERROR;
    const int type = VALUE_TYPES[kind];
    for (size_t i = 0; i < count; ++i) {
        if (type == HEXA_REAL && vr[i] == fmu->time_reference) {
            hexa_fmu_log(fmu, HEXA_ERROR, function, "time is the independent variable: it "
                         "cannot be set");
            return HEXA_ERROR;
        }
        const hexa_variable *v = writable(fmu, function, vr[i], type);
        if (!v)
            return HEXA_ERROR;
        const double value = load(values, kind, i);
        if (type == HEXA_REAL)
            *real_cell(&fmu->data, v) = value;
        else
            *int_cell(&fmu->data, v) = (int)value;
    }
    return HEXA_OK;
}

hexa_status hexa_fmu_no_variables(hexa_fmu *fmu, const char *function, int set, size_t count,
                                  const char *type)
{
    if (hexa_fmu_check_phase(fmu, function, set ? SET_PHASES : GET_PHASES) != HEXA_OK)
        return HEXA_ERROR;
    if (count == 0)
        return HEXA_OK;
    hexa_fmu_log(fmu, HEXA_ERROR, function, "this FMU has no %s variables", type);
    return HEXA_ERROR;
}

/* -- FMU states ------------------------------------------------------------------------- */

#define STATE_MAGIC "hexafmu"
#define STATE_VERSION 2u
#define TOKEN_SIZE 40

/* The block's first bytes; the data and the model's bytes (the payload) follow. */
typedef struct {
    char magic[8];
    uint32_t version;
    uint32_t data_size;
    uint64_t model_size;
    char token[TOKEN_SIZE]; /* the instantiation token, NUL-padded */
    uint64_t checksum;      /* FNV-1a (64 bits) of the payload */
} state_header;

/* Every byte of the header is a checked field: no padding to go unnoticed. */
typedef char state_header_has_no_padding[sizeof(state_header) == 72 ? 1 : -1];

size_t hexa_fmu_state_size(void)
{
    return sizeof(state_header) + sizeof(hexa_data) + hexa_model_size();
}

/* FNV-1a, 64 bits: any change of one byte changes the sum (each step is a bijection of the
   running sum), so a state corrupted in one byte is always refused. */
static uint64_t checksum(const unsigned char *bytes, size_t size)
{
    uint64_t sum = 14695981039346656037u;
    for (size_t i = 0; i < size; ++i) {
        sum ^= bytes[i];
        sum *= 1099511628211u;
    }
    return sum;
}

static void expected_token(const hexa_fmu *fmu, char token[TOKEN_SIZE])
{
    memset(token, 0, TOKEN_SIZE);
    strncpy(token, fmu->token, TOKEN_SIZE - 1);
}

/* Why `block` of `size` bytes is no state of this instance's FMU, or NULL if it is one. */
static const char *state_problem(const hexa_fmu *fmu, const unsigned char *block, size_t size)
{
    state_header header;
    if (size != hexa_fmu_state_size())
        return "its size is not that of this FMU's states";
    memcpy(&header, block, sizeof header);
    if (memcmp(header.magic, STATE_MAGIC, sizeof header.magic) != 0)
        return "it is no HexaPlatform FMU state";
    if (header.version != STATE_VERSION)
        return "it has another format version";
    if (header.data_size != sizeof(hexa_data) || header.model_size != hexa_model_size())
        return "its layout is not this build's";
    char token[TOKEN_SIZE];
    expected_token(fmu, token);
    if (memcmp(header.token, token, TOKEN_SIZE) != 0)
        return "it belongs to another FMU (instantiation token)";
    const unsigned char *payload = block + sizeof header;
    if (checksum(payload, size - sizeof header) != header.checksum)
        return "its checksum does not match its contents (it is corrupted)";
    hexa_data data;
    memcpy(&data, payload, sizeof data);
    if (data.phase < HEXA_PHASE_INSTANTIATED || data.phase > HEXA_PHASE_TERMINATED)
        return "its life-cycle phase is invalid";
    if (data.outputs_current != 0 && data.outputs_current != 1)
        return "its outputs flag is out of range";
    /* A state crafted with a right checksum must not lead a step outside the model. */
    return hexa_model_state_problem(payload + sizeof data);
}

hexa_status hexa_fmu_get_state(hexa_fmu *fmu, const char *function, void **state)
{
    if (!state) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "no pointer to store the state in");
        return HEXA_ERROR;
    }
    unsigned char *block = *state ? *state : fmu->allocate(fmu->host, 1, hexa_fmu_state_size());
    if (!block) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "out of memory");
        return HEXA_ERROR;
    }
    state_header header;
    memset(&header, 0, sizeof header);
    memcpy(header.magic, STATE_MAGIC, sizeof header.magic);
    header.version = STATE_VERSION;
    header.data_size = sizeof(hexa_data);
    header.model_size = hexa_model_size();
    expected_token(fmu, header.token);
    unsigned char *payload = block + sizeof header;
    memcpy(payload, &fmu->data, sizeof fmu->data);
    memcpy(payload + sizeof fmu->data, fmu->model, hexa_model_size());
    header.checksum = checksum(payload, sizeof fmu->data + hexa_model_size());
    memcpy(block, &header, sizeof header);
    *state = block;
    return HEXA_OK;
}

hexa_status hexa_fmu_set_state(hexa_fmu *fmu, const char *function, const void *state)
{
    const unsigned char *block = state;
    const char *problem = block ? state_problem(fmu, block, hexa_fmu_state_size())
                                : "it is NULL";
    if (problem) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "cannot restore the state: %s", problem);
        return HEXA_ERROR;
    }
    memcpy(&fmu->data, block + sizeof(state_header), sizeof fmu->data);
    memcpy(fmu->model, block + sizeof(state_header) + sizeof fmu->data, hexa_model_size());
    hexa_fmu_log(fmu, HEXA_OK, function, "state restored (%s, t = %g s)",
                 PHASE_NAMES[fmu->data.phase], fmu->data.time);
    return HEXA_OK;
}

hexa_status hexa_fmu_free_state(hexa_fmu *fmu, const char *function, void **state)
{
    (void)function;
    if (state) {
        fmu->release(fmu->host, *state);
        *state = NULL;
    }
    return HEXA_OK;
}

hexa_status hexa_fmu_serialize_state(hexa_fmu *fmu, const char *function, const void *state,
                                     unsigned char *bytes, size_t size)
{
    if (!state || !bytes || size < hexa_fmu_state_size()) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "need a state and %lu bytes to write it to",
                     (unsigned long)hexa_fmu_state_size());
        return HEXA_ERROR;
    }
    memcpy(bytes, state, hexa_fmu_state_size());
    return HEXA_OK;
}

hexa_status hexa_fmu_deserialize_state(hexa_fmu *fmu, const char *function,
                                       const unsigned char *bytes, size_t size, void **state)
{
    const char *problem = !bytes ? "no bytes" : !state ? "no pointer to store the state in"
                                                       : state_problem(fmu, bytes, size);
    if (problem) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "cannot read the state: %s", problem);
        return HEXA_ERROR;
    }
    void *block = *state ? *state : fmu->allocate(fmu->host, 1, size);
    if (!block) {
        hexa_fmu_log(fmu, HEXA_ERROR, function, "out of memory");
        return HEXA_ERROR;
    }
    memcpy(block, bytes, size);
    *state = block;
    return HEXA_OK;
}
