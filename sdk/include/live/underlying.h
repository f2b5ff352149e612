/* LIVE SDK host extension "live.host.underlying-pose/1": for a task, the pose its bones would
 * have if the task did not exist, that is the blend of every other task on those bones (with the
 * host's usual priorities, weights and fades; a bone no other task drives gives its fallback:
 * the rest rotation, or the root's last pose). A generator that follows the rest of the motion
 * rather than replacing it uses it: dynamics pulling its bones towards the keyframed motion under
 * them, a layer adding an offset to what the other tasks do.
 *
 * It costs the host a second blend per frame for each task that asks, so it is off until a task
 * asks for it with track(). The pose read in a frame is the one of the previous frame (the host
 * blends after every generator has run), like live_host::get_previous_pose. A task that the
 * tracking task hides on every bone is not put in STANDBY while its output feeds the underlying
 * pose: it stays in RUN and its generator is evaluated, so the underlying pose keeps moving.
 *
 * Get it with host->get_extension(host, LIVE_HOST_UNDERLYING_POSE_ID); a host without it returns
 * NULL. Same thread rules as live_host: call it only from inside a call the host made into the
 * plugin (start or evaluate), for a task of that instance.
 */
#ifndef LIVE_UNDERLYING_H
#define LIVE_UNDERLYING_H

#include "common.h"
#include "host.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_HOST_UNDERLYING_POSE_ID "live.host.underlying-pose/1"

typedef struct live_host_underlying_pose {
  /* Asks the host to blend, from this frame on and until the task ends, every task but this one
   * on the task's bones. Call it from start(); it may allocate. `task_id` is live_task_info::id.
   * LIVE_ERROR_NOT_FOUND for an unknown task. Until the first such blend, get() gives the
   * previous frame's blended pose. */
  live_status (*track)(const live_host* host, const char* task_id);

  /* Copies the last underlying pose of the task's bones: rotations[i] is the local rotation of
   * the task's i-th bone (live_task_info::bones order); `count` must be the task's bone count.
   * `root_translation` (may be NULL) receives the world position of bone 0 when the task drives
   * it. Does not allocate: call it every frame. LIVE_ERROR_NOT_FOUND for an unknown task or one
   * that did not call track(); LIVE_ERROR_INVALID_ARGUMENT for a wrong count or NULL rotations. */
  live_status (*get)(const live_host* host, const char* task_id, live_quat* rotations,
                     uint32_t count, live_vec3* root_translation);
} live_host_underlying_pose;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_UNDERLYING_H */
