// Binary glTF export: what format_glb writes, read back with tinygltf and with LIVE's importer,
// checked by the Khronos glTF Validator, and save_glb's atomic writes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "live/host/humanoid.hpp"
#include "live/io/gltf_export.hpp"
#include "live/io/gltf_import.hpp"
#include "live_test.hpp"

namespace live {
namespace {

namespace fs = std::filesystem;

constexpr float kSqrtHalf = 0.70710678f;

glm::quat quat_xyzw(float x, float y, float z, float w) {
  return glm::quat(w, x, y, z);
}

// Four bones, the spine turned 90° about Z and the hand 90° about X at rest, so that the rest
// world matrices are easy to work out by hand:
//   root  at (0.1, 1.0, -0.2), no rotation
//   spine at (0.1, 1.5, -0.2), Rz(90)            (Rz(90) maps x to y and y to -x)
//   arm   at (0.1, 1.8, -0.2), Rz(90)            (spine + Rz(90) * (0.3, 0, 0))
//   hand  at (0.1, 2.0, -0.2), Rz(90) * Rx(90)   (arm + Rz(90) * (0.2, 0, 0))
SkeletonSettings rig_settings() {
  SkeletonSettings settings;
  settings.bones = {
      {"root", "", {0.0f, 0.0f, 0.0f}, quat_xyzw(0, 0, 0, 1)},
      {"spine", "root", {0.0f, 0.5f, 0.0f}, quat_xyzw(0, 0, kSqrtHalf, kSqrtHalf)},
      {"arm", "spine", {0.3f, 0.0f, 0.0f}, quat_xyzw(0, 0, 0, 1)},
      {"hand", "arm", {0.2f, 0.0f, 0.0f}, quat_xyzw(kSqrtHalf, 0, 0, kSqrtHalf)},
  };
  return settings;
}

Mesh skinned_quad() {
  Mesh mesh;
  mesh.name = "quad";
  mesh.positions = {
      {0.0f, 1.4f, -0.2f}, {0.2f, 1.4f, -0.2f}, {0.2f, 1.7f, -0.2f}, {0.0f, 1.7f, -0.2f}};
  mesh.normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
  mesh.indices = {0, 1, 2, 0, 2, 3};
  // Vertex 2 names joint 1 twice and vertex 3's weights sum to 0.8: the writer merges and
  // normalises them.
  mesh.joints = {{0, 1, 0, 0}, {1, 0, 0, 0}, {1, 2, 1, 3}, {2, 3, 0, 0}};
  mesh.weights = {{0.5f, 0.5f, 0.0f, 0.0f},
                  {1.0f, 0.0f, 0.0f, 0.0f},
                  {0.5f, 0.25f, 0.25f, 0.0f},
                  {0.2f, 0.6f, 0.0f, 0.0f}};
  mesh.base_color = {0.9f, 0.2f, 0.2f, 1.0f};
  return mesh;
}

// A triangle on the arm, in the arm's frame, facing -Y there (+X in model space).
Mesh rigid_fist() {
  Mesh mesh;
  mesh.name = "fist";
  mesh.rigid_bone = 2;
  mesh.positions = {{0.0f, 0.0f, 0.0f}, {0.1f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.1f}};
  mesh.normals.assign(3, glm::vec3(0.0f, -1.0f, 0.0f));
  mesh.indices = {0, 1, 2};
  mesh.base_color = {0.2f, 0.4f, 0.9f, 1.0f};
  return mesh;
}

// A triangle on the hand without normals, the quad's colour (so the two share a material).
Mesh rigid_palm() {
  Mesh mesh;
  mesh.name = "palm";
  mesh.rigid_bone = 3;
  mesh.positions = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.1f, 0.0f}, {0.1f, 0.0f, 0.0f}};
  mesh.indices = {0, 1, 2};
  mesh.base_color = {0.9f, 0.2f, 0.2f, 1.0f};
  return mesh;
}

std::shared_ptr<Character> make_rig() {
  auto skeleton = rig_settings().create();
  EXPECT_TRUE(skeleton.ok()) << (skeleton.ok() ? "" : skeleton.error().message);
  auto character = std::make_shared<Character>();
  character->name = "rig";
  character->skeleton = skeleton.value();
  character->rest_root_translation = {0.1f, 1.0f, -0.2f};
  character->shape.meshes = {skinned_quad(), rigid_fist(), rigid_palm()};
  return character;
}

Track make_track(uint32_t bone, TrackTarget target, Interpolation interpolation,
                 std::vector<float> times, std::vector<float> values) {
  Track track;
  track.bone = bone;
  track.target = target;
  track.interpolation = interpolation;
  track.times = std::move(times);
  track.values = std::move(values);
  return track;
}

// LINEAR rotation of the arm about Y (0°, 45°, 90°) and root translation; "tail" is not a bone
// of the rig and is skipped.
Clip wave_clip() {
  Clip clip;
  clip.name = "wave";
  clip.bone_names = {"arm", "root", "tail"};
  clip.tracks.push_back(make_track(0, TrackTarget::rotation, Interpolation::linear, {0, 0.5f, 1},
                                   {0, 0, 0, 1,                      //
                                    0, 0.38268343f, 0, 0.92387953f,  //
                                    0, kSqrtHalf, 0, kSqrtHalf}));
  clip.tracks.push_back(make_track(1, TrackTarget::translation, Interpolation::linear, {0, 1},
                                   {0.1f, 1.0f, -0.2f, 0.1f, 1.0f, 0.8f}));
  clip.tracks.push_back(
      make_track(2, TrackTarget::rotation, Interpolation::linear, {0}, {0, 0, 0, 1}));
  return clip;
}

// STEP rotation of the spine (Rz 90°, 120°, 60°), CUBICSPLINE translation of the hand and
// rotation of the arm, and a one-key CUBICSPLINE scale of the root (glTF needs two keys for a
// spline, so it is written as LINEAR).
Clip mixed_clip() {
  Clip clip;
  clip.name = "mixed";
  clip.bone_names = {"spine", "hand", "arm", "root"};
  clip.tracks.push_back(make_track(0, TrackTarget::rotation, Interpolation::step, {0, 0.25f, 0.75f},
                                   {0, 0, kSqrtHalf, kSqrtHalf,  //
                                    0, 0, 0.8660254f, 0.5f,      //
                                    0, 0, 0.5f, 0.8660254f}));
  clip.tracks.push_back(make_track(1, TrackTarget::translation, Interpolation::cubic_spline, {0, 1},
                                   {0, 0, 0, 0.2f, 0, 0, 0, 0.1f, 0,  //
                                    0, -0.1f, 0, 0.2f, 0.1f, 0, 0, 0, 0}));
  clip.tracks.push_back(
      make_track(2, TrackTarget::rotation, Interpolation::cubic_spline, {0, 0.5f, 1},
                 {0, 0,    0, 0, 0, 0,           0, 1,           0, 0,    0, 0,  //
                  0, 0.1f, 0, 0, 0, 0.38268343f, 0, 0.92387953f, 0, 0.1f, 0, 0,  //
                  0, 0,    0, 0, 0, kSqrtHalf,   0, kSqrtHalf,   0, 0,    0, 0}));
  clip.tracks.push_back(make_track(3, TrackTarget::scale, Interpolation::cubic_spline, {0.5f},
                                   {0, 0, 0, 1, 1, 1, 0, 0, 0}));
  return clip;
}

