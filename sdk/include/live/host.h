/* LIVE SDK: the services the host offers to plugins.
 *
 * The host gives each plugin one live_host when it creates an instance (an MCM or a decision
 * unit). The struct and everything it points to are owned by the host and stay valid until the
 * instance is destroyed.
 *
 * Threads: the host calls a plugin instance from one thread at a time. These services may be
 * called only from inside a call the host made into the plugin (create, validate, start,
 * evaluate, ...), on that call's thread. Pointers they return are valid until that call returns.
 */
#ifndef LIVE_HOST_H
#define LIVE_HOST_H

#include "common.h"
#include "skeleton.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum live_shape {
  LIVE_SHAPE_BOX = 0,     /* size: full extents along x, y, z */
  LIVE_SHAPE_SPHERE = 1,  /* size.x: radius */
  LIVE_SHAPE_CAPSULE = 2, /* size.x: radius, size.y: length of the cylinder along y */
  LIVE_SHAPE_MESH = 3     /* size: the extents of its bounding box */
} live_shape;

/* A named object of the scene ("red box", "chair"). */
typedef struct live_scene_object {
  const char* name;
  uint32_t shape;     /* a live_shape */
  live_vec3 size;     /* metres, see live_shape */
  float color[4];     /* linear RGBA in [0, 1] */
  live_vec3 position; /* world position of the object's centre */
  live_quat rotation; /* world orientation */
} live_scene_object;

/* The host clock. Fixed rate: time is frame / fps exactly, never an accumulated sum. */
typedef struct live_clock {
  uint64_t frame;
  double time;
  double fps;
} live_clock;

typedef struct live_host live_host;

struct live_host {
  live_version abi_version; /* the host's */
  void* host_data;          /* reserved to the host */
  const char* name;         /* "LIVE" */
  const char* version;      /* the host program's version, "1.0.0" */

  /* Returns the host extension with this id, or NULL when the host has none. */
  const void* (*get_extension)(const live_host* host, const char* extension_id);

  /* Writes one line to the host's log (shown by `live` and by the GUI). `message` is copied. */
  void (*log)(const live_host* host, uint32_t level, const char* message);

  /* The skeleton of character `character`, or NULL when there is no such character. */
  const live_skeleton* (*get_skeleton)(const live_host* host, uint32_t character);

  /* The blended pose of the previous frame (the rest pose before the first frame). */
  live_status (*get_previous_pose)(const live_host* host, uint32_t character,
                                   live_pose_snapshot* out);

  /* Scene objects, by index in [0, object_count) or by name. */
  uint32_t (*object_count)(const live_host* host);
  live_status (*get_object)(const live_host* host, uint32_t index, live_scene_object* out);
  live_status (*find_object)(const live_host* host, const char* name, live_scene_object* out);

  /* The clock of the frame being computed. */
  void (*get_clock)(const live_host* host, live_clock* out);
};

#ifdef __cplusplus
}
#endif

#endif /* LIVE_HOST_H */
