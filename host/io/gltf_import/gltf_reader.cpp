// glTF 2.0 import. tinygltf parses the file; everything it does not check is checked here before
// any data is read: JSON shape and references (before tinygltf sees the file, so that a bad index
// never reaches it), the node graph, every accessor's range within its buffer, sampler counts,
// key times and values. Errors are thrown inside this file as ImportFailure and turned into one
// Error at the API boundary; nothing is thrown across it.
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string_view>

#include "live/io/gltf_import.hpp"

namespace live::io {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct ImportFailure {
  std::string place;
  std::string what;
};

[[noreturn]] void fail(std::string place, std::string what) {
  throw ImportFailure{std::move(place), std::move(what)};
}

std::string indexed(std::string_view base, size_t index) {
  return std::string(base) + "[" + std::to_string(index) + "]";
}

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(9);
  out << value;
  return out.str();
}

// Deeper nesting than any glTF needs would only let a file exhaust the stack of tinygltf's
// recursive walk over `extras`.
constexpr int kMaxJsonDepth = 64;
// An accessor without a buffer view is all zeros; its count alone would decide the allocation.
constexpr size_t kMaxZeroAccessorCount = size_t{1} << 20;
// A referenced file larger than this is refused rather than read into memory.
constexpr uintmax_t kMaxExternalFileBytes = uintmax_t{1} << 30;

std::string line_column(std::string_view text, size_t offset) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

void check_nesting(std::string_view text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth)
        fail(line_column(text, i),
             "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
}

json parse_json(std::string_view text) {
  check_nesting(text);
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& error) {
    // nlohmann's text repeats the position; keep only what it found.
    std::string what = error.what();
    const size_t column = what.find("column ");
    if (column != std::string::npos) {
      const size_t colon = what.find(": ", column);
      if (colon != std::string::npos) what = what.substr(colon + 2);
    }
    const size_t offset = error.byte > 0 ? error.byte - 1 : 0;
    fail(line_column(text, offset), "invalid JSON: " + what);
  } catch (const json::exception& error) {
    fail("JSON", std::string("invalid JSON: ") + error.what());
  }
}

// ---------------------------------------------------------------------------------------------
// The JSON's shape: every integer property this reader or tinygltf uses is an integer >= 0, and
// every index refers to something that exists, in the validator's terms (UNRESOLVED_REFERENCE).

struct IntegerRule {
  const char* array;   // top-level array whose elements hold the property
  const char* path;    // within an element: "a.b", "a[]" for each entry, "*" for every member
  const char* target;  // the top-level array it indexes, "samplers" of the same animation, or ""
};

constexpr IntegerRule kIntegerRules[] = {
    {"accessors", "bufferView", "bufferViews"},
    {"accessors", "byteOffset", ""},
    {"accessors", "componentType", ""},
    {"accessors", "count", ""},
    {"accessors", "sparse.count", ""},
    {"accessors", "sparse.indices.bufferView", "bufferViews"},
    {"accessors", "sparse.indices.byteOffset", ""},
    {"accessors", "sparse.values.bufferView", "bufferViews"},
    {"accessors", "sparse.values.byteOffset", ""},
    {"animations", "channels[].sampler", "samplers"},
    {"animations", "channels[].target.node", "nodes"},
    {"animations", "samplers[].input", "accessors"},
    {"animations", "samplers[].output", "accessors"},
    {"bufferViews", "buffer", "buffers"},
    {"bufferViews", "byteOffset", ""},
    {"bufferViews", "byteLength", ""},
    {"bufferViews", "byteStride", ""},
    {"buffers", "byteLength", ""},
    {"images", "bufferView", "bufferViews"},
    {"materials", "pbrMetallicRoughness.baseColorTexture.index", "textures"},
    {"materials", "pbrMetallicRoughness.metallicRoughnessTexture.index", "textures"},
    {"materials", "normalTexture.index", "textures"},
    {"materials", "occlusionTexture.index", "textures"},
    {"materials", "emissiveTexture.index", "textures"},
    {"meshes", "primitives[].indices", "accessors"},
    {"meshes", "primitives[].material", "materials"},
    {"meshes", "primitives[].mode", ""},
    {"meshes", "primitives[].attributes.*", "accessors"},
    {"meshes", "primitives[].targets[].*", "accessors"},
    {"nodes", "camera", "cameras"},
    {"nodes", "children[]", "nodes"},
    {"nodes", "skin", "skins"},
    {"nodes", "mesh", "meshes"},
    {"scenes", "nodes[]", "nodes"},
    {"skins", "inverseBindMatrices", "accessors"},
    {"skins", "skeleton", "nodes"},
    {"skins", "joints[]", "nodes"},
    {"textures", "sampler", "samplers"},
    {"textures", "source", "images"},
};

constexpr const char* kTopLevelArrays[] = {
    "accessors", "animations", "buffers",  "bufferViews", "cameras", "images",  "materials",
    "meshes",    "nodes",      "samplers", "scenes",      "skins",   "textures"};

size_t array_size(const json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_array() ? it->size() : 0;
}

void check_integer(const json& value, const std::string& place, const IntegerRule& rule,
                   const json& root, const json& element) {
  if (!value.is_number_integer() || value.get<int64_t>() < 0 ||
      value.get<int64_t>() > std::numeric_limits<int32_t>::max())
    fail(place, "expected an integer >= 0, found " + value.dump());
  const std::string_view target = rule.target;
  if (target.empty()) return;
  const size_t count = target == "samplers" && std::string_view(rule.array) == "animations"
                           ? array_size(element, "samplers")
                           : array_size(root, rule.target);
  const auto index = static_cast<size_t>(value.get<int64_t>());
  if (index >= count)
    fail(place, "refers to " + indexed(target, index) + ", which does not exist (" +
                    (count == 0 ? "there are no " + std::string(target)
                                : "the last is " + indexed(target, count - 1)) +
                    ")");
}

void walk_rule(const json& value, std::string_view path, const std::string& place,
               const IntegerRule& rule, const json& root, const json& element) {
  if (path.empty()) return check_integer(value, place, rule, root, element);
  const size_t dot = path.find('.');
  const std::string_view segment = path.substr(0, dot);
  const std::string_view rest = dot == std::string_view::npos ? "" : path.substr(dot + 1);
  if (!value.is_object()) fail(place, "expected an object, found " + value.dump());
  if (segment == "*") {
    for (const auto& [key, member] : value.items())
      walk_rule(member, rest, place + "." + key, rule, root, element);
    return;
  }
  const bool each = segment.size() > 2 && segment.substr(segment.size() - 2) == "[]";
  const std::string name(each ? segment.substr(0, segment.size() - 2) : segment);
  const auto it = value.find(name);
  if (it == value.end()) return;
  const std::string member_place = place + "." + name;
  if (!each) return walk_rule(*it, rest, member_place, rule, root, element);
  if (!it->is_array()) fail(member_place, "expected an array, found " + it->dump());
  for (size_t i = 0; i < it->size(); ++i)
    walk_rule((*it)[i], rest, indexed(member_place, i), rule, root, element);
}

