// Binary glTF export through tinygltf's writer (TinyGLTF::WriteGltfSceneToStream, binary, the one
// buffer as the GLB's BIN chunk). The Debian library is compiled, so nothing is defined before
// <tiny_gltf.h>: its declarations depend on no macro that the library's build set.
//
// Everything is checked before the model is built, so a bad character or clip gives one error
// naming the place, and what tinygltf is handed is always valid glTF: the Khronos validator reads
// the result without errors (tests/io/gltf_export runs it).
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "live/host/files.hpp"
#include "live/host/version.hpp"
#include "live/io/gltf_export.hpp"

namespace live::io {

namespace {

// GLB stores its lengths as uint32; leave room for the header and the JSON chunk.
constexpr uint64_t kMaxBinBytes = (uint64_t{1} << 32) - (uint64_t{64} << 20);

std::string index_path(const char* array, size_t index) {
  return std::string(array) + "[" + std::to_string(index) + "]";
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec4& v) {
  return finite(glm::vec3(v)) && std::isfinite(v.w);
}
bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    if (!finite(m[c])) return false;
  return true;
}

// nlohmann::json (inside tinygltf's writer) throws on invalid UTF-8; names are checked first so
// the error can say which one.
bool valid_utf8(const std::string& text) {
  size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    size_t length = 0;
    uint32_t code = 0;
    if (byte < 0x80) {
      ++i;
      continue;
    } else if ((byte & 0xE0) == 0xC0) {
      length = 2;
      code = byte & 0x1F;
    } else if ((byte & 0xF0) == 0xE0) {
      length = 3;
      code = byte & 0x0F;
    } else if ((byte & 0xF8) == 0xF0) {
      length = 4;
      code = byte & 0x07;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    for (size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    static constexpr uint32_t kSmallest[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kSmallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF))
      return false;
    i += length;
  }
  return true;
}

// glTF requires the last row of a bind matrix to be exactly (0, 0, 0, 1).
bool affine(const glm::mat4& m) {
  constexpr float kTolerance = 1e-4f;
  return std::fabs(m[0][3]) < kTolerance && std::fabs(m[1][3]) < kTolerance &&
         std::fabs(m[2][3]) < kTolerance && std::fabs(m[3][3] - 1.0f) < kTolerance;
}
glm::mat4 exactly_affine(glm::mat4 m) {
  m[0][3] = m[1][3] = m[2][3] = 0.0f;
  m[3][3] = 1.0f;
  return m;
}

// The four weights normalised so that their float sum is 1 (the validator's check), joints of
// zero weight set to 0, and a joint named twice merged into one entry.
struct VertexInfluence {
  glm::u16vec4 joints{0};
  glm::vec4 weights{0.0f};
};
VertexInfluence normalized_influence(const glm::u16vec4& joints, const glm::vec4& weights) {
  std::array<std::pair<uint16_t, double>, 4> merged{};
  size_t used = 0;
  for (int k = 0; k < 4; ++k) {
    if (weights[k] == 0.0f) continue;
    size_t slot = 0;
    while (slot < used && merged[slot].first != joints[k])
      ++slot;
    if (slot == used) merged[used++] = {joints[k], 0.0};
    merged[slot].second += weights[k];
  }
  double sum = 0.0;
  for (size_t k = 0; k < used; ++k)
    sum += merged[k].second;
  VertexInfluence influence;
  size_t largest = 0;
  for (size_t k = 0; k < used; ++k) {
    influence.joints[k] = merged[k].first;
    influence.weights[k] = static_cast<float>(merged[k].second / sum);
    if (influence.weights[k] > influence.weights[largest]) largest = k;
  }
  float others = 0.0f;
  for (size_t k = 0; k < used; ++k)
    if (k != largest) others += influence.weights[k];
  influence.weights[largest] = 1.0f - others;
  return influence;
}

// What a viewer is shown: the character's body when it has one (one continuous skinned mesh), else
// its shape layer. The shape layer's solids stay in LIVE (dynamics reads them from the bones'
// properties); exported beside the body they would only hide inside it.
std::vector<const Mesh*> exported_meshes(const Character& character) {
  std::vector<const Mesh*> meshes;
  if (character.body) {
    meshes.push_back(character.body.get());
    return meshes;
  }
  for (const Mesh& mesh : character.shape.meshes)
    meshes.push_back(&mesh);
  return meshes;
}

// The checks on the input that glTF (or the validator) would otherwise refuse, as one error.
class InputChecker {
 public:
  explicit InputChecker(const Character& character) : character_(character) {}

