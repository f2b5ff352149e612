#include "scene_renderer.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace live::studio {

namespace {

// GLSL 1.20 runs on every context Qt may give (compatibility or ES-free desktop GL 2.1+).
constexpr const char* kVertexShader = R"(
#version 120
attribute vec3 position;
attribute vec3 normal;
uniform mat4 view_projection;
uniform mat4 model;
varying vec3 world_normal;
varying vec3 world_position;
void main() {
  world_normal = mat3(model) * normal;
  vec4 world = model * vec4(position, 1.0);
  world_position = world.xyz;
  gl_Position = view_projection * world;
}
)";

// The same, skinned on the GPU: each vertex blends up to four of the joints' matrices (world *
// inverse bind, made once per joint per frame), so a frame uploads the matrices, not the mesh.
constexpr const char* kSkinnedVertexShader = R"(
#version 120
attribute vec3 position;
attribute vec3 normal;
attribute vec4 joints;
attribute vec4 weights;
uniform mat4 view_projection;
uniform mat4 joint_matrices[JOINTS];
varying vec3 world_normal;
varying vec3 world_position;
void main() {
  mat4 skin = weights.x * joint_matrices[int(joints.x)] + weights.y * joint_matrices[int(joints.y)]
            + weights.z * joint_matrices[int(joints.z)] + weights.w * joint_matrices[int(joints.w)];
  world_normal = mat3(skin) * normal;
  vec4 world = skin * vec4(position, 1.0);
  world_position = world.xyz;
  gl_Position = view_projection * world;
}
)";

// A light that comes with the camera (from above it), so the side in view is always lit, a sun
// from above in front of the humanoid for the forms, sky-and-ground ambient and a faint rim:
// smooth normals read as rounded forms from any side. Back faces (open meshes) are lit as front
// ones.
constexpr const char* kFragmentShader = R"(
#version 120
uniform vec4 color;
uniform float lit;
uniform vec3 eye;
varying vec3 world_normal;
varying vec3 world_position;
void main() {
  vec3 n = normalize(world_normal + vec3(1e-6));
  if (!gl_FrontFacing) n = -n;
  vec3 to_eye = normalize(eye - world_position);
  float head = max(dot(n, normalize(to_eye + vec3(0.0, 0.7, 0.0))), 0.0);
  float sun = max(dot(n, normalize(vec3(0.4, 1.0, 0.6))), 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float rim = pow(1.0 - max(dot(n, to_eye), 0.0), 3.0);
  vec3 shaded = color.rgb * (0.22 + 0.18 * sky + 0.42 * head + 0.3 * sun) + vec3(0.08 * rim);
  gl_FragColor = vec4(mix(color.rgb, shaded, lit), color.a);
}
)";

struct Geometry {
  std::vector<float> vertices;  // position, normal
  std::vector<uint32_t> indices;
};

Geometry unit_cube() {
  Geometry g;
  const glm::vec3 normals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (const glm::vec3& n : normals) {
    const glm::vec3 u = std::abs(n.y) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 v = glm::cross(n, u);
    const uint32_t base = static_cast<uint32_t>(g.vertices.size() / 6);
    for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const glm::vec3 p = 0.5f * (n + static_cast<float>(a) * u + static_cast<float>(b) * v);
      g.vertices.insert(g.vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
    }
    g.indices.insert(g.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return g;
}

Geometry unit_sphere() {
  Geometry g;
  constexpr int kRings = 12, kSegments = 18;
  for (int r = 0; r <= kRings; ++r) {
    const float theta = 3.14159265f * r / kRings;
    for (int s = 0; s <= kSegments; ++s) {
      const float phi = 2.0f * 3.14159265f * s / kSegments;
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                        std::sin(theta) * std::sin(phi));
      g.vertices.insert(g.vertices.end(), {n.x, n.y, n.z, n.x, n.y, n.z});
    }
  }
  for (int r = 0; r < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const uint32_t a = static_cast<uint32_t>(r * (kSegments + 1) + s);
      const uint32_t b = a + kSegments + 1;
      // Counter-clockwise seen from outside, so that back faces can be culled.
      g.indices.insert(g.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
    }
  return g;
}

glm::mat4 to_glm(const live_mat4& m) {
  return glm::make_mat4(m.m);
}

}  // namespace

glm::vec3 Camera::eye() const {
  return target + distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                       std::cos(pitch) * std::cos(yaw));
}

