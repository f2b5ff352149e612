/* LIVE SDK host extension "live.host.recording/1": recording, a host service any task can use.
 *
 * The host keeps the final (blended) pose of a set of bones of a character, frame by frame, from a
 * start time until an end time, and stores it as a clip (a keyframe sequence: one LINEAR rotation
 * track per bone, and a translation track for the root when it is recorded) in the character's
 * library. From then on live.host.character/1 lists it and find_clip() finds it, so a playback
 * task can play it at once; the host can also save it as glTF or BVH.
 *
 * Get it with host->get_extension(host, LIVE_HOST_RECORDING_ID); a host without it returns NULL.
 * Same thread rules as live_host: call it only from inside a call the host made into the plugin
 * (start_task, evaluate, end_task, ...). begin() allocates the recording's storage: call it at a
 * task's start or on a rare command, not every frame.
 *
 * Times are seconds of the host clock (live_eval_context.time). The frame of a step is kept when
 * its time lies within [start, end], with half a frame of slack; the clip's keys count from the
 * first frame kept. The clip is stored in the library at the end of the first frame past `end`
 * (or when the run finishes): until then find_clip() does not see it.
 */
#ifndef LIVE_RECORDING_H
#define LIVE_RECORDING_H

#include "common.h"
#include "host.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_HOST_RECORDING_ID "live.host.recording/1"

/* What to record. Owned by the caller, valid during begin(); the host copies what it keeps. */
typedef struct live_recording_request {
  uint32_t character;    /* live_character.index */
  uint32_t bone_count;   /* 0: every bone of the character */
  const uint32_t* bones; /* [bone_count] skeleton indices */
  const char* clip;      /* the clip's name; no clip of the character may have it yet */
  double start;          /* seconds; a start before the current frame counts from it */
  double end;            /* seconds; HUGE_VAL until end() or the end of the run */
  /* A file the host writes the clip to when the run is done (".glb" or ".bvh"), or NULL / ""
   * for none. Relative to the host's working folder. */
  const char* save;
} live_recording_request;

typedef struct live_host_recording {
  /* Begins a recording and writes its handle into *recording. Fails with
   * LIVE_ERROR_INVALID_ARGUMENT (an unknown character or bone, an empty or taken clip name,
   * end <= start, a save file that is neither .glb nor .bvh); the message says which. */
  live_status (*begin)(const live_host* host, const live_recording_request* request,
                       uint32_t* recording, live_error* error);

  /* Ends a recording: the last frame kept is the last at or before `time` (a time before the
   * recording's current end moves the end there; a later one changes nothing). A recording that
   * kept no frame stores no clip; the host says so in its log. Fails with
   * LIVE_ERROR_NOT_FOUND for an unknown handle. Ending a recording twice is harmless. */
  live_status (*end)(const live_host* host, uint32_t recording, double time, live_error* error);

  /* Whether the recording's clip is in the library yet (LIVE_OK and *stored), or
   * LIVE_ERROR_NOT_FOUND for an unknown handle. */
  live_status (*is_stored)(const live_host* host, uint32_t recording, bool* stored);
} live_host_recording;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_RECORDING_H */