// A clip sampled per frame, as `live run` bakes one: every humanoid bone turns about its own
// axis, the root walks forward along +Z and bobs; 30 frames per second for 2 s.
Clip baked_humanoid_clip(const Skeleton& skeleton) {
  Clip clip;
  clip.name = "baked";
  clip.frame_rate = 30.0f;
  constexpr int kFrames = 61;
  std::vector<float> times;
  for (int f = 0; f < kFrames; ++f)
    times.push_back(static_cast<float>(f) / 30.0f);
  for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone) {
    clip.bone_names.push_back(skeleton.bone_name(bone));
    const glm::vec3 axis = glm::normalize(glm::vec3(1.0f + bone % 3, 0.5f * (bone % 2), 1.0f));
    std::vector<float> values;
    for (float t : times) {
      const glm::quat q =
          glm::angleAxis(0.4f * std::sin(6.2831853f * t + static_cast<float>(bone)), axis) *
          to_glm(skeleton.rest_rotations()[bone]);
      values.insert(values.end(), {q.x, q.y, q.z, q.w});
    }
    clip.tracks.push_back(
        make_track(bone, TrackTarget::rotation, Interpolation::linear, times, values));
  }
  std::vector<float> root;
  for (float t : times)
    root.insert(root.end(), {0.0f, 0.95f + 0.02f * std::sin(12.566371f * t), 0.5f * t});
  clip.tracks.push_back(
      make_track(0, TrackTarget::translation, Interpolation::linear, times, root));
  return clip;
}

// The GLB read back: tinygltf's model, the JSON chunk as written and the chunk lengths.
struct ParsedGlb {
  tinygltf::Model model;
  nlohmann::json json;
  uint32_t declared_length = 0;
  uint32_t json_chunk_length = 0;
  uint32_t bin_chunk_length = 0;
};

uint32_t read_u32(const std::vector<uint8_t>& bytes, size_t offset) {
  uint32_t value = 0;
  std::memcpy(&value, bytes.data() + offset, 4);
  return value;
}

ParsedGlb parse_glb(const std::vector<uint8_t>& bytes) {
  ParsedGlb parsed;
  EXPECT_GE(bytes.size(), 28u);
  if (bytes.size() < 28) return parsed;
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "glTF");
  EXPECT_EQ(read_u32(bytes, 4), 2u);
  parsed.declared_length = read_u32(bytes, 8);
  parsed.json_chunk_length = read_u32(bytes, 12);
  EXPECT_EQ(read_u32(bytes, 16), 0x4E4F534Au);  // "JSON"
  parsed.json =
      nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + parsed.json_chunk_length);
  const size_t bin = 20 + parsed.json_chunk_length;
  if (bin + 8 <= bytes.size()) {
    parsed.bin_chunk_length = read_u32(bytes, bin);
    EXPECT_EQ(read_u32(bytes, bin + 4), 0x004E4942u);  // "BIN"
  }
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  EXPECT_TRUE(loader.LoadBinaryFromMemory(&parsed.model, &error, &warning, bytes.data(),
                                          static_cast<unsigned int>(bytes.size())))
      << error;
  EXPECT_EQ(warning, "");
  return parsed;
}

// An accessor's elements as floats or integers (the writer packs every view tightly).
template <class T>
std::vector<T> accessor_values(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& accessor = model.accessors.at(index);
  const tinygltf::BufferView& view = model.bufferViews.at(accessor.bufferView);
  const size_t count = accessor.count * tinygltf::GetNumComponentsInType(accessor.type);
  EXPECT_EQ(view.byteLength, count * sizeof(T));
  std::vector<T> values(count);
  std::memcpy(values.data(),
              model.buffers.at(view.buffer).data.data() + view.byteOffset + accessor.byteOffset,
              count * sizeof(T));
  return values;
}

void expect_floats_near(const std::vector<float>& actual, const std::vector<float>& expected,
                        float tolerance, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (size_t i = 0; i < actual.size(); ++i)
    EXPECT_NEAR(actual[i], expected[i], tolerance) << what << " [" << i << "]";
}

std::vector<uint8_t> format_or_fail(const Character& character,
                                    const std::vector<const Clip*>& clips) {
  auto bytes = io::format_glb(character, clips);
  EXPECT_TRUE(bytes.ok()) << (bytes.ok() ? "" : bytes.error().message);
  return bytes.ok() ? bytes.value() : std::vector<uint8_t>{};
}

// A fresh directory per test, removed afterwards.
class GltfExport : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("live-gltf-export-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override {
    std::error_code error;
    fs::remove_all(directory_, error);
  }
  fs::path write(const std::string& name, const std::vector<uint8_t>& bytes) {
    const fs::path file = directory_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    return file;
  }
  std::set<std::string> entries(const fs::path& directory) {
    std::set<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(directory))
      names.insert(fs::relative(entry.path(), directory).string());
    return names;
  }
  fs::path directory_;
};

// --- The Khronos glTF Validator -----------------------------------------------------------------

struct ValidatorRun {
  int exit_status = -1;
  std::string output;
};

std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text)
    quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Runs tests/tools/gltf-validator/validate.mjs on a file. The validator is a test dependency that
// scripts/install-deps installs; without it the test fails rather than passing unchecked.
ValidatorRun run_validator(const fs::path& file) {
  ValidatorRun run;
  const fs::path node = LIVE_NODE;
  const fs::path script = LIVE_GLTF_VALIDATOR_SCRIPT;
  if (node.empty() || !fs::exists(node)) {
    ADD_FAILURE() << "node (Node.js) was not found when CMake ran (LIVE_NODE=" << node.string()
                  << "); run scripts/install-deps, then configure again";
    return run;
  }
  if (!fs::exists(script.parent_path() / "node_modules" / "gltf-validator" / "package.json")) {
    ADD_FAILURE() << "the glTF Validator is not installed in " << script.parent_path().string()
                  << "/node_modules; run scripts/install-deps (it runs `npm ci` there)";
    return run;
  }
  const std::string command = shell_quoted(node.string()) + " " + shell_quoted(script.string()) +
                              " " + shell_quoted(file.string()) + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "cannot run " << command << ": " << std::strerror(errno);
    return run;
  }
  char buffer[4096];
  size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0)
    run.output.append(buffer, got);
  const int status = ::pclose(pipe);
  run.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::cout << "$ " << command << "\n" << run.output;
  return run;
}