glm::mat4 Camera::view() const {
  return glm::lookAt(eye(), target, glm::vec3(0, 1, 0));
}

glm::mat4 Camera::projection(QSize pixels) const {
  return glm::perspective(glm::radians(fov_deg),
                          static_cast<float>(pixels.width()) / std::max(1, pixels.height()), 0.05f,
                          200.0f);
}

void Camera::frame(glm::vec3 low, glm::vec3 high, QSize pixels) {
  target = 0.5f * (low + high);
  // In the camera's frame, each corner of the box must be inside both halves of the view.
  const glm::vec3 back = glm::normalize(eye() - target);
  const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), back));
  const glm::vec3 up = glm::cross(back, right);
  const float tan_v = std::tan(glm::radians(fov_deg) * 0.5f);
  const float tan_h = tan_v * static_cast<float>(pixels.width()) / std::max(1, pixels.height());
  float needed = 0.5f;
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 corner((c & 1) ? high.x : low.x, (c & 2) ? high.y : low.y,
                           (c & 4) ? high.z : low.z);
    const glm::vec3 d = corner - target;
    const float toward = glm::dot(d, back);
    needed = std::max(needed, toward + std::fabs(glm::dot(d, right)) / tan_h);
    needed = std::max(needed, toward + std::fabs(glm::dot(d, up)) / tan_v);
  }
  distance = 1.08f * needed;
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::fill(QOpenGLBuffer& buffer, const void* data, int bytes) {
  if (!buffer.isCreated()) buffer.create();
  buffer.bind();
  buffer.allocate(data, bytes);
  buffer.release();
}

bool SceneRenderer::initialize(QString* error) {
  initializeOpenGLFunctions();
  program_ = std::make_unique<QOpenGLShaderProgram>();
  program_->addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader);
  program_->addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  program_->bindAttributeLocation("position", 0);
  program_->bindAttributeLocation("normal", 1);
  if (!program_->link()) {
    if (error != nullptr) *error = "the shaders did not link: " + program_->log();
    program_.reset();
    return false;
  }
  initialize_skinning();
  model_location_ = program_->uniformLocation("model");
  color_location_ = program_->uniformLocation("color");
  lit_location_ = program_->uniformLocation("lit");
  view_projection_location_ = program_->uniformLocation("view_projection");
  eye_location_ = program_->uniformLocation("eye");
  auto make = [](const Geometry& g) {
    auto mesh = std::make_unique<GpuMesh>();
    mesh->vertices.setUsagePattern(QOpenGLBuffer::StaticDraw);
    fill(mesh->vertices, g.vertices.data(), static_cast<int>(g.vertices.size() * sizeof(float)));
    fill(mesh->indices, g.indices.data(), static_cast<int>(g.indices.size() * sizeof(uint32_t)));
    mesh->index_count = static_cast<int>(g.indices.size());
    mesh->closed = true;
    return mesh;
  };
  cube_ = make(unit_cube());
  sphere_ = make(unit_sphere());
  // The ground grid: lines every half metre over 20 m, as a line list.
  Geometry grid;
  for (int i = -20; i <= 20; ++i) {
    const float a = 0.5f * static_cast<float>(i);
    const uint32_t base = static_cast<uint32_t>(grid.vertices.size() / 6);
    grid.vertices.insert(grid.vertices.end(), {a, 0, -10, 0, 1, 0, a, 0, 10, 0, 1, 0});
    grid.vertices.insert(grid.vertices.end(), {-10, 0, a, 0, 1, 0, 10, 0, a, 0, 1, 0});
    grid.indices.insert(grid.indices.end(), {base, base + 1, base + 2, base + 3});
  }
  grid_ = make(grid);
  lines_ = std::make_unique<GpuMesh>();
  lines_->vertices.setUsagePattern(QOpenGLBuffer::DynamicDraw);
  return true;
}

