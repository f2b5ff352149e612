// What the benchmarks share: the real plugins, loaded once, and the counter of time per item
// (per character, per frame) that they report beside Google Benchmark's time per iteration.
#ifndef LIVE_TESTS_BENCH_BENCH_SUPPORT_HPP
#define LIVE_TESTS_BENCH_BENCH_SUPPORT_HPP

#include <benchmark/benchmark.h>

#include <cstdint>

#include "live/host/plugins.hpp"
#include "live_test.hpp"

namespace live::bench {

// The plugins of plugins/, as built, loaded on first use.
inline const PluginRegistry& real_plugins() {
  static PluginRegistry registry;
  static bool loaded = [] {
    test::load_real_plugins(registry);
    return true;
  }();
  (void)loaded;
  return registry;
}

// Reports `name` as the time per item, for `items` items per iteration.
inline void time_per_item(benchmark::State& state, const char* name, int64_t items) {
  state.counters[name] =
      benchmark::Counter(static_cast<double>(state.iterations() * items),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace live::bench

#endif  // LIVE_TESTS_BENCH_BENCH_SUPPORT_HPP
