/* LIVE SDK host extension "live.host.underlying-pose/2": for a task, the pose the character would
 * have this frame if the task did not exist, that is the blend of the other tasks (with the
 * host's usual priorities, weights and fades; a bone no other task drives gives its fallback: the
 * rest rotation, or the root's last pose), and its forward kinematics. A generator that follows
 * the rest of the motion rather than replacing it uses it: dynamics pulling its bones towards the
 * keyframed motion under them, a leg task that needs to know where the hips are this frame.
 *
 * Which outputs a tracking task sees. Every frame the host evaluates first the tasks that do not
 * track an underlying pose, then those that do, in ascending priority (and, within a priority, in
 * the order the tasks were added). Just before it evaluates a tracking task T, it blends every
 * task of T's character except T and the tracking tasks that come after T in that order, from
 * their outputs of THIS frame. So T sees this frame's output of every task that does not track,
 * and of every tracking task evaluated before it; it never sees a task evaluated after it (which
 * has no output yet this frame), not even the previous frame's. The pose is of the same frame as
 * T's evaluate(): no frame of lag.
 *
 * The second blend and its forward kinematics cost the host something for each task that asks,
 * so they are off until a task asks for them with track(). A task that the tracking task hides
 * on every bone is not put in STANDBY while its output feeds the underlying pose: it stays in
 * RUN and its generator is evaluated, so the underlying pose keeps moving.
 *
 * When it is valid. The pose is blended just before the tracking task's evaluate() and kept until
 * its next one. get() and get_pose() during that evaluate() give this frame's; called for task T
 * from elsewhere (another task's evaluate() in the same frame, or T's start()), they give T's
 * last underlying pose, which is the previous frame's when T has not been evaluated yet in this
 * one; before T's first blend, the previous frame's final pose.
 *
 * Replaces "live.host.underlying-pose/1" (the previous frame's blend of the other tasks), which
 * LIVE no longer offers.
 *
 * Get it with host->get_extension(host, LIVE_HOST_UNDERLYING_POSE_ID); a host without it returns
 * NULL. Same thread rules as live_host: call it only from inside a call the host made into the
 * plugin (start or evaluate), for a task of that instance.
 */
#ifndef LIVE_UNDERLYING_H
#define LIVE_UNDERLYING_H

#include "common.h"
#include "host.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_HOST_UNDERLYING_POSE_ID "live.host.underlying-pose/2"

typedef struct live_host_underlying_pose {
  /* Asks the host to blend, from this frame on and until the task ends, the other tasks under
   * the task (see above). Call it from start(); it may allocate. `task_id` is live_task_info::id.
   * LIVE_ERROR_NOT_FOUND for an unknown task. Until the first such blend, get() and get_pose()
   * give the previous frame's final pose. */
  live_status (*track)(const live_host* host, const char* task_id);

  /* Copies the underlying pose of the task's bones: rotations[i] is the local rotation of the
   * task's i-th bone (live_task_info::bones order); `count` must be the task's bone count.
   * `root_translation` (may be NULL) receives the world position of bone 0 in the underlying
   * pose. Does not allocate: call it every frame. LIVE_ERROR_NOT_FOUND for an unknown task or one
   * that did not call track(); LIVE_ERROR_INVALID_ARGUMENT for a wrong count or NULL rotations. */
  live_status (*get)(const live_host* host, const char* task_id, live_quat* rotations,
                     uint32_t count, live_vec3* root_translation);

  /* The whole character's underlying pose: the local rotation of every bone of the skeleton, the
   * root's world translation and every bone's world matrix (bone frame to world), so that a task
   * on the legs knows where the hips are this frame. The arrays are the host's, valid until the
   * call into the plugin that asked returns; copy what you keep. Does not allocate. The same
   * errors as get(). */
  live_status (*get_pose)(const live_host* host, const char* task_id, live_pose_snapshot* out);
} live_host_underlying_pose;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_UNDERLYING_H */
