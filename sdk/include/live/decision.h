/* LIVE SDK: decision units, the script languages that turn orders into tasks.
 *
 * An order ("walk to the red box") reaches a decision unit, which runs a script of its language
 * and answers with tasks through a host-provided sink. The host reads script files on the unit's
 * behalf and hands it their text, so a unit needs no file system: scripts run sandboxed.
 *
 * Threads: the host calls a factory and its units from its main thread only.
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

#define LIVE_DECISION_FACTORY_ID "live.decision-factory/1"

/* A task a script asks for. Owned by the unit, valid during the add_task() call. */
typedef struct live_task_request {
  /* The task's name within the order ("walk"), or NULL. The host makes it unique among its
   * tasks: the name itself when free, else name-2, name-3, ... (the order's summary lists the
   * ids given). `after` and kill_task() accept the names of this order's tasks. */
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
  /* Parameters by id; the host checks them against the MCM's declarations and fills defaults.
   * Here the set may be partial and in any order. */
  const live_param_set* params;
} live_task_request;

typedef struct live_task_sink live_task_sink;

/* Where a unit sends what an order decided. Owned by the host, valid during handle_order(). */
struct live_task_sink {
  void* sink_data; /* reserved to the host */
  /* Adds a task; on refusal (an unknown MCM, bone, parameter...) returns an error explaining it,
   * which the unit should report as a diagnostic at the script line that asked. */
  live_status (*add_task)(const live_task_sink* sink, const live_task_request* request,
                          live_error* error);
  /* Kills a task at `time` seconds relative to the order's `now`. */
  live_status (*kill_task)(const live_task_sink* sink, const char* task_id, double time,
                           live_error* error);
};

/* A message about a script, with the place it is about. */
typedef struct live_diagnostic {
  uint32_t level;      /* a live_log_level */
  const char* file;    /* the script's name as given to load_script() */
  uint32_t line;       /* from 1; 0 when unknown */
  uint32_t column;     /* from 1; 0 when unknown */
  const char* message; /* what was expected and what was found */
} live_diagnostic;

typedef struct live_diagnostic_sink live_diagnostic_sink;

/* Owned by the host, valid during the call that receives it; report() copies the diagnostic. */
struct live_diagnostic_sink {
  void* sink_data;
  void (*report)(const live_diagnostic_sink* sink, const live_diagnostic* diagnostic);
};

typedef struct live_decision_descriptor {
  live_version abi_version;
  const char* id; /* "livescript", "lua" */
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

  /* Loads a script (an order library). `source` is `length` bytes of UTF-8, owned by the host and
   * valid during the call. Syntax errors go to `diagnostics` with line and column. */
  live_status (*load_script)(const live_decision_unit* unit, const char* file_name,
                             const char* source, size_t length,
                             const live_diagnostic_sink* diagnostics);

  /* Splits an order into tasks, sent to `tasks`. `now` is the host time the order arrives at.
   * Returns LIVE_ERROR_NOT_FOUND when no loaded script understands the order. The unit bounds the
   * work one order may do and fails with a diagnostic instead of running on. */
  live_status (*handle_order)(const live_decision_unit* unit, const char* order, double now,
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
  /* Returns NULL and fills `error` when the id is unknown. */
  const live_decision_unit* (*create)(const live_decision_factory* factory, const live_host* host,
                                      const char* unit_id, live_error* error);
};

#ifdef __cplusplus
}
#endif

#endif /* LIVE_DECISION_H */
