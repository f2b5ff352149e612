/* LIVE SDK host extensions "live.host.task-status/1" and "live.host.task-metric/1" (below).
 *
 * "live.host.task-status/1": a generator's short word on how one of its
 * tasks is doing ("0.123 m short of the goal"), which the host shows beside the task in its
 * timeline (the summary, timeline.json and .svg, the GUI) and keeps after the task has ended.
 *
 * Get it with host->get_extension(host, LIVE_HOST_TASK_STATUS_ID); a host without it returns
 * NULL. Same thread rules as live_host: call it only from inside a call the host made into the
 * plugin, for a task of that instance.
 */
#ifndef LIVE_STATUS_H
#define LIVE_STATUS_H

#include "common.h"
#include "host.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_HOST_TASK_STATUS_ID "live.host.task-status/1"

typedef struct live_host_task_status {
  /* Replaces the task's status with `text` (one line, copied; NULL or "" clears it). `task_id`
   * is live_task_info::id. The host may allocate to keep the text: call it when the status
   * changes, not every frame. LIVE_ERROR_NOT_FOUND for an unknown task. */
  live_status (*set_task_status)(const live_host* host, const char* task_id, const char* text);
} live_host_task_status;

/* Host extension "live.host.task-metric/1": named figures a generator reports about one of its
 * tasks ("error_m": how far an IK effector ended from its goal; "aim_error_deg"), which the host
 * keeps per task (the last value of each name) and lists in the run's motion report
 * (metrics.json and summary.txt), so that runs and generators can be compared by numbers.
 *
 * Get it with host->get_extension(host, LIVE_HOST_TASK_METRIC_ID); a host without it returns
 * NULL. Same thread rules as live_host. */
#define LIVE_HOST_TASK_METRIC_ID "live.host.task-metric/1"

typedef struct live_host_task_metric {
  /* Sets the task's figure `name` ([a-z0-9_]+, copied; its unit as a suffix: _m, _deg, _s) to
   * `value` (finite). The host allocates the first time a task reports a name; reporting a name
   * again does not allocate, so a generator may report every frame. LIVE_ERROR_NOT_FOUND for an
   * unknown task; LIVE_ERROR_INVALID_ARGUMENT for a NULL or malformed name or a value that is
   * not finite. */
  live_status (*set_task_metric)(const live_host* host, const char* task_id, const char* name,
                                 double value);
} live_host_task_metric;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_STATUS_H */
