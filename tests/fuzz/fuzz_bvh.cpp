// libFuzzer target for the BVH reader: any bytes must give a model or an error, never a crash,
// a hang, a sanitizer report or an allocation past the reader's limits.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "live/io/bvh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto model = live::io::read_bvh(text, "fuzz.bvh");
  if (model && !model.value().clips.empty()) {
    // What is read must hold together: the clip passes its own checks.
    const live::Status valid = model.value().clips[0].validate();
    if (!valid) __builtin_trap();
  }
  return 0;
}
