/* The layout of every public SDK struct, listed once and evaluated by both a C and a C++
 * compiler: a plugin written in C and a host written in C++ must agree on every size, alignment
 * and offset, or the ABI is broken in a way neither compiler would warn about. */
#ifndef LIVE_TESTS_SDK_ABI_LAYOUT_H
#define LIVE_TESTS_SDK_ABI_LAYOUT_H

#include <live/live.h>

#ifdef __cplusplus
#define LIVE_LAYOUT_ALIGNOF(T) alignof(T)
#else
#define LIVE_LAYOUT_ALIGNOF(T) _Alignof(T)
#endif

/* One entry a line, which clang-format would fold into a paragraph. */
/* clang-format off */
/* X(type) for every struct of the ABI. */
#define LIVE_LAYOUT_TYPES(X)  \
  X(live_version)             \
  X(live_error)               \
  X(live_quat)                \
  X(live_vec3)                \
  X(live_mat4)                \
  X(live_param_info)          \
  X(live_param_value)         \
  X(live_param_set)           \
  X(live_bone_group)          \
  X(live_skeleton)            \
  X(live_character)           \
  X(live_pose_snapshot)       \
  X(live_weight_function)     \
  X(live_task_info)           \
  X(live_eval_context)        \
  X(live_pose_view)           \
  X(live_scene_object)        \
  X(live_clock)               \
  X(live_host)                \
  X(live_mcm_descriptor)      \
  X(live_mcm)                 \
  X(live_mcm_factory)         \
  X(live_task_request)        \
  X(live_task_sink)           \
  X(live_diagnostic)          \
  X(live_diagnostic_sink)     \
  X(live_order)               \
  X(live_decision_descriptor) \
  X(live_decision_unit)       \
  X(live_decision_factory)    \
  X(live_plugin_descriptor)   \
  X(live_entry)

/* X(type, member) for fields whose place matters beyond their struct's size: the ones shared
 * with glTF buffers, and the last field of each function table, whose offset adds up every
 * member before it. */
#define LIVE_LAYOUT_FIELDS(X)         \
  X(live_quat, x)                     \
  X(live_quat, y)                     \
  X(live_quat, z)                     \
  X(live_quat, w)                     \
  X(live_vec3, x)                     \
  X(live_vec3, y)                     \
  X(live_vec3, z)                     \
  X(live_mat4, m)                     \
  X(live_error, param)                \
  X(live_entry, get_factory)          \
  X(live_host, get_clock)             \
  X(live_mcm, end_task)               \
  X(live_mcm_factory, create)         \
  X(live_decision_unit, get_order)    \
  X(live_order, now)                  \
  X(live_decision_factory, create)    \
  X(live_param_info, max_count)       \
  X(live_pose_view, root_translation)
/* clang-format on */

#define LIVE_LAYOUT_TYPE_FACTS(T) sizeof(T), LIVE_LAYOUT_ALIGNOF(T),
#define LIVE_LAYOUT_FIELD_FACTS(T, M) offsetof(T, M),

/* Every fact, in one order: sizes and alignments, then offsets. */
#define LIVE_LAYOUT_FACTS \
  LIVE_LAYOUT_TYPES(LIVE_LAYOUT_TYPE_FACTS) LIVE_LAYOUT_FIELDS(LIVE_LAYOUT_FIELD_FACTS)

#ifdef __cplusplus
extern "C" {
#endif

/* The facts as the C compiler sees them (abi_layout.c). */
extern const size_t live_c_layout[];
extern const size_t live_c_layout_count;

#ifdef __cplusplus
}
#endif

#endif /* LIVE_TESTS_SDK_ABI_LAYOUT_H */
