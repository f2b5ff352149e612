/* LIVE SDK host extension "live.host.character/1": what the host knows of a character beyond its
 * skeleton, i.e. the dynamic properties of its bones (mass, muscles, joint limits, shape) and its
 * library of clips (keyframe sequences).
 *
 * Get it with host->get_extension(host, LIVE_HOST_CHARACTER_ID); a host without it returns NULL.
 * Same thread rules as live_host: call it only from inside a call the host made into the plugin.
 * Everything it returns is owned by the host. Bone properties are constant for the life of the
 * character. A clip view stays valid for the life of the MCM instance it was given to: the host
 * adds clips to a library while it runs (recording) but removes or replaces none.
 */
#ifndef LIVE_CHARACTER_H
#define LIVE_CHARACTER_H

#include "common.h"
#include "host.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LIVE_HOST_CHARACTER_ID "live.host.character/1"

/* How far a joint may turn away from its rest rotation. The limited rotation is
 * delta = conjugate(rest_rotation) * local_rotation, in the bone's rest frame. */
typedef enum live_joint_limit_kind {
  LIVE_JOINT_LIMIT_NONE = 0,
  /* delta = swing * twist: twist about twist_axis within [twist_min, twist_max], and a swing
   * of at most swing_max about an axis perpendicular to twist_axis. */
  LIVE_JOINT_LIMIT_SWING_TWIST = 1,
  /* delta's Euler angles in euler_order, per axis x, y, z within [euler_min, euler_max]. */
  LIVE_JOINT_LIMIT_EULER = 2
} live_joint_limit_kind;

/* Euler orders: XYZ means R = Rx(x) * Ry(y) * Rz(z). */
typedef enum live_euler_order {
  LIVE_EULER_XYZ = 0,
  LIVE_EULER_XZY = 1,
  LIVE_EULER_YXZ = 2,
  LIVE_EULER_YZX = 3,
  LIVE_EULER_ZXY = 4,
  LIVE_EULER_ZYX = 5
} live_euler_order;

typedef struct live_bone_properties {
  float mass;      /* kg */
  float stiffness; /* muscle spring towards the target pose, N m / rad */
  float damping;   /* N m s / rad */
  uint32_t limit_kind; /* a live_joint_limit_kind */
  live_vec3 twist_axis; /* unit, bone frame: towards the child joint */
  float swing_max;      /* radians */
  float twist_min, twist_max;
  uint32_t euler_order; /* a live_euler_order */
  float euler_min[3], euler_max[3]; /* radians, per axis x, y, z */
  /* The bone's solid, for inertia and collisions: a capsule along twist_axis (size.x radius,
   * size.y cylinder length) or a box (full extents), centred at `shape_center` in the bone frame. */
  uint32_t shape; /* LIVE_SHAPE_CAPSULE or LIVE_SHAPE_BOX */
  live_vec3 shape_size;
  live_vec3 shape_center;
} live_bone_properties;

typedef enum live_track_target {
  LIVE_TRACK_TRANSLATION = 0, /* 3 floats per value, metres */
  LIVE_TRACK_ROTATION = 1,    /* 4 floats per value, x y z w */
  LIVE_TRACK_SCALE = 2        /* 3 floats per value */
} live_track_target;

/* glTF 2.0's sampler interpolations, with the same meaning. */
typedef enum live_interpolation {
  LIVE_INTERPOLATION_STEP = 0,
  LIVE_INTERPOLATION_LINEAR = 1,
  /* Three values per key: in-tangent, value, out-tangent. */
  LIVE_INTERPOLATION_CUBIC_SPLINE = 2
} live_interpolation;

#define LIVE_NO_BONE 0xFFFFFFFFu

typedef struct live_track_view {
  uint32_t bone;         /* the character's bone, or LIVE_NO_BONE when its name matched none */
  const char* bone_name; /* as the clip names it */
  uint32_t target;        /* a live_track_target */
  uint32_t interpolation; /* a live_interpolation */
  uint32_t key_count;
  const float* times;  /* [key_count] seconds, strictly increasing */
  const float* values; /* [key_count * components * (3 for CUBIC_SPLINE, else 1)] */
} live_track_view;

typedef struct live_clip_view {
  const char* name;
  float start_time; /* the earliest key */
  float end_time;   /* the latest key; the clip's duration counts from 0 */
  float frame_rate; /* the rate its keys were made at, 0 when irregular */
  uint32_t track_count;
  const live_track_view* tracks; /* [track_count] */
} live_clip_view;

typedef struct live_host_character {
  /* LIVE_OK, or LIVE_ERROR_NOT_FOUND for an unknown character or bone. */
  live_status (*get_bone_properties)(const live_host* host, uint32_t character, uint32_t bone,
                                     live_bone_properties* out);
  uint32_t (*clip_count)(const live_host* host, uint32_t character);
  live_status (*get_clip)(const live_host* host, uint32_t character, uint32_t index,
                          live_clip_view* out);
  live_status (*find_clip)(const live_host* host, uint32_t character, const char* name,
                           live_clip_view* out);
} live_host_character;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_CHARACTER_H */
