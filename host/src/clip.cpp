#include "live/host/clip.hpp"

#include <algorithm>
#include <cmath>

#include "live/host/skeleton.hpp"

namespace live {

std::string_view interpolation_name(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::step:
      return "STEP";
    case Interpolation::linear:
      return "LINEAR";
    case Interpolation::cubic_spline:
      return "CUBICSPLINE";
  }
  return "?";
}

std::string_view track_target_name(TrackTarget target) {
  switch (target) {
    case TrackTarget::translation:
      return "translation";
    case TrackTarget::rotation:
      return "rotation";
    case TrackTarget::scale:
      return "scale";
  }
  return "?";
}

float Clip::start_time() const {
  bool any = false;
  float start = 0.0f;
  for (const Track& track : tracks) {
    if (track.times.empty()) continue;
    start = any ? std::min(start, track.times.front()) : track.times.front();
    any = true;
  }
  return start;
}

float Clip::end_time() const {
  float end = 0.0f;
  for (const Track& track : tracks)
    if (!track.times.empty()) end = std::max(end, track.times.back());
  return end;
}

size_t Clip::key_count() const {
  size_t count = 0;
  for (const Track& track : tracks) count += track.key_count();
  return count;
}

Status Clip::validate() const {
  for (size_t t = 0; t < tracks.size(); ++t) {
    const Track& track = tracks[t];
    const std::string where = "tracks[" + std::to_string(t) + "]";
    auto fail = [&](const std::string& what) -> Status {
      std::string message = "clip \"" + name + "\": " + where;
      if (track.bone < bone_names.size()) {
        message += " (";
        message += track_target_name(track.target);
        message += " of " + bone_names[track.bone] + ")";
      }
      message += ": " + what;
      return Error{message, where};
    };
    if (track.bone >= bone_names.size())
      return fail("names bone " + std::to_string(track.bone) + " but the clip has " +
                  std::to_string(bone_names.size()) + " bones");
    if (track.times.empty()) return fail("has no keys");
    const size_t expected = track.times.size() * track.tuples_per_key() * track.components();
    if (track.values.size() != expected)
      return fail("has " + std::to_string(track.values.size()) + " values, expected " +
                  std::to_string(expected));
    for (size_t k = 0; k < track.times.size(); ++k) {
      const float time = track.times[k];
      if (!std::isfinite(time) || time < 0.0f)
        return fail("key " + std::to_string(k) + " has time " + std::to_string(time) +
                    ", expected a finite time >= 0");
      if (k > 0 && !(time > track.times[k - 1]))
        return fail("key " + std::to_string(k) + " has time " + std::to_string(time) +
                    ", not after the previous key's " + std::to_string(track.times[k - 1]));
    }
    for (float value : track.values)
      if (!std::isfinite(value)) return fail("has a value that is not a finite number");
    if (track.target == TrackTarget::rotation) {
      const size_t stride = 4 * track.tuples_per_key();
      const size_t first = track.interpolation == Interpolation::cubic_spline ? 4 : 0;
      for (size_t k = 0; k < track.times.size(); ++k) {
        const float* q = &track.values[k * stride + first];
        const float length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (std::fabs(length - 1.0f) > 1e-3f)
          return fail("key " + std::to_string(k) + " is not a unit quaternion (length " +
                      std::to_string(length) + ")");
      }
    }
  }
  return success();
}

namespace {

// The key interval [i, i + 1] holding `time`, for times[0] <= time < times.back().
uint32_t find_interval(const std::vector<float>& times, float time, uint32_t* cursor) {
  const uint32_t last = static_cast<uint32_t>(times.size()) - 1;
  if (cursor != nullptr && *cursor < last && times[*cursor] <= time) {
    // Forward playback moves at most a few keys per frame: walk from where we were.
    uint32_t i = *cursor;
    for (int steps = 0; steps < 4 && i + 1 < last && times[i + 1] <= time; ++steps) ++i;
    if (times[i + 1] > time) return *cursor = i;
  }
  const auto upper = std::upper_bound(times.begin(), times.end(), time);
  const uint32_t i = static_cast<uint32_t>(upper - times.begin()) - 1;
  if (cursor != nullptr) *cursor = i;
  return i;
}

glm::vec4 load(const Track& track, size_t tuple) {
  const float* v = &track.values[tuple * track.components()];
  return track.components() == 4 ? glm::vec4(v[0], v[1], v[2], v[3])
                                  : glm::vec4(v[0], v[1], v[2], 0.0f);
}

glm::vec4 normalized_rotation(glm::vec4 q) {
  const float length = glm::length(q);
  return length > 0.0f ? q / length : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
}

}  // namespace

