// The 3D view: the characters (the built-in humanoid's body, or its capsules on demand; a loaded
// model's meshes), the skeleton on demand, the scene's objects and the ground, drawn by
// SceneRenderer. Left drag orbits, right or middle drag pans, the wheel zooms, F frames the
// selection.
//
// It is a QOpenGLWindow shown through QWidget::createWindowContainer, not a QOpenGLWidget: a
// QOpenGLWidget makes Qt compose the whole top-level window with OpenGL on every flush (the
// window's pixels uploaded as a texture, drawn, swapped), which under Mesa's software rasteriser
// cost more than drawing the scene. A window of its own swaps only its own pixels, and the
// other widgets flush only what they repainted.
#ifndef LIVE_STUDIO_VIEW3D_HPP
#define LIVE_STUDIO_VIEW3D_HPP

#include <QImage>
#include <QOpenGLWindow>
#include <QSurfaceFormat>

#include <memory>

#include "document.hpp"
#include "scene_renderer.hpp"

namespace live::studio {

// The view's surface: a depth buffer and no multisampling (4x multisampling quadruples the
// fragments a software rasteriser shades).
QSurfaceFormat view_surface_format();

class View3D : public QOpenGLWindow {
  Q_OBJECT

 public:
  explicit View3D(Document& document, QWindow* parent = nullptr);
  ~View3D() override;

  void set_show_skeleton(bool show);
  bool show_skeleton() const { return options_.show_skeleton; }
  // The shape layer's capsules and boxes (the solids dynamics uses) instead of the body.
  void set_show_capsules(bool show);
  bool show_capsules() const { return options_.show_capsules; }
  void set_selected_bone(int character, int bone);
  void set_selected_object(int object);
  // Points the camera at the selected bone or object, else at every character.
  void frame_selection();
  Camera& camera() { return camera_; }
  const SceneRenderer& renderer() const { return renderer_; }
  // How long the last paintGL took, milliseconds (the benchmark reads it).
  double last_paint_ms() const { return last_paint_ms_; }
  // How many times paintGL ran (the benchmark checks each frame painted the view once).
  uint64_t paint_count() const { return paint_count_; }
  // Paints and swaps now, as the next update would (the benchmark's frame).
  void paint_now();
  // The view drawn into an image of its size (for screenshots): rendered again into a
  // framebuffer object, since a window's back buffer is undefined after a swap.
  QImage render_image();

 protected:
  void initializeGL() override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  Document& document_;
  SceneRenderer renderer_;
  RenderOptions options_;
  Camera camera_;
  bool scene_dirty_ = true;
  QPoint last_mouse_;
  double last_paint_ms_ = 0.0;
  uint64_t paint_count_ = 0;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_VIEW3D_HPP
