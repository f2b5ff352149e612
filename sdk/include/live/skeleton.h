/* LIVE SDK: how the host shows a character's skeleton and pose to plugins.
 *
 * A skeleton is an array of bones kept parent-before-child: parents[i] < i for every bone but the
 * root (parents[0] == -1), so forward kinematics is one pass from 0 to bone_count - 1. Each bone
 * has a local rotation relative to its parent and a fixed offset from its parent's joint,
 * expressed in the parent's frame. The character's root translation places bone 0 in the world.
 */
#ifndef LIVE_SKELETON_H
#define LIVE_SKELETON_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A named set of bones ("left_arm", "legs", ...), indices ascending. */
typedef struct live_bone_group {
  const char* name;
  uint32_t bone_count;
  const uint32_t* bones;
} live_bone_group;

/* Owned by the host; constant and valid for as long as the character exists, which is at least
 * as long as any MCM instance created for it. Readable from any thread. */
typedef struct live_skeleton {
  uint32_t bone_count;
  const char* const* bone_names;   /* [bone_count], unique */
  const int32_t* parents;          /* [bone_count], -1 for the root */
  const live_quat* rest_rotations; /* [bone_count], local */
  const live_vec3* rest_offsets;   /* [bone_count], metres, in the parent's frame */
  uint32_t group_count;
  const live_bone_group* groups; /* [group_count] */
} live_skeleton;

/* A character as a plugin sees it. Owned by the host, valid for the life of the MCM instance it
 * was given to. `index` is what the host service calls take to name this character. */
typedef struct live_character {
  uint32_t index;
  const char* name;
  const live_skeleton* skeleton;
  live_vec3 rest_root_translation; /* where bone 0 stands in the world at rest */
} live_character;

/* A pose of a whole character: the blended result of a frame. Owned by the host. */
typedef struct live_pose_snapshot {
  uint32_t bone_count;
  const live_quat* local_rotations; /* [bone_count] */
  live_vec3 root_translation;       /* world position of bone 0 */
  const live_mat4* world_matrices;  /* [bone_count], bone frame to world */
} live_pose_snapshot;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_SKELETON_H */
