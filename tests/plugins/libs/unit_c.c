/* A decision unit in plain C, without the SDK's C++ layer: it proves that the unit ABI is usable
 * from C alone, and that a C unit can follow every rule the validator checks.
 *
 * It knows one order, "nod", answered with a pose task on the Head. It loads no scripts.
 *
 * The same file is built once more per rule the tests need broken (see CMakeLists.txt), so that
 * the broken rule is the only thing that differs from a sound unit:
 *
 *   UNIT_CREATE_NULL_SILENTLY  create() returns NULL and says nothing;
 *   UNIT_ORDER_COUNT_LIES      order_count() says 5 and get_order() gives NULL;
 *   UNIT_ABORT_IN_ORDER        handle_order() calls abort() on the order it knows;
 *   UNIT_HANG_IN_ORDER         handle_order() never returns for an order it does not know;
 *   UNIT_FAILS_SILENTLY        handle_order() fails an unknown order without a diagnostic;
 *   UNIT_IGNORES_REFUSALS      asks for a task of an MCM nobody has, and answers LIVE_OK anyway;
 *   UNIT_ACCEPTS_ANY_SCRIPT    load_script() takes any bytes;
 *   UNIT_ECHOES_ORDERS         every order is repeated whole in an info diagnostic;
 *   UNIT_RETIRED_FACTORY       offers its factory under the retired id live.decision-factory/1.
 *
 * UNIT_NAME names the build: it is the unit's id; UNIT_PLUGIN_ID is the plugin's id.
 */
#define _POSIX_C_SOURCE 200809L

#include <live/live.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifndef UNIT_NAME
#define UNIT_NAME "good_unit_c"
#endif
#ifndef UNIT_PLUGIN_ID
#define UNIT_PLUGIN_ID "org.live.test.good-unit-c"
#endif

#ifdef UNIT_IGNORES_REFUSALS
#define UNIT_MCM "no_such_mcm"
#else
#define UNIT_MCM "pose"
#endif

static const live_decision_descriptor descriptor = {
    LIVE_ABI_VERSION_INIT,      UNIT_NAME, "Unit in C (" UNIT_NAME ")", "LIVE tests", "1.0.0",
    "Knows the order \"nod\".", ""};

static void report(const live_diagnostic_sink* sink, uint32_t level, const char* message) {
  live_diagnostic diagnostic;
  if (sink == NULL || sink->report == NULL) return;
  diagnostic.level = level;
  diagnostic.file = NULL; /* about the order itself */
  diagnostic.line = 0;
  diagnostic.column = 0;
  diagnostic.message = message;
  sink->report(sink, &diagnostic);
}

static void unit_destroy(const live_decision_unit* unit) {
  free((void*)unit);
}

static const void* unit_get_extension(const live_decision_unit* unit, const char* id) {
  (void)unit;
  (void)id;
  return NULL;
}

static live_status unit_load_script(const live_decision_unit* unit, const char* file_name,
                                    const char* source, size_t length,
                                    const live_diagnostic_sink* diagnostics) {
  (void)unit;
  (void)file_name;
  (void)source;
  (void)length;
#ifdef UNIT_ACCEPTS_ANY_SCRIPT
  (void)diagnostics;
  return LIVE_OK;
#else
  report(diagnostics, LIVE_LOG_ERROR, "this unit loads no scripts");
  return LIVE_ERROR_FAILED;
#endif
}

static live_status nod(const live_task_sink* tasks, const live_diagnostic_sink* diagnostics) {
  static const char* const bones[] = {"Head"};
  static const double euler[] = {15, 0, 0};
  live_param_value value;
  live_param_set params;
  live_task_request request;
  live_error error;
  live_status status;
  memset(&value, 0, sizeof value);
  value.id = "euler_deg";
  value.type = LIVE_PARAM_FLOAT_ARRAY;
  value.numbers = euler;
  value.number_count = 3;
  params.count = 1;
  params.values = &value;
  memset(&request, 0, sizeof request);
  request.id = "nod";
  request.mcm = UNIT_MCM;
  request.bones = bones;
  request.bone_count = 1;
  request.end = 1.0;
  request.weight.shape = LIVE_WEIGHT_CONSTANT;
  request.weight.value = 1.0;
  request.params = &params;
  memset(&error, 0, sizeof error);
  status = tasks->add_task(tasks, &request, &error);
#ifdef UNIT_IGNORES_REFUSALS
  (void)status;
  (void)diagnostics;
  return LIVE_OK;
#else
  if (status != LIVE_OK) {
    report(diagnostics, LIVE_LOG_ERROR, error.message);
    return LIVE_ERROR_FAILED;
  }
  return LIVE_OK;
#endif
}

