// LIVE SDK, C++ layer: small lookups on the C views of a skeleton and a task that every MCM needs.
// Header-only; nothing here allocates, so it may be called from evaluate().
#ifndef LIVE_CPP_SKELETON_HPP
#define LIVE_CPP_SKELETON_HPP

#include <live/host.h>
#include <live/skeleton.h>
#include <live/task.h>

#include <cstring>

namespace live::sdk {

// The skeleton index of the bone with this name, or -1.
inline int find_bone(const live_skeleton& skeleton, const char* name) {
  for (uint32_t b = 0; b < skeleton.bone_count; ++b) {
    if (std::strcmp(skeleton.bone_names[b], name) == 0) return static_cast<int>(b);
  }
  return -1;
}

// The group with this name, or NULL.
inline const live_bone_group* find_group(const live_skeleton& skeleton, const char* name) {
  for (uint32_t g = 0; g < skeleton.group_count; ++g) {
    if (std::strcmp(skeleton.groups[g].name, name) == 0) return &skeleton.groups[g];
  }
  return nullptr;
}

// Where skeleton bone `bone` sits in the task's bones (and so in its pose views), or -1.
inline int task_slot(const live_task_info& task, uint32_t bone) {
  for (uint32_t i = 0; i < task.bone_count; ++i) {
    if (task.bones[i] == bone) return static_cast<int>(i);
  }
  return -1;
}

// "box", "sphere", "capsule" or "mesh", for a live_shape; "unknown" for anything else.
inline const char* shape_name(uint32_t shape) {
  switch (shape) {
    case LIVE_SHAPE_BOX:
      return "box";
    case LIVE_SHAPE_SPHERE:
      return "sphere";
    case LIVE_SHAPE_CAPSULE:
      return "capsule";
    case LIVE_SHAPE_MESH:
      return "mesh";
    default:
      return "unknown";
  }
}

}  // namespace live::sdk

#endif  // LIVE_CPP_SKELETON_HPP