void check_json_shape(const json& root) {
  if (!root.is_object()) fail("JSON", "expected an object at the top, found " + root.dump());
  for (const char* name : kTopLevelArrays) {
    const auto it = root.find(name);
    if (it == root.end()) continue;
    if (!it->is_array()) fail(name, "expected an array");
    for (size_t i = 0; i < it->size(); ++i)
      if (!(*it)[i].is_object()) fail(indexed(name, i), "expected an object");
  }
  if (const auto scene = root.find("scene"); scene != root.end()) {
    static constexpr IntegerRule kScene{"", "", "scenes"};
    check_integer(*scene, "scene", kScene, root, root);
  }
  for (const IntegerRule& rule : kIntegerRules) {
    const auto array = root.find(rule.array);
    if (array == root.end()) continue;
    for (size_t i = 0; i < array->size(); ++i)
      walk_rule((*array)[i], rule.path, indexed(rule.array, i), rule, root, (*array)[i]);
  }
  const auto asset = root.find("asset");
  if (asset == root.end() || !asset->is_object()) fail("asset", "missing: every glTF has one");
  const auto version = asset->find("version");
  if (version == asset->end() || !version->is_string())
    fail("asset.version", "missing: expected \"2.0\"");
  if (version->get<std::string>().rfind("2.", 0) != 0)
    fail("asset.version", "is " + version->dump() + ", expected 2.x");
}

// ---------------------------------------------------------------------------------------------
// GLB container (glTF 2.0 section 4.4), checked here so that tinygltf sees only a sound one.

uint32_t read_u32(std::span<const uint8_t> bytes, size_t offset) {
  return uint32_t{bytes[offset]} | uint32_t{bytes[offset + 1]} << 8 |
         uint32_t{bytes[offset + 2]} << 16 | uint32_t{bytes[offset + 3]} << 24;
}

std::string hex(uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", value);
  return text;
}

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

std::string_view glb_json_chunk(std::span<const uint8_t> bytes) {
  auto offset_place = [](size_t offset) { return "offset " + std::to_string(offset); };
  if (bytes.size() < 12)
    fail(offset_place(0),
         "not a GLB: " + std::to_string(bytes.size()) + " bytes, shorter than the 12-byte header");
  if (read_u32(bytes, 0) != kGlbMagic)
    fail(offset_place(0),
         "not a GLB: magic is " + hex(read_u32(bytes, 0)) + ", expected 0x46546C67 (\"glTF\")");
  if (read_u32(bytes, 4) != 2)
    fail(offset_place(4), "GLB version is " + std::to_string(read_u32(bytes, 4)) + ", expected 2");
  if (read_u32(bytes, 8) != bytes.size())
    fail(offset_place(8), "GLB header declares " + std::to_string(read_u32(bytes, 8)) +
                              " bytes, the file has " + std::to_string(bytes.size()));
  size_t offset = 12;
  std::string_view json_text;
  for (int chunk = 0; offset < bytes.size(); ++chunk) {
    if (bytes.size() - offset < 8)
      fail(offset_place(offset),
           "GLB chunk header cut short: " + std::to_string(bytes.size() - offset) + " bytes left");
    const uint32_t length = read_u32(bytes, offset), type = read_u32(bytes, offset + 4);
    if (length > bytes.size() - offset - 8)
      fail(offset_place(offset), "GLB chunk " + std::to_string(chunk) + " declares " +
                                     std::to_string(length) + " bytes, only " +
                                     std::to_string(bytes.size() - offset - 8) + " follow");
    if (length % 4 != 0)
      fail(offset_place(offset), "GLB chunk " + std::to_string(chunk) + " length " +
                                     std::to_string(length) + " is not a multiple of 4");
    if (chunk == 0 && type != kChunkJson)
      fail(offset_place(offset + 4),
           "the first GLB chunk is of type " + hex(type) + ", expected JSON (0x4E4F534A)");
    if (chunk == 0)
      json_text =
          std::string_view(reinterpret_cast<const char*>(bytes.data()) + offset + 8, length);
    if (chunk == 1 && type != kChunkBin)
      fail(offset_place(offset + 4),
           "the second GLB chunk is of type " + hex(type) + ", expected BIN (0x004E4942)");
    if (chunk > 0 && type == kChunkJson) fail(offset_place(offset + 4), "a second JSON chunk");
    offset += 8 + size_t{length};
  }
  if (offset == 12) fail(offset_place(12), "GLB has no JSON chunk");
  return json_text;
}

// ---------------------------------------------------------------------------------------------
// File access for tinygltf: only the buffers the JSON names, inside the base directory.

std::string percent_decoded(std::string_view uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(std::string(uri.substr(i + 1, 2)), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

struct FileAccess {
  std::set<std::string> allowed;  // canonical paths of the external buffers
};

std::string canonical_or_empty(const fs::path& path) {
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(path, error);
  return error ? std::string() : canonical.string();
}

FileAccess allowed_files(const json& root, const fs::path& base_dir, const std::string& source) {
  FileAccess access;
  if (base_dir.empty()) return access;
  const std::string base = canonical_or_empty(base_dir);
  if (base.empty()) return access;
  const auto buffers = root.find("buffers");
  if (buffers == root.end()) return access;
  for (size_t i = 0; i < buffers->size(); ++i) {
    const auto uri = (*buffers)[i].find("uri");
    if (uri == (*buffers)[i].end() || !uri->is_string()) continue;
    const std::string text = uri->get<std::string>();
    if (text.rfind("data:", 0) == 0) continue;
    const fs::path relative = percent_decoded(text);
    const std::string place = indexed("buffers", i) + ".uri";
    if (relative.is_absolute() || text.find("://") != std::string::npos)
      fail(place,
           "\"" + text + "\" is not a relative path; only files beside " + source + " are read");
    const std::string file = canonical_or_empty(base_dir / relative);
    if (file.empty() || file.rfind(base + "/", 0) != 0)
      fail(place, "\"" + text + "\" leads outside the folder of " + source);
    access.allowed.insert(file);
  }
  return access;
}

bool file_allowed(const std::string& path, void* user) {
  const auto* access = static_cast<const FileAccess*>(user);
  return access->allowed.count(canonical_or_empty(path)) > 0;
}

std::string expand_nothing(const std::string& path, void*) {
  return path;
}

bool read_allowed_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                       void* user) {
  if (!file_allowed(path, user)) {
    if (err) *err += "not allowed to read " + path + "\n";
    return false;
  }
  std::error_code error;
  const uintmax_t size = fs::file_size(path, error);
  if (error || size > kMaxExternalFileBytes) {
    if (err) *err += "cannot read " + path + "\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(static_cast<size_t>(size));
  if (size > 0) in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size));
  if (!in) {
    if (err) *err += "cannot read " + path + "\n";
    return false;
  }
  return true;
}

bool write_nothing(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed\n";
  return false;
}

// Textures are not kept, so images are never decoded.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// ---------------------------------------------------------------------------------------------
// Accessors: checked against their buffer view and buffer before any element is read.

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

std::string component_type_name(int component_type, bool normalized) {
  std::string name;
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      name = "BYTE";
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      name = "UNSIGNED_BYTE";
      break;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      name = "SHORT";
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      name = "UNSIGNED_SHORT";
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      name = "UNSIGNED_INT";
      break;
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      name = "FLOAT";
      break;
    default:
      name = std::to_string(component_type);
  }
  return normalized ? "normalized " + name : name;
}

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "?";
  }
}

