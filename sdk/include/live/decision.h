/* LIVE SDK: decision units, the script languages that turn orders into tasks.
 *
 * An order ("walk to the red box") reaches a decision unit, which runs a script of its language
 * and answers with tasks through a host-provided sink. The host reads script files on the unit's
 * behalf and hands it their text, so a unit needs no file system: scripts run sandboxed.
 * The SDK's C++ layer (live/cpp/decision.hpp) turns all of this into one small class.
 *
 * Threads: the host calls a factory and its units from its main thread only, one call at a time.
 *
 * The contract, rule by rule (the validator, `live plugin validate`, checks the ones marked *):
 *
 * Scripts
 *  - When the host creates a unit it loads the unit's own order library, the file
 *    `<folder of the plugin library>/scripts/orders.<file_extension>`, when that file exists; a
 *    library that fails to load fails the creation. `live run --script F` loads more, after it.
 *  - * A script that loads returns LIVE_OK; one that does not returns another status with at least
 *    one LIVE_LOG_ERROR diagnostic, and changes nothing (the orders loaded before stay). An empty
 *    script may do either. A unit without scripts refuses every script, with a diagnostic.
 *
 * Orders
 *  - * The host hands an order as written (live_order.text: the user's bytes, with their case,
 *    line breaks and punctuation) and its normalised form beside it (live_order.normalized:
 *    trimmed, ASCII letters in lower case, each run of white space one space, final '.' and '!'
 *    dropped; live::sdk::normalize_order). Match patterns against the normalised form, so that
 *    "Walk to the  Red Box." is "walk to the red box"; read values (a bone name, a choice such as
 *    "ZYX", JSON with its line numbers) from the text as written.
 *  - * handle_order returns LIVE_OK when the order ran (with or without tasks),
 *    LIVE_ERROR_NOT_FOUND when nothing the unit knows understands it (an empty order included),
 *    and any other status when it failed. A failure has a reason: at least one LIVE_LOG_ERROR
 *    diagnostic before returning. The host shows the first error diagnostic, with its place, as
 *    the order's error; it logs the others.
 *  - LIVE_ERROR_NOT_FOUND, and only it, makes the host try the order as several: it splits the
 *    text at " and " and ", then " (found in the normalised form; each part keeps its written
 *    text) and runs the parts in turn, each when the finite tasks of the one before have ended.
 *    So a unit that cannot match "go to the chair and sit down" as a whole answers NOT_FOUND,
 *    not an error about an object named "chair and sit down".
 *  - When handle_order fails, the host kills every task the order had added, at `now`: nothing
 *    half-done runs.
 *  - * The unit bounds the work one order may do and fails with a diagnostic instead of running
 *    on; the validator sends an empty order, an unknown one and one of 100 KB.
 *  - * order_count()/get_order() list what the unit understands: get_order(i) is non-NULL and
 *    non-empty for every i < order_count(), NULL from order_count() on. A pattern writes
 *    placeholders in angle brackets, each standing for a scene object's name ("walk to
 *    <object>"): the validator fills them with a scene object, and expects the order to run.
 *
 * Tasks
 *  - * add_task() checks a request as a task file's task is checked: the MCM must be loaded, the
 *    bones must be the character's, and each parameter is converted to the type its MCM declares
 *    (a whole FLOAT to an INT, a STRING to a CHOICE or to a one-entry STRING_LIST, ...), bounds
 *    checked, defaults filled. A refusal returns a status and a message, which the unit should
 *    report as an error diagnostic at the place that asked for the task, and fail the order. The
 *    message is truncated to LIVE_ERROR_MESSAGE_CAPACITY bytes; the host keeps the whole of it and
 *    shows that when a diagnostic repeats the truncated text.
 *  - A request whose id is NULL or empty is named after its MCM; two tasks of one order with the
 *    same name are refused (the second). The host makes names unique among the session's tasks
 *    (walk, walk-2, ...), and the order's summary lists the ids it gave.
 *  - Times are relative: to the order's `now`, or to the end of the task named by `after`.
 *
 * Diagnostics
 *  - `file` is the script's name as given to load_script(); NULL or "" when the place is in the
 *    order itself: `line` and `column` then count in live_order.text (from 1; columns in code
 *    points). An unknown object is the order's fault, not the script's: name it with the scene's
 *    objects and the closest one (live::sdk::unknown_object_message), without a script place.
 */
#ifndef LIVE_DECISION_H
#define LIVE_DECISION_H

#include "common.h"
#include "host.h"
#include "params.h"
#include "task.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Revision 2: handle_order() takes a live_order (the order as written and normalised). A plugin
 * that offers only "live.decision-factory/1" is skipped with a line asking for a rebuild. */
#define LIVE_DECISION_FACTORY_ID "live.decision-factory/2"