void SceneRenderer::initialize_skinning() {
  // As many joints as the vertex stage's uniforms hold beside the other uniforms, at most 128;
  // a mesh with more is skinned on the CPU.
  GLint components = 0;
  glGetIntegerv(GL_MAX_VERTEX_UNIFORM_COMPONENTS, &components);
  const int joints = std::min(128, (static_cast<int>(components) - 64) / 16);
  if (joints < 24) return;
  auto program = std::make_unique<QOpenGLShaderProgram>();
  const QString source = QString(kSkinnedVertexShader).replace("JOINTS", QString::number(joints));
  program->addShaderFromSourceCode(QOpenGLShader::Vertex, source);
  program->addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  program->bindAttributeLocation("position", 0);
  program->bindAttributeLocation("normal", 1);
  program->bindAttributeLocation("joints", 2);
  program->bindAttributeLocation("weights", 3);
  if (!program->link()) return;  // the CPU skins them all
  skinned_.program = std::move(program);
  skinned_.joint_limit = joints;
  skinned_.color = skinned_.program->uniformLocation("color");
  skinned_.lit = skinned_.program->uniformLocation("lit");
  skinned_.view_projection = skinned_.program->uniformLocation("view_projection");
  skinned_.eye = skinned_.program->uniformLocation("eye");
  skinned_.joints = skinned_.program->uniformLocation("joint_matrices");
}

int SceneRenderer::gpu_skinned_meshes() const {
  return static_cast<int>(std::count_if(meshes_.begin(), meshes_.end(),
                                        [](const auto& mesh) { return mesh->gpu_skinned; }));
}

void SceneRenderer::release() {
  skinned_.program.reset();
  meshes_.clear();
  skins_.clear();
  cube_.reset();
  sphere_.reset();
  grid_.reset();
  lines_.reset();
  program_.reset();
}

void SceneRenderer::upload(const Mesh& mesh, int character, bool closed, bool body) {
  auto gpu = std::make_unique<GpuMesh>();
  gpu->character = character;
  gpu->mesh = &mesh;
  gpu->closed = closed;
  gpu->body = body;
  if (mesh.skinned() && skinned_.program) {
    uint32_t highest = 0;
    for (const glm::u16vec4& j : mesh.joints)
      highest = std::max({highest, uint32_t(j.x), uint32_t(j.y), uint32_t(j.z), uint32_t(j.w)});
    gpu->gpu_skinned = mesh.joints.size() == mesh.positions.size() &&
                       mesh.weights.size() == mesh.positions.size() &&
                       highest < static_cast<uint32_t>(skinned_.joint_limit);
  }
  if (gpu->gpu_skinned) {
    std::vector<float> vertices;
    vertices.reserve(mesh.positions.size() * 14);
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::vec3 p = mesh.positions[v];
      const glm::vec3 n = v < mesh.normals.size() ? mesh.normals[v] : glm::vec3(0, 1, 0);
      const glm::vec4 j(mesh.joints[v]), w = mesh.weights[v];
      vertices.insert(vertices.end(),
                      {p.x, p.y, p.z, n.x, n.y, n.z, j.x, j.y, j.z, j.w, w.x, w.y, w.z, w.w});
    }
    gpu->vertices.setUsagePattern(QOpenGLBuffer::StaticDraw);
    fill(gpu->vertices, vertices.data(), static_cast<int>(vertices.size() * sizeof(float)));
    fill(gpu->indices, mesh.indices.data(),
         static_cast<int>(mesh.indices.size() * sizeof(uint32_t)));
    gpu->index_count = static_cast<int>(mesh.indices.size());
    meshes_.push_back(std::move(gpu));
    return;
  }
  std::vector<float> vertices;
  vertices.reserve(mesh.positions.size() * 6);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 p = mesh.positions[v];
    const glm::vec3 n = v < mesh.normals.size() ? mesh.normals[v] : glm::vec3(0, 1, 0);
    vertices.insert(vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
  }
  gpu->vertices.setUsagePattern(mesh.skinned() ? QOpenGLBuffer::DynamicDraw
                                               : QOpenGLBuffer::StaticDraw);
  fill(gpu->vertices, vertices.data(), static_cast<int>(vertices.size() * sizeof(float)));
  fill(gpu->indices, mesh.indices.data(), static_cast<int>(mesh.indices.size() * sizeof(uint32_t)));
  gpu->index_count = static_cast<int>(mesh.indices.size());
  if (mesh.skinned()) gpu->skinned = std::move(vertices);
  meshes_.push_back(std::move(gpu));
}

