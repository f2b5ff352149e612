/* A minimal plugin in C with one MCM that holds its bones at rest, built several times with one
 * rule broken per build, so that the broken rule is the only reason the host has to refuse it:
 *
 *   VARIANT_ABI_MAJOR=2     the entry claims another ABI major;
 *   VARIANT_INIT_REFUSES    init() returns false;
 *   VARIANT_HIDDEN_ENTRY    the entry is defined but not exported (no LIVE_EXPORT, hidden
 *                        visibility): a plugin author's likeliest way to lose the symbol.
 *
 * VARIANT_NAME names the build: the plugin id is "org.live.test.<VARIANT_NAME>", the MCM id
 * VARIANT_NAME.
 */
#include <live/live.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef VARIANT_NAME
#error "VARIANT_NAME must name the build"
#endif
#ifndef VARIANT_ABI_MAJOR
#define VARIANT_ABI_MAJOR LIVE_ABI_VERSION_MAJOR
#endif

static const live_plugin_descriptor kPluginDescriptor = {
    "org.live.test." VARIANT_NAME, "Variant " VARIANT_NAME, "LIVE tests", "1.0.0",
    "A minimal plugin with one rule broken on purpose."};

static const live_mcm_descriptor kMcmDescriptor = {
    {VARIANT_ABI_MAJOR, LIVE_ABI_VERSION_MINOR, LIVE_ABI_VERSION_REVISION},
    VARIANT_NAME,
    "Variant",
    "LIVE tests",
    "1.0.0",
    "Leaves its bones where they are.",
    0,
    NULL};

static void destroy(const live_mcm* mcm) {
  free(mcm->mcm_data);
}

static const void* get_extension(const live_mcm* mcm, const char* extension_id) {
  (void)mcm;
  (void)extension_id;
  return NULL;
}

static live_status fail(live_error* error, live_status status, const char* message) {
  if (error != NULL) snprintf(error->message, sizeof error->message, "%s", message);
  return status;
}

static live_status check(const live_task_info* task, const live_param_set* params,
                         live_error* error) {
  if (task == NULL || params == NULL) {
    return fail(error, LIVE_ERROR_INVALID_ARGUMENT, "no task or parameter set was given");
  }
  if (params->count != 0) return fail(error, LIVE_ERROR_INVALID_PARAMETER, "takes no parameters");
  return LIVE_OK;
}

static live_status validate_task(const live_mcm* mcm, const live_task_info* task,
                                 const live_param_set* params, live_error* error) {
  (void)mcm;
  return check(task, params, error);
}

static live_status start_task(const live_mcm* mcm, const live_task_info* task,
                              const live_param_set* params, const live_eval_context* context,
                              void** task_data, live_error* error) {
  (void)mcm;
  (void)context;
  if (task_data == NULL) return LIVE_ERROR_INVALID_ARGUMENT;
  *task_data = NULL;
  return check(task, params, error);
}

static live_status evaluate(const live_mcm* mcm, void* task_data, const live_eval_context* context,
                            live_pose_view* pose, live_error* error) {
  (void)mcm;
  (void)task_data;
  (void)context;
  (void)pose;
  (void)error;
  return LIVE_OK;
}

static void no_op(const live_mcm* mcm, void* task_data, const live_eval_context* context) {
  (void)mcm;
  (void)task_data;
  (void)context;
}

static void end_task(const live_mcm* mcm, void* task_data, uint32_t reason,
                     const live_eval_context* context) {
  (void)mcm;
  (void)task_data;
  (void)reason;
  (void)context;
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
  (void)character;
  if (mcm_id == NULL || strcmp(mcm_id, VARIANT_NAME) != 0) {
    fail(error, LIVE_ERROR_NOT_FOUND, "this plugin has no such MCM");
    return NULL;
  }
  live_mcm* mcm = malloc(sizeof *mcm);
  if (mcm == NULL) return NULL;
  const live_mcm instance = {&kMcmDescriptor, NULL,     destroy, get_extension, validate_task,
                             start_task,      evaluate, no_op,   no_op,         end_task};
  *mcm = instance;
  mcm->mcm_data = mcm;
  return mcm;
}

static const live_mcm_factory kFactory = {count, get_descriptor, create};

static bool initialised = false;

static bool init(const char* plugin_path) {
  (void)plugin_path;
#ifdef VARIANT_INIT_REFUSES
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
  if (!initialised || factory_id == NULL) return NULL;
  return strcmp(factory_id, LIVE_MCM_FACTORY_ID) == 0 ? &kFactory : NULL;
}

#ifdef VARIANT_HIDDEN_ENTRY
/* What LIVE_DEFINE_ENTRY would give, minus LIVE_EXPORT. Another function is exported instead,
 * so that a test can tell "exports the wrong symbol" from "exports nothing at all". */
LIVE_EXPORT int live_test_not_an_entry(void) {
  return 0;
}
const live_entry live_plugin_entry = {
#else
LIVE_DEFINE_ENTRY = {
#endif
    {VARIANT_ABI_MAJOR, LIVE_ABI_VERSION_MINOR, LIVE_ABI_VERSION_REVISION},
    &kPluginDescriptor,
    init,
    deinit,
    get_factory};