// One accepted encoding of an accessor's elements.
struct Format {
  int component_type;
  bool normalized;
};
constexpr Format kFloat{TINYGLTF_COMPONENT_TYPE_FLOAT, false};
constexpr Format kByteNorm{TINYGLTF_COMPONENT_TYPE_BYTE, true};
constexpr Format kUByteNorm{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, true};
constexpr Format kShortNorm{TINYGLTF_COMPONENT_TYPE_SHORT, true};
constexpr Format kUShortNorm{TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true};
constexpr Format kUByte{TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, false};
constexpr Format kUShort{TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, false};
constexpr Format kUInt{TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, false};

struct AccessorView {
  int index = -1;
  const uint8_t* base = nullptr;  // null: every element is zero
  size_t stride = 0;
  size_t count = 0;
  int component_type = TINYGLTF_COMPONENT_TYPE_FLOAT;
  int components = 1;
  bool normalized = false;

  float component(size_t element, int c) const {
    if (base == nullptr) return 0.0f;
    const uint8_t* p =
        base + element * stride + static_cast<size_t>(c) * component_size(component_type);
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? *p / 255.0f : *p;
      case TINYGLTF_COMPONENT_TYPE_BYTE: {
        const auto v = static_cast<int8_t>(*p);
        return normalized ? std::max(v / 127.0f, -1.0f) : v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? v / 65535.0f : v;
      }
      case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t v;
        std::memcpy(&v, p, 2);
        return normalized ? std::max(v / 32767.0f, -1.0f) : v;
      }
      default:
        return 0.0f;
    }
  }
  uint32_t integer(size_t element, int c) const {
    if (base == nullptr) return 0;
    const uint8_t* p =
        base + element * stride + static_cast<size_t>(c) * component_size(component_type);
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return *p;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      default:
        return 0;
    }
  }
};

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, std::string source)
      : model_(model), source_(std::move(source)) {}

  ImportedModel read();

 private:
  struct Transform {
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
    glm::dmat4 matrix{1.0};
  };
  // How a node's keys become the keys of its LIVE bone.
  struct BoneBuild {
    int node = -1;  // -1: the added root
    int parent = -1;
    bool top = false;       // its LIVE parent is model space (or the added root)
    glm::dmat4 above{1.0};  // top: the world transform of the node's parent in the file
    glm::dquat above_rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 parent_scale{1.0};  // the accumulated rest scale of the parent
    glm::dvec3 scale{1.0};         // the accumulated rest scale of this node
  };

  void warn(const std::string& place, const std::string& what) {
    warnings_.push_back(source_ + ": " + place + ": " + what);
  }

  void check_buffer_views();
  AccessorView accessor(int index, const std::string& place, int type,
                        std::initializer_list<Format> formats) const;
  void read_node_transforms();
  void check_node_graph();
  std::vector<int> scene_roots();
  void build_skeleton(const std::vector<int>& tops, const std::vector<char>& included);
  void build_skinned();
  void build_rigid();
  std::vector<glm::dmat4> rest_world() const;
  void read_inverse_binds(const tinygltf::Skin& skin);
  void read_primitive(int mesh_index, size_t primitive_index, int rigid_bone,
                      const glm::dvec3& rigid_scale);
  void read_meshes();
  void read_animations();
  std::string bone_name(int node) const {
    return model_.nodes[node].name.empty() ? "node_" + std::to_string(node)
                                           : model_.nodes[node].name;
  }

  const tinygltf::Model& model_;
  std::string source_;
  std::vector<std::string> warnings_;
  std::vector<Transform> local_;
  std::vector<glm::dmat4> world_;
  std::vector<int> parent_;
  std::vector<BoneBuild> bones_;
  std::vector<int> bone_of_node_;     // -1 when the node is not a bone
  std::vector<int> skin_joint_bone_;  // skin 0's joint index -> bone
  bool skinned_ = false;
  ImportedModel result_;
};

void GltfReader::check_buffer_views() {
  for (size_t i = 0; i < model_.bufferViews.size(); ++i) {
    const tinygltf::BufferView& view = model_.bufferViews[i];
    const std::string place = indexed("bufferViews", i);
    const size_t size = model_.buffers[view.buffer].data.size();
    if (view.byteLength > size || view.byteOffset > size - view.byteLength)
      fail(place, "bytes " + std::to_string(view.byteOffset) + " to " +
                      std::to_string(uint64_t{view.byteOffset} + view.byteLength) +
                      " lie beyond buffers[" + std::to_string(view.buffer) + "], which has " +
                      std::to_string(size) + " bytes");
    if (view.byteStride != 0 &&
        (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0))
      fail(place + ".byteStride",
           "is " + std::to_string(view.byteStride) + ", expected a multiple of 4 from 4 to 252");
  }
}

AccessorView GltfReader::accessor(int index, const std::string& place, int type,
                                  std::initializer_list<Format> formats) const {
  if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
    fail(place, index < 0
                    ? "missing: an accessor is required"
                    : "refers to accessors[" + std::to_string(index) + "], which does not exist");
  const tinygltf::Accessor& a = model_.accessors[index];
  const std::string accessor_place = indexed("accessors", index);
  const std::string described = "accessors[" + std::to_string(index) + "] (" + type_name(a.type) +
                                " " + component_type_name(a.componentType, a.normalized) + ")";
  if (a.type != type) fail(place, described + " is not " + type_name(type));
  bool accepted = false;
  std::string expected;
  for (const Format& format : formats) {
    accepted |= format.component_type == a.componentType &&
                (format.normalized == a.normalized ||
                 format.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT);
    expected += (expected.empty() ? "" : " or ") +
                component_type_name(format.component_type, format.normalized);
  }
  if (!accepted) fail(place, described + " has the wrong component type: expected " + expected);
  if (a.sparse.isSparse) fail(accessor_place + ".sparse", "sparse accessors are not supported");
  AccessorView view;
  view.index = index;
  view.count = a.count;
  view.component_type = a.componentType;
  view.components = component_count(a.type);
  view.normalized = a.normalized;
  const size_t element_size =
      static_cast<size_t>(component_size(a.componentType)) * view.components;
  if (a.bufferView < 0) {
    if (a.count > kMaxZeroAccessorCount)
      fail(accessor_place + ".count", "is " + std::to_string(a.count) +
                                          " without a buffer view; at most " +
                                          std::to_string(kMaxZeroAccessorCount) + " allowed");
    return view;
  }
  const tinygltf::BufferView& buffer_view = model_.bufferViews[a.bufferView];
  view.stride = buffer_view.byteStride != 0 ? buffer_view.byteStride : element_size;
  if (buffer_view.byteStride != 0 && buffer_view.byteStride < element_size)
    fail(accessor_place, "elements of " + std::to_string(element_size) +
                             " bytes do not fit the byteStride " +
                             std::to_string(buffer_view.byteStride) + " of bufferViews[" +
                             std::to_string(a.bufferView) + "]");
  if (a.count > 0) {
    const uint64_t end =
        uint64_t{a.byteOffset} + uint64_t{a.count - 1} * view.stride + element_size;
    if (a.count > std::numeric_limits<uint32_t>::max() || end > buffer_view.byteLength)
      fail(accessor_place, std::to_string(a.count) + " elements from byte " +
                               std::to_string(a.byteOffset) + " need " + std::to_string(end) +
                               " bytes, but bufferViews[" + std::to_string(a.bufferView) +
                               "] has " + std::to_string(buffer_view.byteLength));
  }
  view.base =
      model_.buffers[buffer_view.buffer].data.data() + buffer_view.byteOffset + a.byteOffset;
  return view;
}