void SceneRenderer::set_scene(const Scene& scene) {
  meshes_.clear();
  skins_.assign(scene.characters.size(), Skin{});
  for (size_t c = 0; c < scene.characters.size(); ++c) {
    const Character& character = *scene.characters[c].character;
    // The built-in humanoid's solids and body are closed and wound outward; a loaded model's
    // meshes may be open or double-sided, so they keep both faces.
    const bool builtin = character.source == "builtin:humanoid";
    for (const Mesh& mesh : character.shape.meshes)
      upload(mesh, static_cast<int>(c), builtin, false);
    if (character.body) upload(*character.body, static_cast<int>(c), builtin, true);
    Skin& skin = skins_[c];
    if (!character.shape.inverse_bind_matrices.empty()) {
      skin.inverse_bind = character.shape.inverse_bind_matrices;
    } else {
      // Bound in the rest pose (Character::body).
      for (const glm::mat4& world : character.rest_world_matrices())
        skin.inverse_bind.push_back(glm::inverse(world));
    }
    skin.matrices.resize(skin.inverse_bind.size());
  }
}

void SceneRenderer::set_culling(bool closed) {
  // Culling halves the triangles the software rasteriser sets up and shades.
  if (closed == cull_enabled_) return;
  if (closed)
    glEnable(GL_CULL_FACE);
  else
    glDisable(GL_CULL_FACE);
  cull_enabled_ = closed;
}

void SceneRenderer::draw(GpuMesh& mesh, const float* model, const float* color, bool lit) {
  glUniformMatrix4fv(model_location_, 1, GL_FALSE, model);
  glUniform4fv(color_location_, 1, color);
  program_->setUniformValue(lit_location_, lit ? 1.0f : 0.0f);
  set_culling(mesh.closed);
  mesh.vertices.bind();
  program_->enableAttributeArray(0);
  program_->enableAttributeArray(1);
  program_->setAttributeBuffer(0, GL_FLOAT, 0, 3, 6 * sizeof(float));
  program_->setAttributeBuffer(1, GL_FLOAT, 3 * sizeof(float), 3, 6 * sizeof(float));
  mesh.indices.bind();
  glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  mesh.indices.release();
  mesh.vertices.release();
}

void SceneRenderer::draw_ground() {
  const glm::mat4 identity(1.0f);
  // A slab just below y = 0, and the grid on it.
  const glm::mat4 slab =
      glm::scale(glm::translate(identity, {0, -0.011f, 0}), glm::vec3(20.0f, 0.02f, 20.0f));
  const float color[4] = {0.78f, 0.78f, 0.74f, 1.0f};
  draw(*cube_, glm::value_ptr(slab), color, true);
  const float line_color[4] = {0.55f, 0.55f, 0.52f, 1.0f};
  glUniformMatrix4fv(model_location_, 1, GL_FALSE, glm::value_ptr(identity));
  glUniform4fv(color_location_, 1, line_color);
  program_->setUniformValue(lit_location_, 0.0f);
  grid_->vertices.bind();
  program_->setAttributeBuffer(0, GL_FLOAT, 0, 3, 6 * sizeof(float));
  program_->setAttributeBuffer(1, GL_FLOAT, 3 * sizeof(float), 3, 6 * sizeof(float));
  grid_->indices.bind();
  glDrawElements(GL_LINES, grid_->index_count, GL_UNSIGNED_INT, nullptr);
  grid_->indices.release();
  grid_->vertices.release();
}

void SceneRenderer::draw_objects(const Scene& scene, double time, const RenderOptions& options) {
  const glm::mat4 identity(1.0f);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    glm::mat4 model =
        glm::translate(identity, object.position_at(time)) * glm::mat4_cast(object.rotation);
    GpuMesh* shape = cube_.get();
    if (object.shape == LIVE_SHAPE_SPHERE) {
      model = glm::scale(model, glm::vec3(object.size.x));
      shape = sphere_.get();
    } else {
      model = glm::scale(model, object.size);
    }
    glm::vec4 color = object.color;
    if (static_cast<int>(o) == options.selected_object)
      color = glm::mix(color, glm::vec4(1, 1, 0, 1), 0.5f);
    draw(*shape, glm::value_ptr(model), glm::value_ptr(color), true);
  }
}

