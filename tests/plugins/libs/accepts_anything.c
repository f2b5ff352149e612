/* A plugin in plain C that follows the ABI to the letter but trusts its parameters: it declares
 * bounds and choices and then accepts any value, of any type, and even no parameter set at all.
 * params.h asks every plugin to check what it receives; the loader cannot see this fault (the
 * declarations are sound), so catching it is the validator's job.
 */
#include <live/live.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ACCEPTS_ANYTHING_MCM_ID "accepts_anything"

static const char* const kStyles[] = {"calm", "brisk"};

static const live_param_info kParams[] = {
    {.id = "speed",
     .name = "Speed",
     .description = "How fast, in metres per second.",
     .type = LIVE_PARAM_FLOAT,
     .unit = "m/s",
     .min_value = 0,
     .max_value = 10,
     .default_value = 1},
    {.id = "style",
     .name = "Style",
     .description = "How it looks.",
     .type = LIVE_PARAM_CHOICE,
     .unit = "",
     .default_text = "calm",
     .choices = kStyles,
     .choice_count = 2},
};

static const live_plugin_descriptor kPluginDescriptor = {
    "org.live.test.accepts-anything", "Accepts anything", "LIVE tests", "1.0.0",
    "Declares parameters and never checks them."};

static const live_mcm_descriptor kMcmDescriptor = {LIVE_ABI_VERSION_INIT,
                                                   ACCEPTS_ANYTHING_MCM_ID,
                                                   "Accepts anything",
                                                   "LIVE tests",
                                                   "1.0.0",
                                                   "Holds its bones at rest, whatever it is told.",
                                                   2,
                                                   kParams};

static void destroy(const live_mcm* mcm) {
  free(mcm->mcm_data);
}

static const void* get_extension(const live_mcm* mcm, const char* extension_id) {
  (void)mcm;
  (void)extension_id;
  return NULL;
}

/* The fault under test: no look at `params` at all. */
static live_status validate_task(const live_mcm* mcm, const live_task_info* task,
                                 const live_param_set* params, live_error* error) {
  (void)mcm;
  (void)task;
  (void)params;
  (void)error;
  return LIVE_OK;
}

static live_status start_task(const live_mcm* mcm, const live_task_info* task,
                              const live_param_set* params, const live_eval_context* context,
                              void** task_data, live_error* error) {
  (void)mcm;
  (void)task;
  (void)params;
  (void)context;
  (void)error;
  if (task_data == NULL) return LIVE_ERROR_INVALID_ARGUMENT;
  *task_data = NULL;
  return LIVE_OK;
}

static live_status evaluate(const live_mcm* mcm, void* task_data, const live_eval_context* context,
                            live_pose_view* pose, live_error* error) {
  (void)mcm;
  (void)task_data;
  (void)context;
  (void)error;
  if (pose == NULL || (pose->bone_count > 0 && pose->rotations == NULL)) {
    return LIVE_ERROR_INVALID_ARGUMENT;
  }
  const live_quat identity = {0.0f, 0.0f, 0.0f, 1.0f};
  for (uint32_t i = 0; i < pose->bone_count; ++i)
    pose->rotations[i] = identity;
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
  if (mcm_id == NULL || strcmp(mcm_id, ACCEPTS_ANYTHING_MCM_ID) != 0) {
    if (error != NULL) snprintf(error->message, sizeof error->message, "no such MCM");
    return NULL;
  }
  live_mcm* mcm = malloc(sizeof *mcm);
  if (mcm == NULL) return NULL;
  const live_mcm instance = {&kMcmDescriptor, mcm,      destroy, get_extension, validate_task,
                             start_task,      evaluate, standby, standby,       end_task};
  *mcm = instance;
  return mcm;
}

static const live_mcm_factory kFactory = {count, get_descriptor, create};

static bool initialised = false;

static bool init(const char* plugin_path) {
  (void)plugin_path;
  initialised = true;
  return true;
}

static void deinit(void) {
  initialised = false;
}

static const void* get_factory(const char* factory_id) {
  if (!initialised || factory_id == NULL) return NULL;
  return strcmp(factory_id, LIVE_MCM_FACTORY_ID) == 0 ? &kFactory : NULL;
}

LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &kPluginDescriptor, init, deinit, get_factory};