// The unit quaternion of q. `off_unit` tells whether it was further from unit length than
// quantised or rounded rotations are, which is worth a warning.
glm::dquat checked_rotation(glm::dquat q, const std::string& place, bool* off_unit) {
  const double length = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(length) || length < 1e-6)
    fail(place, "rotation (" + number_text(q.x) + ", " + number_text(q.y) + ", " +
                    number_text(q.z) + ", " + number_text(q.w) +
                    ") is not a unit quaternion and cannot be normalised");
  *off_unit = std::fabs(length - 1.0) > 2e-3;
  return q / length;
}

void GltfReader::read_node_transforms() {
  local_.resize(model_.nodes.size());
  for (size_t i = 0; i < model_.nodes.size(); ++i) {
    const tinygltf::Node& node = model_.nodes[i];
    const std::string place = indexed("nodes", i);
    Transform& local = local_[i];
    auto finite = [&](const std::vector<double>& values, const char* key, size_t size) {
      if (values.empty()) return false;
      if (values.size() != size)
        fail(place + "." + key,
             "has " + std::to_string(values.size()) + " numbers, expected " + std::to_string(size));
      for (double v : values)
        if (!std::isfinite(v)) fail(place + "." + key, "holds a number that is not finite");
      return true;
    };
    if (finite(node.matrix, "matrix", 16)) {
      if (!node.translation.empty() || !node.rotation.empty() || !node.scale.empty())
        fail(place, "has both a matrix and translation/rotation/scale");
      glm::dmat4 m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          m[c][r] = node.matrix[c * 4 + r];
      local.translation = glm::dvec3(m[3]);
      glm::dvec3 columns[3] = {glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2])};
      local.scale = {glm::length(columns[0]), glm::length(columns[1]), glm::length(columns[2])};
      if (glm::determinant(glm::dmat3(m)) < 0.0) local.scale.x = -local.scale.x;
      if (local.scale.x == 0.0 || local.scale.y == 0.0 || local.scale.z == 0.0) {
        warn(place + ".matrix", "has a zero scale; its rotation is taken as identity");
      } else {
        const glm::dmat3 rotation(columns[0] / local.scale.x, columns[1] / local.scale.y,
                                  columns[2] / local.scale.z);
        local.rotation = glm::normalize(glm::quat_cast(rotation));
      }
    } else {
      if (finite(node.translation, "translation", 3))
        local.translation = {node.translation[0], node.translation[1], node.translation[2]};
      if (finite(node.rotation, "rotation", 4)) {
        bool off_unit = false;
        local.rotation = checked_rotation(
            glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]),
            place + ".rotation", &off_unit);
        if (off_unit) warn(place + ".rotation", "not of unit length; normalised");
      }
      if (finite(node.scale, "scale", 3))
        local.scale = {node.scale[0], node.scale[1], node.scale[2]};
    }
    local.matrix = glm::translate(glm::dmat4(1.0), local.translation) *
                   glm::mat4_cast(local.rotation) * glm::scale(glm::dmat4(1.0), local.scale);
    if (node.matrix.size() == 16)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          local.matrix[c][r] = node.matrix[c * 4 + r];
    const glm::dvec3 s = glm::abs(local.scale);
    if (std::max({s.x, s.y, s.z}) - std::min({s.x, s.y, s.z}) > 1e-4 * std::max({s.x, s.y, s.z}))
      warn(place, "node " + bone_name(static_cast<int>(i)) + " has a non-uniform scale (" +
                      number_text(local.scale.x) + ", " + number_text(local.scale.y) + ", " +
                      number_text(local.scale.z) +
                      "); LIVE's bones are unscaled, so its children's offsets are scaled and the "
                      "mesh binds exactly only for uniform scale");
  }
}

void GltfReader::check_node_graph() {
  const size_t n = model_.nodes.size();
  parent_.assign(n, -1);
  for (size_t p = 0; p < n; ++p) {
    const auto& children = model_.nodes[p].children;
    for (size_t k = 0; k < children.size(); ++k) {
      const int child = children[k];
      const std::string place = indexed("nodes", p) + indexed(".children", k);
      if (child == static_cast<int>(p))
        fail(place, "node " + std::to_string(p) + " is its own child (a loop)");
      if (parent_[child] >= 0)
        fail(place, "node " + std::to_string(child) + " already has a parent, node " +
                        std::to_string(parent_[child]) + "; a node has at most one");
      parent_[child] = static_cast<int>(p);
    }
  }
  // With one parent each, a node whose chain of parents never ends is on a loop.
  std::vector<char> state(n, 0);  // 0 unknown, 1 on the current walk, 2 reaches a root
  for (size_t start = 0; start < n; ++start) {
    std::vector<int> walk;
    int node = static_cast<int>(start);
    while (node >= 0 && state[node] == 0) {
      state[node] = 1;
      walk.push_back(node);
      node = parent_[node];
    }
    if (node >= 0 && state[node] == 1) {
      const int p = parent_[node];
      const auto& children = model_.nodes[p].children;
      const size_t k = std::find(children.begin(), children.end(), node) - children.begin();
      fail(indexed("nodes", p) + indexed(".children", k),
           "node " + std::to_string(node) + " is an ancestor of node " + std::to_string(p) +
               ": the nodes form a loop");
    }
    for (int w : walk)
      state[w] = 2;
  }
  world_.assign(n, glm::dmat4(1.0));
  std::vector<char> done(n, 0);
  for (size_t start = 0; start < n; ++start) {
    std::vector<int> chain;
    for (int node = static_cast<int>(start); node >= 0 && !done[node]; node = parent_[node])
      chain.push_back(node);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const int p = parent_[*it];
      world_[*it] = (p >= 0 ? world_[p] : glm::dmat4(1.0)) * local_[*it].matrix;
      done[*it] = 1;
    }
  }
}

std::vector<int> GltfReader::scene_roots() {
  std::vector<int> roots;
  if (model_.scenes.empty()) {
    for (size_t i = 0; i < model_.nodes.size(); ++i)
      if (parent_[i] < 0) roots.push_back(static_cast<int>(i));
    return roots;
  }
  const int scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
  const auto& nodes = model_.scenes[scene].nodes;
  for (size_t k = 0; k < nodes.size(); ++k) {
    const std::string place = indexed("scenes", scene) + indexed(".nodes", k);
    if (parent_[nodes[k]] >= 0)
      fail(place, "node " + std::to_string(nodes[k]) + " is a child of node " +
                      std::to_string(parent_[nodes[k]]) + ", not a root");
    if (std::find(roots.begin(), roots.end(), nodes[k]) != roots.end())
      fail(place, "node " + std::to_string(nodes[k]) + " is listed twice");
    roots.push_back(nodes[k]);
  }
  return roots;
}