  Status check_character() const {
    const Character& c = character_;
    if (!c.skeleton || c.skeleton->bone_count() == 0)
      return fail("skeleton", "has no bones, expected at least one");
    const Skeleton& skeleton = *c.skeleton;
    if (skeleton.bone_count() > std::numeric_limits<uint16_t>::max())
      return fail("skeleton", "has " + std::to_string(skeleton.bone_count()) +
                                  " bones, more than JOINTS_0 can index (65535)");
    if (!valid_utf8(c.name)) return fail("name", "is not valid UTF-8");
    if (!finite(c.rest_root_translation))
      return fail("rest_root_translation", "is not a finite vector");
    for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone) {
      const std::string where = index_path("skeleton.bones", bone);
      if (!valid_utf8(skeleton.bone_name(bone))) return fail(where, "the name is not valid UTF-8");
      const glm::quat q = to_glm(skeleton.rest_rotations()[bone]);
      if (!finite(glm::vec4(q.x, q.y, q.z, q.w)) || glm::length(q) < 0.5f)
        return fail(where + " (" + skeleton.bone_name(bone) + ")",
                    "the rest rotation is not a unit quaternion");
      if (!finite(to_glm(skeleton.rest_offsets()[bone])))
        return fail(where + " (" + skeleton.bone_name(bone) + ")",
                    "the rest offset is not a finite vector");
    }
    const auto& ibm = c.shape.inverse_bind_matrices;
    if (!ibm.empty() && ibm.size() != skeleton.bone_count())
      return fail("shape.inverse_bind_matrices", "has " + std::to_string(ibm.size()) +
                                                     " matrices, expected one per bone (" +
                                                     std::to_string(skeleton.bone_count()) + ")");
    for (size_t bone = 0; bone < ibm.size(); ++bone) {
      const std::string where = index_path("shape.inverse_bind_matrices", bone);
      if (!finite(ibm[bone])) return fail(where, "has a value that is not a finite number");
      if (!affine(ibm[bone])) return fail(where, "is not affine (last row not 0, 0, 0, 1)");
      if (std::fabs(glm::determinant(ibm[bone])) < 1e-12f) return fail(where, "cannot be inverted");
    }
    if (c.body) {
      if (Status checked = check_mesh(*c.body, "body"); !checked) return checked;
      return success();
    }
    for (size_t m = 0; m < c.shape.meshes.size(); ++m)
      if (Status checked = check_mesh(c.shape.meshes[m], index_path("shape.meshes", m)); !checked)
        return checked;
    return success();
  }

  Status check_clip(const Clip* clip, size_t index) const {
    const std::string where = index_path("clips", index);
    if (clip == nullptr) return fail(where, "is null, expected a clip");
    if (Status checked = clip->validate(); !checked)
      return Error{checked.error().message, where + "." + checked.error().where};
    if (!valid_utf8(clip->name)) return fail(where, "the clip's name is not valid UTF-8");
    // glTF allows one channel per node and property.
    std::map<std::pair<int32_t, TrackTarget>, size_t> seen;
    for (size_t t = 0; t < clip->tracks.size(); ++t) {
      const Track& track = clip->tracks[t];
      const auto bone = character_.skeleton->find_bone(clip->bone_names[track.bone]);
      if (!bone) continue;
      const auto [it, inserted] =
          seen.emplace(std::make_pair(static_cast<int32_t>(*bone), track.target), t);
      if (!inserted)
        return Error{"clip \"" + clip->name + "\": " + index_path("tracks", t) + " animates the " +
                         std::string(track_target_name(track.target)) + " of " +
                         clip->bone_names[track.bone] + ", as " + index_path("tracks", it->second) +
                         " does; expected one track per bone and property",
                     where + "." + index_path("tracks", t)};
    }
    return success();
  }

