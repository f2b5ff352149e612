/* LIVE SDK host extension "live.host.scene/1": what a decision script needs to know of the scene
 * beyond its objects (live_host::get_object): where each character stands and faces, and the
 * timing and travel of its clips, so that a script can work out how long a walk takes.
 *
 * Get it with host->get_extension(host, LIVE_HOST_SCENE_ID); a host without it returns NULL.
 * Same thread rules as live_host: call it only from inside a call the host made into the plugin.
 * Strings it returns are owned by the host and valid until that call returns.
 */
#ifndef LIVE_SCENE_H
#define LIVE_SCENE_H

#include "common.h"
#include "host.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_HOST_SCENE_ID "live.host.scene/1"

/* A character as the last computed frame leaves it. */
typedef struct live_scene_character {
  const char* name;
  /* Where it stands: its root's world position dropped to the ground (y = 0). */
  live_vec3 position;
  /* Which way it faces, about +Y, in degrees in (-180, 180]: 0 is +Z, 90 is +X (the convention
   * of the playback MCM's heading_deg). */
  double heading_deg;
  /* Its root's world height above the ground, metres. */
  double root_height;
  uint32_t bone_count;
} live_scene_character;

/* What a script needs of a clip to plan with it. */
typedef struct live_clip_summary {
  const char* name;
  double duration; /* seconds from the clip's first key to its last */
  /* The root's displacement from the first key to the last (clip space, metres): one cycle's
   * travel for a cyclic walk. Zero when the clip does not move the root. */
  live_vec3 root_displacement;
} live_clip_summary;

typedef struct live_host_scene {
  uint32_t (*character_count)(const live_host* host);
  /* LIVE_OK, or LIVE_ERROR_NOT_FOUND for an index out of range. */
  live_status (*get_character)(const live_host* host, uint32_t index, live_scene_character* out);
  /* The index of the character with this name; LIVE_ERROR_NOT_FOUND when there is none. */
  live_status (*find_character)(const live_host* host, const char* name, uint32_t* index);
  /* LIVE_ERROR_NOT_FOUND for an unknown character or clip. */
  live_status (*get_clip_summary)(const live_host* host, uint32_t character, const char* clip,
                                  live_clip_summary* out);
} live_host_scene;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_SCENE_H */
