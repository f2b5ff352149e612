// Keyframe sequences (clips): per-bone tracks of translation, rotation or scale keys, kept as the
// file gave them (glTF's STEP, LINEAR and CUBICSPLINE samplers; BVH frames as LINEAR keys).
//
// A clip names the bones it animates; it is bound to a skeleton by name (ClipBinding), so a clip
// can come from another file than the character. Sampling follows the glTF 2.0 specification,
// appendix C: STEP holds a key until the next, LINEAR lerps vectors and slerps rotations along the
// shortest arc, CUBICSPLINE is the cubic Hermite spline with the keys' tangents scaled by the key
// interval, its rotations normalised. Before the first key a track holds the first value; after
// the last, the last.
#ifndef LIVE_HOST_CLIP_HPP
#define LIVE_HOST_CLIP_HPP

#include <live/common.h>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/math.hpp"
#include "live/host/result.hpp"

namespace live {

class Skeleton;

enum class Interpolation : uint8_t { step, linear, cubic_spline };
enum class TrackTarget : uint8_t { translation, rotation, scale };

std::string_view interpolation_name(Interpolation interpolation);  // "STEP", "LINEAR", ...
std::string_view track_target_name(TrackTarget target);            // "translation", ...

struct Track {
  uint32_t bone = 0;  // index in Clip::bone_names
  TrackTarget target = TrackTarget::rotation;
  Interpolation interpolation = Interpolation::linear;
  std::vector<float> times;  // seconds, strictly increasing, >= 0
  // Per key, components() floats: x y z for translation (metres) and scale, x y z w for a
  // rotation. A CUBICSPLINE track holds three such tuples per key: in-tangent, value, out-tangent.
  std::vector<float> values;

  uint32_t components() const { return target == TrackTarget::rotation ? 4u : 3u; }
  uint32_t tuples_per_key() const { return interpolation == Interpolation::cubic_spline ? 3u : 1u; }
  size_t key_count() const { return times.size(); }
};

struct Clip {
  std::string name;
  std::string source;                   // the file it came from, or how it was made
  std::vector<std::string> bone_names;  // the bones the tracks animate
  std::vector<Track> tracks;
  // The rate the keys were made at (BVH: 1 / Frame Time; glTF: from the keys' spacing; a
  // recording: its frame rate); 0 when the keys are irregular.
  float frame_rate = 0.0f;

  float start_time() const;  // the earliest key, 0 for a clip without keys
  float end_time() const;    // the latest key
  float duration() const { return end_time(); }  // from time 0, as glTF players count it
  size_t key_count() const;                      // over all tracks

  // Times increasing, value counts matching, unit rotations, finite numbers, known bones.
  // The error's `where` names the track ("tracks[3]").
  Status validate() const;
};

// A track's value at `time`, as four floats (w = 0 for a vector). `cursor` is the key interval
// found last time: forward playback then finds keys in amortised constant time. May be null.
glm::vec4 sample_track(const Track& track, float time, uint32_t* cursor = nullptr);

// The frame rate of regularly spaced keys (1 / the spacing, rounded to 1e-3 Hz), or 0.
float regular_frame_rate(std::span<const float> times);

// How a clip's bones map onto a skeleton's.
struct ClipBinding {
  std::vector<int32_t> skeleton_bone;     // per clip bone: the skeleton's bone, or -1
  std::vector<std::string> unmatched;     // clip bones the skeleton does not have
  std::vector<uint32_t> rotation_track;   // per skeleton bone: a rotation track index, or kNone
  std::vector<uint32_t> root_translation_track;  // one entry: the root's translation track, or kNone
  static constexpr uint32_t kNone = UINT32_MAX;
};
ClipBinding bind_clip(const Clip& clip, const Skeleton& skeleton);

// Samples a clip into a whole skeleton's local rotations and root translation. Bones the clip
// does not animate keep the rest pose; the root translation keeps `rest_root_translation` when
// the clip has no translation track on the root. Caller-owned outputs; no allocation.
struct SampleClipJob {
  const Clip* clip = nullptr;
  const ClipBinding* binding = nullptr;
  const Skeleton* skeleton = nullptr;
  float time = 0.0f;
  glm::vec3 rest_root_translation{0.0f};
  std::span<uint32_t> cursors;       // [clip->tracks.size()], zero-initialised by the caller
  std::span<live_quat> rotations;    // [skeleton->bone_count()]
  live_vec3* root_translation = nullptr;

  bool validate() const;
  bool run() const;
};

}  // namespace live

#endif  // LIVE_HOST_CLIP_HPP
