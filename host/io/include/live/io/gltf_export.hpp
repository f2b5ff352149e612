// Binary glTF export: a character's mesh and skin with clips, viewable in any glTF viewer and
// valid for the Khronos glTF Validator.
#ifndef LIVE_IO_GLTF_EXPORT_HPP
#define LIVE_IO_GLTF_EXPORT_HPP

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "live/host/character.hpp"
#include "live/host/result.hpp"

namespace live::io {

// One skin over the character's skeleton (a node per bone, rest pose as node transforms), its
// shape layer as skinned meshes (rigid meshes become meshes skinned to their one bone), and one
// animation per clip, its samplers' interpolation kept. Clip bones the skeleton lacks are
// skipped.
Result<std::vector<uint8_t>> format_glb(const Character& character,
                                        std::span<const Clip* const> clips);
// Written atomically: a temporary file renamed into place.
Status save_glb(const std::filesystem::path& file, const Character& character,
                std::span<const Clip* const> clips);

}  // namespace live::io

#endif  // LIVE_IO_GLTF_EXPORT_HPP
