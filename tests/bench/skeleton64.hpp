// The benchmarks' character: 64 bones (a root, a spine of 7, four limbs of 14), shared so that
// every benchmark measures the same skeleton.
#ifndef LIVE_TESTS_BENCH_SKELETON64_HPP
#define LIVE_TESTS_BENCH_SKELETON64_HPP

#include <cstdint>
#include <memory>
#include <string>

#include "live/host/skeleton.hpp"

namespace live::bench {

inline constexpr uint32_t kBones = 64;

// "b12": appended, not concatenated, which GCC 12 warns about wrongly (-Wrestrict) at -O3.
inline std::string numbered(const char* prefix, int64_t n) {
  std::string name = prefix;
  name += std::to_string(n);
  return name;
}

// 64 bones: a root, a spine of 7, and four limbs of 14.
inline std::shared_ptr<const Skeleton> skeleton64() {
  static const std::shared_ptr<const Skeleton> skeleton = [] {
    SkeletonSettings settings;
    settings.bones.push_back({"b0", "", {0, 0, 0}, {1, 0, 0, 0}});
    std::string parent = "b0";
    for (int i = 1; i <= 7; ++i) {
      const std::string name = numbered("b", i);
      settings.bones.push_back({name, parent, {0, 0.1f, 0}, {1, 0, 0, 0}});
      parent = name;
    }
    int next = 8;
    for (int limb = 0; limb < 4; ++limb) {
      parent = limb < 2 ? "b7" : "b0";
      for (int k = 0; k < 14; ++k, ++next) {
        const std::string name = numbered("b", next);
        settings.bones.push_back(
            {name, parent, {limb % 2 ? -0.05f : 0.05f, -0.05f, 0}, {1, 0, 0, 0}});
        parent = name;
      }
    }
    return settings.create().value();
  }();
  return skeleton;
}

}  // namespace live::bench

#endif  // LIVE_TESTS_BENCH_SKELETON64_HPP
