// Loading a character from what a scene or a command names: a .glb/.gltf/.bvh file (with its
// description `<stem>.character.json` beside it when there is one) or "builtin:humanoid".
#ifndef LIVE_IO_LOAD_HPP
#define LIVE_IO_LOAD_HPP

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "live/host/character.hpp"
#include "live/host/plugins.hpp"
#include "live/host/result.hpp"
#include "live/host/scene.hpp"
#include "live/host/task_file.hpp"

namespace live::io {

struct LoadCharacterOptions {
  std::filesystem::path description;  // empty: `<stem>.character.json` beside the model, if any
};

Result<std::shared_ptr<Character>> load_character(const std::string& model,
                                                  const LoadCharacterOptions& options = {});

// Loads the clips of a file (glTF or BVH) for a character that has them by bone name.
Result<std::vector<Clip>> load_clips(const std::filesystem::path& file);

// A clip as the bytes of a file, by the file's extension: .bvh (io::format_bvh), else binary glTF
// with the character's mesh and skin (io::format_glb). Errors start with the file's name.
Result<std::vector<uint8_t>> format_clip_file(const std::filesystem::path& file,
                                              const Character& character, const Clip& clip);
// The same, written under a temporary name and renamed into place.
Status save_clip_file(const std::filesystem::path& file, const Character& character,
                      const Clip& clip);

// A task parameter that names a clip (declared with LIVE_PARAM_HINT_CLIP) may name a file
// instead: "walk.bvh" (its first clip) or "Fox.glb#Run". For each such value, loads the file's
// clips into the library of the task's character (a clip already there from the same file is
// reused) and rewrites the value to the clip's name in the library, so the generator sees
// library clips only. Relative files are read from `base_dir` (the task file's folder). Errors
// name the task file, the JSON path of the parameter and what the file holds.
Status resolve_clip_files(TaskFile& tasks, const Scene& scene, const PluginRegistry& plugins,
                          const std::filesystem::path& base_dir);

}  // namespace live::io

#endif  // LIVE_IO_LOAD_HPP
