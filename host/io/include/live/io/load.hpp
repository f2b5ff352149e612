// Loading a character from what a scene or a command names: a .glb/.gltf/.bvh file (with its
// description `<stem>.character.json` beside it when there is one) or "builtin:humanoid".
#ifndef LIVE_IO_LOAD_HPP
#define LIVE_IO_LOAD_HPP

#include <filesystem>
#include <memory>
#include <string>

#include "live/host/character.hpp"
#include "live/host/result.hpp"

namespace live::io {

struct LoadCharacterOptions {
  std::filesystem::path description;  // empty: `<stem>.character.json` beside the model, if any
};

Result<std::shared_ptr<Character>> load_character(const std::string& model,
                                                  const LoadCharacterOptions& options = {});

// Loads the clips of a file (glTF or BVH) for a character that has them by bone name.
Result<std::vector<Clip>> load_clips(const std::filesystem::path& file);

}  // namespace live::io

#endif  // LIVE_IO_LOAD_HPP