/* A task a script asks for. Owned by the unit, valid during the add_task() call. */
typedef struct live_task_request {
  /* The task's name within the order ("walk"), or NULL (or "") for the MCM's id. The host makes
   * it unique among its tasks: the name itself when free, else name-2, name-3, ... (the order's
   * summary lists the ids given). `after` and kill_task() accept the names of this order's
   * tasks. */
  const char* id;
  const char* mcm;          /* an MCM id */
  const char* character;    /* a character name; NULL for the first character */
  const char* const* bones; /* bone or group names */
  uint32_t bone_count;
  double start;      /* seconds, relative to the order's `now` */
  double end;        /* seconds, relative; HUGE_VAL when open */
  const char* after; /* the name of a task of this order (or the id of any task) this one
                        starts after, or NULL. `start` and `end` are then relative to that
                        task's end; a negative `start` overlaps it (for a cross-fade). */
  uint32_t priority; /* a live_priority */
  live_weight_function weight;
  double fade_in;
  double fade_out;
  /* Parameters by id, typed by what the script wrote; the host converts each to the type the
   * MCM declares, checks it and fills defaults. Here the set may be partial and in any order. */
  const live_param_set* params;
} live_task_request;

typedef struct live_task_sink live_task_sink;

/* Where a unit sends what an order decided. Owned by the host, valid during handle_order(). */
struct live_task_sink {
  void* sink_data; /* reserved to the host */
  /* Adds a task; on refusal (an unknown MCM, bone, parameter...) returns an error explaining it,
   * which the unit should report as a diagnostic at the place that asked. */
  live_status (*add_task)(const live_task_sink* sink, const live_task_request* request,
                          live_error* error);
  /* Kills a task at `time` seconds (>= 0) relative to the order's `now`. */
  live_status (*kill_task)(const live_task_sink* sink, const char* task_id, double time,
                           live_error* error);
};

/* A message about a script or an order, with the place it is about. */
typedef struct live_diagnostic {
  uint32_t level;      /* a live_log_level */
  const char* file;    /* the script's name as given to load_script(); NULL or "": the order */
  uint32_t line;       /* from 1; 0 when unknown */
  uint32_t column;     /* from 1, in code points; 0 when unknown */
  const char* message; /* what was expected and what was found */
} live_diagnostic;

typedef struct live_diagnostic_sink live_diagnostic_sink;

/* Owned by the host, valid during the call that receives it; report() copies the diagnostic. */
struct live_diagnostic_sink {
  void* sink_data;
  void (*report)(const live_diagnostic_sink* sink, const live_diagnostic* diagnostic);
};

/* An order, as the host hands it to handle_order(). Owned by the host, valid during the call. */
typedef struct live_order {
  /* sizeof(live_order) as the host knows it: fields added later lie beyond it in older hosts. */
  size_t struct_size;
  const char* text; /* as written: UTF-8, `length` bytes, then a NUL */
  size_t length;
  const char* normalized; /* for pattern matching (see the contract above), then a NUL */
  size_t normalized_length;
  double now; /* the host time the order arrives at, seconds */
} live_order;

typedef struct live_decision_descriptor {
  live_version abi_version;
  const char* id; /* "livescript", "lua": what `live run --decision` names */
  const char* name;
  const char* vendor;
  const char* version;
  const char* description;
  const char* file_extension; /* of its scripts, without the dot: "lua" */
} live_decision_descriptor;

typedef struct live_decision_unit live_decision_unit;

/* A decision unit instance. Owned by the plugin until destroy(). */
struct live_decision_unit {
  const live_decision_descriptor* descriptor;
  void* unit_data;

  void (*destroy)(const live_decision_unit* unit);
  const void* (*get_extension)(const live_decision_unit* unit, const char* extension_id);

  /* Loads a script (an order library). `source` is `length` bytes of UTF-8 (never NULL), owned
   * by the host and valid during the call. Syntax errors go to `diagnostics` with line and
   * column. */
  live_status (*load_script)(const live_decision_unit* unit, const char* file_name,
                             const char* source, size_t length,
                             const live_diagnostic_sink* diagnostics);

  /* Splits an order into tasks, sent to `tasks`: LIVE_OK, LIVE_ERROR_NOT_FOUND when nothing the
   * unit knows understands it, or a failure explained by an error diagnostic. */
  live_status (*handle_order)(const live_decision_unit* unit, const live_order* order,
                              const live_task_sink* tasks, const live_diagnostic_sink* diagnostics);

  /* The orders the loaded scripts understand, as patterns with their placeholders
   * ("walk to <object>"), for `live orders` and the GUI. The string is owned by the unit and valid
   * until the next load_script() or destroy(). */
  uint32_t (*order_count)(const live_decision_unit* unit);
  const char* (*get_order)(const live_decision_unit* unit, uint32_t index);
};

typedef struct live_decision_factory live_decision_factory;

struct live_decision_factory {
  uint32_t (*count)(const live_decision_factory* factory);
  const live_decision_descriptor* (*get_descriptor)(const live_decision_factory* factory,
                                                    uint32_t index);
  /* Returns NULL and fills `error` (a message, always) when the id is unknown or the unit cannot
   * be made. `host` stays valid until the unit is destroyed. */
  const live_decision_unit* (*create)(const live_decision_factory* factory, const live_host* host,
                                      const char* unit_id, live_error* error);
};

#ifdef __cplusplus
}
#endif

#endif /* LIVE_DECISION_H */
