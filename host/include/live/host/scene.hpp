// A scene: characters, named objects and the ground. A scene file is JSON; with none, LIVE uses
// its embedded default (the built-in humanoid, a red box, a chair).
#ifndef LIVE_HOST_SCENE_HPP
#define LIVE_HOST_SCENE_HPP

#include <live/host.h>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/math.hpp"
#include "live/host/result.hpp"
#include "live/host/skeleton.hpp"

namespace live {

struct SceneCharacter {
  std::string name;
  std::string model;  // "builtin:humanoid"
  std::shared_ptr<const Skeleton> skeleton;
  glm::vec3 position{0.0f};               // where it stands on the ground
  glm::vec3 rest_root_translation{0.0f};  // where its bone 0 stands at rest, in the world
};

struct SceneObject {
  std::string name;
  live_shape shape = LIVE_SHAPE_BOX;
  glm::vec3 size{1.0f};
  glm::vec4 color{1.0f};
  glm::vec3 position{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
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

// Reads a scene file. Errors name the file and the JSON path.
Result<Scene> load_scene(const std::filesystem::path& file);
Result<Scene> parse_scene(std::string_view text, const std::string& source);

}  // namespace live

#endif  // LIVE_HOST_SCENE_HPP
