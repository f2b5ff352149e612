// The playback MCM's benchmark (issue 4): characters of 64 bones, 3 playback tasks on every bone
// at the same priority (weights 0.2, 0.3, 0.5), each playing a 2 s clip of 30 keys per bone with
// rotation and translation keys, then the host's blending and forward kinematics.
//
//   BM_PlaybackFrame/N  the whole frame for N characters through a Session: states, winners, the
//                       real playback plugin's evaluate through the C ABI (x3), blending, FK;
// "per_character" is the time per character-frame. ozz-animation takes about 2.0 us (1
// character) to 3.3 us (1000) per character-frame for the same work (issue 4); measure the two
// side by side with ozz_reference/compare.sh, since figures taken apart on a shared machine
// differ by more than the programs do.
//
// Only the root's translation track reaches the pose (a live_pose_view carries local rotations
// and the root translation): root_motion is on, so it is sampled; the other bones' translation
// tracks are in the clip, as the issue asks, but playback has nowhere to write them.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "bench_support.hpp"
#include "live/host/plugins.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"
#include "skeleton64.hpp"

namespace live {
namespace {

using bench::kBones;
constexpr int kKeys = 30;
constexpr float kClipSeconds = 2.0f;

using bench::numbered;
using bench::skeleton64;

// 30 keys over 2 s per bone: a rotation swinging about an axis of its own, and a translation.
Clip bench_clip() {
  Clip clip;
  clip.name = "bench";
  clip.source = "benchmark";
  clip.frame_rate = (kKeys - 1) / kClipSeconds;
  for (uint32_t b = 0; b < kBones; ++b) {
    clip.bone_names.push_back(numbered("b", b));
    Track rotation, translation;
    rotation.bone = translation.bone = b;
    rotation.target = TrackTarget::rotation;
    translation.target = TrackTarget::translation;
    const glm::vec3 axis = glm::normalize(glm::vec3(std::sin(b * 1.3f), 1.0f, std::cos(b * 0.7f)));
    for (int k = 0; k < kKeys; ++k) {
      const float t = kClipSeconds * k / (kKeys - 1);
      const float angle = 0.6f * std::sin(6.2831853f * t / kClipSeconds + 0.1f * b);
      const glm::quat q = glm::angleAxis(angle, axis);
      rotation.times.push_back(t);
      rotation.values.insert(rotation.values.end(), {q.x, q.y, q.z, q.w});
      translation.times.push_back(t);
      translation.values.insert(translation.values.end(),
                                {0.01f * b, 0.9f + 0.02f * angle, 0.7f * t});
    }
    clip.tracks.push_back(std::move(rotation));
    clip.tracks.push_back(std::move(translation));
  }
  return clip;
}

std::shared_ptr<Character> bench_character() {
  static const std::shared_ptr<Character> character = [] {
    auto c = std::make_shared<Character>();
    c->name = "bench";
    c->source = "benchmark";
    c->skeleton = skeleton64();
    c->bone_properties.resize(kBones);
    c->rest_root_translation = glm::vec3(0.0f, 1.0f, 0.0f);
    if (!c->library.add(bench_clip())) std::abort();
    return c;
  }();
  return character;
}

const PluginRegistry& plugins() {
  return bench::real_plugins();
}

Scene scene_of(int64_t characters) {
  Scene scene;
  scene.source = "benchmark";
  for (int64_t i = 0; i < characters; ++i) {
    SceneCharacter c;
    c.name = numbered("c", i);
    c.model = "benchmark";
    // One character description shared by all: the clip is read, never changed.
    c.character = bench_character();
    c.skeleton = c.character->skeleton;
    c.position = glm::vec3(static_cast<float>(i), 0.0f, 0.0f);
    c.rest_root_translation = c.position + glm::vec3(0.0f, 1.0f, 0.0f);
    scene.characters.push_back(std::move(c));
  }
  return scene;
}

constexpr double kWeights[3] = {0.2, 0.3, 0.5};
constexpr double kOffsets[3] = {0.0, 0.5, 1.3};

TaskSpec playback_task(int task, const std::string& character) {
  TaskSpec spec;
  spec.id = numbered("t", task);
  spec.mcm = "playback";
  spec.character = character;
  spec.bones = {"all"};
  spec.start = 0.0;
  spec.priority = LIVE_PRIORITY_MEDIUM;
  spec.weight.value = kWeights[task];
  spec.params = ParamSet::defaults(*plugins().find_mcm("playback").descriptor);
  spec.params.find("clip")->text = "bench";
  spec.params.find("cyclic")->number = 1;
  spec.params.find("offset")->number = kOffsets[task];
  spec.params.find("root_motion")->number = 1;
  return spec;
}

void per_character(benchmark::State& state, int64_t characters) {
  bench::time_per_item(state, "per_character", characters);
}

void BM_PlaybackFrame(benchmark::State& state) {
  const int64_t characters = state.range(0);
  if (plugins().find_mcm("playback").descriptor == nullptr) {
    state.SkipWithError("the playback plugin was not found");
    return;
  }
  Session session(scene_of(characters), plugins(), SessionSettings{});
  for (int64_t c = 0; c < characters; ++c) {
    for (int task = 0; task < 3; ++task) {
      if (!session.add_task(playback_task(task, numbered("c", c)))) {
        state.SkipWithError("a task was refused");
        return;
      }
    }
  }
  session.step();  // the tasks start
  for (auto _ : state) {
    session.step();
    benchmark::DoNotOptimize(session.scheduler(0).pose().world_matrices.data());
  }
  // The benchmark measures the real thing only if bone 20 is the weighted blend of the three
  // clips at the session's time (the normalised, sign-aligned weighted sum: the default mode),
  // each sampled here by the host's own sampler. The clip's last pose repeats its first (the
  // swing is periodic over 2 s), so its cycle is 2 s.
  const Track& track = bench_character()->library.find("bench")->tracks[2 * 20];
  glm::vec4 blend(0.0f), first(0.0f);
  for (int task = 0; task < 3; ++task) {
    const double clip_time = std::fmod(kOffsets[task] + session.time(), kClipSeconds);
    const glm::vec4 q = sample_track(track, static_cast<float>(clip_time));
    if (task == 0) first = q;
    blend += static_cast<float>(kWeights[task]) * (glm::dot(first, q) < 0.0f ? -q : q);
  }
  blend = glm::normalize(blend);
  const live_quat& got = session.scheduler(0).pose().local_rotations[20];
  if (test::angle_between(got, live_quat{blend.x, blend.y, blend.z, blend.w}) > 2e-3) {
    state.SkipWithError("bone 20 is not the blend of the three clips");
  }
  per_character(state, characters);
}
BENCHMARK(BM_PlaybackFrame)->Arg(1)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace live
