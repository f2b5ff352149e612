#include "live/host/scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "json_reader.hpp"
#include "live/host/euler.hpp"
#include "live/host/files.hpp"
#include "live/host/humanoid.hpp"

namespace live {

namespace {

constexpr const char* kBuiltinHumanoid = "builtin:humanoid";
constexpr float kMaxCoordinate = 1e4f;  // metres: a scene larger than 10 km is a typo

SceneCharacter scene_character(std::string name, std::string model,
                               std::shared_ptr<Character> character, glm::vec3 position) {
  SceneCharacter placed;
  placed.name = std::move(name);
  placed.model = std::move(model);
  character->name = placed.name;
  placed.skeleton = character->skeleton;
  placed.position = position;
  placed.rest_root_translation = position + character->rest_root_translation;
  placed.character = std::move(character);
  return placed;
}

// The built-in humanoid of a scene comes with its own clips, so that the orders of the default
// order library (walk, sit, reach, wave) work on any scene that uses it.
SceneCharacter humanoid_character(std::string name, glm::vec3 position) {
  return scene_character(std::move(name), kBuiltinHumanoid, make_humanoid_with_clips(), position);
}

SceneObject object(std::string name, live_shape shape, glm::vec3 size, glm::vec4 color,
                   glm::vec3 position) {
  SceneObject o;
  o.name = std::move(name);
  o.shape = shape;
  o.size = size;
  o.color = color;
  o.position = position;
  return o;
}

std::optional<live_shape> parse_shape(std::string_view name) {
  if (name == "box") return LIVE_SHAPE_BOX;
  if (name == "sphere") return LIVE_SHAPE_SPHERE;
  if (name == "capsule") return LIVE_SHAPE_CAPSULE;
  return std::nullopt;
}

// Reads an array of `count` numbers within [min_value, max_value].
template <int N>
Result<glm::vec<N, float>> read_vector(const jsonio::Reader& reader, const nlohmann::json& value,
                                       const std::string& path, float min_value, float max_value) {
  if (!value.is_array() || value.size() != N) {
    return reader.expected(path, "an array of " + std::to_string(N) + " numbers", value);
  }
  glm::vec<N, float> v(0.0f);
  for (int i = 0; i < N; ++i) {
    auto x = reader.number(value[i], jsonio::index_path(path, i), min_value, max_value);
    if (!x) return x.error();
    v[i] = static_cast<float>(x.value());
  }
  return v;
}

// An object's "path": [{"time": t, "position": [x, y, z]}, ...], times strictly ascending.
Result<std::vector<ObjectKey>> read_object_path(const jsonio::Reader& reader,
                                                const nlohmann::json& value,
                                                const std::string& path) {
  constexpr double kMaxTime = 86400.0;  // a day of scene time
  constexpr size_t kMaxKeys = 100000;
  if (!value.is_array() || value.empty() || value.size() > kMaxKeys) {
    return reader.expected(path, "an array of 1 to 100000 keys {\"time\", \"position\"}", value);
  }
  std::vector<ObjectKey> keys;
  keys.reserve(value.size());
  for (size_t k = 0; k < value.size(); ++k) {
    const std::string key_path = jsonio::index_path(path, k);
    const nlohmann::json& item = value[k];
    if (!item.is_object()) return reader.expected(key_path, "an object", item);
    if (auto bad = reader.check_keys(item, key_path, {"time", "position"})) return *bad;
    if (!item.contains("time") || !item.contains("position"))
      return reader.fail(key_path, "a key needs a \"time\" and a \"position\"");
    auto time = reader.number(item["time"], jsonio::key_path(key_path, "time"), 0.0, kMaxTime);
    if (!time) return time.error();
    if (!keys.empty() && time.value() <= keys.back().time) {
      return reader.expected(jsonio::key_path(key_path, "time"), "a time after the previous key's",
                             item["time"]);
    }
    auto position = read_vector<3>(reader, item["position"], jsonio::key_path(key_path, "position"),
                                   -kMaxCoordinate, kMaxCoordinate);
    if (!position) return position.error();
    keys.push_back(ObjectKey{time.value(), position.value()});
  }
  return keys;
}

}  // namespace

glm::vec3 SceneObject::position_at(double time) const {
  if (path.empty()) return position;
  if (path.size() == 1) return path.front().position;
  const double first = path.front().time, last = path.back().time;
  // A loop's last key is its first again: the path starts over at every period.
  if (path_loop && time >= last) time = first + std::fmod(time - first, last - first);
  if (time <= first) return path.front().position;
  if (time >= last) return path.back().position;
  // Binary search: an object is asked for a few times per frame, its path may be long.
  const auto after = std::upper_bound(path.begin(), path.end(), time,
                                      [](double t, const ObjectKey& key) { return t < key.time; });
  const ObjectKey& b = *after;
  const ObjectKey& a = *(after - 1);
  const float u = static_cast<float>((time - a.time) / (b.time - a.time));
  return glm::mix(a.position, b.position, u);
}

const SceneCharacter* Scene::find_character(std::string_view name) const {
  const int index = character_index(name);
  return index < 0 ? nullptr : &characters[index];
}

int Scene::character_index(std::string_view name) const {
  for (size_t i = 0; i < characters.size(); ++i) {
    if (characters[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const SceneObject* Scene::find_object(std::string_view name) const {
  for (const SceneObject& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

Scene default_scene() {
  Scene scene;
  scene.source = "<embedded default>";
  scene.characters.push_back(humanoid_character("humanoid", glm::vec3(0.0f)));
  // In front of the character (+Z): a table-high stand with the red box on it, and a chair.
  // The stand is counter-high, so that the box on it is in reach of the humanoid's hand from
  // where a walk stops (docs/orders.md's REACH, 0.4 m from the box, clear of the stand).
  scene.objects.push_back(object("stand", LIVE_SHAPE_BOX, {0.5f, 0.9f, 0.5f},
                                 {0.55f, 0.45f, 0.35f, 1.0f}, {0.3f, 0.45f, 1.6f}));
  scene.objects.push_back(object("red box", LIVE_SHAPE_BOX, {0.2f, 0.2f, 0.2f},
                                 {0.8f, 0.1f, 0.1f, 1.0f}, {0.3f, 1.0f, 1.6f}));
  scene.objects.push_back(object("chair", LIVE_SHAPE_BOX, {0.45f, 0.45f, 0.45f},
                                 {0.3f, 0.3f, 0.6f, 1.0f}, {-1.2f, 0.225f, 1.5f}));
  return scene;
}

Result<Scene> parse_scene(std::string_view text, const std::string& source,
                          const SceneLoaders& loaders, const std::filesystem::path& base_dir) {
  const jsonio::Reader reader(source);
  auto parsed = reader.parse(text);
  if (!parsed) return parsed.error();
  const nlohmann::json& root = parsed.value();
  if (!root.is_object()) return reader.expected("", "a JSON object", root);
  if (auto bad = reader.check_keys(root, "", {"characters", "objects"})) return *bad;

  Scene scene;
  scene.source = source;
  const nlohmann::json characters = root.value("characters", nlohmann::json::array());
  if (!characters.is_array() || characters.empty()) {
    return reader.expected("characters", "an array of at least one character", characters);
  }
  for (size_t i = 0; i < characters.size(); ++i) {
    const std::string path = jsonio::index_path("characters", i);
    const nlohmann::json& item = characters[i];
    if (!item.is_object()) return reader.expected(path, "an object", item);
    if (auto bad = reader.check_keys(item, path, {"name", "model", "position", "clips"}))
      return *bad;
    if (!item.contains("name")) return reader.fail(path, "a character needs a \"name\"");
    auto name = reader.text(item["name"], jsonio::key_path(path, "name"));
    if (!name) return name.error();
    if (name.value().empty() || scene.find_character(name.value()) != nullptr) {
      return reader.expected(jsonio::key_path(path, "name"), "a name no other character has",
                             item["name"]);
    }
    const nlohmann::json model = item.value("model", nlohmann::json(kBuiltinHumanoid));
    const std::string model_path = jsonio::key_path(path, "model");
    if (!model.is_string() || model.get<std::string>().empty())
      return reader.expected(model_path, "\"builtin:humanoid\" or a .glb, .gltf or .bvh file",
                             model);
    std::string model_name = model.get<std::string>();
    std::shared_ptr<Character> character;
    if (model_name == kBuiltinHumanoid) {
      // With its clips, as in the default scene: the orders need them.
      character = make_humanoid_with_clips();
    } else {
      if (!loaders.character)
        return reader.expected(model_path,
                               "\"builtin:humanoid\" (this program reads no model files)", model);
      model_name = (base_dir / model_name).lexically_normal().string();
      auto loaded = loaders.character(model_name);
      if (!loaded) return reader.fail(model_path, loaded.error().message);
      character = loaded.value();
    }
    if (item.contains("clips")) {
      const std::string clips_path = jsonio::key_path(path, "clips");
      const nlohmann::json& clips = item["clips"];
      if (!clips.is_array()) return reader.expected(clips_path, "an array of clip files", clips);
      for (size_t c = 0; c < clips.size(); ++c) {
        const std::string clip_path = jsonio::index_path(clips_path, c);
        auto file = reader.text(clips[c], clip_path);
        if (!file) return file.error();
        if (!loaders.clips) return reader.fail(clip_path, "this program reads no clip files");
        auto loaded = loaders.clips(base_dir / file.value());
        if (!loaded) return reader.fail(clip_path, loaded.error().message);
        for (Clip& clip : loaded.value()) {
          if (Status added = character->library.add(std::move(clip)); !added)
            return reader.fail(clip_path, added.error().message);
        }
      }
    }
    glm::vec3 position(0.0f);
    if (item.contains("position")) {
      auto p = read_vector<3>(reader, item["position"], jsonio::key_path(path, "position"),
                              -kMaxCoordinate, kMaxCoordinate);
      if (!p) return p.error();
      position = p.value();
    }
    scene.characters.push_back(
        scene_character(name.value(), model_name, std::move(character), position));
  }

  const nlohmann::json objects = root.value("objects", nlohmann::json::array());
  if (!objects.is_array()) return reader.expected("objects", "an array", objects);
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string path = jsonio::index_path("objects", i);
    const nlohmann::json& item = objects[i];
    if (!item.is_object()) return reader.expected(path, "an object", item);
    if (auto bad = reader.check_keys(
            item, path,
            {"name", "shape", "size", "color", "position", "rotation_deg", "path", "path_loop"})) {
      return *bad;
    }
    SceneObject o;
    if (!item.contains("name")) return reader.fail(path, "an object needs a \"name\"");
    auto name = reader.text(item["name"], jsonio::key_path(path, "name"));
    if (!name) return name.error();
    if (name.value().empty() || scene.find_object(name.value()) != nullptr) {
      return reader.expected(jsonio::key_path(path, "name"), "a name no other object has",
                             item["name"]);
    }
    o.name = name.value();
    const nlohmann::json shape = item.value("shape", nlohmann::json("box"));
    const auto parsed_shape =
        shape.is_string() ? parse_shape(shape.get<std::string>()) : std::nullopt;
    if (!parsed_shape) {
      return reader.expected(jsonio::key_path(path, "shape"), "box, sphere or capsule", shape);
    }
    o.shape = *parsed_shape;
    if (item.contains("size")) {
      auto size = read_vector<3>(reader, item["size"], jsonio::key_path(path, "size"), 0.0f,
                                 kMaxCoordinate);
      if (!size) return size.error();
      o.size = size.value();
    }
    if (item.contains("color")) {
      auto color =
          read_vector<4>(reader, item["color"], jsonio::key_path(path, "color"), 0.0f, 1.0f);
      if (!color) return color.error();
      o.color = color.value();
    }
    if (item.contains("position")) {
      auto p = read_vector<3>(reader, item["position"], jsonio::key_path(path, "position"),
                              -kMaxCoordinate, kMaxCoordinate);
      if (!p) return p.error();
      o.position = p.value();
    }
    if (item.contains("path")) {
      if (item.contains("position")) {
        return reader.fail(jsonio::key_path(path, "path"),
                           "an object has either a \"position\" or a \"path\", not both");
      }
      auto keys = read_object_path(reader, item["path"], jsonio::key_path(path, "path"));
      if (!keys) return keys.error();
      o.path = std::move(keys.value());
      o.position = o.path.front().position;
    }
    if (item.contains("path_loop")) {
      const std::string loop_path = jsonio::key_path(path, "path_loop");
      if (!item["path_loop"].is_boolean())
        return reader.expected(loop_path, "true or false", item["path_loop"]);
      if (o.path.size() < 2)
        return reader.fail(loop_path, "a loop needs a \"path\" of at least two keys");
      o.path_loop = item["path_loop"].get<bool>();
    }
    if (item.contains("rotation_deg")) {
      auto r = read_vector<3>(reader, item["rotation_deg"], jsonio::key_path(path, "rotation_deg"),
                              -360.0f, 360.0f);
      if (!r) return r.error();
      o.rotation =
          to_glm(euler_to_quat(glm::dvec3(r.value()) * sdk::kDegreesToRadians, EulerOrder::XYZ));
    }
    scene.objects.push_back(std::move(o));
  }
  return scene;
}

Result<Scene> load_scene(const std::filesystem::path& file, const SceneLoaders& loaders) {
  auto text = read_text_file(file);
  if (!text) return text.error();
  return parse_scene(text.value(), file.string(), loaders, file.parent_path());
}

}  // namespace live