void SceneRenderer::skin(GpuMesh& gpu, const Skin& skin) {
  // A matrix per vertex from the joints' matrices, made once per joint this frame.
  const Mesh& mesh = *gpu.mesh;
  const size_t joints = skin.matrices.size();
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    glm::mat4 blended(0.0f);
    for (int k = 0; k < 4; ++k) {
      const float w = v < mesh.weights.size() ? mesh.weights[v][k] : (k == 0 ? 1.0f : 0.0f);
      const size_t joint = v < mesh.joints.size() ? mesh.joints[v][k] : 0;
      if (w <= 0.0f || joint >= joints) continue;
      blended += w * skin.matrices[joint];
    }
    const glm::vec3 p = glm::vec3(blended * glm::vec4(mesh.positions[v], 1.0f));
    const glm::vec3 n =
        v < mesh.normals.size() ? glm::mat3(blended) * mesh.normals[v] : glm::vec3(0, 1, 0);
    float* out = &gpu.skinned[v * 6];
    out[0] = p.x, out[1] = p.y, out[2] = p.z, out[3] = n.x, out[4] = n.y, out[5] = n.z;
  }
  gpu.vertices.bind();
  gpu.vertices.write(0, gpu.skinned.data(), static_cast<int>(gpu.skinned.size() * sizeof(float)));
  gpu.vertices.release();
}

void SceneRenderer::draw_characters(const Session& session, const RenderOptions& options) {
  const glm::vec4 highlight(1.0f, 0.85f, 0.1f, 1.0f);
  const glm::mat4 identity(1.0f);
  for (size_t c = 0; c < skins_.size() && c < session.character_count(); ++c) {
    const Pose& pose = session.scheduler(static_cast<uint32_t>(c)).pose();
    Skin& skin = skins_[c];
    for (size_t j = 0; j < skin.matrices.size() && j < pose.world_matrices.size(); ++j)
      skin.matrices[j] = to_glm(pose.world_matrices[j]) * skin.inverse_bind[j];
  }
  for (auto& gpu : meshes_) {
    const size_t c = static_cast<size_t>(gpu->character);
    if (c >= session.character_count() || c >= skins_.size()) continue;
    // A character with a body shows it, or its capsules when asked; others their meshes.
    const bool has_body = session.scene().characters[c].character->body != nullptr;
    if (has_body && gpu->body == options.show_capsules) continue;
    const Pose& pose = session.scheduler(static_cast<uint32_t>(c)).pose();
    const Mesh& mesh = *gpu->mesh;
    if (!mesh.skinned()) {
      if (static_cast<size_t>(mesh.rigid_bone) >= pose.world_matrices.size()) continue;
      const glm::mat4 model = to_glm(pose.world_matrices[static_cast<size_t>(mesh.rigid_bone)]);
      const bool selected =
          gpu->character == options.selected_character && mesh.rigid_bone == options.selected_bone;
      const glm::vec4 color = selected ? highlight : mesh.base_color;
      draw(*gpu, glm::value_ptr(model), glm::value_ptr(color), true);
      continue;
    }
    if (gpu->gpu_skinned) {
      draw_skinned(*gpu, skins_[c], mesh.base_color);
      continue;
    }
    skin(*gpu, skins_[c]);
    draw(*gpu, glm::value_ptr(identity), glm::value_ptr(mesh.base_color), true);
  }
}