// Rigid frame and scale of a matrix that is a TRS (the decomposition glTF requires of matrices).
void decompose(const glm::dmat4& m, glm::dquat* rotation, glm::dvec3* scale) {
  glm::dvec3 columns[3] = {glm::dvec3(m[0]), glm::dvec3(m[1]), glm::dvec3(m[2])};
  *scale = {glm::length(columns[0]), glm::length(columns[1]), glm::length(columns[2])};
  if (glm::determinant(glm::dmat3(m)) < 0.0) scale->x = -scale->x;
  if (scale->x == 0.0 || scale->y == 0.0 || scale->z == 0.0) {
    *rotation = glm::dquat(1.0, 0.0, 0.0, 0.0);
    return;
  }
  *rotation = glm::normalize(glm::quat_cast(
      glm::dmat3(columns[0] / scale->x, columns[1] / scale->y, columns[2] / scale->z)));
}

void GltfReader::build_skeleton(const std::vector<int>& tops, const std::vector<char>& included) {
  const bool added_root = tops.size() != 1;
  std::set<std::string> used;
  auto unique_name = [&](std::string name) {
    // A later bone whose name is taken gets "_2", "_3", ... in bone order (parents first), so the
    // first keeps the file's name and the names are the same on every load.
    if (used.insert(name).second) return name;
    for (int n = 2;; ++n) {
      std::string candidate = name + "_" + std::to_string(n);
      if (used.insert(candidate).second) return candidate;
    }
  };
  bone_of_node_.assign(model_.nodes.size(), -1);
  auto& bones = result_.skeleton.bones;
  if (added_root) {
    bones.push_back(BoneSettings{unique_name("root"), "", glm::vec3(0.0f), glm::quat(1, 0, 0, 0)});
    bones_.push_back(BoneBuild{});
  }
  for (int top : tops) {
    // Depth first with an explicit stack: a long chain of nodes must not exhaust the call stack.
    std::vector<std::pair<int, int>> stack{{top, added_root ? 0 : -1}};
    while (!stack.empty()) {
      const auto [node, parent_bone] = stack.back();
      stack.pop_back();
      const Transform& local = local_[node];
      BoneBuild build;
      build.node = node;
      build.parent = parent_bone;
      BoneSettings bone;
      bone.name = unique_name(bone_name(node));
      glm::dvec3 offset;
      glm::dquat rotation = local.rotation;
      if (node == top) {
        build.top = true;
        const int p = parent_[node];
        build.above = p >= 0 ? world_[p] : glm::dmat4(1.0);
        glm::dvec3 above_scale;
        decompose(build.above, &build.above_rotation, &above_scale);
        build.parent_scale = above_scale;
        offset = glm::dvec3(build.above * glm::dvec4(local.translation, 1.0));
        rotation = glm::normalize(build.above_rotation * local.rotation);
      } else {
        build.parent_scale = bones_[parent_bone].scale;
        offset = build.parent_scale * local.translation;
      }
      build.scale = build.parent_scale * local.scale;
      bone.parent = parent_bone >= 0 ? bones[parent_bone].name : "";
      bone.offset = glm::vec3(offset);
      bone.rest_rotation = glm::quat(rotation);
      const int index = static_cast<int>(bones.size());
      bone_of_node_[node] = index;
      bones.push_back(std::move(bone));
      bones_.push_back(build);
      const auto& children = model_.nodes[node].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it)
        if (included[*it]) stack.push_back({*it, index});
    }
  }
  result_.rest_root_translation = bones[0].offset;
}

std::vector<glm::dmat4> GltfReader::rest_world() const {
  const auto& bones = result_.skeleton.bones;
  std::vector<glm::dmat4> world(bones.size());
  for (size_t b = 0; b < bones.size(); ++b) {
    const glm::dmat4 local = glm::translate(glm::dmat4(1.0), glm::dvec3(bones[b].offset)) *
                             glm::mat4_cast(glm::dquat(bones[b].rest_rotation));
    world[b] = bones_[b].parent >= 0 ? world[bones_[b].parent] * local : local;
  }
  return world;
}

void GltfReader::build_skinned() {
  for (size_t s = 0; s < model_.skins.size(); ++s) {
    const auto& joints = model_.skins[s].joints;
    const std::string place = indexed("skins", s) + ".joints";
    if (joints.empty()) fail(place, "is empty: a skin has at least one joint");
    std::map<int, size_t> seen;
    for (size_t k = 0; k < joints.size(); ++k)
      if (const auto [it, fresh] = seen.emplace(joints[k], k); !fresh)
        fail(indexed(place, k), "node " + std::to_string(joints[k]) +
                                    " is listed twice (also joints[" + std::to_string(it->second) +
                                    "])");
    // Khronos' rule, for every skin (even one LIVE then ignores): one matrix per joint, no more,
    // no fewer.
    if (const int ibm = model_.skins[s].inverseBindMatrices; ibm >= 0) {
      const std::string ibm_place = indexed("skins", s) + ".inverseBindMatrices";
      const AccessorView view = accessor(ibm, ibm_place, TINYGLTF_TYPE_MAT4, {kFloat});
      if (view.count != joints.size())
        fail(ibm_place, "accessors[" + std::to_string(view.index) + "] has " +
                            std::to_string(view.count) + " matrices, expected " +
                            std::to_string(joints.size()) + " (one per joint)");
    }
  }
  if (model_.skins.size() > 1)
    warn("skins", std::to_string(model_.skins.size() - 1) +
                      " skin(s) after the first ignored: the first skin makes the skeleton");
  const tinygltf::Skin& skin = model_.skins[0];
  const size_t n = model_.nodes.size();
  // Nodes parents first, and per node how many joints its subtree holds: linear in the node
  // count, however deep the trees are.
  std::vector<int> order;
  for (size_t i = 0; i < n; ++i)
    if (parent_[i] < 0) order.push_back(static_cast<int>(i));
  for (size_t k = 0; k < order.size(); ++k)
    for (int child : model_.nodes[order[k]].children)
      order.push_back(child);
  std::vector<char> is_joint(n, 0);
  for (int joint : skin.joints)
    is_joint[joint] = 1;
  std::vector<size_t> joints_below(n, 0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    joints_below[*it] += is_joint[*it];
    if (parent_[*it] >= 0) joints_below[parent_[*it]] += joints_below[*it];
  }
  std::vector<int> tops;
  if (skin.skeleton >= 0) {
    std::vector<char> under(n, 0);
    std::vector<int> stack{skin.skeleton};
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      under[node] = 1;
      for (int child : model_.nodes[node].children)
        stack.push_back(child);
    }
    for (size_t k = 0; k < skin.joints.size(); ++k)
      if (!under[skin.joints[k]])
        fail(indexed("skins[0].joints", k),
             "node " + std::to_string(skin.joints[k]) + " (" + bone_name(skin.joints[k]) +
                 ") is not under the skeleton root, node " + std::to_string(skin.skeleton) +
                 " (skins[0].skeleton)");
    tops.push_back(skin.skeleton);
  } else {
    // Per tree holding joints, their nearest common ancestor: the deepest node whose subtree
    // holds all of the tree's joints. Several trees get an added root.
    for (size_t i = 0; i < n; ++i) {
      if (parent_[i] >= 0 || joints_below[i] == 0) continue;
      int node = static_cast<int>(i);
      for (bool deeper = true; deeper && !is_joint[node];) {
        deeper = false;
        for (int child : model_.nodes[node].children)
          if (joints_below[child] == joints_below[node]) {
            node = child;
            deeper = true;
            break;
          }
      }
      tops.push_back(node);
    }
  }
  std::vector<char> included(n, 0);
  for (int top : tops)
    included[top] = 1;
  for (int joint : skin.joints)
    for (int node = joint; node >= 0 && !included[node]; node = parent_[node])
      included[node] = 1;
  build_skeleton(tops, included);
  skin_joint_bone_.clear();
  for (int joint : skin.joints)
    skin_joint_bone_.push_back(bone_of_node_[joint]);
  read_inverse_binds(skin);
}

