// What the livescript library tests share: a scene given as plain data (the Environment a host
// would be), which keeps every task, kill and diagnostic it receives.
#ifndef LIVE_TESTS_LIVESCRIPT_TEST_HPP
#define LIVE_TESTS_LIVESCRIPT_TEST_HPP

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "livescript.hpp"

namespace live::livescript::test {

struct Kill {
  std::string name;
  double time = 0;
};

class SceneData final : public Environment {
 public:
  std::optional<CharacterInfo> character;
  std::vector<ObjectInfo> objects;
  std::vector<ClipInfo> clips;
  // Decides on each task; the default takes them all.
  std::function<std::optional<Refusal>(const TaskRequest&)> judge;

  std::vector<TaskRequest> tasks;
  std::vector<Kill> kills;
  std::vector<Diagnostic> diagnostics;

  void report(const Diagnostic& diagnostic) override { diagnostics.push_back(diagnostic); }
  std::optional<CharacterInfo> first_character() override { return character; }
  std::optional<ObjectInfo> find_object(const std::string& name) override {
    for (const ObjectInfo& object : objects) {
      if (object.name == name) return object;
    }
    return std::nullopt;
  }
  std::vector<std::string> object_names() override {
    std::vector<std::string> names;
    for (const ObjectInfo& object : objects)
      names.push_back(object.name);
    return names;
  }
  std::optional<ClipInfo> find_clip(const std::string& name) override {
    for (const ClipInfo& clip : clips) {
      if (clip.name == name) return clip;
    }
    return std::nullopt;
  }
  std::optional<Refusal> add_task(const TaskRequest& request) override {
    if (judge) {
      if (auto refused = judge(request)) return refused;
    }
    tasks.push_back(request);
    return std::nullopt;
  }
  std::optional<Refusal> kill_task(const std::string& name, double time) override {
    kills.push_back(Kill{name, time});
    return std::nullopt;
  }
};

// A scene like the default one, with round numbers: the character at (1, 0, 2) facing +Z, a red
// box at (3, 0.25, 6), a chair at (-1, 0.45, 0.5); a walk of 1.2 s moving (0.3, 0, 1.2), a stand
// that does not move, and sit, reach and wave clips.
inline SceneData round_scene() {
  SceneData scene;
  scene.character = CharacterInfo{"humanoid", {1, 0, 2}, 0, 0.95};
  scene.objects = {{"stand", {0, 0.5, -2}, {0.5, 1, 0.5}, "box"},
                   {"red box", {3, 0.25, 6}, {0.5, 0.5, 0.5}, "box"},
                   {"chair", {-1, 0.45, 0.5}, {0.5, 0.9, 0.5}, "box"}};
  scene.clips = {{"walk", 1.2, {0.3, 0, 1.2}},
                 {"stand", 0, {0, 0, 0}},
                 {"sit", 2, {0, -0.4, -0.3}},
                 {"reach", 1, {0, 0, 0}},
                 {"wave", 1.2, {0, 0, 0}}};
  return scene;
}

// Collects what a load reports.
class Diagnostics final : public DiagnosticSink {
 public:
  void report(const Diagnostic& diagnostic) override { all.push_back(diagnostic); }
  std::vector<Diagnostic> all;
};

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The shipped order library, from the source tree.
inline std::string order_library() {
  return read_file(std::filesystem::path(LIVE_SOURCE_DIR) / "plugins/livescript/orders.live");
}

inline const ParamValue* find_param(const TaskRequest& task, const std::string& id) {
  for (const ParamValue& param : task.params) {
    if (param.id == id) return &param;
  }
  return nullptr;
}

}  // namespace live::livescript::test

#endif  // LIVE_TESTS_LIVESCRIPT_TEST_HPP
