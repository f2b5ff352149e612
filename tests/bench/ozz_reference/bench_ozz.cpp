// ozz-animation doing the work of bench_playback.cpp, for a side-by-side comparison on the same
// machine (see README.md here): the figures of two programs measured apart on a shared machine
// differ by more than the programs do.
//
// The same work, the ozz way: a 64-joint skeleton of skeleton64.hpp's topology (RawSkeleton and
// SkeletonBuilder); one 2 s animation with, per joint, the 30 rotation and 30 translation keys of
// bench_clip() and one scale key (RawAnimation and AnimationBuilder, no keyframe reduction). Per
// character and frame: three SamplingJob runs, each with its own SamplingJob::Context, at clip
// offsets 0.0, 0.5 and 1.3 s looping over the 2 s cycle; a BlendingJob of the three layers
// (weights 0.2, 0.3, 0.5, the skeleton's rest pose underneath); a LocalToModelJob into 64
// Float4x4. Each character owns its contexts, locals and matrices; the animation and the
// skeleton are shared. Time advances by 1/60 s per iteration, as a Session's does.
//
//   BM_OzzFrame/N                         as above;
//   BM_OzzFrameRootTranslationOnly/N      the other joints' translations are one constant key:
//                                         a LIVE pose carries rotations and the root's
//                                         translation only, so this is the closer work.
// "per_character" is bench_playback.cpp's counter: the time per character-frame.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "ozz/animation/offline/animation_builder.h"
#include "ozz/animation/offline/raw_animation.h"
#include "ozz/animation/offline/raw_skeleton.h"
#include "ozz/animation/offline/skeleton_builder.h"
#include "ozz/animation/runtime/animation.h"
#include "ozz/animation/runtime/blending_job.h"
#include "ozz/animation/runtime/local_to_model_job.h"
#include "ozz/animation/runtime/sampling_job.h"
#include "ozz/animation/runtime/skeleton.h"
#include "ozz/base/containers/vector.h"
#include "ozz/base/maths/simd_math.h"
#include "ozz/base/maths/soa_transform.h"
#include "ozz/base/memory/unique_ptr.h"