void expect_valid(const fs::path& file) {
  const ValidatorRun run = run_validator(file);
  EXPECT_EQ(run.exit_status, 0) << run.output;
  EXPECT_NE(run.output.find(": 0 errors,"), std::string::npos) << run.output;
}

// The harness itself: it must see an error where there is one, or the checks below prove nothing.
TEST_F(GltfExport, ValidatorHarnessReportsErrors) {
  // length_mismatch.glb declares 49 bytes and has 48 (its .report.json beside it says so).
  const ValidatorRun run = run_validator(test::data_dir() / "bad-gltf" / "length_mismatch.glb");
  EXPECT_EQ(run.exit_status, 1) << run.output;
  EXPECT_NE(run.output.find("error GLB_LENGTH_MISMATCH"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(": 1 errors,"), std::string::npos) << run.output;
}

TEST_F(GltfExport, ValidatorAcceptsTheHandMadeRig) {
  auto rig = make_rig();
  const Clip wave = wave_clip(), mixed = mixed_clip();
  expect_valid(write("rig.glb", format_or_fail(*rig, {&wave, &mixed})));
}

TEST_F(GltfExport, ValidatorAcceptsTheHumanoid) {
  auto humanoid = make_humanoid_character();
  const Clip baked = baked_humanoid_clip(*humanoid->skeleton);
  expect_valid(write("humanoid.glb", format_or_fail(*humanoid, {&baked})));
}

// --- The structure written
// ------------------------------------------------------------------------

TEST_F(GltfExport, ContainerIsAlignedAndExact) {
  auto rig = make_rig();
  const Clip wave = wave_clip(), mixed = mixed_clip();
  const std::vector<uint8_t> bytes = format_or_fail(*rig, {&wave, &mixed});
  const ParsedGlb glb = parse_glb(bytes);
  EXPECT_EQ(glb.declared_length, bytes.size());
  EXPECT_EQ(glb.json_chunk_length % 4, 0u);
  EXPECT_EQ(glb.bin_chunk_length % 4, 0u);
  EXPECT_EQ(20 + glb.json_chunk_length + 8 + glb.bin_chunk_length, bytes.size());
  ASSERT_EQ(glb.json["buffers"].size(), 1u);
  EXPECT_FALSE(glb.json["buffers"][0].contains("uri"));
  EXPECT_EQ(glb.json["buffers"][0]["byteLength"].get<uint32_t>(), glb.bin_chunk_length);
  for (const auto& view : glb.json["bufferViews"])
    EXPECT_EQ(view.value("byteOffset", 0u) % 4, 0u) << view.dump();
  EXPECT_EQ(glb.json["asset"]["version"], "2.0");
  EXPECT_EQ(glb.json["asset"]["generator"].get<std::string>().rfind("LIVE ", 0), 0u);
}

TEST_F(GltfExport, NodesFollowTheSkeleton) {
  auto rig = make_rig();
  const ParsedGlb glb = parse_glb(format_or_fail(*rig, {}));
  const tinygltf::Model& model = glb.model;
  ASSERT_EQ(model.nodes.size(), 5u);  // four bones and the mesh node
  const std::vector<std::string> names = {"root", "spine", "arm", "hand", "rig"};
  for (size_t n = 0; n < names.size(); ++n)
    EXPECT_EQ(model.nodes[n].name, names[n]);
  EXPECT_EQ(model.nodes[0].children, std::vector<int>{1});
  EXPECT_EQ(model.nodes[1].children, std::vector<int>{2});
  EXPECT_EQ(model.nodes[2].children, std::vector<int>{3});
  EXPECT_TRUE(model.nodes[3].children.empty());
  EXPECT_TRUE(model.nodes[4].children.empty());
  // The root's translation is the character's rest root translation, the others their offsets.
  EXPECT_EQ(model.nodes[0].translation, (std::vector<double>{0.1f, 1.0f, -0.2f}));
  EXPECT_EQ(model.nodes[1].translation, (std::vector<double>{0.0f, 0.5f, 0.0f}));
  EXPECT_EQ(model.nodes[3].translation, (std::vector<double>{0.2f, 0.0f, 0.0f}));
  ASSERT_EQ(model.nodes[1].rotation.size(), 4u);
  EXPECT_NEAR(model.nodes[1].rotation[2], kSqrtHalf, 1e-7);
  EXPECT_NEAR(model.nodes[1].rotation[3], kSqrtHalf, 1e-7);
  EXPECT_NEAR(model.nodes[3].rotation[0], kSqrtHalf, 1e-7);
  // The mesh node carries the mesh and the skin, and is a scene root, not under a joint.
  EXPECT_EQ(model.nodes[4].mesh, 0);
  EXPECT_EQ(model.nodes[4].skin, 0);
  EXPECT_TRUE(model.nodes[4].translation.empty());
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.defaultScene, 0);
  EXPECT_EQ(model.scenes[0].nodes, (std::vector<int>{0, 4}));
}