 private:
  Status check_mesh(const Mesh& mesh, const std::string& where) const {
    const std::string named = mesh.name.empty() ? where : where + " (" + mesh.name + ")";
    auto mesh_fail = [&](const std::string& field, const std::string& what) {
      return Error{character_prefix() + named + field + ": " + what, where + field};
    };
    if (!valid_utf8(mesh.name)) return mesh_fail("", "the name is not valid UTF-8");
    const size_t vertices = mesh.positions.size();
    if (vertices > std::numeric_limits<uint32_t>::max() - 1)
      return mesh_fail(".positions", "has too many vertices for 32-bit indices");
    for (size_t v = 0; v < vertices; ++v)
      if (!finite(mesh.positions[v]))
        return mesh_fail(index_path(".positions", v), "is not a finite vector");
    if (!mesh.normals.empty()) {
      if (mesh.normals.size() != vertices)
        return mesh_fail(".normals", "has " + std::to_string(mesh.normals.size()) +
                                         " normals, expected one per position (" +
                                         std::to_string(vertices) + ")");
      for (size_t v = 0; v < vertices; ++v) {
        const glm::vec3& n = mesh.normals[v];
        if (!finite(n) || glm::length(n) < 1e-6f)
          return mesh_fail(index_path(".normals", v), "is not a finite non-zero vector");
      }
    }
    if (mesh.indices.empty()) {
      if (vertices % 3 != 0)
        return mesh_fail(".indices", "is empty and the " + std::to_string(vertices) +
                                         " positions are not whole triangles");
    } else {
      if (mesh.indices.size() % 3 != 0)
        return mesh_fail(".indices", "has " + std::to_string(mesh.indices.size()) +
                                         " indices, expected three per triangle");
      for (size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= vertices)
          return mesh_fail(index_path(".indices", i),
                           "is " + std::to_string(mesh.indices[i]) + ", expected less than " +
                               std::to_string(vertices) + " (the vertex count)");
    }
    if (!finite(mesh.base_color)) return mesh_fail(".base_color", "is not a finite colour");
    const uint32_t bones = character_.skeleton->bone_count();
    if (!mesh.skinned()) {
      if (static_cast<uint32_t>(mesh.rigid_bone) >= bones)
        return mesh_fail(".rigid_bone", "is " + std::to_string(mesh.rigid_bone) +
                                            ", expected a bone index below " +
                                            std::to_string(bones));
      return success();
    }
    if (mesh.joints.size() != vertices || mesh.weights.size() != vertices)
      return mesh_fail(".joints", "has " + std::to_string(mesh.joints.size()) + " joints and " +
                                      std::to_string(mesh.weights.size()) +
                                      " weights, expected one each per position (" +
                                      std::to_string(vertices) + ")");
    for (size_t v = 0; v < vertices; ++v) {
      float sum = 0.0f;
      for (int k = 0; k < 4; ++k) {
        const float w = mesh.weights[v][k];
        if (!std::isfinite(w) || w < 0.0f)
          return mesh_fail(index_path(".weights", v),
                           "has a weight that is negative or not finite");
        if (w > 0.0f && mesh.joints[v][k] >= bones)
          return mesh_fail(index_path(".joints", v),
                           "names joint " + std::to_string(mesh.joints[v][k]) +
                               ", expected a bone index below " + std::to_string(bones));
        sum += w;
      }
      if (!(sum > 1e-6f)) return mesh_fail(index_path(".weights", v), "are all zero");
    }
    return success();
  }

