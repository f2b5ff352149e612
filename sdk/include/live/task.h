/* LIVE SDK: tasks, the elementary bricks of an animation, as a motion generator sees them.
 *
 * A task binds one motion generator (MCM) to a set of bones between a start and an end time, with
 * a priority and a weight function. The host runs its state machine:
 *
 *   WAIT    the clock has not reached the start;
 *   START   the first frame at or after the start: the host calls start_task();
 *   RUN     the task produces motion for at least one of its bones: the host calls evaluate();
 *   STANDBY tasks of higher priority hold every one of its bones: no evaluate(), but the task's
 *           own time runs on; the host calls standby() on entry and resume() on the way back;
 *   KILL    the end was reached or a kill command came: the host calls end_task(), once.
 *
 * The host decides which tasks win each bone before any generator runs, so a task in STANDBY
 * costs nothing. The blending of the tasks' outputs is the host's work, not the generator's.
 */
#ifndef LIVE_TASK_H
#define LIVE_TASK_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* From the highest to the lowest: HIGH, MEDIUM, LOW, then BASE, the lowest of all (appended in
 * ABI 1.1, hence its value). A base task drives a bone only where no task of low, medium or high
 * priority does (a standing idle under everything else) and is never averaged with them; a
 * higher task fading in moves the bone from the base result to its own, as between any two
 * levels. Compare priorities by this order, not by their values. */
typedef enum live_priority {
  LIVE_PRIORITY_LOW = 0,
  LIVE_PRIORITY_MEDIUM = 1,
  LIVE_PRIORITY_HIGH = 2,
  LIVE_PRIORITY_BASE = 3
} live_priority;

typedef enum live_task_state {
  LIVE_TASK_WAIT = 0,
  LIVE_TASK_START = 1,
  LIVE_TASK_RUN = 2,
  LIVE_TASK_STANDBY = 3,
  LIVE_TASK_KILL = 4
} live_task_state;

/* Why a task ended, given to end_task(). */
typedef enum live_end_reason {
  LIVE_END_REACHED = 0, /* the clock reached the task's end */
  LIVE_END_KILLED = 1,  /* a kill command */
  LIVE_END_FAILED = 2,  /* the generator or the host reported an error for this task */
  LIVE_END_SHUTDOWN = 3 /* the host stops before the task's end */
} live_end_reason;

/* Weight functions take the task's normalised time u in [0, 1] and return a weight >= 0. */
typedef enum live_weight_shape {
  LIVE_WEIGHT_CONSTANT = 0, /* value */
  LIVE_WEIGHT_RISE = 1,     /* value * u */
  LIVE_WEIGHT_EASE_IN = 2,  /* value * (3u^2 - 2u^3) */
  LIVE_WEIGHT_BELL = 3,     /* value * sin^2(pi u): low at both ends */
  LIVE_WEIGHT_KEYS = 4      /* piecewise linear through (u, weight) keys, held past the ends */
} live_weight_shape;

typedef struct live_weight_function {
  uint32_t shape;     /* a live_weight_shape */
  double value;       /* the scale of CONSTANT, RISE, EASE_IN and BELL */
  const double* keys; /* KEYS: key_count pairs (u, weight), u ascending; owned by the caller */
  uint32_t key_count;
} live_weight_function;

/* A task as its generator sees it. Owned by the host; valid during the call that receives it
 * (validate_task, start_task). Copy what you keep: the bone indices stay the same for the task's
 * life and are the order of every pose view of this task. */
typedef struct live_task_info {
  const char* id;
  uint32_t bone_count;
  const uint32_t* bones; /* skeleton indices, ascending (so parents come first), unique */
  double start;          /* seconds */
  double end;            /* seconds; +infinity (HUGE_VAL) when the end is open */
  uint32_t priority;     /* a live_priority (BASE is the lowest, see above) */
  double fade_in;        /* seconds */
  double fade_out;       /* seconds */
} live_task_info;

/* The clock as one evaluate() sees it. */
typedef struct live_eval_context {
  uint64_t frame;   /* the host's frame number, from 0 */
  double time;      /* the host clock at this frame: frame / fps, seconds */
  double dt;        /* one frame, seconds */
  double task_time; /* time since the task's start, seconds; it runs on in STANDBY */
  double u;         /* normalised task time in [0, 1]; 0 for a task whose end is open */
} live_eval_context;

/* Where a generator writes one frame of one task. The host owns every array: they hold the
 * previous frame's blended pose of these bones on entry, and the generator overwrites what it
 * drives. Valid only during the evaluate() call; never keep the pointers. */
typedef struct live_pose_view {
  uint32_t bone_count;   /* the task's bones */
  const uint32_t* bones; /* [bone_count] skeleton indices, the task's order */
  live_quat* rotations;  /* [bone_count] local rotations, unit quaternions */
  /* The root's world translation, when the task drives bone 0; NULL otherwise. */
  live_vec3* root_translation;
} live_pose_view;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_TASK_H */
