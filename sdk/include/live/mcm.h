/* LIVE SDK: motion generators (MCMs).
 *
 * A plugin offers MCMs through the factory LIVE_MCM_FACTORY_ID (see entry.h). The host creates
 * one live_mcm instance per character that uses it; the instance runs any number of that
 * character's tasks, each with its own opaque `task_data`.
 *
 * Threads: the host calls a factory from its main thread. It calls one instance, and everything
 * reached through it, from one thread at a time (not always the same thread); different instances
 * may run at the same moment on different threads, so a plugin shares no mutable state between
 * instances without a lock.
 *
 * Real time: evaluate() is called once per running task per frame, for all of the task's bones at
 * once. It must not allocate, block or do I/O; allocate in start_task() instead.
 *
 * Errors: a call that fails returns a live_status other than LIVE_OK and writes why into the
 * caller's live_error. No C++ exception may leave a plugin function.
 */
#ifndef LIVE_MCM_H
#define LIVE_MCM_H

#include "common.h"
#include "host.h"
#include "params.h"
#include "skeleton.h"
#include "task.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_MCM_FACTORY_ID "live.mcm-factory/1"

/* Describes one MCM. Owned by the plugin, constant, valid from the plugin's init() to its
 * deinit(). */
typedef struct live_mcm_descriptor {
  live_version abi_version; /* the SDK the MCM was built with */
  const char* id;           /* the name tasks use ("pose", "playback"): [a-z0-9_.-]+, unique */
  const char* name;         /* for people: "Pose" */
  const char* vendor;
  const char* version;     /* the MCM's own version, "1.2.0" */
  const char* description; /* one sentence */
  uint32_t param_count;
  const live_param_info* params; /* [param_count], ids unique */
} live_mcm_descriptor;

typedef struct live_mcm live_mcm;

/* One MCM instance for one character. The plugin owns the struct; it stays valid until
 * destroy(). Every `task_data` pointer belongs to the plugin and is opaque to the host. */
struct live_mcm {
  const live_mcm_descriptor* descriptor;
  void* mcm_data; /* reserved to the plugin */

  /* Frees the instance. Every task it started has been ended first. */
  void (*destroy)(const live_mcm* mcm);

  /* Returns the instance's extension with this id, or NULL. */
  const void* (*get_extension)(const live_mcm* mcm, const char* extension_id);

  /* Checks that a task could start with these parameters, without starting it: the host calls it
   * when it reads a task file or when the GUI edits a task. Returns LIVE_OK, or
   * LIVE_ERROR_INVALID_PARAMETER with error->param set to the refused parameter. */
  live_status (*validate_task)(const live_mcm* mcm, const live_task_info* task,
                               const live_param_set* params, live_error* error);

  /* START: initialises a task and returns its state in *task_data (may stay NULL). The previous
   * frame's pose is available through live_host::get_previous_pose. On failure *task_data is
   * ignored and the task goes to KILL without an end_task() call. */
  live_status (*start_task)(const live_mcm* mcm, const live_task_info* task,
                            const live_param_set* params, const live_eval_context* context,
                            void** task_data, live_error* error);

  /* RUN (and the START frame): writes one frame of the task into `pose`. Called once per task per
   * frame. A failure ends the task (end_task() with LIVE_END_FAILED). */
  live_status (*evaluate)(const live_mcm* mcm, void* task_data, const live_eval_context* context,
                          live_pose_view* pose, live_error* error);

  /* RUN -> STANDBY and STANDBY -> RUN. The task's time keeps running while in STANDBY; the next
   * evaluate() after resume() gives the time the task has reached. */
  void (*standby)(const live_mcm* mcm, void* task_data, const live_eval_context* context);
  void (*resume)(const live_mcm* mcm, void* task_data, const live_eval_context* context);

  /* KILL: the task is over (a live_end_reason says why); free its task_data. Called exactly once
   * for every task whose start_task() succeeded. */
  void (*end_task)(const live_mcm* mcm, void* task_data, uint32_t reason,
                   const live_eval_context* context);
};

/* MCM extension "live.mcm.full-pose/1" (optional; fetched with live_mcm::get_extension): whether a
 * task's evaluate() writes every rotation of its pose view.
 *
 * Before each evaluate() the host fills the view's rotations with the current pose of the task's
 * bones, so that a bone the generator leaves alone stays where it is. For a task that writes them
 * all, that copy is wasted work; when the task declares it here, the host skips it, and the
 * view's rotations hold unspecified (finite or not) values on entry to evaluate(). The root
 * translation, when the view has one, is filled either way. A host that does not know this
 * extension always fills the view, which is right for every generator, and an instance without
 * it (get_extension returns NULL) is taken to write only some rotations.
 *
 * The struct belongs to the plugin: constant, valid until the instance's destroy(). */
#define LIVE_MCM_FULL_POSE_ID "live.mcm.full-pose/1"

typedef struct live_mcm_full_pose {
  /* True when every successful evaluate() of this task writes all of pose->rotations[0,
   * bone_count). The host calls it once per task, right after start_task() succeeded, on the
   * thread that runs the instance, with the task_data start_task() returned; the answer holds
   * until the task ends. */
  bool (*writes_every_rotation)(const live_mcm* mcm, void* task_data);
} live_mcm_full_pose;

typedef struct live_mcm_factory live_mcm_factory;

/* The factory of the MCMs of one plugin. Owned by the plugin, valid until deinit(). */
struct live_mcm_factory {
  uint32_t (*count)(const live_mcm_factory* factory);

  /* The descriptor at `index` in [0, count), or NULL for an index out of range. */
  const live_mcm_descriptor* (*get_descriptor)(const live_mcm_factory* factory, uint32_t index);

  /* Creates an instance of MCM `mcm_id` for `character`. Returns NULL and writes the reason into
   * `error` when the id is unknown or the character cannot be driven. `host` and `character` are
   * owned by the host and outlive the instance. */
  const live_mcm* (*create)(const live_mcm_factory* factory, const live_host* host,
                            const char* mcm_id, const live_character* character, live_error* error);
};

#ifdef __cplusplus
}
#endif

#endif /* LIVE_MCM_H */