glm::vec4 sample_track(const Track& track, float time, uint32_t* cursor) {
  const size_t n = track.times.size();
  const bool rotation = track.target == TrackTarget::rotation;
  if (n == 0) return rotation ? glm::vec4(0.0f, 0.0f, 0.0f, 1.0f) : glm::vec4(0.0f);
  const bool cubic = track.interpolation == Interpolation::cubic_spline;
  // The tuple of key k's value: the middle one of three for CUBICSPLINE.
  auto value_tuple = [&](size_t k) { return cubic ? 3 * k + 1 : k; };
  if (!(time > track.times.front())) return load(track, value_tuple(0));
  if (time >= track.times.back()) return load(track, value_tuple(n - 1));

  const uint32_t i = find_interval(track.times, time, cursor);
  const float t0 = track.times[i], t1 = track.times[i + 1];
  const float interval = t1 - t0;
  const float s = (time - t0) / interval;
  switch (track.interpolation) {
    case Interpolation::step:
      return load(track, i);
    case Interpolation::linear: {
      const glm::vec4 a = load(track, i), b = load(track, i + 1);
      if (!rotation) return a + (b - a) * s;
      const live_quat q = slerp(live_quat{a.x, a.y, a.z, a.w}, live_quat{b.x, b.y, b.z, b.w}, s);
      return glm::vec4(q.x, q.y, q.z, q.w);
    }
    case Interpolation::cubic_spline: {
      // glTF 2.0 appendix C: the Hermite basis with tangents scaled by the key interval.
      const glm::vec4 v0 = load(track, 3 * i + 1), out0 = load(track, 3 * i + 2);
      const glm::vec4 in1 = load(track, 3 * (i + 1)), v1 = load(track, 3 * (i + 1) + 1);
      const float s2 = s * s, s3 = s2 * s;
      const glm::vec4 p = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * interval * out0 +
                          (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * interval * in1;
      return rotation ? normalized_rotation(p) : p;
    }
  }
  return load(track, i);
}

float regular_frame_rate(std::span<const float> times) {
  if (times.size() < 2) return 0.0f;
  const double spacing =
      (static_cast<double>(times.back()) - times.front()) / static_cast<double>(times.size() - 1);
  if (!(spacing > 0.0)) return 0.0f;
  for (size_t k = 1; k < times.size(); ++k) {
    const double step = static_cast<double>(times[k]) - times[k - 1];
    // Keys stored as floats drift by a few ulps; a missing or doubled frame is far beyond this.
    if (std::fabs(step - spacing) > 0.01 * spacing + 1e-6) return 0.0f;
  }
  return static_cast<float>(std::round(1000.0 / spacing) / 1000.0);
}

ClipBinding bind_clip(const Clip& clip, const Skeleton& skeleton) {
  ClipBinding binding;
  binding.skeleton_bone.assign(clip.bone_names.size(), -1);
  for (size_t b = 0; b < clip.bone_names.size(); ++b) {
    if (const auto bone = skeleton.find_bone(clip.bone_names[b]))
      binding.skeleton_bone[b] = static_cast<int32_t>(*bone);
    else
      binding.unmatched.push_back(clip.bone_names[b]);
  }
  binding.rotation_track.assign(skeleton.bone_count(), ClipBinding::kNone);
  binding.root_translation_track.assign(1, ClipBinding::kNone);
  for (size_t t = 0; t < clip.tracks.size(); ++t) {
    const Track& track = clip.tracks[t];
    if (track.bone >= binding.skeleton_bone.size()) continue;
    const int32_t bone = binding.skeleton_bone[track.bone];
    if (bone < 0) continue;
    if (track.target == TrackTarget::rotation)
      binding.rotation_track[bone] = static_cast<uint32_t>(t);
    else if (track.target == TrackTarget::translation && bone == 0)
      binding.root_translation_track[0] = static_cast<uint32_t>(t);
  }
  return binding;
}

bool SampleClipJob::validate() const {
  if (clip == nullptr || binding == nullptr || skeleton == nullptr) return false;
  if (!std::isfinite(time)) return false;
  if (cursors.size() < clip->tracks.size()) return false;
  if (rotations.size() < skeleton->bone_count()) return false;
  if (binding->rotation_track.size() != skeleton->bone_count() ||
      binding->root_translation_track.size() != 1)
    return false;
  // A binding made for another clip would index tracks this one does not have.
  const size_t tracks = clip->tracks.size();
  for (uint32_t t : binding->rotation_track)
    if (t != ClipBinding::kNone && t >= tracks) return false;
  const uint32_t root = binding->root_translation_track[0];
  return root == ClipBinding::kNone || root < tracks;
}

bool SampleClipJob::run() const {
  if (!validate()) return false;
  const auto rest = skeleton->rest_rotations();
  for (uint32_t bone = 0; bone < skeleton->bone_count(); ++bone) {
    const uint32_t t = binding->rotation_track[bone];
    if (t == ClipBinding::kNone) {
      rotations[bone] = rest[bone];
      continue;
    }
    const glm::vec4 q = sample_track(clip->tracks[t], time, &cursors[t]);
    rotations[bone] = live_quat{q.x, q.y, q.z, q.w};
  }
  if (root_translation != nullptr) {
    const uint32_t t = binding->root_translation_track[0];
    const glm::vec3 p = t == ClipBinding::kNone
                            ? rest_root_translation
                            : glm::vec3(sample_track(clip->tracks[t], time, &cursors[t]));
    *root_translation = to_live(p);
  }
  return true;
}

}  // namespace live
