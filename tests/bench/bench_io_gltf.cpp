// glTF import figures: load time of CesiumMan (from memory and from the file), and the cost of
// sampling a whole skeleton's pose from an imported clip, per call and per joint.
//   build/release/bin/bench_io_gltf --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "live/host/clip.hpp"
#include "live/host/skeleton.hpp"
#include "live/io/gltf_import.hpp"
#include "live_test.hpp"

namespace {

std::vector<uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void BM_ReadGltfCesiumManFromMemory(benchmark::State& state) {
  const std::filesystem::path file = live::test::data_dir() / "gltf/CesiumMan.glb";
  const std::vector<uint8_t> bytes = read_bytes(file);
  for (auto _ : state) {
    auto model = live::io::read_gltf(bytes, "CesiumMan.glb", {});
    if (!model) state.SkipWithError(model.error().message.c_str());
    benchmark::DoNotOptimize(model);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_ReadGltfCesiumManFromMemory)->Unit(benchmark::kMillisecond);

void BM_LoadGltfCesiumManFromFile(benchmark::State& state) {
  const std::filesystem::path file = live::test::data_dir() / "gltf/CesiumMan.glb";
  for (auto _ : state) {
    auto model = live::io::load_gltf(file);
    if (!model) state.SkipWithError(model.error().message.c_str());
    benchmark::DoNotOptimize(model);
  }
}
BENCHMARK(BM_LoadGltfCesiumManFromFile)->Unit(benchmark::kMillisecond);

// Samples `clip_name` of `file` over the whole skeleton with SampleClipJob, stepping time by
// 1/60 s through the clip as playback does (so the cursors move forward).
void sample_clip(benchmark::State& state, const char* file, const char* clip_name) {
  auto model = live::io::load_gltf(live::test::data_dir() / file);
  if (!model) return state.SkipWithError(model.error().message.c_str());
  auto skeleton = model.value().skeleton.create();
  if (!skeleton) return state.SkipWithError(skeleton.error().message.c_str());
  const live::Clip* clip = nullptr;
  for (const live::Clip& c : model.value().clips)
    if (c.name == clip_name) clip = &c;
  if (clip == nullptr) return state.SkipWithError("no such clip");
  const live::ClipBinding binding = live::bind_clip(*clip, *skeleton.value());
  std::vector<uint32_t> cursors(clip->tracks.size(), 0);
  std::vector<live_quat> rotations(skeleton.value()->bone_count());
  live_vec3 root{};
  live::SampleClipJob job;
  job.clip = clip;
  job.binding = &binding;
  job.skeleton = skeleton.value().get();
  job.rest_root_translation = model.value().rest_root_translation;
  job.cursors = cursors;
  job.rotations = rotations;
  job.root_translation = &root;
  const float duration = clip->duration();
  float time = 0.0f;
  for (auto _ : state) {
    job.time = time;
    if (!job.run()) return state.SkipWithError("SampleClipJob failed");
    benchmark::DoNotOptimize(rotations.data());
    time += 1.0f / 60.0f;
    if (time > duration) {
      time = 0.0f;
      std::fill(cursors.begin(), cursors.end(), 0u);
    }
  }
  const double joints = skeleton.value()->bone_count();
  state.counters["joints"] = joints;
  // Time per joint: the inverted rate of joints sampled per second.
  state.counters["per_joint"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * joints,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_SampleCesiumManWalk(benchmark::State& state) {
  sample_clip(state, "gltf/CesiumMan.glb", "animation_0");
}
BENCHMARK(BM_SampleCesiumManWalk);

void BM_SampleFoxRun(benchmark::State& state) {
  sample_clip(state, "gltf/Fox.glb", "Run");
}
BENCHMARK(BM_SampleFoxRun);

}  // namespace