  std::string character_prefix() const {
    return character_.name.empty() ? std::string{} : "character \"" + character_.name + "\": ";
  }
  Error fail(const std::string& where, const std::string& what) const {
    return Error{character_prefix() + where + ": " + what, where};
  }

  const Character& character_;
};

uint64_t estimated_bin_bytes(const Character& character, std::span<const Clip* const> clips) {
  uint64_t bytes = uint64_t{64} * character.skeleton->bone_count();
  for (const Mesh* mesh : exported_meshes(character)) {
    const uint64_t vertices = mesh->positions.size();
    bytes += vertices * (12 + 12 + 8 + 16) + uint64_t{4} * mesh->indices.size() + 16;
  }
  for (const Clip* clip : clips)
    for (const Track& track : clip->tracks)
      bytes += uint64_t{4} * (track.times.size() + track.values.size()) + 8;
  return bytes;
}

// Builds the tinygltf model: one buffer, a view per accessor, each view 4-byte aligned.
class ModelBuilder {
 public:
  ModelBuilder() {
    model_.buffers.emplace_back();
    model_.asset.version = "2.0";
    model_.asset.generator = std::string("LIVE ") + kVersion;
  }

  tinygltf::Model& model() { return model_; }

  int add_view(const void* data, size_t bytes, int target) {
    std::vector<unsigned char>& bin = model_.buffers[0].data;
    bin.resize((bin.size() + 3) & ~size_t{3}, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bin.size();
    view.byteLength = bytes;
    view.target = target;
    const auto* begin = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), begin, begin + bytes);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size()) - 1;
  }

  int add_accessor(const void* data, size_t count, int component_type, int type, int target,
                   std::vector<double> min = {}, std::vector<double> max = {}) {
    const size_t bytes = count * component_bytes(component_type) * component_count(type);
    tinygltf::Accessor accessor;
    accessor.bufferView = add_view(data, bytes, target);
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count = count;
    accessor.minValues = std::move(min);
    accessor.maxValues = std::move(max);
    model_.accessors.push_back(std::move(accessor));
    return static_cast<int>(model_.accessors.size()) - 1;
  }

  // Float data with the bounds of each component (what POSITION and animation inputs need).
  int add_float_accessor(const float* data, size_t count, int type, int target, bool bounds) {
    std::vector<double> min, max;
    if (bounds) {
      const size_t components = component_count(type);
      min.assign(components, std::numeric_limits<double>::infinity());
      max.assign(components, -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < count; ++i)
        for (size_t c = 0; c < components; ++c) {
          min[c] = std::min<double>(min[c], data[i * components + c]);
          max[c] = std::max<double>(max[c], data[i * components + c]);
        }
    }
    return add_accessor(data, count, TINYGLTF_COMPONENT_TYPE_FLOAT, type, target, std::move(min),
                        std::move(max));
  }

  // The buffer ends aligned too, so the declared byteLength is the BIN chunk's exact length.
  void finish() {
    std::vector<unsigned char>& bin = model_.buffers[0].data;
    bin.resize((bin.size() + 3) & ~size_t{3}, 0);
  }

 private:
  static size_t component_bytes(int component_type) {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
      default:
        return 4;  // FLOAT, UNSIGNED_INT: the only other types written
    }
  }
  static size_t component_count(int type) {
    switch (type) {
      case TINYGLTF_TYPE_SCALAR:
        return 1;
      case TINYGLTF_TYPE_VEC3:
        return 3;
      case TINYGLTF_TYPE_VEC4:
        return 4;
      case TINYGLTF_TYPE_MAT4:
        return 16;
      default:
        return 1;
    }
  }

  tinygltf::Model model_;
};

std::vector<double> to_doubles(const glm::vec3& v) {
  return {v.x, v.y, v.z};
}