void GltfReader::read_inverse_binds(const tinygltf::Skin& skin) {
  const std::vector<glm::dmat4> world = rest_world();
  auto& binds = result_.shape.inverse_bind_matrices;
  binds.resize(world.size());
  for (size_t b = 0; b < world.size(); ++b)
    binds[b] = glm::mat4(glm::inverse(world[b]));
  AccessorView view;
  if (skin.inverseBindMatrices >= 0) {
    // Its count was checked with every skin's (build_skinned).
    view = accessor(skin.inverseBindMatrices, "skins[0].inverseBindMatrices", TINYGLTF_TYPE_MAT4,
                    {kFloat});
  }
  for (size_t k = 0; k < skin.joints.size(); ++k) {
    glm::dmat4 ibm(1.0);
    if (skin.inverseBindMatrices >= 0)
      for (int c = 0; c < 16; ++c) {
        const float v = view.component(k, c);
        if (!std::isfinite(v))
          fail("skins[0].inverseBindMatrices",
               "matrix " + std::to_string(k) + " holds a number that is not finite");
        ibm[c / 4][c % 4] = v;
      }
    // The file's joint frame is LIVE's unscaled frame times the joint's accumulated rest scale.
    const int bone = skin_joint_bone_[k];
    binds[bone] = glm::mat4(glm::scale(glm::dmat4(1.0), bones_[bone].scale) * ibm);
  }
}

void GltfReader::build_rigid() {
  const std::vector<int> roots = scene_roots();
  if (roots.empty())
    fail(model_.scenes.empty() ? "nodes" : "scenes",
         "no nodes to make a skeleton of (and no skin)");
  std::vector<char> included(model_.nodes.size(), 0);
  std::vector<int> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    included[node] = 1;
    for (int child : model_.nodes[node].children)
      stack.push_back(child);
  }
  build_skeleton(roots, included);
}

void GltfReader::read_primitive(int mesh_index, size_t p, int rigid_bone,
                                const glm::dvec3& rigid_scale) {
  const tinygltf::Mesh& source_mesh = model_.meshes[mesh_index];
  const tinygltf::Primitive& primitive = source_mesh.primitives[p];
  const std::string place = indexed("meshes", mesh_index) + indexed(".primitives", p);
  const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES) {
    warn(place + ".mode", "mode " + std::to_string(mode) + " skipped: only TRIANGLES are kept");
    return;
  }
  auto attribute = [&](const char* name) {
    const auto it = primitive.attributes.find(name);
    return it == primitive.attributes.end() ? -1 : it->second;
  };
  const std::string attributes = place + ".attributes.";
  if (attribute("POSITION") < 0) fail(attributes + "POSITION", "missing");
  Mesh mesh;
  mesh.name = source_mesh.name.empty() ? "mesh_" + std::to_string(mesh_index) : source_mesh.name;
  if (source_mesh.primitives.size() > 1) mesh.name += "." + std::to_string(p);
  mesh.rigid_bone = rigid_bone;
  const AccessorView positions =
      accessor(attribute("POSITION"), attributes + "POSITION", TINYGLTF_TYPE_VEC3, {kFloat});
  const size_t count = positions.count;
  auto same_count = [&](const AccessorView& view, const char* name) {
    if (view.count != count)
      fail(attributes + name, "accessors[" + std::to_string(view.index) + "] has " +
                                  std::to_string(view.count) + " elements, POSITION has " +
                                  std::to_string(count));
  };
  mesh.positions.resize(count);
  for (size_t v = 0; v < count; ++v) {
    glm::dvec3 position(positions.component(v, 0), positions.component(v, 1),
                        positions.component(v, 2));
    if (!std::isfinite(position.x + position.y + position.z))
      fail(attributes + "POSITION", "vertex " + std::to_string(v) + " is not finite");
    if (rigid_bone >= 0) position *= rigid_scale;
    mesh.positions[v] = glm::vec3(position);
  }
  if (attribute("NORMAL") >= 0) {
    const AccessorView normals =
        accessor(attribute("NORMAL"), attributes + "NORMAL", TINYGLTF_TYPE_VEC3, {kFloat});
    same_count(normals, "NORMAL");
    mesh.normals.resize(count);
    for (size_t v = 0; v < count; ++v) {
      glm::dvec3 normal(normals.component(v, 0), normals.component(v, 1), normals.component(v, 2));
      if (rigid_bone >= 0) normal /= rigid_scale;
      const double length = glm::length(normal);
      mesh.normals[v] = std::isfinite(length) && length > 0.0 ? glm::vec3(normal / length)
                                                              : glm::vec3(0.0f, 1.0f, 0.0f);
    }
  }
  if (primitive.indices >= 0) {
    const AccessorView indices = accessor(primitive.indices, place + ".indices",
                                          TINYGLTF_TYPE_SCALAR, {kUByte, kUShort, kUInt});
    if (indices.count % 3 != 0)
      fail(place + ".indices",
           std::to_string(indices.count) + " indices do not make whole triangles");
    mesh.indices.resize(indices.count);
    for (size_t i = 0; i < indices.count; ++i) {
      mesh.indices[i] = indices.integer(i, 0);
      if (mesh.indices[i] >= count)
        fail(place + ".indices", "index " + std::to_string(i) + " is " +
                                     std::to_string(mesh.indices[i]) + ", but there are " +
                                     std::to_string(count) + " vertices");
    }
  } else {
    if (count % 3 != 0)
      fail(attributes + "POSITION",
           std::to_string(count) + " vertices without indices do not make whole triangles");
    mesh.indices.resize(count);
    for (size_t i = 0; i < count; ++i)
      mesh.indices[i] = static_cast<uint32_t>(i);
  }
  if (rigid_bone < 0) {
    if (attribute("JOINTS_0") < 0 || attribute("WEIGHTS_0") < 0) {
      warn(place, "skinned mesh without JOINTS_0 and WEIGHTS_0 skipped");
      return;
    }
    const AccessorView joints = accessor(attribute("JOINTS_0"), attributes + "JOINTS_0",
                                         TINYGLTF_TYPE_VEC4, {kUByte, kUShort});
    const AccessorView weights = accessor(attribute("WEIGHTS_0"), attributes + "WEIGHTS_0",
                                          TINYGLTF_TYPE_VEC4, {kFloat, kUByteNorm, kUShortNorm});
    same_count(joints, "JOINTS_0");
    same_count(weights, "WEIGHTS_0");
    if (attribute("JOINTS_1") >= 0 || attribute("WEIGHTS_1") >= 0)
      warn(attributes + "JOINTS_1", "influences beyond four per vertex ignored");
    mesh.joints.resize(count);
    mesh.weights.resize(count);
    size_t unweighted = 0;
    for (size_t v = 0; v < count; ++v) {
      glm::vec4 weight(weights.component(v, 0), weights.component(v, 1), weights.component(v, 2),
                       weights.component(v, 3));
      for (int c = 0; c < 4; ++c) {
        const uint32_t joint = joints.integer(v, c);
        if (joint >= skin_joint_bone_.size())
          fail(attributes + "JOINTS_0", "vertex " + std::to_string(v) + " names joint " +
                                            std::to_string(joint) + ", but skins[0] has " +
                                            std::to_string(skin_joint_bone_.size()));
        mesh.joints[v][c] = static_cast<uint16_t>(skin_joint_bone_[joint]);
        if (!(weight[c] >= 0.0f) || !std::isfinite(weight[c])) weight[c] = 0.0f;
      }
      const float sum = weight.x + weight.y + weight.z + weight.w;
      if (sum > 0.0f) {
        mesh.weights[v] = weight / sum;
      } else {
        mesh.weights[v] = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
        ++unweighted;
      }
    }
    if (unweighted > 0)
      warn(attributes + "WEIGHTS_0",
           std::to_string(unweighted) + " vertices without weight bound to their first joint");
  }
  if (!primitive.targets.empty()) warn(place + ".targets", "morph targets ignored");
  if (primitive.material >= 0) {
    const auto& factor = model_.materials[primitive.material].pbrMetallicRoughness.baseColorFactor;
    if (factor.size() == 4) mesh.base_color = glm::vec4(factor[0], factor[1], factor[2], factor[3]);
  }
  result_.shape.meshes.push_back(std::move(mesh));
}

