// The built-in humanoid's body (BodyMeshSettings::create): what making it costs, paid once per
// process when the first humanoid is made.
#include <benchmark/benchmark.h>

#include "live/host/humanoid.hpp"

namespace {

void BM_HumanoidBody(benchmark::State& state) {
  const live::BodyMeshSettings settings = live::humanoid_body_settings();
  size_t vertices = 0;
  for (auto _ : state) {
    auto mesh = settings.create(*live::builtin_humanoid());
    if (!mesh) {
      state.SkipWithError(mesh.error().message.c_str());
      return;
    }
    vertices = mesh.value().positions.size();
    benchmark::DoNotOptimize(mesh);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_HumanoidBody)->Unit(benchmark::kMillisecond);

}  // namespace
