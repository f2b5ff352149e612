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
// skipped (a clip left with no track gives no animation, as glTF needs a channel). A one-key
// CUBICSPLINE track is written as LINEAR (glTF needs two keys for a spline; one key samples the
// same). Rotations are normalised; weights are normalised, a joint named twice merged.
//
// Errors (one message, the place in `Error::where`): no bones, a clip that fails
// Clip::validate() or animates a bone's property twice, non-finite numbers, indices, joints or
// bones out of range, counts that do not match, names that are not UTF-8.
Result<std::vector<uint8_t>> format_glb(const Character& character,
                                        std::span<const Clip* const> clips);
// Written atomically: a temporary file renamed into place, so a failure leaves neither the file
// nor the temporary; an error names the file and says why.
Status save_glb(const std::filesystem::path& file, const Character& character,
                std::span<const Clip* const> clips);

}  // namespace live::io

#endif  // LIVE_IO_GLTF_EXPORT_HPP
