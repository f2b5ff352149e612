/* A complete plugin in plain C, without the SDK's C++ layer: it proves that the ABI is usable
 * from C alone and that a C plugin can follow every rule the validator checks.
 *
 * Its one MCM holds the task's bones at a rotation of `angle_deg` about one axis (`axis`),
 * mirrored when `mirror` is set. Every parameter set is checked against the declarations before
 * anything else happens, and a refusal names the parameter.
 *
 * The same file is built once more per rule the tests need broken (see CMakeLists.txt), so that
 * the broken rule is the only thing that differs from a sound plugin:
 *
 *   C_PLUGIN_TRUSTS_PARAMETERS  declares its parameters and then accepts any set, of any shape;
 *   C_PLUGIN_ABI_MAJOR=2        the entry claims another ABI major;
 *   C_PLUGIN_INIT_REFUSES       init() returns false;
 *   C_PLUGIN_FAULT_IN_INIT=F    init() faults: F is 1 (SIGSEGV), 2 (abort), 3 (exit(3)) or 4 (never
 *                               returns); C_PLUGIN_FAULT_IN_FACTORY=F does the same in
 *                               get_factory(), C_PLUGIN_FAULT_IN_CONSTRUCTOR=F in a constructor
 *                               of the library, run by the system loader;
 *   C_PLUGIN_HIDDEN_ENTRY       the entry is defined but not exported (no LIVE_EXPORT, hidden
 *                               visibility): a plugin author's likeliest way to lose the symbol.
 *
 * C_PLUGIN_NAME names the build: it is the MCM's id; C_PLUGIN_ID is the plugin's id and
 * C_PLUGIN_TITLE its name for people.
 */
#include <live/live.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef C_PLUGIN_NAME
#define C_PLUGIN_NAME "good_c"
#endif
#ifndef C_PLUGIN_ID
#define C_PLUGIN_ID "org.live.test.good-c"
#endif
#ifndef C_PLUGIN_TITLE
#define C_PLUGIN_TITLE "Good C"
#endif
#ifndef C_PLUGIN_ABI_MAJOR
#define C_PLUGIN_ABI_MAJOR LIVE_ABI_VERSION_MAJOR
#endif

static const char* const kAxes[] = {"x", "y", "z"};

enum { kAngle, kAxis, kMirror, kParamCount };

static const live_param_info kParams[kParamCount] = {
    [kAngle] = {.id = "angle_deg",
                .name = "Angle",
                .description = "The rotation about the axis, in degrees.",
                .type = LIVE_PARAM_FLOAT,
                .unit = "deg",
                .min_value = -180,
                .max_value = 180,
                .default_value = 0},
    [kAxis] = {.id = "axis",
               .name = "Axis",
               .description = "The axis of the bones' frames to rotate about.",
               .type = LIVE_PARAM_CHOICE,
               .unit = "",
               .default_text = "y",
               .choices = kAxes,
               .choice_count = 3},
    [kMirror] = {.id = "mirror",
                 .name = "Mirror",
                 .description = "Rotates the other way.",
                 .type = LIVE_PARAM_BOOL,
                 .unit = "",
                 .max_value = 1,
                 .default_value = 0},
};

static const live_plugin_descriptor kPluginDescriptor = {
    C_PLUGIN_ID, C_PLUGIN_TITLE, "LIVE tests", "1.0.0",
    "A plugin written in plain C (good_c.c says which rule a build breaks, if any)."};

static const live_mcm_descriptor kMcmDescriptor = {
    {C_PLUGIN_ABI_MAJOR, LIVE_ABI_VERSION_MINOR, LIVE_ABI_VERSION_REVISION},
    C_PLUGIN_NAME,
    "Good C",
    "LIVE tests",
    "1.0.0",
    "Holds the task's bones at a rotation about one axis.",
    kParamCount,
    kParams};

/* Writes a failure into the caller's record (which may be NULL) and returns `status`. */
static live_status fail(live_error* error, live_status status, const char* param,
                        const char* format, ...) {
  if (error != NULL) {
    va_list args;
    va_start(args, format);
    vsnprintf(error->message, sizeof error->message, format, args);
    va_end(args);
    snprintf(error->param, sizeof error->param, "%s", param != NULL ? param : "");
  }
  return status;
}

/* The values of a set that passed check_params(). */
typedef struct good_values {
  double angle_deg;
  int axis; /* index in kAxes */
  int mirror;
} good_values;

