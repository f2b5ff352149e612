#include "view3d.hpp"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLFramebufferObject>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace live::studio {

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
  renderer_.release();
  doneCurrent();
}

void View3D::set_show_skeleton(bool show) {
  options_.show_skeleton = show;
  update();
}

void View3D::set_show_capsules(bool show) {
  options_.show_capsules = show;
  update();
}

void View3D::set_selected_bone(int character, int bone) {
  options_.selected_character = bone < 0 ? -1 : character;
  options_.selected_bone = bone;
  if (bone >= 0) options_.selected_object = -1;
  update();
}

void View3D::set_selected_object(int object) {
  options_.selected_object = object;
  if (object >= 0) options_.selected_bone = -1;
  update();
}

void View3D::frame_selection() {
  const Session& session = document_.session();
  const Scene& scene = document_.scene();
  if (options_.selected_bone >= 0 &&
      static_cast<uint32_t>(options_.selected_character) < session.character_count()) {
    const Pose& pose = session.scheduler(static_cast<uint32_t>(options_.selected_character)).pose();
    if (static_cast<uint32_t>(options_.selected_bone) < pose.bone_count()) {
      camera_.target = pose.world_position(static_cast<uint32_t>(options_.selected_bone));
      camera_.distance = 1.2f;
      update();
      return;
    }
  }
  if (options_.selected_object >= 0 &&
      static_cast<size_t>(options_.selected_object) < scene.objects.size()) {
    const SceneObject& object = scene.objects[static_cast<size_t>(options_.selected_object)];
    camera_.target = object.position_at(document_.time());
    camera_.distance = std::max(1.0f, 3.0f * glm::length(object.size));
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
  camera_.target = 0.5f * (low + high);
  camera_.distance = std::max(2.0f, 1.6f * glm::length(high - low) + 1.5f);
  update();
}

void View3D::initializeGL() {
  QString error;
  if (!renderer_.initialize(&error)) qWarning("live-studio: %s", qPrintable(error));
  scene_dirty_ = true;
}

void View3D::paintGL() {
  QElapsedTimer timer;
  timer.start();
  if (scene_dirty_ && renderer_.initialized()) {
    renderer_.set_scene(document_.scene());
    scene_dirty_ = false;
  }
  const QSize pixels = size() * devicePixelRatio();
  renderer_.render(document_.scene(), document_.session(), document_.time(), camera_, options_,
                   pixels);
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
    camera_.yaw -= 0.01f * static_cast<float>(delta.x());
    camera_.pitch = std::clamp(camera_.pitch + 0.01f * static_cast<float>(delta.y()), -1.5f, 1.5f);
  } else if (event->buttons() & (Qt::RightButton | Qt::MiddleButton | Qt::LeftButton)) {
    const glm::mat4 view = camera_.view();
    const glm::vec3 right(view[0][0], view[1][0], view[2][0]);
    const glm::vec3 up(view[0][1], view[1][1], view[2][1]);
    const float scale = camera_.distance * 0.0015f;
    camera_.target +=
        scale * (-static_cast<float>(delta.x()) * right + static_cast<float>(delta.y()) * up);
  }
  update();
}

void View3D::wheelEvent(QWheelEvent* event) {
  camera_.distance =
      std::clamp(camera_.distance * std::pow(0.9f, event->angleDelta().y() / 120.0f), 0.2f, 150.0f);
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