TEST_F(GltfExport, SkinHasEveryBoneAndInverseRestMatrices) {
  auto rig = make_rig();
  const tinygltf::Model model = parse_glb(format_or_fail(*rig, {})).model;
  ASSERT_EQ(model.skins.size(), 1u);
  const tinygltf::Skin& skin = model.skins[0];
  EXPECT_EQ(skin.joints, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(skin.skeleton, 0);
  const tinygltf::Accessor& ibm = model.accessors.at(skin.inverseBindMatrices);
  EXPECT_EQ(ibm.type, TINYGLTF_TYPE_MAT4);
  EXPECT_EQ(ibm.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  EXPECT_EQ(ibm.count, 4u);
  EXPECT_EQ(model.bufferViews.at(ibm.bufferView).byteStride, 0u);
  const std::vector<float> matrices = accessor_values<float>(model, skin.inverseBindMatrices);
  // root: the inverse of a translation by (0.1, 1.0, -0.2).
  expect_floats_near({matrices.begin(), matrices.begin() + 16},
                     {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -0.1f, -1.0f, 0.2f, 1}, 1e-6f,
                     "root's inverse bind matrix");
  // arm at (0.1, 1.8, -0.2) turned Rz(90): the inverse turns Rz(-90), mapping x to -y and y to
  // x (the columns), and translates by -Rz(-90) * (0.1, 1.8, -0.2) = (-1.8, 0.1, 0.2).
  expect_floats_near({matrices.begin() + 32, matrices.begin() + 48},
                     {0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, -1.8f, 0.1f, 0.2f, 1}, 1e-6f,
                     "arm's inverse bind matrix");
}

TEST_F(GltfExport, InverseBindMatricesOfTheShapeLayerAreKept) {
  auto rig = make_rig();
  // Bind space moved up by 1 m against the rest pose: IBM = inverse(rest world) * T(0, -1, 0)...
  // written as given, and the rigid fist placed where those matrices put it.
  for (const glm::mat4& world : rig->rest_world_matrices())
    rig->shape.inverse_bind_matrices.push_back(
        glm::inverse(world) * glm::mat4(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1));
  const tinygltf::Model model = parse_glb(format_or_fail(*rig, {})).model;
  const std::vector<float> matrices =
      accessor_values<float>(model, model.skins.at(0).inverseBindMatrices);
  // root: translation by -(0.1, 1.0, -0.2) after (0, -1, 0).
  EXPECT_NEAR(matrices[12], -0.1f, 1e-6f);
  EXPECT_NEAR(matrices[13], -2.0f, 1e-6f);
  EXPECT_NEAR(matrices[14], 0.2f, 1e-6f);
  // The fist's first corner is the arm's joint, (0.1, 1.8, -0.2) at rest: 1 m higher in bind space.
  const int fist_positions = model.meshes.at(0).primitives.at(1).attributes.at("POSITION");
  const std::vector<float> positions = accessor_values<float>(model, fist_positions);
  EXPECT_NEAR(positions[0], 0.1f, 1e-6f);
  EXPECT_NEAR(positions[1], 2.8f, 1e-6f);
  EXPECT_NEAR(positions[2], -0.2f, 1e-6f);
}

TEST_F(GltfExport, MeshesBecomeSkinnedPrimitives) {
  auto rig = make_rig();
  const tinygltf::Model model = parse_glb(format_or_fail(*rig, {})).model;
  ASSERT_EQ(model.meshes.size(), 1u);
  const auto& primitives = model.meshes[0].primitives;
  ASSERT_EQ(primitives.size(), 3u);
  // Vertex and index counts as the fixture's meshes have them.
  const size_t vertices[3] = {4, 3, 3}, indices[3] = {6, 3, 3};
  for (size_t p = 0; p < 3; ++p) {
    const auto& attributes = primitives[p].attributes;
    EXPECT_EQ(primitives[p].mode, TINYGLTF_MODE_TRIANGLES);
    for (const char* semantic : {"POSITION", "JOINTS_0", "WEIGHTS_0"})
      EXPECT_EQ(model.accessors.at(attributes.at(semantic)).count, vertices[p]) << semantic;
    EXPECT_EQ(model.accessors.at(primitives[p].indices).count, indices[p]);
    EXPECT_EQ(model.accessors.at(attributes.at("JOINTS_0")).componentType,
              TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    EXPECT_EQ(model.accessors.at(attributes.at("WEIGHTS_0")).componentType,
              TINYGLTF_COMPONENT_TYPE_FLOAT);
  }
  EXPECT_EQ(primitives[0].attributes.count("NORMAL"), 1u);
  EXPECT_EQ(primitives[1].attributes.count("NORMAL"), 1u);
  EXPECT_EQ(primitives[2].attributes.count("NORMAL"), 0u);  // the palm has none

  // The skinned quad: positions as given, joints merged and weights normalised.
  const tinygltf::Accessor& quad = model.accessors.at(primitives[0].attributes.at("POSITION"));
  EXPECT_EQ(quad.minValues, (std::vector<double>{0.0f, 1.4f, -0.2f}));
  EXPECT_EQ(quad.maxValues, (std::vector<double>{0.2f, 1.7f, -0.2f}));
  EXPECT_EQ(accessor_values<uint16_t>(model, primitives[0].attributes.at("JOINTS_0")),
            (std::vector<uint16_t>{0, 1, 0, 0, 1, 0, 0, 0, 1, 2, 0, 0, 2, 3, 0, 0}));
  // Vertex 2: 0.5 + 0.25 on joint 1, 0.25 on joint 2; vertex 3: 0.2 and 0.6 over 0.8.
  expect_floats_near(accessor_values<float>(model, primitives[0].attributes.at("WEIGHTS_0")),
                     {0.5f, 0.5f, 0, 0, 1, 0, 0, 0, 0.75f, 0.25f, 0, 0, 0.25f, 0.75f, 0, 0}, 1e-6f,
                     "quad weights");

  // The rigid fist on the arm (at (0.1, 1.8, -0.2), Rz(90)): its corners (0, 0, 0), (0.1, 0, 0),
  // (0, 0, 0.1) go to the arm's joint, 0.1 up, and 0.1 towards +Z; its normal -Y goes to +X.
  expect_floats_near(accessor_values<float>(model, primitives[1].attributes.at("POSITION")),
                     {0.1f, 1.8f, -0.2f, 0.1f, 1.9f, -0.2f, 0.1f, 1.8f, -0.1f}, 1e-6f,
                     "fist positions");
  expect_floats_near(accessor_values<float>(model, primitives[1].attributes.at("NORMAL")),
                     {1, 0, 0, 1, 0, 0, 1, 0, 0}, 1e-6f, "fist normals");
  EXPECT_EQ(accessor_values<uint16_t>(model, primitives[1].attributes.at("JOINTS_0")),
            (std::vector<uint16_t>{2, 0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0}));
  expect_floats_near(accessor_values<float>(model, primitives[1].attributes.at("WEIGHTS_0")),
                     {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, 0.0f, "fist weights");
  // The palm on the hand (at (0.1, 2.0, -0.2), Rz(90) * Rx(90), mapping y to z and x to y).
  const tinygltf::Accessor& palm = model.accessors.at(primitives[2].attributes.at("POSITION"));
  expect_floats_near(accessor_values<float>(model, primitives[2].attributes.at("POSITION")),
                     {0.1f, 2.0f, -0.2f, 0.1f, 2.0f, -0.1f, 0.1f, 2.1f, -0.2f}, 1e-6f,
                     "palm positions");
  ASSERT_EQ(palm.minValues.size(), 3u);
  EXPECT_NEAR(palm.minValues[1], 2.0, 1e-6);
  EXPECT_NEAR(palm.maxValues[1], 2.1, 1e-6);
  EXPECT_NEAR(palm.maxValues[2], -0.1, 1e-6);

  // One material per colour: the quad and the palm share the red one.
  ASSERT_EQ(model.materials.size(), 2u);
  EXPECT_EQ(primitives[0].material, primitives[2].material);
  EXPECT_NE(primitives[0].material, primitives[1].material);
  const auto& red = model.materials[primitives[0].material].pbrMetallicRoughness.baseColorFactor;
  expect_floats_near({red.begin(), red.end()}, {0.9f, 0.2f, 0.2f, 1.0f}, 0.0f, "red");
  const auto& blue = model.materials[primitives[1].material].pbrMetallicRoughness.baseColorFactor;
  expect_floats_near({blue.begin(), blue.end()}, {0.2f, 0.4f, 0.9f, 1.0f}, 0.0f, "blue");
}

TEST_F(GltfExport, ClipsBecomeAnimations) {
  auto rig = make_rig();
  const Clip wave = wave_clip(), mixed = mixed_clip();
  const tinygltf::Model model = parse_glb(format_or_fail(*rig, {&wave, &mixed})).model;
  ASSERT_EQ(model.animations.size(), 2u);
  const tinygltf::Animation& a0 = model.animations[0];
  const tinygltf::Animation& a1 = model.animations[1];
  EXPECT_EQ(a0.name, "wave");
  EXPECT_EQ(a1.name, "mixed");

  // wave: the arm's rotation and the root's translation; the "tail" track is skipped.
  ASSERT_EQ(a0.channels.size(), 2u);
  ASSERT_EQ(a0.samplers.size(), 2u);
  EXPECT_EQ(a0.channels[0].target_node, 2);
  EXPECT_EQ(a0.channels[0].target_path, "rotation");
  EXPECT_EQ(a0.channels[1].target_node, 0);
  EXPECT_EQ(a0.channels[1].target_path, "translation");
  for (const auto& sampler : a0.samplers)
    EXPECT_EQ(sampler.interpolation, "LINEAR");
  const tinygltf::Accessor& times = model.accessors.at(a0.samplers[0].input);
  EXPECT_EQ(times.count, 3u);
  EXPECT_EQ(times.type, TINYGLTF_TYPE_SCALAR);
  EXPECT_EQ(times.minValues, std::vector<double>{0.0});
  EXPECT_EQ(times.maxValues, std::vector<double>{1.0});
  EXPECT_EQ(accessor_values<float>(model, a0.samplers[0].input), (std::vector<float>{0, 0.5f, 1}));
  EXPECT_EQ(model.accessors.at(a0.samplers[0].output).type, TINYGLTF_TYPE_VEC4);
  EXPECT_EQ(model.accessors.at(a0.samplers[0].output).count, 3u);
  EXPECT_EQ(model.accessors.at(a0.samplers[1].output).type, TINYGLTF_TYPE_VEC3);
  EXPECT_EQ(accessor_values<float>(model, a0.samplers[1].output),
            (std::vector<float>{0.1f, 1.0f, -0.2f, 0.1f, 1.0f, 0.8f}));

  // mixed: interpolation kept; a spline's output has three tuples per key.
  ASSERT_EQ(a1.channels.size(), 4u);
  const std::vector<std::string> interpolations = {"STEP", "CUBICSPLINE", "CUBICSPLINE", "LINEAR"};
  const std::vector<int> nodes = {1, 3, 2, 0};
  const std::vector<std::string> paths = {"rotation", "translation", "rotation", "scale"};
  const std::vector<size_t> input_counts = {3, 2, 3, 1}, output_counts = {3, 6, 9, 1};
  for (size_t c = 0; c < 4; ++c) {
    const tinygltf::AnimationSampler& sampler = a1.samplers.at(a1.channels[c].sampler);
    EXPECT_EQ(a1.channels[c].target_node, nodes[c]) << c;
    EXPECT_EQ(a1.channels[c].target_path, paths[c]) << c;
    EXPECT_EQ(sampler.interpolation, interpolations[c]) << c;
    EXPECT_EQ(model.accessors.at(sampler.input).count, input_counts[c]) << c;
    EXPECT_EQ(model.accessors.at(sampler.output).count, output_counts[c]) << c;
  }
  // The spline's tuples as the clip has them (in-tangent, value, out-tangent per key).
  EXPECT_EQ(accessor_values<float>(model, a1.samplers.at(1).output), mixed.tracks[1].values);
  // The one-key spline kept its value alone.
  EXPECT_EQ(accessor_values<float>(model, a1.samplers.at(3).output), (std::vector<float>{1, 1, 1}));
}

TEST_F(GltfExport, HumanoidWithABakedClip) {
  auto humanoid = make_humanoid_character();
  const Skeleton& skeleton = *humanoid->skeleton;
  const Clip baked = baked_humanoid_clip(skeleton);
  const tinygltf::Model model = parse_glb(format_or_fail(*humanoid, {&baked})).model;
  // 21 bones (humanoid.hpp) and the mesh node.
  ASSERT_EQ(skeleton.bone_count(), 21u);
  ASSERT_EQ(model.nodes.size(), 22u);
  std::vector<int> parent(model.nodes.size(), -1);
  for (size_t n = 0; n < model.nodes.size(); ++n)
    for (int child : model.nodes[n].children)
      parent.at(child) = static_cast<int>(n);
  for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone) {
    EXPECT_EQ(model.nodes[bone].name, skeleton.bone_name(bone));
    EXPECT_EQ(parent[bone], skeleton.parents()[bone]) << skeleton.bone_name(bone);
  }
  EXPECT_EQ(parent[21], -1);
  expect_floats_near({model.nodes[0].translation.begin(), model.nodes[0].translation.end()},
                     {0.0f, 0.95f, 0.0f}, 0.0f, "hips at kHumanoidRootHeight");
  EXPECT_EQ(model.skins.at(0).joints.size(), 21u);
  // Its body, one continuous skinned mesh, in one primitive: the shape layer's capsules and
  // boxes (one primitive each before the humanoid had a body) would only hide inside it.
  ASSERT_EQ(model.meshes.at(0).primitives.size(), 1u);
  const tinygltf::Primitive& body = model.meshes[0].primitives[0];
  EXPECT_EQ(model.accessors.at(body.attributes.at("POSITION")).count,
            humanoid->body->positions.size());
  EXPECT_EQ(model.accessors.at(body.indices).count, humanoid->body->indices.size());
  EXPECT_GT(model.accessors.at(body.attributes.at("POSITION")).maxValues.at(1), 1.7);  // a head
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& animation = model.animations[0];
  EXPECT_EQ(animation.name, "baked");
  EXPECT_EQ(animation.channels.size(), 22u);  // a rotation per bone and the root's translation
  // Every track has the same 61 key times: one input accessor serves them all.
  std::set<int> inputs;
  for (const auto& sampler : animation.samplers) {
    inputs.insert(sampler.input);
    EXPECT_EQ(model.accessors.at(sampler.output).count, 61u);
  }
  ASSERT_EQ(inputs.size(), 1u);
  const tinygltf::Accessor& times = model.accessors.at(*inputs.begin());
  EXPECT_EQ(times.count, 61u);
  EXPECT_EQ(times.maxValues, std::vector<double>{60.0f / 30.0f});
  // The humanoid's rest rotations are all identity, so its inverse bind matrices are pure
  // translations: the LeftHand's joint at 0.95 + 0.10 + 0.15 + 0.17 = 1.37 m up, and
  // 0.04 + 0.14 + 0.28 + 0.25 = 0.71 m to the left (its offsets in humanoid.cpp).
  const uint32_t left_hand = *skeleton.find_bone("LeftHand");
  const std::vector<float> matrices =
      accessor_values<float>(model, model.skins[0].inverseBindMatrices);
  EXPECT_NEAR(matrices[16 * left_hand + 12], -0.71f, 1e-5f);
  EXPECT_NEAR(matrices[16 * left_hand + 13], -1.37f, 1e-5f);
  EXPECT_NEAR(matrices[16 * left_hand + 14], 0.0f, 1e-6f);
}

TEST_F(GltfExport, CharacterWithoutMeshesHasNoMeshNode) {
  auto rig = make_rig();
  rig->shape.meshes.clear();
  // A clip of bones the rig lacks gives no animation: glTF wants a channel in each.
  Clip strangers;
  strangers.name = "strangers";
  strangers.bone_names = {"tail"};
  strangers.tracks.push_back(
      make_track(0, TrackTarget::rotation, Interpolation::linear, {0}, {0, 0, 0, 1}));
  const std::vector<uint8_t> bytes = format_or_fail(*rig, {&strangers});
  const tinygltf::Model model = parse_glb(bytes).model;
  EXPECT_EQ(model.nodes.size(), 4u);
  EXPECT_TRUE(model.meshes.empty());
  EXPECT_TRUE(model.animations.empty());
  EXPECT_EQ(model.skins.size(), 1u);
  EXPECT_EQ(model.scenes.at(0).nodes, std::vector<int>{0});
  expect_valid(write("bones-only.glb", bytes));
}

TEST_F(GltfExport, UnindexedEmptyAndLargeMeshes) {
  auto rig = make_rig();
  Mesh unindexed = rigid_palm();
  unindexed.indices.clear();  // three positions, one triangle
  Mesh empty;
  empty.name = "empty";
  empty.rigid_bone = 0;
  // A strip of 70000 vertices: more than 16-bit indices can address below the restart value.
  Mesh large;
  large.name = "large";
  large.rigid_bone = 1;
  constexpr uint32_t kColumns = 35000;
  for (uint32_t i = 0; i < kColumns; ++i) {
    large.positions.push_back({0.001f * static_cast<float>(i), 0.0f, 0.0f});
    large.positions.push_back({0.001f * static_cast<float>(i), 0.1f, 0.0f});
  }
  for (uint32_t i = 0; i + 1 < kColumns; ++i)
    large.indices.insert(large.indices.end(),
                         {2 * i, 2 * i + 2, 2 * i + 1, 2 * i + 1, 2 * i + 2, 2 * i + 3});
  rig->shape.meshes = {unindexed, empty, large};
  const std::vector<uint8_t> bytes = format_or_fail(*rig, {});
  const tinygltf::Model model = parse_glb(bytes).model;
  const auto& primitives = model.meshes.at(0).primitives;
  ASSERT_EQ(primitives.size(), 2u);  // the empty mesh has nothing to draw
  EXPECT_EQ(primitives[0].indices, -1);
  EXPECT_EQ(model.accessors.at(primitives[0].attributes.at("POSITION")).count, 3u);
  const tinygltf::Accessor& indices = model.accessors.at(primitives[1].indices);
  EXPECT_EQ(indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  EXPECT_EQ(indices.count, 6u * (kColumns - 1));
  EXPECT_EQ(model.accessors.at(primitives[1].attributes.at("POSITION")).count, 2u * kColumns);
  expect_valid(write("meshes.glb", bytes));
}

// --- Round trips through LIVE's glTF importer ---------------------------------------------------

bool near_rotation(const glm::quat& a, const glm::quat& b, float tolerance) {
  const float sign = glm::dot(a, b) < 0.0f ? -1.0f : 1.0f;
  return std::fabs(a.x - sign * b.x) <= tolerance && std::fabs(a.y - sign * b.y) <= tolerance &&
         std::fabs(a.z - sign * b.z) <= tolerance && std::fabs(a.w - sign * b.w) <= tolerance;
}

// Export, import, and compare the skeleton and the poses sampled every 1/60 s and past the end.
void expect_round_trip(const Character& character, const std::vector<const Clip*>& clips) {
  const std::vector<uint8_t> bytes = format_or_fail(character, clips);
  auto imported = io::read_gltf(bytes, "roundtrip.glb", fs::temp_directory_path());
  ASSERT_TRUE(imported.ok()) << imported.error().message;
  const ImportedModel& model = imported.value();
  const Skeleton& original = *character.skeleton;
  ASSERT_EQ(model.skeleton.bones.size(), original.bone_count());
  for (uint32_t bone = 0; bone < original.bone_count(); ++bone) {
    const BoneSettings& read = model.skeleton.bones[bone];
    const std::string& name = original.bone_name(bone);
    EXPECT_EQ(read.name, name);
    const int32_t parent = original.parents()[bone];
    EXPECT_EQ(read.parent, parent < 0 ? std::string{} : original.bone_name(parent)) << name;
    EXPECT_TRUE(near_rotation(read.rest_rotation, to_glm(original.rest_rotations()[bone]), 1e-5f))
        << name;
    if (bone == 0) continue;
    const glm::vec3 offset = to_glm(original.rest_offsets()[bone]);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(read.offset[c], offset[c], 1e-5f) << name;
  }
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(model.rest_root_translation[c], character.rest_root_translation[c], 1e-5f);

  auto created = model.skeleton.create();
  ASSERT_TRUE(created.ok()) << created.error().message;
  const Skeleton& skeleton = *created.value();
  ASSERT_EQ(model.clips.size(), clips.size());
  for (size_t c = 0; c < clips.size(); ++c) {
    const Clip& before = *clips[c];
    const Clip& after = model.clips[c];
    EXPECT_EQ(after.name, before.name);
    const ClipBinding binding_before = bind_clip(before, original);
    const ClipBinding binding_after = bind_clip(after, skeleton);
    std::vector<uint32_t> cursors_before(before.tracks.size(), 0);
    std::vector<uint32_t> cursors_after(after.tracks.size(), 0);
    std::vector<live_quat> pose_before(original.bone_count()), pose_after(skeleton.bone_count());
    live_vec3 root_before{}, root_after{};
    SampleClipJob job_before{
        &before,        &binding_before, &original,   0.0f, character.rest_root_translation,
        cursors_before, pose_before,     &root_before};
    SampleClipJob job_after{
        &after,        &binding_after, &skeleton,  0.0f, model.rest_root_translation,
        cursors_after, pose_after,     &root_after};
    const int steps = static_cast<int>(std::ceil(before.duration() * 60.0f)) + 3;
    for (int step = 0; step <= steps; ++step) {
      job_before.time = job_after.time = static_cast<float>(step) / 60.0f;
      ASSERT_TRUE(job_before.run());
      ASSERT_TRUE(job_after.run());
      for (uint32_t bone = 0; bone < original.bone_count(); ++bone)
        EXPECT_TRUE(near_rotation(to_glm(pose_after[bone]), to_glm(pose_before[bone]), 1e-5f))
            << before.name << " " << original.bone_name(bone) << " at " << job_before.time;
      EXPECT_NEAR(root_after.x, root_before.x, 1e-5f) << before.name << " at " << job_before.time;
      EXPECT_NEAR(root_after.y, root_before.y, 1e-5f) << before.name << " at " << job_before.time;
      EXPECT_NEAR(root_after.z, root_before.z, 1e-5f) << before.name << " at " << job_before.time;
    }
  }
}

TEST_F(GltfExport, RoundTripOfTheHandMadeRig) {
  auto rig = make_rig();
  const Clip wave = wave_clip(), mixed = mixed_clip();
  expect_round_trip(*rig, {&wave, &mixed});
}

TEST_F(GltfExport, RoundTripOfTheHumanoid) {
  auto humanoid = make_humanoid_character();
  const Clip baked = baked_humanoid_clip(*humanoid->skeleton);
  expect_round_trip(*humanoid, {&baked});
}

// The humanoid's body read back by LIVE's importer: the same vertices, normals, triangles and
// skin, so a viewer shows the figure LIVE draws.
TEST_F(GltfExport, RoundTripKeepsTheHumanoidsBody) {
  auto humanoid = make_humanoid_character();
  auto imported =
      io::read_gltf(format_or_fail(*humanoid, {}), "humanoid.glb", fs::temp_directory_path());
  ASSERT_TRUE(imported.ok()) << imported.error().message;
  const ShapeLayer& shape = imported.value().shape;
  ASSERT_EQ(shape.meshes.size(), 1u);
  const Mesh& read = shape.meshes[0];
  const Mesh& body = *humanoid->body;
  EXPECT_TRUE(read.skinned());
  ASSERT_EQ(read.positions.size(), body.positions.size());
  EXPECT_EQ(read.indices, body.indices);
  for (size_t v = 0; v < body.positions.size(); ++v) {
    ASSERT_LT(glm::length(read.positions[v] - body.positions[v]), 1e-6f) << v;
    ASSERT_LT(glm::length(read.normals[v] - body.normals[v]), 1e-5f) << v;
    for (int k = 0; k < 4; ++k) {
      ASSERT_NEAR(read.weights[v][k], body.weights[v][k], 1e-6f) << v;
      if (body.weights[v][k] > 0.0f) {
        ASSERT_EQ(read.joints[v][k], body.joints[v][k]) << v;
      }
    }
  }
}

TEST_F(GltfExport, RoundTripKeepsTheShapeLayer) {
  auto rig = make_rig();
  auto imported = io::read_gltf(format_or_fail(*rig, {}), "rig.glb", fs::temp_directory_path());
  ASSERT_TRUE(imported.ok()) << imported.error().message;
  const ShapeLayer& shape = imported.value().shape;
  ASSERT_EQ(shape.meshes.size(), 3u);
  EXPECT_EQ(shape.meshes[1].positions.size(), 3u);
  // Skinned now, on the arm: its model-space corners as the writer placed them.
  EXPECT_TRUE(shape.meshes[1].skinned());
  EXPECT_NEAR(shape.meshes[1].positions[1].y, 1.9f, 1e-6f);
  EXPECT_EQ(shape.meshes[1].joints[0].x, 2);
  ASSERT_EQ(shape.inverse_bind_matrices.size(), 4u);
  EXPECT_NEAR(shape.inverse_bind_matrices[2][3][0], -1.8f, 1e-6f);
}

// --- Errors
// ----------------------------------------------------------------------------------------

std::string format_error(const Character& character, const std::vector<const Clip*>& clips) {
  auto bytes = io::format_glb(character, clips);
  EXPECT_FALSE(bytes.ok());
  return bytes.ok() ? std::string{} : bytes.error().message;
}

TEST_F(GltfExport, RefusesACharacterWithoutBones) {
  Character empty;
  empty.name = "empty";
  EXPECT_EQ(format_error(empty, {}),
            "character \"empty\": skeleton: has no bones, expected at least one");
}

TEST_F(GltfExport, RefusesAClipWithMismatchedCounts) {
  auto rig = make_rig();
  Clip wave = wave_clip();
  wave.tracks[1].values.pop_back();  // 5 values for 2 translation keys
  const std::string message = format_error(*rig, {&wave});
  EXPECT_NE(
      message.find("clip \"wave\": tracks[1] (translation of root): has 5 values, expected 6"),
      std::string::npos)
      << message;
  auto result = io::format_glb(*rig, std::vector<const Clip*>{&wave});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().where, "clips[0].tracks[1]");
}

TEST_F(GltfExport, RefusesNonFiniteValues) {
  {
    auto rig = make_rig();
    rig->shape.meshes[0].positions[1].y = std::nanf("");
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[0] (quad).positions[1]: is not a finite vector");
  }
  {
    auto rig = make_rig();
    rig->rest_root_translation.x = INFINITY;
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": rest_root_translation: is not a finite vector");
  }
  {
    auto rig = make_rig();
    rig->shape.meshes[2].base_color.g = std::nanf("");
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[2] (palm).base_color: is not a finite colour");
  }
  {
    auto rig = make_rig();
    Clip mixed = mixed_clip();
    mixed.tracks[1].values[4] = INFINITY;
    const std::string message = format_error(*rig, {&mixed});
    EXPECT_NE(message.find("clip \"mixed\": tracks[1]"), std::string::npos) << message;
    EXPECT_NE(message.find("not a finite number"), std::string::npos) << message;
  }
  {
    auto rig = make_rig();
    for (const glm::mat4& world : rig->rest_world_matrices())
      rig->shape.inverse_bind_matrices.push_back(glm::inverse(world));
    rig->shape.inverse_bind_matrices[3][1][1] = std::nanf("");
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.inverse_bind_matrices[3]: has a value that is not a "
              "finite number");
  }
}

TEST_F(GltfExport, RefusesBadMeshes) {
  {
    auto rig = make_rig();
    rig->shape.meshes[0].indices[4] = 4;  // the quad has 4 vertices
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[0] (quad).indices[4]: is 4, expected less than 4 "
              "(the vertex count)");
  }
  {
    auto rig = make_rig();
    rig->shape.meshes[0].joints[1].x = 7;
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[0] (quad).joints[1]: names joint 7, expected a "
              "bone index below 4");
  }
  {
    auto rig = make_rig();
    rig->shape.meshes[1].rigid_bone = 4;
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[1] (fist).rigid_bone: is 4, expected a bone index "
              "below 4");
  }
  {
    auto rig = make_rig();
    rig->shape.meshes[1].normals[2] = glm::vec3(0.0f);
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[1] (fist).normals[2]: is not a finite non-zero "
              "vector");
  }
  {
    auto rig = make_rig();
    rig->shape.meshes[0].weights[3] = glm::vec4(0.0f);
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[0] (quad).weights[3]: are all zero");
  }
  {
    auto rig = make_rig();
    rig->shape.meshes[0].weights[0].y = -0.5f;
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[0] (quad).weights[0]: has a weight that is "
              "negative or not finite");
  }
  {
    auto rig = make_rig();
    rig->shape.meshes[0].indices.pop_back();
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.meshes[0] (quad).indices: has 5 indices, expected three "
              "per triangle");
  }
  {
    auto rig = make_rig();
    rig->shape.inverse_bind_matrices.assign(2, glm::mat4(1.0f));
    EXPECT_EQ(format_error(*rig, {}),
              "character \"rig\": shape.inverse_bind_matrices: has 2 matrices, expected one per "
              "bone (4)");
  }
}

