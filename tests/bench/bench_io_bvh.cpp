// Benchmarks of live_io_bvh: loading cmu_131_01_walk.bvh (31 joints, 994 frames, 716 kB), from
// memory and from the file, and the cost per joint of sampling the clip it gives.
#include <benchmark/benchmark.h>

#include <memory>

#include "live/host/character.hpp"
#include "live/host/files.hpp"
#include "live/io/bvh.hpp"
#include "live_test.hpp"

namespace {

const std::filesystem::path& walk_file() {
  static const std::filesystem::path file = live::test::data_dir() / "bvh" / "cmu_131_01_walk.bvh";
  return file;
}

void BM_ParseWalkFromMemory(benchmark::State& state) {
  auto text = live::read_text_file(walk_file());
  if (!text) {
    state.SkipWithError(text.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    auto model = live::io::read_bvh(text.value(), walk_file().string());
    if (!model) state.SkipWithError(model.error().message.c_str());
    benchmark::DoNotOptimize(model);
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(text.value().size()));
}
BENCHMARK(BM_ParseWalkFromMemory)->Unit(benchmark::kMillisecond);

void BM_LoadWalkFromFile(benchmark::State& state) {
  for (auto _ : state) {
    auto model = live::io::load_bvh(walk_file());
    if (!model) state.SkipWithError(model.error().message.c_str());
    benchmark::DoNotOptimize(model);
  }
}
BENCHMARK(BM_LoadWalkFromFile)->Unit(benchmark::kMillisecond);

// One SampleClipJob over the whole skeleton per iteration, at times that move on by 1/120 s (as
// playback does) and wrap at the clip's end.
void BM_SampleWalkPerJoint(benchmark::State& state) {
  auto model = live::io::load_bvh(walk_file());
  if (!model) {
    state.SkipWithError(model.error().message.c_str());
    return;
  }
  auto character = live::build_character(std::move(model.value()), nullptr);
  if (!character) {
    state.SkipWithError(character.error().message.c_str());
    return;
  }
  const live::Character& c = *character.value();
  const live::Clip& clip = c.library.at(0);
  const live::ClipBinding binding = live::bind_clip(clip, *c.skeleton);
  std::vector<uint32_t> cursors(clip.tracks.size(), 0);
  std::vector<live_quat> rotations(c.skeleton->bone_count());
  live_vec3 root{};
  live::SampleClipJob job;
  job.clip = &clip;
  job.binding = &binding;
  job.skeleton = c.skeleton.get();
  job.rest_root_translation = c.rest_root_translation;
  job.cursors = cursors;
  job.rotations = rotations;
  job.root_translation = &root;
  const float end = clip.end_time();
  float time = 0.0f;
  for (auto _ : state) {
    job.time = time;
    if (!job.run()) state.SkipWithError("SampleClipJob refused its inputs");
    benchmark::DoNotOptimize(rotations.data());
    time += 1.0f / 120.0f;
    if (time > end) time = 0.0f;
  }
  const double joints = c.skeleton->bone_count();
  state.counters["joints"] = joints;
  state.counters["joints_per_second"] =
      benchmark::Counter(double(state.iterations()) * joints, benchmark::Counter::kIsRate);
  state.counters["time_per_joint"] =
      benchmark::Counter(double(state.iterations()) * joints,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SampleWalkPerJoint);

}  // namespace