void add_skeleton(ModelBuilder& builder, const Character& character) {
  const Skeleton& skeleton = *character.skeleton;
  tinygltf::Model& model = builder.model();
  const auto parents = skeleton.parents();
  for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone) {
    tinygltf::Node node;
    node.name = skeleton.bone_name(bone);
    const glm::vec3 translation =
        bone == 0 ? character.rest_root_translation : to_glm(skeleton.rest_offsets()[bone]);
    const glm::quat rotation = glm::normalize(to_glm(skeleton.rest_rotations()[bone]));
    node.translation = to_doubles(translation);
    node.rotation = {rotation.x, rotation.y, rotation.z, rotation.w};
    model.nodes.push_back(std::move(node));
  }
  for (uint32_t bone = 1; bone < skeleton.bone_count(); ++bone)
    model.nodes[parents[bone]].children.push_back(static_cast<int>(bone));
}

// The skin, and per bone the matrix that takes a rigid mesh from its bone's frame into the bind
// space the inverse bind matrices expect.
std::vector<glm::mat4> add_skin(ModelBuilder& builder, const Character& character) {
  const uint32_t bones = character.skeleton->bone_count();
  std::vector<glm::mat4> bind_matrices;
  std::vector<glm::mat4> inverse_bind_matrices;
  if (character.shape.inverse_bind_matrices.empty()) {
    bind_matrices = character.rest_world_matrices();
    for (const glm::mat4& world : bind_matrices)
      inverse_bind_matrices.push_back(exactly_affine(glm::affineInverse(world)));
  } else {
    for (const glm::mat4& ibm : character.shape.inverse_bind_matrices) {
      inverse_bind_matrices.push_back(exactly_affine(ibm));
      bind_matrices.push_back(exactly_affine(glm::inverse(inverse_bind_matrices.back())));
    }
  }
  std::vector<float> packed(size_t{16} * bones);
  for (uint32_t bone = 0; bone < bones; ++bone)
    std::memcpy(&packed[size_t{16} * bone], glm::value_ptr(inverse_bind_matrices[bone]),
                16 * sizeof(float));
  tinygltf::Skin skin;
  skin.name = character.name;
  skin.skeleton = 0;
  for (uint32_t bone = 0; bone < bones; ++bone)
    skin.joints.push_back(static_cast<int>(bone));
  skin.inverseBindMatrices =
      builder.add_float_accessor(packed.data(), bones, TINYGLTF_TYPE_MAT4, 0, false);
  builder.model().skins.push_back(std::move(skin));
  return bind_matrices;
}

int material_for(tinygltf::Model& model, std::map<std::array<float, 4>, int>& materials,
                 const glm::vec4& colour) {
  std::array<float, 4> key;
  for (int c = 0; c < 4; ++c)
    key[c] = std::clamp(colour[c], 0.0f, 1.0f);
  const auto found = materials.find(key);
  if (found != materials.end()) return found->second;
  tinygltf::Material material;
  material.name = "base_color_" + std::to_string(materials.size());
  material.pbrMetallicRoughness.baseColorFactor = {key[0], key[1], key[2], key[3]};
  // Matte, as a shape layer of plain coloured solids is meant to look.
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = 0.8;
  if (key[3] < 1.0f) material.alphaMode = "BLEND";
  model.materials.push_back(std::move(material));
  const int index = static_cast<int>(model.materials.size()) - 1;
  materials.emplace(key, index);
  return index;
}