namespace {

constexpr int kBones = 64;
constexpr int kKeys = 30;
constexpr float kClipSeconds = 2.0f;
constexpr double kFrame = 1.0 / 60.0;
constexpr double kWeights[3] = {0.2, 0.3, 0.5};
constexpr double kOffsets[3] = {0.0, 0.5, 1.3};

std::string numbered(const char* prefix, int n) {
  std::string name = prefix;
  name += std::to_string(n);
  return name;
}

using ozz::animation::offline::RawSkeleton;

RawSkeleton::Joint make_joint(int index, const ozz::math::Float3& translation) {
  RawSkeleton::Joint joint;
  const std::string name = numbered("b", index);
  joint.name = name.c_str();
  joint.transform.translation = translation;
  joint.transform.rotation = ozz::math::Quaternion::identity();
  joint.transform.scale = ozz::math::Float3::one();
  return joint;
}

// skeleton64(): b0 root; spine b1..b7, each a child of the previous, (0, 0.1, 0);
// four limbs of 14 joints, limbs 0 and 1 hang from b7, limbs 2 and 3 from b0,
// each joint (+-0.05, -0.05, 0), + for even limbs. Identity rest rotations.
// Children are added so that ozz's depth-first joint order is b0, b1, ..., b63,
// i.e. ozz joint i is our bone i (checked at start-up).
ozz::unique_ptr<ozz::animation::Skeleton> skeleton64() {
  RawSkeleton raw;
  raw.roots.push_back(make_joint(0, ozz::math::Float3(0.f, 0.f, 0.f)));

  // Builds a chain of joints starting at index first, hanging from parent.
  auto chain = [](RawSkeleton::Joint* parent, int first, int count, const ozz::math::Float3& t) {
    RawSkeleton::Joint* at = parent;
    for (int k = 0; k < count; ++k) {
      at->children.push_back(make_joint(first + k, t));
      at = &at->children.back();
    }
  };

  // Spine first (so that it comes right after b0 in depth-first order).
  chain(&raw.roots[0], 1, 7, ozz::math::Float3(0.f, 0.1f, 0.f));
  RawSkeleton::Joint* b7 = &raw.roots[0];
  for (int i = 1; i <= 7; ++i)
    b7 = &b7->children[0];
  int next = 8;
  for (int limb = 0; limb < 4; ++limb, next += 14) {
    const ozz::math::Float3 t(limb % 2 ? -0.05f : 0.05f, -0.05f, 0.f);
    chain(limb < 2 ? b7 : &raw.roots[0], next, 14, t);
  }
  if (!raw.Validate() || raw.num_joints() != kBones) std::abort();
  return ozz::animation::offline::SkeletonBuilder()(raw);
}

// bench_clip(): for every bone b, 30 keys over 2 s:
// rotation angleAxis(0.6 * sin(2 pi t / 2 + 0.1 b), normalize(sin(1.3 b), 1, cos(0.7 b)))
// translation (0.01 b, 0.9 + 0.02 angle, 0.7 t); plus one scale key (1, 1, 1).
ozz::math::Quaternion key_rotation(int b, int k, float* angle_out = nullptr) {
  const float t = kClipSeconds * k / (kKeys - 1);
  const float bf = static_cast<float>(b);
  const ozz::math::Float3 axis =
      ozz::math::Normalize(ozz::math::Float3(std::sin(bf * 1.3f), 1.0f, std::cos(bf * 0.7f)));
  const float angle = 0.6f * std::sin(6.2831853f * t / kClipSeconds + 0.1f * bf);
  if (angle_out) *angle_out = angle;
  // Same as glm::angleAxis: (axis * sin(angle / 2), cos(angle / 2)).
  const float s = std::sin(angle * 0.5f);
  return ozz::math::Quaternion(axis.x * s, axis.y * s, axis.z * s, std::cos(angle * 0.5f));
}

// root_translation_only: the joints other than the root keep one constant translation key.
ozz::unique_ptr<ozz::animation::Animation> bench_clip(bool root_translation_only) {
  ozz::animation::offline::RawAnimation raw;
  raw.duration = kClipSeconds;
  raw.name = "bench";
  raw.tracks.resize(kBones);
  for (int b = 0; b < kBones; ++b) {
    auto& track = raw.tracks[b];
    for (int k = 0; k < kKeys; ++k) {
      const float t = kClipSeconds * k / (kKeys - 1);
      float angle = 0.f;
      const ozz::math::Quaternion q = key_rotation(b, k, &angle);
      track.rotations.push_back({t, q});
      if (root_translation_only && b != 0) {
        if (k == 0) track.translations.push_back({0.f, ozz::math::Float3(0.01f * b, 0.9f, 0.f)});
        continue;
      }
      track.translations.push_back(
          {t, ozz::math::Float3(0.01f * b, 0.9f + 0.02f * angle, 0.7f * t)});
    }
    track.scales.push_back({0.f, ozz::math::Float3::one()});
  }
  if (!raw.Validate()) std::abort();
  ozz::animation::offline::AnimationBuilder builder;  // No optimisation.
  return builder(raw);
}

struct Shared {
  ozz::unique_ptr<ozz::animation::Skeleton> skeleton = skeleton64();
  ozz::unique_ptr<ozz::animation::Animation> animation = bench_clip(false);
  ozz::unique_ptr<ozz::animation::Animation> root_translation_only = bench_clip(true);
};

const Shared& shared() {
  static const Shared s = [] {
    Shared r;
    if (!r.skeleton || !r.animation || !r.root_translation_only) std::abort();
    // ozz joint i must be our bone i (depth-first order of the raw skeleton).
    const auto names = r.skeleton->joint_names();
    for (int i = 0; i < kBones; ++i) {
      if (numbered("b", i) != names[i]) std::abort();
    }
    return r;
  }();
  return s;
}

// Everything a character owns, allocated once before the timed loop.
struct Character {
  explicit Character(int num_joints, int num_soa) : blended(num_soa), models(num_joints) {
    for (int task = 0; task < 3; ++task) {
      contexts[task].reset(new ozz::animation::SamplingJob::Context(num_joints));
      locals[task].resize(num_soa);
    }
  }
  std::unique_ptr<ozz::animation::SamplingJob::Context> contexts[3];
  ozz::vector<ozz::math::SoaTransform> locals[3];
  ozz::vector<ozz::math::SoaTransform> blended;
  ozz::vector<ozz::math::Float4x4> models;
};

bool frame(const Shared& s, const ozz::animation::Animation& animation, Character& c, double time) {
  ozz::animation::BlendingJob::Layer layers[3];
  for (int task = 0; task < 3; ++task) {
    ozz::animation::SamplingJob sampling;
    sampling.animation = &animation;
    sampling.context = c.contexts[task].get();
    sampling.ratio =
        static_cast<float>(std::fmod(kOffsets[task] + time, double{kClipSeconds}) / kClipSeconds);
    sampling.output = ozz::make_span(c.locals[task]);
    if (!sampling.Run()) return false;
    layers[task].transform = ozz::make_span(c.locals[task]);
    layers[task].weight = static_cast<float>(kWeights[task]);
  }
  ozz::animation::BlendingJob blending;
  blending.layers = layers;
  blending.rest_pose = s.skeleton->joint_rest_poses();
  blending.output = ozz::make_span(c.blended);
  if (!blending.Run()) return false;

  ozz::animation::LocalToModelJob ltm;
  ltm.skeleton = s.skeleton.get();
  ltm.input = ozz::make_span(c.blended);
  ltm.output = ozz::make_span(c.models);
  return ltm.Run();
}

// Our own sampler of the raw keys: slerp between the two keys around clip_time.
ozz::math::Quaternion sample_raw_rotation(int bone, double clip_time) {
  const double step = kClipSeconds / (kKeys - 1);
  int k = static_cast<int>(clip_time / step);
  if (k > kKeys - 2) k = kKeys - 2;
  const float alpha = static_cast<float>((clip_time - k * step) / step);
  ozz::math::Quaternion a = key_rotation(bone, k);
  ozz::math::Quaternion b = key_rotation(bone, k + 1);
  // Own slerp, in double (ozz::math::SLerp returns _a outright when the keys
  // are closer than acos(.999), which these keys are).
  double dot = double{a.x} * b.x + double{a.y} * b.y + double{a.z} * b.z + double{a.w} * b.w;
  if (dot < 0.0) {
    b = -b;
    dot = -dot;
  }
  double wa = 1.0 - alpha, wb = alpha;
  if (dot < 1.0 - 1e-12) {
    const double theta = std::acos(dot > 1.0 ? 1.0 : dot);
    const double sin_theta = std::sin(theta);
    wa = std::sin((1.0 - alpha) * theta) / sin_theta;
    wb = std::sin(alpha * theta) / sin_theta;
  }
  return ozz::math::Normalize(ozz::math::Quaternion(
      static_cast<float>(wa * a.x + wb * b.x), static_cast<float>(wa * a.y + wb * b.y),
      static_cast<float>(wa * a.z + wb * b.z), static_cast<float>(wa * a.w + wb * b.w)));
}

void per_character(benchmark::State& state, int64_t characters) {
  state.counters["per_character"] =
      benchmark::Counter(static_cast<double>(state.iterations() * characters),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void run_frames(benchmark::State& state, bool root_translation_only) {
  const int64_t characters = state.range(0);
  const Shared& s = shared();
  const ozz::animation::Animation& animation =
      root_translation_only ? *s.root_translation_only : *s.animation;
  const int num_joints = s.skeleton->num_joints();
  const int num_soa = s.skeleton->num_soa_joints();

  std::vector<std::unique_ptr<Character>> crowd;
  crowd.reserve(static_cast<size_t>(characters));
  for (int64_t i = 0; i < characters; ++i) {
    crowd.emplace_back(new Character(num_joints, num_soa));
  }

  double time = 0.0;
  for (auto& c : crowd) {  // The tasks start (untimed), like session.step().
    if (!frame(s, animation, *c, time)) {
      state.SkipWithError("an ozz job failed");
      return;
    }
  }
  for (auto _ : state) {
    time += kFrame;
    for (auto& c : crowd) {
      frame(s, animation, *c, time);
    }
    benchmark::DoNotOptimize(crowd[0]->models.data());
  }

  // Joint 20's blended local rotation must be the normalised, sign-aligned
  // weighted blend of the three clips at the last frame's time, each sampled
  // here from the raw keys with our own slerp.
  ozz::math::Quaternion blend(0.f, 0.f, 0.f, 0.f), first;
  for (int task = 0; task < 3; ++task) {
    const double clip_time = std::fmod(kOffsets[task] + time, double{kClipSeconds});
    ozz::math::Quaternion q = sample_raw_rotation(20, clip_time);
    if (task == 0) first = q;
    if (ozz::math::Dot(first, q) < 0.f) q = -q;
    blend = blend + q * static_cast<float>(kWeights[task]);
  }
  blend = ozz::math::Normalize(blend);
  const ozz::math::SoaQuaternion& r = crowd[0]->blended[20 / 4].rotation;
  float x[4], y[4], z[4], w[4];
  ozz::math::StorePtrU(r.x, x);
  ozz::math::StorePtrU(r.y, y);
  ozz::math::StorePtrU(r.z, z);
  ozz::math::StorePtrU(r.w, w);
  const int lane = 20 % 4;
  const ozz::math::Quaternion got(x[lane], y[lane], z[lane], w[lane]);
  // Dot in double: a float dot near 1 only resolves angles of ~7e-4 rad.
  const double dot = std::fabs(double{got.x} * blend.x + double{got.y} * blend.y +
                               double{got.z} * blend.z + double{got.w} * blend.w);
  const double angle = 2.0 * std::acos(dot > 1.0 ? 1.0 : dot);
  state.counters["check_rad"] = angle;
  if (angle > 2e-3) {
    state.SkipWithError("joint 20 is not the blend of the three clips");
  }
  per_character(state, characters);
}
void BM_OzzFrame(benchmark::State& state) {
  run_frames(state, false);
}
void BM_OzzFrameRootTranslationOnly(benchmark::State& state) {
  run_frames(state, true);
}
BENCHMARK(BM_OzzFrame)->Arg(1)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OzzFrameRootTranslationOnly)
    ->Arg(1)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