static live_status unit_handle_order(const live_decision_unit* unit, const live_order* order,
                                     const live_task_sink* tasks,
                                     const live_diagnostic_sink* diagnostics) {
  (void)unit;
  if (order == NULL || order->struct_size < sizeof(live_order) || tasks == NULL) {
    report(diagnostics, LIVE_LOG_ERROR, "no order or no task sink was given");
    return LIVE_ERROR_INVALID_ARGUMENT;
  }
#ifdef UNIT_ECHOES_ORDERS
  report(diagnostics, LIVE_LOG_INFO, order->text);
#endif
  if (strcmp(order->normalized, "nod") == 0) {
#ifdef UNIT_ABORT_IN_ORDER
    abort();
#endif
    return nod(tasks, diagnostics);
  }
#ifdef UNIT_HANG_IN_ORDER
  /* Sleeping, not spinning: a hung unit waiting for its timeout should not slow the tests that
   * run beside it on a small machine. */
  for (;;) {
    const struct timespec hour = {3600, 0};
    nanosleep(&hour, NULL);
  }
#endif
#ifdef UNIT_FAILS_SILENTLY
  return LIVE_ERROR_FAILED;
#else
  return LIVE_ERROR_NOT_FOUND;
#endif
}

static uint32_t unit_order_count(const live_decision_unit* unit) {
  (void)unit;
#ifdef UNIT_ORDER_COUNT_LIES
  return 5;
#else
  return 1;
#endif
}

static const char* unit_get_order(const live_decision_unit* unit, uint32_t index) {
  (void)unit;
#ifdef UNIT_ORDER_COUNT_LIES
  (void)index;
  return NULL;
#else
  return index == 0 ? "nod" : NULL;
#endif
}

static uint32_t factory_count(const live_decision_factory* factory) {
  (void)factory;
  return 1;
}

static const live_decision_descriptor* factory_get_descriptor(const live_decision_factory* factory,
                                                              uint32_t index) {
  (void)factory;
  return index == 0 ? &descriptor : NULL;
}

static const live_decision_unit* factory_create(const live_decision_factory* factory,
                                                const live_host* host, const char* unit_id,
                                                live_error* error) {
  live_decision_unit* unit;
  (void)factory;
  (void)host;
  if (unit_id == NULL || strcmp(unit_id, UNIT_NAME) != 0) {
    if (error != NULL) snprintf(error->message, sizeof error->message, "no unit '%s'", unit_id);
    return NULL;
  }
#ifdef UNIT_CREATE_NULL_SILENTLY
  return NULL;
#endif
  unit = (live_decision_unit*)calloc(1, sizeof *unit);
  if (unit == NULL) {
    if (error != NULL) snprintf(error->message, sizeof error->message, "out of memory");
    return NULL;
  }
  unit->descriptor = &descriptor;
  unit->destroy = unit_destroy;
  unit->get_extension = unit_get_extension;
  unit->load_script = unit_load_script;
  unit->handle_order = unit_handle_order;
  unit->order_count = unit_order_count;
  unit->get_order = unit_get_order;
  return unit;
}

static const live_decision_factory factory = {factory_count, factory_get_descriptor,
                                              factory_create};

static const live_plugin_descriptor plugin_descriptor = {UNIT_PLUGIN_ID, "Unit in C", "LIVE tests",
                                                         "1.0.0", "A decision unit in plain C."};

static bool initialised = false;

static bool plugin_init(const char* path) {
  (void)path;
  initialised = true;
  return true;
}

static void plugin_deinit(void) {
  initialised = false;
}

static const void* plugin_get_factory(const char* id) {
#ifdef UNIT_RETIRED_FACTORY
  const char* offered = "live.decision-factory/1";
#else
  const char* offered = LIVE_DECISION_FACTORY_ID;
#endif
  if (!initialised || id == NULL) return NULL;
  return strcmp(id, offered) == 0 ? &factory : NULL;
}

LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &plugin_descriptor, plugin_init, plugin_deinit,
                     plugin_get_factory};