void add_shape(ModelBuilder& builder, const Character& character,
               const std::vector<glm::mat4>& bind_matrices) {
  tinygltf::Model& model = builder.model();
  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = character.name;
  std::map<std::array<float, 4>, int> materials;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::u16vec4> joints;
  std::vector<glm::vec4> weights;
  for (const Mesh* exported : exported_meshes(character)) {
    const Mesh& mesh = *exported;
    const size_t vertices = mesh.positions.size();
    if (vertices == 0) continue;  // nothing to draw, and glTF accessors need an element
    positions.resize(vertices);
    normals.resize(mesh.normals.empty() ? 0 : vertices);
    joints.resize(vertices);
    weights.resize(vertices);
    if (mesh.skinned()) {
      positions.assign(mesh.positions.begin(), mesh.positions.end());
      for (size_t v = 0; v < normals.size(); ++v)
        normals[v] = glm::normalize(mesh.normals[v]);
      for (size_t v = 0; v < vertices; ++v) {
        const VertexInfluence influence = normalized_influence(mesh.joints[v], mesh.weights[v]);
        joints[v] = influence.joints;
        weights[v] = influence.weights;
      }
    } else {
      const glm::mat4& bind = bind_matrices[mesh.rigid_bone];
      const glm::mat3 normal_matrix = glm::inverseTranspose(glm::mat3(bind));
      for (size_t v = 0; v < vertices; ++v)
        positions[v] = glm::vec3(bind * glm::vec4(mesh.positions[v], 1.0f));
      for (size_t v = 0; v < normals.size(); ++v)
        normals[v] = glm::normalize(normal_matrix * mesh.normals[v]);
      std::fill(joints.begin(), joints.end(),
                glm::u16vec4(static_cast<uint16_t>(mesh.rigid_bone), 0, 0, 0));
      std::fill(weights.begin(), weights.end(), glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
    }

    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.material = material_for(model, materials, mesh.base_color);
    primitive.attributes["POSITION"] = builder.add_float_accessor(
        &positions[0].x, vertices, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    if (!normals.empty())
      primitive.attributes["NORMAL"] = builder.add_float_accessor(
          &normals[0].x, vertices, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    primitive.attributes["JOINTS_0"] =
        builder.add_accessor(&joints[0].x, vertices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                             TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
    primitive.attributes["WEIGHTS_0"] = builder.add_float_accessor(
        &weights[0].x, vertices, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    if (!mesh.indices.empty()) {
      // 16-bit indices when they fit below the primitive restart value 0xFFFF.
      if (vertices < 0xFFFF) {
        std::vector<uint16_t> narrow(mesh.indices.begin(), mesh.indices.end());
        primitive.indices = builder.add_accessor(
            narrow.data(), narrow.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
            TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      } else {
        primitive.indices = builder.add_accessor(
            mesh.indices.data(), mesh.indices.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
            TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      }
    }
    gltf_mesh.primitives.push_back(std::move(primitive));
  }
  if (gltf_mesh.primitives.empty()) return;
  model.meshes.push_back(std::move(gltf_mesh));

  tinygltf::Node node;
  node.name = character.name.empty() ? "mesh" : character.name;
  node.mesh = 0;
  node.skin = 0;
  model.nodes.push_back(std::move(node));
}

void add_animation(ModelBuilder& builder, const Character& character, const Clip& clip) {
  tinygltf::Animation animation;
  animation.name = clip.name;
  // Tracks that share their key times (a baked clip: all of them) share one input accessor.
  std::vector<std::pair<const std::vector<float>*, int>> inputs;
  std::vector<float> values;
  for (const Track& track : clip.tracks) {
    const auto bone = character.skeleton->find_bone(clip.bone_names[track.bone]);
    if (!bone) continue;

    int input = -1;
    for (const auto& [times, accessor] : inputs)
      if (*times == track.times) input = accessor;
    if (input < 0) {
      input = builder.add_float_accessor(track.times.data(), track.times.size(),
                                         TINYGLTF_TYPE_SCALAR, 0, true);
      inputs.emplace_back(&track.times, input);
    }

    const size_t components = track.components();
    const size_t keys = track.key_count();
    Interpolation interpolation = track.interpolation;
    values.assign(track.values.begin(), track.values.end());
    if (interpolation == Interpolation::cubic_spline && keys < 2) {
      // glTF needs two keys for a spline; one key holds its value whatever the interpolation.
      values.assign(track.values.begin() + components,
                    track.values.begin() + 2 * static_cast<ptrdiff_t>(components));
      interpolation = Interpolation::linear;
    }
    if (track.target == TrackTarget::rotation) {
      // The clip accepts rotations within 1e-3 of unit length; glTF wants them normalised. A
      // spline's tangents are not rotations and stay as they are.
      const size_t tuples = interpolation == Interpolation::cubic_spline ? 3 : 1;
      const size_t value_tuple = tuples == 3 ? 1 : 0;
      for (size_t k = 0; k < keys; ++k) {
        float* q = &values[(k * tuples + value_tuple) * 4];
        const glm::vec4 unit = glm::normalize(glm::vec4(q[0], q[1], q[2], q[3]));
        for (int c = 0; c < 4; ++c)
          q[c] = unit[c];
      }
    }

    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = builder.add_float_accessor(
        values.data(), values.size() / components,
        components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3, 0, false);
    sampler.interpolation = std::string(interpolation_name(interpolation));
    animation.samplers.push_back(std::move(sampler));

    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = static_cast<int>(*bone);
    channel.target_path = std::string(track_target_name(track.target));
    animation.channels.push_back(std::move(channel));
  }
  // An animation must have a channel; a clip of only unknown bones has nothing to say here.
  if (!animation.channels.empty()) builder.model().animations.push_back(std::move(animation));
}

}  // namespace

Result<std::vector<uint8_t>> format_glb(const Character& character,
                                        std::span<const Clip* const> clips) {
  const InputChecker checker(character);
  if (Status checked = checker.check_character(); !checked) return checked.error();
  for (size_t c = 0; c < clips.size(); ++c)
    if (Status checked = checker.check_clip(clips[c], c); !checked) return checked.error();
  if (estimated_bin_bytes(character, clips) > kMaxBinBytes)
    return Error{
        "the character and its clips need more than 4 GiB of binary data, more than a "
        "GLB can hold"};

  // Nothing below throws but for memory (bounded above) and what nlohmann::json may still refuse
  // inside tinygltf's writer; neither may cross the API.
  try {
    ModelBuilder builder;
    add_skeleton(builder, character);
    const std::vector<glm::mat4> bind_matrices = add_skin(builder, character);
    add_shape(builder, character, bind_matrices);
    for (const Clip* clip : clips)
      add_animation(builder, character, *clip);
    builder.finish();

    tinygltf::Model& model = builder.model();
    tinygltf::Scene scene;
    scene.name = character.name;
    scene.nodes.push_back(0);
    if (!model.meshes.empty()) scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
    model.scenes.push_back(std::move(scene));
    model.defaultScene = 0;

    std::ostringstream stream(std::ios::out | std::ios::binary);
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, stream, false, true))
      return Error{"tinygltf could not write the model"};
    const std::string bytes = std::move(stream).str();
    return std::vector<uint8_t>(bytes.begin(), bytes.end());
  } catch (const std::exception& error) {
    return Error{std::string("the GLB could not be written: ") + error.what()};
  }
}

Status save_glb(const std::filesystem::path& file, const Character& character,
                std::span<const Clip* const> clips) {
  const std::string name = file.string();
  auto bytes = format_glb(character, clips);
  if (!bytes) return Error{name + ": " + bytes.error().message, bytes.error().where};

  OutputFiles outputs;
  auto temporary = outputs.add(file);
  if (!temporary) {
    const std::string& message = temporary.error().message;
    // OutputFiles names the directory or the file itself; say which output it was for.
    return Error{message.rfind(name, 0) == 0 ? message : name + ": " + message};
  }
  {
    std::ofstream stream(temporary.value(), std::ios::binary | std::ios::trunc);
    if (!stream)
      return Error{name + ": cannot be written: " + std::strerror(errno) + " (opening " +
                   temporary.value().string() + ")"};
    stream.write(reinterpret_cast<const char*>(bytes.value().data()),
                 static_cast<std::streamsize>(bytes.value().size()));
    stream.close();
    if (!stream) return Error{name + ": cannot be written: " + std::strerror(errno)};
  }
  if (Status committed = outputs.commit(); !committed) return committed;
  return success();
}

}  // namespace live::io