void GltfReader::read_meshes() {
  for (size_t i = 0; i < model_.nodes.size(); ++i) {
    const tinygltf::Node& node = model_.nodes[i];
    if (node.mesh < 0) continue;
    const std::string place = indexed("nodes", i);
    int rigid_bone = -1;
    if (skinned_ && node.skin == 0) {
      rigid_bone = -1;
    } else if (node.skin > 0) {
      warn(place + ".skin", "mesh skipped: it uses skins[" + std::to_string(node.skin) +
                                "], only the first skin is imported");
      continue;
    } else if (bone_of_node_[i] >= 0) {
      rigid_bone = bone_of_node_[i];
    } else {
      warn(place + ".mesh", "mesh skipped: its node is not in the skeleton");
      continue;
    }
    const glm::dvec3 scale = rigid_bone >= 0 ? bones_[rigid_bone].scale : glm::dvec3(1.0);
    for (size_t p = 0; p < model_.meshes[node.mesh].primitives.size(); ++p)
      read_primitive(node.mesh, p, rigid_bone, scale);
  }
  if (!model_.textures.empty() || !model_.images.empty())
    warn("textures", "textures are not kept; meshes keep their base colour factor");
}

Interpolation parse_interpolation(const std::string& text, const std::string& place) {
  if (text == "LINEAR" || text.empty()) return Interpolation::linear;
  if (text == "STEP") return Interpolation::step;
  if (text == "CUBICSPLINE") return Interpolation::cubic_spline;
  fail(place + ".interpolation",
       "is \"" + text + "\", expected \"LINEAR\", \"STEP\" or \"CUBICSPLINE\"");
}

void GltfReader::read_animations() {
  std::set<std::string> clip_names;
  std::set<int> scale_warned;
  for (size_t a = 0; a < model_.animations.size(); ++a) {
    const tinygltf::Animation& animation = model_.animations[a];
    const std::string animation_place = indexed("animations", a);
    // Inputs are checked once per sampler; outputs once per channel, whose path decides their type.
    std::vector<std::vector<float>> times(animation.samplers.size());
    std::vector<Interpolation> interpolation(animation.samplers.size());
    for (size_t s = 0; s < animation.samplers.size(); ++s) {
      const tinygltf::AnimationSampler& sampler = animation.samplers[s];
      const std::string place = animation_place + indexed(".samplers", s);
      interpolation[s] = parse_interpolation(sampler.interpolation, place);
      const AccessorView input =
          accessor(sampler.input, place + ".input", TINYGLTF_TYPE_SCALAR, {kFloat});
      if (input.count == 0) fail(place + ".input", "has no keys");
      if (interpolation[s] == Interpolation::cubic_spline && input.count < 2)
        fail(place + ".input", "CUBICSPLINE needs at least two keys, found 1");
      auto& keys = times[s];
      keys.resize(input.count);
      for (size_t k = 0; k < input.count; ++k) {
        keys[k] = input.component(k, 0);
        const std::string key = "key " + std::to_string(k) + " (accessors[" +
                                std::to_string(input.index) + "]) has time " + number_text(keys[k]);
        if (!std::isfinite(keys[k])) fail(place + ".input", key + ", expected a finite number");
        if (keys[k] < 0.0f) fail(place + ".input", key + ", expected a time >= 0");
        if (k > 0 && !(keys[k] > keys[k - 1]))
          fail(place + ".input", key + ", not after the previous key's " +
                                     number_text(keys[k - 1]) + " (times must increase)");
      }
    }
    Clip clip;
    std::string name = animation.name.empty() ? "animation_" + std::to_string(a) : animation.name;
    for (int n = 2; !clip_names.insert(name).second; ++n)
      name = (animation.name.empty() ? "animation_" + std::to_string(a) : animation.name) + "_" +
             std::to_string(n);
    clip.name = name;
    clip.source = source_;
    std::map<int, uint32_t> clip_bone;  // skeleton bone -> index in clip.bone_names
    std::set<std::pair<int, std::string>> targets;
    bool weights_warned = false;
    size_t longest = 0;
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      const tinygltf::AnimationChannel& channel = animation.channels[c];
      const std::string place = animation_place + indexed(".channels", c);
      const std::string& path = channel.target_path;
      if (path != "translation" && path != "rotation" && path != "scale" && path != "weights")
        fail(place + ".target.path", "is \"" + path +
                                         "\", expected \"translation\", \"rotation\", \"scale\" "
                                         "or \"weights\"");
      if (channel.sampler < 0) fail(place + ".sampler", "missing");
      if (channel.target_node < 0) {
        warn(place + ".target", "channel without a target node skipped");
        continue;
      }
      if (!targets.emplace(channel.target_node, path).second)
        fail(place + ".target", "a second channel for the " + path + " of node " +
                                    std::to_string(channel.target_node));
      if (path == "weights") {
        if (!weights_warned) warn(place, "morph target weights channels skipped");
        weights_warned = true;
        continue;
      }
      const tinygltf::AnimationSampler& sampler = animation.samplers[channel.sampler];
      const std::string sampler_place = animation_place + indexed(".samplers", channel.sampler);
      Track track;
      track.interpolation = interpolation[channel.sampler];
      track.target = path == "translation" ? TrackTarget::translation
                     : path == "rotation"  ? TrackTarget::rotation
                                           : TrackTarget::scale;
      const AccessorView output =
          track.target == TrackTarget::rotation
              ? accessor(sampler.output, sampler_place + ".output", TINYGLTF_TYPE_VEC4,
                         {kFloat, kByteNorm, kUByteNorm, kShortNorm, kUShortNorm})
              : accessor(sampler.output, sampler_place + ".output", TINYGLTF_TYPE_VEC3, {kFloat});
      const size_t keys = times[channel.sampler].size();
      const size_t expected = keys * track.tuples_per_key();
      // The validator names the channel's sampler here, since the channel decides the count.
      if (output.count != expected)
        fail(place + ".sampler",
             "samplers[" + std::to_string(channel.sampler) + "] (" +
                 std::string(interpolation_name(track.interpolation)) + ") has " +
                 std::to_string(keys) + " input keys, so its output accessors[" +
                 std::to_string(output.index) + "] must have " + std::to_string(expected) +
                 " values (" +
                 (track.tuples_per_key() == 3 ? "in-tangent, value, out-tangent per key"
                                              : "one per key") +
                 "), found " + std::to_string(output.count));
      if (channel.target_node >= static_cast<int>(bone_of_node_.size()) ||
          bone_of_node_[channel.target_node] < 0) {
        warn(place + ".target.node", "node " + std::to_string(channel.target_node) + " (" +
                                         bone_name(channel.target_node) +
                                         ") is not in the skeleton; channel skipped");
        continue;
      }
      const int bone = bone_of_node_[channel.target_node];
      const BoneBuild& build = bones_[bone];
      const uint32_t components = track.components();
      track.times = times[channel.sampler];
      track.values.resize(output.count * components);
      bool warned = false;
      for (size_t e = 0; e < output.count; ++e) {
        float* out = &track.values[e * components];
        for (uint32_t k = 0; k < components; ++k) {
          out[k] = output.component(e, static_cast<int>(k));
          if (!std::isfinite(out[k]))
            fail(sampler_place + ".output", "value " + std::to_string(e) + " (accessors[" +
                                                std::to_string(output.index) +
                                                "]) is not a finite number");
        }
        const bool tangent = track.tuples_per_key() == 3 && e % 3 != 1;
        if (track.target == TrackTarget::rotation) {
          glm::dquat q(out[3], out[0], out[1], out[2]);
          bool off_unit = false;
          if (!tangent) q = checked_rotation(q, sampler_place + ".output", &off_unit);
          if (off_unit && !warned)
            warn(sampler_place + ".output",
                 "rotation of key " + std::to_string(e / track.tuples_per_key()) +
                     " (and maybe others) not of unit length; normalised");
          warned |= off_unit;
          // Quaternion multiplication is linear, so the tangents turn with the values.
          if (build.top) q = build.above_rotation * q;
          out[0] = static_cast<float>(q.x);
          out[1] = static_cast<float>(q.y);
          out[2] = static_cast<float>(q.z);
          out[3] = static_cast<float>(q.w);
        } else if (track.target == TrackTarget::translation) {
          glm::dvec3 t(out[0], out[1], out[2]);
          if (build.top)
            t = tangent ? glm::dmat3(build.above) * t
                        : glm::dvec3(build.above * glm::dvec4(t, 1.0));
          else
            t *= build.parent_scale;
          out[0] = static_cast<float>(t.x);
          out[1] = static_cast<float>(t.y);
          out[2] = static_cast<float>(t.z);
        }
      }
      // A scale track that holds 1 changes nothing and is not worth a word.
      bool scales = false;
      if (track.target == TrackTarget::scale)
        for (size_t e = track.tuples_per_key() == 3 ? 1 : 0; e < output.count;
             e += track.tuples_per_key())
          for (uint32_t k = 0; k < 3; ++k)
            scales |= std::fabs(track.values[e * 3 + k] - 1.0f) > 1e-4f;
      if (scales && scale_warned.insert(channel.target_node).second)
        warn(place, "node " + std::to_string(channel.target_node) + " (" +
                        bone_name(channel.target_node) +
                        ") has an animated scale: kept in the clip, but LIVE's bones are unscaled");
      const auto [it, fresh] =
          clip_bone.emplace(bone, static_cast<uint32_t>(clip.bone_names.size()));
      if (fresh) clip.bone_names.push_back(result_.skeleton.bones[bone].name);
      track.bone = it->second;
      if (track.times.size() > longest) {
        longest = track.times.size();
        clip.frame_rate = regular_frame_rate(track.times);
      }
      clip.tracks.push_back(std::move(track));
    }
    result_.clips.push_back(std::move(clip));
  }
}

