// glTF 2.0 import (.gltf with external or data-URI buffers, .glb) through tinygltf, with the
// checks tinygltf does not make.
#ifndef LIVE_IO_GLTF_IMPORT_HPP
#define LIVE_IO_GLTF_IMPORT_HPP

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "live/host/character.hpp"
#include "live/host/result.hpp"

namespace live::io {

// The first skin becomes the skeleton (its joints, with the nodes between them, parents first;
// rest pose from the node transforms; the transforms of the nodes above the skeleton folded into
// the root), its skinned meshes the shape layer (with the inverse bind matrices). A file without
// a skin gives a skeleton of its scene's nodes (several roots under one added root), each mesh
// rigid on its node. Every animation becomes a clip (unnamed ones: "animation_<index>"), its
// samplers' interpolation kept. Errors name the file and the place (the Khronos validator's JSON
// pointer, dotted), and `where` holds the place alone: `Fox.glb: animations[0].channels[1].sampler:
// samplers[1] (LINEAR) has 2 input keys, so its output accessors[7] must have 2 values (one per
// key), found 3`. GLB container errors name a byte offset, JSON syntax errors `line:column`.
Result<ImportedModel> load_gltf(const std::filesystem::path& file);
// The same from bytes in memory (a .glb when they start with "glTF", JSON otherwise); external
// URIs are resolved against `base_dir`.
Result<ImportedModel> read_gltf(std::span<const uint8_t> bytes, const std::string& source,
                                const std::filesystem::path& base_dir);

}  // namespace live::io

#endif  // LIVE_IO_GLTF_IMPORT_HPP