static live_status check_params(const live_param_set* set, good_values* out, live_error* error) {
#ifdef C_PLUGIN_TRUSTS_PARAMETERS
  /* The fault on purpose: nothing is checked, and the values are the declared defaults. */
  (void)set;
  (void)error;
  if (out != NULL) {
    out->angle_deg = kParams[kAngle].default_value;
    out->axis = 1;
    out->mirror = 0;
  }
  return LIVE_OK;
#else
  if (set == NULL || (set->count > 0 && set->values == NULL)) {
    return fail(error, LIVE_ERROR_INVALID_ARGUMENT, NULL, "no parameter set was given");
  }
  if (set->count != kParamCount) {
    return fail(error, LIVE_ERROR_INVALID_PARAMETER, NULL, "expected %d parameter values, found %u",
                kParamCount, (unsigned)set->count);
  }
  for (int i = 0; i < kParamCount; ++i) {
    const live_param_value* value = &set->values[i];
    const char* id = kParams[i].id;
    if (value->id == NULL || strcmp(value->id, id) != 0) {
      return fail(error, LIVE_ERROR_INVALID_PARAMETER, id, "expected the value of '%s' here", id);
    }
    if (value->type != kParams[i].type) {
      return fail(error, LIVE_ERROR_INVALID_PARAMETER, id, "the value has another type (%u)",
                  (unsigned)value->type);
    }
  }
  const double angle = set->values[kAngle].number;
  if (!isfinite(angle) || angle < kParams[kAngle].min_value || angle > kParams[kAngle].max_value) {
    return fail(error, LIVE_ERROR_INVALID_PARAMETER, "angle_deg",
                "expected a value in [-180, 180] deg, found %g", angle);
  }
  const char* axis = set->values[kAxis].text;
  int axis_index = -1;
  for (int c = 0; c < 3 && axis != NULL; ++c) {
    if (strcmp(axis, kAxes[c]) == 0) axis_index = c;
  }
  if (axis_index < 0) {
    return fail(error, LIVE_ERROR_INVALID_PARAMETER, "axis", "expected one of x, y, z, found '%s'",
                axis != NULL ? axis : "(null)");
  }
  const double mirror = set->values[kMirror].number;
  if (mirror != 0.0 && mirror != 1.0) {
    return fail(error, LIVE_ERROR_INVALID_PARAMETER, "mirror", "expected true or false, found %g",
                mirror);
  }
  if (out != NULL) {
    out->angle_deg = angle;
    out->axis = axis_index;
    out->mirror = mirror != 0.0;
  }
  return LIVE_OK;
#endif
}

static live_status check_task(const live_task_info* task, live_error* error) {
  if (task == NULL || (task->bone_count > 0 && task->bones == NULL)) {
    return fail(error, LIVE_ERROR_INVALID_ARGUMENT, NULL, "no task was given");
  }
  return LIVE_OK;
}

static void destroy(const live_mcm* mcm) {
  free(mcm->mcm_data);
}

static const void* get_extension(const live_mcm* mcm, const char* extension_id) {
  (void)mcm;
  (void)extension_id;
  return NULL;
}

static live_status validate_task(const live_mcm* mcm, const live_task_info* task,
                                 const live_param_set* params, live_error* error) {
  (void)mcm;
  const live_status status = check_task(task, error);
  return status != LIVE_OK ? status : check_params(params, NULL, error);
}

static live_status start_task(const live_mcm* mcm, const live_task_info* task,
                              const live_param_set* params, const live_eval_context* context,
                              void** task_data, live_error* error) {
  (void)mcm;
  if (context == NULL || task_data == NULL) {
    return fail(error, LIVE_ERROR_INVALID_ARGUMENT, NULL, "no context or task_data");
  }
  good_values values = {0.0, 0, 0};
  live_status status = check_task(task, error);
  if (status == LIVE_OK) status = check_params(params, &values, error);
  if (status != LIVE_OK) return status;
  /* The rotation is computed here, once, so that evaluate() only copies it. */
  live_quat* rotation = malloc(sizeof *rotation);
  if (rotation == NULL) return fail(error, LIVE_ERROR_FAILED, NULL, "out of memory");
  const double sign = values.mirror ? -1.0 : 1.0;
  const double half = 0.5 * sign * values.angle_deg * 3.14159265358979323846 / 180.0;
  const float s = (float)sin(half);
  *rotation = (live_quat){values.axis == 0 ? s : 0.0f, values.axis == 1 ? s : 0.0f,
                          values.axis == 2 ? s : 0.0f, (float)cos(half)};
  *task_data = rotation;
  return LIVE_OK;
}

static live_status evaluate(const live_mcm* mcm, void* task_data, const live_eval_context* context,
                            live_pose_view* pose, live_error* error) {
  (void)mcm;
  if (task_data == NULL || context == NULL || pose == NULL ||
      (pose->bone_count > 0 && pose->rotations == NULL)) {
    return fail(error, LIVE_ERROR_INVALID_ARGUMENT, NULL, "no task, context or pose");
  }
  const live_quat rotation = *(const live_quat*)task_data;
  for (uint32_t i = 0; i < pose->bone_count; ++i)
    pose->rotations[i] = rotation;
  return LIVE_OK;
}