void SceneRenderer::draw_skinned(GpuMesh& mesh, const Skin& skin, const glm::vec4& color) {
  QOpenGLShaderProgram& program = *skinned_.program;
  program.bind();
  glUniformMatrix4fv(skinned_.view_projection, 1, GL_FALSE, glm::value_ptr(view_projection_));
  glUniform3f(skinned_.eye, eye_.x, eye_.y, eye_.z);
  const int joints = std::min(static_cast<int>(skin.matrices.size()), skinned_.joint_limit);
  if (joints > 0)
    glUniformMatrix4fv(skinned_.joints, joints, GL_FALSE, glm::value_ptr(skin.matrices[0]));
  glUniform4fv(skinned_.color, 1, glm::value_ptr(color));
  program.setUniformValue(skinned_.lit, 1.0f);
  set_culling(mesh.closed);
  constexpr int kStride = 14 * sizeof(float);
  mesh.vertices.bind();
  for (int a = 0; a < 4; ++a)
    program.enableAttributeArray(a);
  program.setAttributeBuffer(0, GL_FLOAT, 0, 3, kStride);
  program.setAttributeBuffer(1, GL_FLOAT, 3 * sizeof(float), 3, kStride);
  program.setAttributeBuffer(2, GL_FLOAT, 6 * sizeof(float), 4, kStride);
  program.setAttributeBuffer(3, GL_FLOAT, 10 * sizeof(float), 4, kStride);
  mesh.indices.bind();
  glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  mesh.indices.release();
  mesh.vertices.release();
  program.disableAttributeArray(2);
  program.disableAttributeArray(3);
  program_->bind();
}

void SceneRenderer::draw_skeletons(const Session& session, const RenderOptions& options) {
  const glm::vec4 highlight(1.0f, 0.85f, 0.1f, 1.0f);
  const glm::mat4 identity(1.0f);
  // Over everything; the selected bone (always shown) in yellow.
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  cull_enabled_ = false;
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    const bool this_selected =
        static_cast<int>(c) == options.selected_character && options.selected_bone >= 0;
    if (!options.show_skeleton && !this_selected) continue;
    const Scheduler& scheduler = session.scheduler(c);
    const Pose& pose = scheduler.pose();
    const auto parents = scheduler.skeleton().parents();
    for (int pass = 0; pass < 2; ++pass) {
      line_scratch_.clear();
      for (uint32_t b = 0; b < pose.bone_count() && b < parents.size(); ++b) {
        if (parents[b] < 0) continue;
        const bool selected = this_selected && static_cast<int>(b) == options.selected_bone;
        if ((pass == 1) != selected) continue;
        if (pass == 0 && !options.show_skeleton) continue;
        const glm::vec3 a = pose.world_position(static_cast<uint32_t>(parents[b]));
        const glm::vec3 e = pose.world_position(b);
        line_scratch_.insert(line_scratch_.end(), {a.x, a.y, a.z, 0, 1, 0, e.x, e.y, e.z, 0, 1, 0});
      }
      if (line_scratch_.empty()) continue;
      fill(lines_->vertices, line_scratch_.data(),
           static_cast<int>(line_scratch_.size() * sizeof(float)));
      const glm::vec4 color = pass == 1 ? highlight : glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
      glUniformMatrix4fv(model_location_, 1, GL_FALSE, glm::value_ptr(identity));
      glUniform4fv(color_location_, 1, glm::value_ptr(color));
      program_->setUniformValue(lit_location_, 0.0f);
      lines_->vertices.bind();
      program_->setAttributeBuffer(0, GL_FLOAT, 0, 3, 6 * sizeof(float));
      program_->setAttributeBuffer(1, GL_FLOAT, 3 * sizeof(float), 3, 6 * sizeof(float));
      glLineWidth(pass == 1 ? 4.0f : 1.5f);
      glDrawArrays(GL_LINES, 0, static_cast<int>(line_scratch_.size() / 6));
      lines_->vertices.release();
    }
  }
  glLineWidth(1.0f);
}

void SceneRenderer::render(const Scene& scene, const Session& session, double time,
                           const Camera& camera, const RenderOptions& options, QSize pixels) {
  glViewport(0, 0, pixels.width(), pixels.height());
  glClearColor(0.62f, 0.70f, 0.78f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glCullFace(GL_BACK);
  glDisable(GL_CULL_FACE);
  cull_enabled_ = false;
  if (!program_) return;
  program_->bind();
  view_projection_ = camera.projection(pixels) * camera.view();
  glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, glm::value_ptr(view_projection_));
  eye_ = camera.eye();
  glUniform3f(eye_location_, eye_.x, eye_.y, eye_.z);
  draw_ground();
  draw_objects(scene, time, options);
  draw_characters(session, options);
  draw_skeletons(session, options);
  program_->release();
}

}  // namespace live::studio