TEST_F(GltfExport, RefusesBadClips) {
  auto rig = make_rig();
  {
    Clip wave = wave_clip();
    wave.tracks.push_back(wave.tracks[0]);  // the arm's rotation twice
    EXPECT_EQ(format_error(*rig, {&wave}),
              "clip \"wave\": tracks[3] animates the rotation of arm, as tracks[0] does; expected "
              "one track per bone and property");
  }
  {
    const std::vector<const Clip*> clips = {nullptr};
    auto result = io::format_glb(*rig, clips);
    ASSERT_FALSE(result.ok());
    EXPECT_EQ(result.error().message, "character \"rig\": clips[0]: is null, expected a clip");
  }
  {
    Clip wave = wave_clip();
    wave.name = "bad\xff name";
    EXPECT_EQ(format_error(*rig, {&wave}),
              "character \"rig\": clips[0]: the clip's name is not valid UTF-8");
  }
}

TEST_F(GltfExport, RefusesNamesThatAreNotUtf8) {
  SkeletonSettings settings = rig_settings();
  settings.bones[2].name = "arm\xc3";  // a lead byte without its continuation
  settings.bones[3].parent = "arm\xc3";
  auto skeleton = settings.create();
  ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
  auto rig = make_rig();
  rig->skeleton = skeleton.value();
  EXPECT_EQ(format_error(*rig, {}),
            "character \"rig\": skeleton.bones[2]: the name is not valid UTF-8");
}