static void standby(const live_mcm* mcm, void* task_data, const live_eval_context* context) {
  (void)mcm;
  (void)task_data;
  (void)context;
}

static void end_task(const live_mcm* mcm, void* task_data, uint32_t reason,
                     const live_eval_context* context) {
  (void)mcm;
  (void)reason;
  (void)context;
  free(task_data);
}

static uint32_t count(const live_mcm_factory* factory) {
  (void)factory;
  return 1;
}

static const live_mcm_descriptor* get_descriptor(const live_mcm_factory* factory, uint32_t index) {
  (void)factory;
  return index == 0 ? &kMcmDescriptor : NULL;
}

static const live_mcm* create(const live_mcm_factory* factory, const live_host* host,
                              const char* mcm_id, const live_character* character,
                              live_error* error) {
  (void)factory;
  (void)host;
  if (mcm_id == NULL || character == NULL || character->skeleton == NULL) {
    fail(error, LIVE_ERROR_INVALID_ARGUMENT, NULL, "no MCM id or character was given");
    return NULL;
  }
  if (strcmp(mcm_id, C_PLUGIN_NAME) != 0) {
    fail(error, LIVE_ERROR_NOT_FOUND, NULL, "this plugin has no MCM '%s'", mcm_id);
    return NULL;
  }
  live_mcm* mcm = malloc(sizeof *mcm);
  if (mcm == NULL) {
    fail(error, LIVE_ERROR_FAILED, NULL, "out of memory");
    return NULL;
  }
  const live_mcm instance = {&kMcmDescriptor, mcm,      destroy, get_extension, validate_task,
                             start_task,      evaluate, standby, standby,       end_task};
  *mcm = instance;
  return mcm;
}

static const live_mcm_factory kFactory = {count, get_descriptor, create};

/* The factory is offered only between init() and deinit(), as entry.h asks. */
static bool initialised = false;

#if defined(C_PLUGIN_FAULT_IN_INIT) || defined(C_PLUGIN_FAULT_IN_FACTORY) || \
    defined(C_PLUGIN_FAULT_IN_CONSTRUCTOR)
#include <unistd.h>
/* The faults a researcher's plugin commits most: a wild pointer, a failed assertion, an exit()
 * left in from a command-line tool, an endless loop (here a sleep, so that a hung plugin does not
 * slow the tests beside it while it waits for the host's time-out). */
static void fault(int kind) {
  switch (kind) {
    case 1: {
      /* A volatile address in the never-mapped first page, not a null pointer: UBSan would abort
       * on that first, and the compiler may turn it into a trap. */
      volatile size_t address = 16;
      *(volatile int*)address = 1;
      break;
    }
    case 2:
      abort();
    case 3:
      exit(3);
    default:
      for (;;)
        sleep(3600);
  }
}
#endif

#ifdef C_PLUGIN_FAULT_IN_CONSTRUCTOR
__attribute__((constructor)) static void construct(void) {
  fault(C_PLUGIN_FAULT_IN_CONSTRUCTOR);
}
#endif

static bool init(const char* plugin_path) {
  (void)plugin_path;
#ifdef C_PLUGIN_FAULT_IN_INIT
  fault(C_PLUGIN_FAULT_IN_INIT);
#endif
#ifdef C_PLUGIN_INIT_REFUSES
  return false;
#else
  initialised = true;
  return true;
#endif
}

static void deinit(void) {
  initialised = false;
}

static const void* get_factory(const char* factory_id) {
#ifdef C_PLUGIN_FAULT_IN_FACTORY
  fault(C_PLUGIN_FAULT_IN_FACTORY);
#endif
  if (!initialised || factory_id == NULL) return NULL;
  return strcmp(factory_id, LIVE_MCM_FACTORY_ID) == 0 ? &kFactory : NULL;
}

#ifdef C_PLUGIN_HIDDEN_ENTRY
/* What LIVE_DEFINE_ENTRY would give, minus LIVE_EXPORT. Another function is exported instead,
 * so that a test can tell "exports the wrong symbol" from "exports nothing at all". */
LIVE_EXPORT int live_test_not_an_entry(void) {
  return 0;
}
const live_entry live_plugin_entry = {
#else
LIVE_DEFINE_ENTRY = {
#endif
    {C_PLUGIN_ABI_MAJOR, LIVE_ABI_VERSION_MINOR, LIVE_ABI_VERSION_REVISION},
    &kPluginDescriptor,
    init,
    deinit,
    get_factory};
