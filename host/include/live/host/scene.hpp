// A scene: characters, named objects and the ground. A scene file is JSON; with none, LIVE uses
// its embedded default (the built-in humanoid, a red box, a chair).
#ifndef LIVE_HOST_SCENE_HPP
#define LIVE_HOST_SCENE_HPP

#include <live/host.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/character.hpp"
#include "live/host/math.hpp"
#include "live/host/result.hpp"
#include "live/host/skeleton.hpp"

namespace live {

struct SceneCharacter {
  std::string name;
  std::string model;  // "builtin:humanoid", or the model file
  // Its skeleton, shape layer, bone properties and clip library; shared with nobody else, so a
  // recording adds to this character's library alone.
  std::shared_ptr<Character> character;
  std::shared_ptr<const Skeleton> skeleton;  // character->skeleton
  glm::vec3 position{0.0f};                  // where it stands on the ground
  glm::vec3 rest_root_translation{0.0f};     // where its bone 0 stands at rest, in the world
};

// A key of an object's path: where its centre is at `time` (seconds of the session's clock).
struct ObjectKey {
  double time = 0.0;
  glm::vec3 position{0.0f};
};

struct SceneObject {
  std::string name;
  live_shape shape = LIVE_SHAPE_BOX;
  glm::vec3 size{1.0f};
  glm::vec4 color{1.0f};
  glm::vec3 position{0.0f};  // where it stands when it has no path
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  // A moving object (a ball to follow, a door handle that swings): keys in ascending time,
  // interpolated linearly, held before the first and after the last unless `path_loop`, which
  // repeats the path from its first key's time with the period last - first.
  std::vector<ObjectKey> path;
  bool path_loop = false;

  // Its centre at `time`: `position` without a path. Does not allocate.
  glm::vec3 position_at(double time) const;
};

struct Scene {
  std::string source;  // the file, or "<embedded default>"
  std::vector<SceneCharacter> characters;
  std::vector<SceneObject> objects;

  const SceneCharacter* find_character(std::string_view name) const;
  int character_index(std::string_view name) const;  // -1 when absent
  const SceneObject* find_object(std::string_view name) const;
};

Scene default_scene();

// How a scene file's models and clip files are read: the importers live apart from the runtime
// (live/io), so the program that reads scenes passes them in. Without them, a scene may use only
// the built-in humanoid. Paths are already resolved against the scene file's folder.
struct SceneLoaders {
  std::function<Result<std::shared_ptr<Character>>(const std::string& model)> character;
  std::function<Result<std::vector<Clip>>(const std::filesystem::path& file)> clips;
};

// Reads a scene file:
//   { "characters": [ { "name": "bob", "model": "models/Fox.glb", "position": [1, 0, 0],
//                       "clips": ["walk.bvh"] } ],
//     "objects": [ { "name": "red box", "shape": "box", "size": [0.2, 0.2, 0.2], ... } ] }
// Errors name the file and the JSON path; a model's own error is prefixed with that path.
Result<Scene> load_scene(const std::filesystem::path& file, const SceneLoaders& loaders = {});
Result<Scene> parse_scene(std::string_view text, const std::string& source,
                          const SceneLoaders& loaders = {},
                          const std::filesystem::path& base_dir = {});

}  // namespace live

#endif  // LIVE_HOST_SCENE_HPP
