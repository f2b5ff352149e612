// libFuzzer target for the glTF reader: any bytes, as JSON or GLB (by the "glTF" magic), with no
// base directory, so that no file is ever read. Any crash, sanitizer report, leak, hang or huge
// allocation is a bug; an error result is the expected answer to most inputs.
#include <cstddef>
#include <cstdint>

#include "live/io/gltf_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto result = live::io::read_gltf({data, size}, "fuzz.gltf", {});
  if (result.ok()) {
    // A model that loads must be one LIVE can build a skeleton from.
    (void)result.value().skeleton.create();
  }
  return 0;
}