ImportedModel GltfReader::read() {
  result_.source = source_;
  check_buffer_views();
  read_node_transforms();
  check_node_graph();
  skinned_ = !model_.skins.empty();
  if (skinned_)
    build_skinned();
  else
    build_rigid();
  read_meshes();
  read_animations();
  result_.warnings = std::move(warnings_);
  return std::move(result_);
}

bool ends_with_glb(const std::string& name) {
  if (name.size() < 4) return false;
  std::string end = name.substr(name.size() - 4);
  for (char& c : end)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return end == ".glb";
}

Result<ImportedModel> read_checked(std::span<const uint8_t> bytes, const std::string& source,
                                   const fs::path& base_dir) {
  const bool binary =
      (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) || ends_with_glb(source);
  const std::string_view text =
      binary ? glb_json_chunk(bytes)
             : std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const json root = parse_json(text);
  check_json_shape(root);
  FileAccess access = allowed_files(root, base_dir, source);

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&file_allowed, &expand_nothing, &read_allowed_file,
                                              &write_nothing, &access});
  tinygltf::Model model;
  std::string error, warning;
  const std::string base = base_dir.empty() ? std::string() : base_dir.string();
  bool loaded = false;
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) fail("", "larger than 4 GiB");
  if (binary)
    loaded = loader.LoadBinaryFromMemory(&model, &error, &warning, bytes.data(),
                                         static_cast<unsigned int>(bytes.size()), base);
  else
    loaded = loader.LoadASCIIFromString(&model, &error, &warning, text.data(),
                                        static_cast<unsigned int>(text.size()), base);
  if (!loaded) {
    while (!error.empty() && (error.back() == '\n' || error.back() == ' '))
      error.pop_back();
    for (char& c : error)
      if (c == '\n') c = ';';
    fail("", "tinygltf could not read it: " + error);
  }
  // tinygltf's own checks pass files that load; ours decide.
  return GltfReader(model, source).read();
}

}  // namespace

Result<ImportedModel> read_gltf(std::span<const uint8_t> bytes, const std::string& source,
                                const std::filesystem::path& base_dir) {
  try {
    return read_checked(bytes, source, base_dir);
  } catch (const ImportFailure& failure) {
    const std::string place = failure.place.empty() ? "" : failure.place + ": ";
    return Error{source + ": " + place + failure.what, failure.place};
  } catch (const std::bad_alloc&) {
    return Error{source + ": out of memory while reading it"};
  } catch (const std::exception& error) {
    return Error{source + ": cannot read it: " + error.what()};
  } catch (...) {
    return Error{source + ": cannot read it"};
  }
}

Result<ImportedModel> load_gltf(const std::filesystem::path& file) {
  std::error_code error;
  const uintmax_t size = fs::file_size(file, error);
  if (error) return Error{file.string() + ": cannot read it: " + error.message()};
  if (size > kMaxExternalFileBytes) return Error{file.string() + ": larger than 1 GiB"};
  std::ifstream in(file, std::ios::binary);
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (size > 0) in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (!in) return Error{file.string() + ": cannot read it"};
  return read_gltf(bytes, file.string(),
                   file.parent_path().empty() ? fs::path(".") : file.parent_path());
}

}  // namespace live::io
