#include "view3d.hpp"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLFramebufferObject>
#include <QWheelEvent>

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
void main() {
  world_normal = mat3(model) * normal;
  gl_Position = view_projection * model * vec4(position, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(
#version 120
uniform vec4 color;
uniform float lit;
varying vec3 world_normal;
void main() {
  vec3 light = normalize(vec3(0.4, 1.0, 0.6));
  float diffuse = abs(dot(normalize(world_normal + vec3(1e-6)), light));
  float shade = mix(1.0, 0.35 + 0.65 * diffuse, lit);
  gl_FragColor = vec4(color.rgb * shade, color.a);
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

QSurfaceFormat view_surface_format() {
  QSurfaceFormat format;
  format.setDepthBufferSize(24);
  format.setSamples(0);
  return format;
}

View3D::View3D(Document& document, QWindow* parent)
    : QOpenGLWindow(QOpenGLWindow::NoPartialUpdate, parent), document_(document) {
  setFormat(view_surface_format());
  // Several frames computed in one player tick ask for one paint: update() only schedules one.
  connect(&document_, &Document::time_changed, this, qOverload<>(&QPaintDeviceWindow::update));
  connect(&document_, &Document::scene_changed, this, [this] {
    scene_dirty_ = true;
    update();
  });
}

View3D::~View3D() {
  makeCurrent();
  release_scene();
  cube_.reset();
  sphere_.reset();
  grid_.reset();
  lines_.reset();
  program_.reset();
  doneCurrent();
}

void View3D::set_show_skeleton(bool show) {
  show_skeleton_ = show;
  update();
}

void View3D::set_selected_bone(int character, int bone) {
  selected_character_ = bone < 0 ? -1 : character;
  selected_bone_ = bone;
  if (bone >= 0) selected_object_ = -1;
  update();
}

void View3D::set_selected_object(int object) {
  selected_object_ = object;
  if (object >= 0) selected_bone_ = -1;
  update();
}

void View3D::frame_selection() {
  const Session& session = document_.session();
  const Scene& scene = document_.scene();
  if (selected_bone_ >= 0 &&
      static_cast<uint32_t>(selected_character_) < session.character_count()) {
    const Pose& pose = session.scheduler(static_cast<uint32_t>(selected_character_)).pose();
    if (static_cast<uint32_t>(selected_bone_) < pose.bone_count()) {
      target_ = pose.world_position(static_cast<uint32_t>(selected_bone_));
      distance_ = 1.2f;
      update();
      return;
    }
  }
  if (selected_object_ >= 0 && static_cast<size_t>(selected_object_) < scene.objects.size()) {
    const SceneObject& object = scene.objects[static_cast<size_t>(selected_object_)];
    target_ = object.position_at(document_.time());
    distance_ = std::max(1.0f, 3.0f * glm::length(object.size));
    update();
    return;
  }
  glm::vec3 low(1e9f), high(-1e9f);
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    const Pose& pose = session.scheduler(c).pose();
    for (uint32_t b = 0; b < pose.bone_count(); ++b) {
      low = glm::min(low, pose.world_position(b));
      high = glm::max(high, pose.world_position(b));
    }
  }
  if (low.x > high.x) return;
  target_ = 0.5f * (low + high);
  distance_ = std::max(2.0f, 1.6f * glm::length(high - low) + 1.5f);
  update();
}

void View3D::fill(QOpenGLBuffer& buffer, const void* data, int bytes) {
  if (!buffer.isCreated()) buffer.create();
  buffer.bind();
  buffer.allocate(data, bytes);
  buffer.release();
}

void View3D::initializeGL() {
  initializeOpenGLFunctions();
  program_ = std::make_unique<QOpenGLShaderProgram>();
  program_->addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader);
  program_->addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  program_->bindAttributeLocation("position", 0);
  program_->bindAttributeLocation("normal", 1);
  if (!program_->link())
    qWarning("live-studio: shader link failed: %s", qPrintable(program_->log()));
  model_location_ = program_->uniformLocation("model");
  color_location_ = program_->uniformLocation("color");
  lit_location_ = program_->uniformLocation("lit");
  view_projection_location_ = program_->uniformLocation("view_projection");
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
  scene_dirty_ = true;
}

void View3D::release_scene() {
  meshes_.clear();
}

void View3D::upload_scene() {
  release_scene();
  const Scene& scene = document_.scene();
  for (size_t c = 0; c < scene.characters.size(); ++c) {
    for (const Mesh& mesh : scene.characters[c].character->shape.meshes) {
      auto gpu = std::make_unique<GpuMesh>();
      gpu->character = static_cast<int>(c);
      gpu->mesh = &mesh;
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
      fill(gpu->indices, mesh.indices.data(),
           static_cast<int>(mesh.indices.size() * sizeof(uint32_t)));
      gpu->index_count = static_cast<int>(mesh.indices.size());
      // The built-in humanoid's capsules and boxes are closed and wound outward; a loaded
      // model's meshes may be open or double-sided, so they keep both faces.
      gpu->closed = scene.characters[c].character->source == "builtin:humanoid";
      if (mesh.skinned()) gpu->skinned = std::move(vertices);
      meshes_.push_back(std::move(gpu));
    }
  }
  scene_dirty_ = false;
}

void View3D::resizeGL(int width, int height) {
  projection_ = glm::perspective(glm::radians(45.0f),
                                 static_cast<float>(width) / std::max(1, height), 0.05f, 200.0f);
}

glm::vec3 View3D::eye() const {
  return target_ + distance_ * glm::vec3(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_),
                                         std::cos(pitch_) * std::cos(yaw_));
}

glm::mat4 View3D::view_matrix() const {
  return glm::lookAt(eye(), target_, glm::vec3(0, 1, 0));
}

void View3D::draw(GpuMesh& mesh, const float* model, const float* color, bool lit) {
  glUniformMatrix4fv(model_location_, 1, GL_FALSE, model);
  glUniform4fv(color_location_, 1, color);
  program_->setUniformValue(lit_location_, lit ? 1.0f : 0.0f);
  // Culling halves the triangles the software rasteriser sets up and shades.
  if (mesh.closed != cull_enabled_) {
    if (mesh.closed)
      glEnable(GL_CULL_FACE);
    else
      glDisable(GL_CULL_FACE);
    cull_enabled_ = mesh.closed;
  }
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

void View3D::paintGL() {
  QElapsedTimer timer;
  timer.start();
  if (scene_dirty_) upload_scene();
  const qreal ratio = devicePixelRatio();
  glViewport(0, 0, static_cast<int>(width() * ratio), static_cast<int>(height() * ratio));
  glClearColor(0.62f, 0.70f, 0.78f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glCullFace(GL_BACK);
  glDisable(GL_CULL_FACE);
  cull_enabled_ = false;
  if (!program_ || !program_->isLinked()) return;
  program_->bind();
  const glm::mat4 view_projection = projection_ * view_matrix();
  glUniformMatrix4fv(view_projection_location_, 1, GL_FALSE, glm::value_ptr(view_projection));
  const glm::mat4 identity(1.0f);

  // The ground: a slab just below y = 0, and the grid on it.
  {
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

  // Objects.
  const Scene& scene = document_.scene();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    glm::mat4 model = glm::translate(identity, object.position_at(document_.time())) *
                      glm::mat4_cast(object.rotation);
    GpuMesh* shape = cube_.get();
    if (object.shape == LIVE_SHAPE_SPHERE) {
      model = glm::scale(model, glm::vec3(object.size.x));
      shape = sphere_.get();
    } else {
      model = glm::scale(model, object.size);
    }
    glm::vec4 color = object.color;
    if (static_cast<int>(o) == selected_object_)
      color = glm::mix(color, glm::vec4(1, 1, 0, 1), 0.5f);
    draw(*shape, glm::value_ptr(model), glm::value_ptr(color), true);
  }

  // Characters: rigid meshes follow their bone; skinned ones are skinned here.
  const Session& session = document_.session();
  const glm::vec4 highlight(1.0f, 0.85f, 0.1f, 1.0f);
  for (auto& gpu : meshes_) {
    if (static_cast<uint32_t>(gpu->character) >= session.character_count()) continue;
    const Pose& pose = session.scheduler(static_cast<uint32_t>(gpu->character)).pose();
    const Mesh& mesh = *gpu->mesh;
    if (!mesh.skinned()) {
      if (static_cast<size_t>(mesh.rigid_bone) >= pose.world_matrices.size()) continue;
      const glm::mat4 model = to_glm(pose.world_matrices[static_cast<size_t>(mesh.rigid_bone)]);
      const bool selected =
          gpu->character == selected_character_ && mesh.rigid_bone == selected_bone_;
      const glm::vec4 color = selected ? highlight : mesh.base_color;
      draw(*gpu, glm::value_ptr(model), glm::value_ptr(color), true);
      continue;
    }
    const auto& inverse_bind = document_.scene()
                                   .characters[static_cast<size_t>(gpu->character)]
                                   .character->shape.inverse_bind_matrices;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      glm::mat4 skin(0.0f);
      for (int k = 0; k < 4; ++k) {
        const float w = v < mesh.weights.size() ? mesh.weights[v][k] : (k == 0 ? 1.0f : 0.0f);
        const size_t joint = v < mesh.joints.size() ? mesh.joints[v][k] : 0;
        if (w <= 0.0f || joint >= pose.world_matrices.size() || joint >= inverse_bind.size())
          continue;
        skin += w * (to_glm(pose.world_matrices[joint]) * inverse_bind[joint]);
      }
      const glm::vec3 p = glm::vec3(skin * glm::vec4(mesh.positions[v], 1.0f));
      const glm::vec3 n =
          v < mesh.normals.size() ? glm::mat3(skin) * mesh.normals[v] : glm::vec3(0, 1, 0);
      float* out = &gpu->skinned[v * 6];
      out[0] = p.x, out[1] = p.y, out[2] = p.z, out[3] = n.x, out[4] = n.y, out[5] = n.z;
    }
    gpu->vertices.bind();
    gpu->vertices.write(0, gpu->skinned.data(),
                        static_cast<int>(gpu->skinned.size() * sizeof(float)));
    gpu->vertices.release();
    draw(*gpu, glm::value_ptr(identity), glm::value_ptr(mesh.base_color), true);
  }

  // The skeleton, over everything; the selected bone (always shown) in yellow.
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  cull_enabled_ = false;
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    const bool this_selected = static_cast<int>(c) == selected_character_ && selected_bone_ >= 0;
    if (!show_skeleton_ && !this_selected) continue;
    const Scheduler& scheduler = session.scheduler(c);
    const Pose& pose = scheduler.pose();
    const auto parents = scheduler.skeleton().parents();
    for (int pass = 0; pass < 2; ++pass) {
      line_scratch_.clear();
      for (uint32_t b = 0; b < pose.bone_count() && b < parents.size(); ++b) {
        if (parents[b] < 0) continue;
        const bool selected = this_selected && static_cast<int>(b) == selected_bone_;
        if ((pass == 1) != selected) continue;
        if (pass == 0 && !show_skeleton_) continue;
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
  program_->release();
  last_paint_ms_ = timer.nsecsElapsed() / 1e6;
  ++paint_count_;
}

void View3D::paint_now() {
  update();
  QEvent request(QEvent::UpdateRequest);
  QCoreApplication::sendEvent(this, &request);
}

QImage View3D::render_image() {
  if (!isValid()) return {};
  makeCurrent();
  const QSize pixels = size() * devicePixelRatio();
  QOpenGLFramebufferObject target(pixels, QOpenGLFramebufferObject::Depth);
  target.bind();
  paintGL();
  QImage image = target.toImage();
  target.release();
  doneCurrent();
  return image;
}

void View3D::mousePressEvent(QMouseEvent* event) {
  last_mouse_ = event->pos();
}

void View3D::mouseMoveEvent(QMouseEvent* event) {
  const QPoint delta = event->pos() - last_mouse_;
  last_mouse_ = event->pos();
  if (event->buttons() & Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier)) {
    yaw_ -= 0.01f * static_cast<float>(delta.x());
    pitch_ = std::clamp(pitch_ + 0.01f * static_cast<float>(delta.y()), -1.5f, 1.5f);
  } else if (event->buttons() & (Qt::RightButton | Qt::MiddleButton | Qt::LeftButton)) {
    const glm::mat4 view = view_matrix();
    const glm::vec3 right(view[0][0], view[1][0], view[2][0]);
    const glm::vec3 up(view[0][1], view[1][1], view[2][1]);
    const float scale = distance_ * 0.0015f;
    target_ +=
        scale * (-static_cast<float>(delta.x()) * right + static_cast<float>(delta.y()) * up);
  }
  update();
}

void View3D::wheelEvent(QWheelEvent* event) {
  distance_ =
      std::clamp(distance_ * std::pow(0.9f, event->angleDelta().y() / 120.0f), 0.2f, 150.0f);
  update();
}

void View3D::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_F) {
    frame_selection();
    return;
  }
  QOpenGLWindow::keyPressEvent(event);
}

}  // namespace live::studio