TEST_F(GltfExport, NonAsciiNamesAreWritten) {
  SkeletonSettings settings = rig_settings();
  settings.bones[2].name = "bras_gauche_épaule";
  settings.bones[3].parent = settings.bones[2].name;
  auto skeleton = settings.create();
  ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
  auto rig = make_rig();
  rig->skeleton = skeleton.value();
  const tinygltf::Model model = parse_glb(format_or_fail(*rig, {})).model;
  EXPECT_EQ(model.nodes.at(2).name, "bras_gauche_épaule");
}

// --- save_glb
// --------------------------------------------------------------------------------------

TEST_F(GltfExport, SaveLeavesOnlyTheFinalFile) {
  auto rig = make_rig();
  const Clip wave = wave_clip();
  const std::vector<const Clip*> clips = {&wave};
  const fs::path file = directory_ / "out" / "rig.glb";
  const Status saved = io::save_glb(file, *rig, clips);
  ASSERT_TRUE(saved.ok()) << saved.error().message;
  EXPECT_EQ(entries(directory_), (std::set<std::string>{"out", "out/rig.glb"}));
  // The same bytes as format_glb gives.
  std::ifstream in(file, std::ios::binary);
  const std::vector<uint8_t> written((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
  EXPECT_EQ(written, format_or_fail(*rig, clips));
  // Saving again replaces it.
  ASSERT_TRUE(io::save_glb(file, *rig, {}).ok());
  EXPECT_EQ(entries(directory_), (std::set<std::string>{"out", "out/rig.glb"}));
  EXPECT_LT(fs::file_size(file), written.size());
}

TEST_F(GltfExport, SaveIntoADirectoryThatCannotBeCreatedLeavesNothing) {
  auto rig = make_rig();
  // A file where the directory should be: creating "blocker/sub" fails, whoever runs the test.
  std::ofstream(directory_ / "blocker") << "in the way";
  const fs::path file = directory_ / "blocker" / "sub" / "rig.glb";
  const Status saved = io::save_glb(file, *rig, {});
  ASSERT_FALSE(saved.ok());
  EXPECT_EQ(saved.error().message.rfind(file.string() + ": ", 0), 0u) << saved.error().message;
  EXPECT_NE(saved.error().message.find("cannot create the directory"), std::string::npos)
      << saved.error().message;
  EXPECT_EQ(entries(directory_), std::set<std::string>{"blocker"});
}

TEST_F(GltfExport, SaveIntoADirectoryNoOneCanWriteLeavesNothing) {
  auto rig = make_rig();
  // procfs refuses new files even to root, unlike a chmod 0555 directory (the tests may run as
  // root in a container).
  const fs::path file = "/proc/self/live-gltf-export-test.glb";
  const Status saved = io::save_glb(file, *rig, {});
  ASSERT_FALSE(saved.ok());
  EXPECT_EQ(saved.error().message.rfind(file.string() + ": cannot be written: ", 0), 0u)
      << saved.error().message;
  EXPECT_FALSE(fs::exists(file));
  for (const auto& entry : fs::directory_iterator("/proc/self"))
    EXPECT_EQ(entry.path().filename().string().find("live-gltf-export-test"), std::string::npos);
}

TEST_F(GltfExport, SaveOfABadCharacterCreatesNothing) {
  Character empty;
  const fs::path file = directory_ / "new" / "empty.glb";
  const Status saved = io::save_glb(file, empty, {});
  ASSERT_FALSE(saved.ok());
  EXPECT_EQ(saved.error().message,
            file.string() + ": skeleton: has no bones, expected at least one");
  EXPECT_TRUE(entries(directory_).empty());
}

TEST_F(GltfExport, SaveOverADirectoryIsRefused) {
  auto rig = make_rig();
  fs::create_directories(directory_ / "rig.glb");
  const Status saved = io::save_glb(directory_ / "rig.glb", *rig, {});
  ASSERT_FALSE(saved.ok());
  EXPECT_NE(saved.error().message.find("is a directory"), std::string::npos)
      << saved.error().message;
  EXPECT_EQ(entries(directory_), std::set<std::string>{"rig.glb"});
}

}  // namespace
}  // namespace live
