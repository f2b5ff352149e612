/* LIVE SDK host extension "live.host.task-control/1": a generator ends one of its own tasks.
 *
 * Some motion only knows when it is done as it runs: a walk towards a goal ends when the
 * character has stopped there, not at a time a script could compute beforehand. Such a task is
 * given an end that bounds it (a script's generous estimate), and its generator sends the kill
 * command itself when the motion is over: the task then fades out over its fade_out from the
 * current frame and ends, exactly as after a kill command from a script or the user, and the
 * orders waiting for it go on.
 *
 * Get it with host->get_extension(host, LIVE_HOST_TASK_CONTROL_ID); a host without it returns
 * NULL. Same thread rules as live_host: call it only from inside a call the host made into the
 * plugin (start or evaluate), for a task of that instance.
 */
#ifndef LIVE_CONTROL_H
#define LIVE_CONTROL_H

#include "common.h"
#include "host.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_HOST_TASK_CONTROL_ID "live.host.task-control/1"

typedef struct live_host_task_control {
  /* A kill command for task `task_id` (live_task_info::id) at the time of the frame being
   * computed: from the next frame on the task fades out over its fade_out, then goes to KILL
   * (end_task() with LIVE_END_KILLED). A second call, or a call after an earlier kill, changes
   * nothing. Does not allocate. LIVE_ERROR_NOT_FOUND for an unknown task;
   * LIVE_ERROR_INVALID_ARGUMENT for a NULL argument. */
  live_status (*kill_task)(const live_host* host, const char* task_id);
} live_host_task_control;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_CONTROL_H */
