// The 3D view: the characters' shape layers (the built-in humanoid's bone meshes, skinned glTF
// meshes skinned on the CPU), the skeleton on demand, the scene's objects and the ground. Left
// drag orbits, right or middle drag pans, the wheel zooms, F frames the selection.
//
// It is a QOpenGLWindow shown through QWidget::createWindowContainer, not a QOpenGLWidget: a
// QOpenGLWidget makes Qt compose the whole top-level window with OpenGL on every flush (the
// window's pixels uploaded as a texture, drawn, swapped), which under Mesa's software rasteriser
// cost more than drawing the scene. A window of its own swaps only its own pixels, and the
// other widgets flush only what they repainted.
#ifndef LIVE_STUDIO_VIEW3D_HPP
#define LIVE_STUDIO_VIEW3D_HPP

#include <QImage>
#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QOpenGLWindow>
#include <QSurfaceFormat>

#include <memory>
#include <vector>

#include "document.hpp"

namespace live::studio {

// The view's surface: a depth buffer and no multisampling (4x multisampling quadruples the
// fragments a software rasteriser shades).
QSurfaceFormat view_surface_format();

class View3D : public QOpenGLWindow, protected QOpenGLFunctions {
  Q_OBJECT

 public:
  explicit View3D(Document& document, QWindow* parent = nullptr);
  ~View3D() override;

  void set_show_skeleton(bool show);
  bool show_skeleton() const { return show_skeleton_; }
  void set_selected_bone(int character, int bone);
  void set_selected_object(int object);
  // Points the camera at the selected bone or object, else at every character.
  void frame_selection();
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
  void resizeGL(int width, int height) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  struct GpuMesh {
    QOpenGLBuffer vertices{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer indices{QOpenGLBuffer::IndexBuffer};
    int index_count = 0;
    int character = -1;
    bool closed = false;         // a closed, outward-wound mesh: back faces can be culled
    const Mesh* mesh = nullptr;  // in the document's scene
    std::vector<float> skinned;  // scratch for CPU skinning, reused every frame
  };
  void upload_scene();
  void release_scene();
  static void fill(QOpenGLBuffer& buffer, const void* data, int bytes);
  void draw(GpuMesh& mesh, const float* model, const float* color, bool lit);
  glm::mat4 view_matrix() const;
  glm::vec3 eye() const;

  Document& document_;
  std::unique_ptr<QOpenGLShaderProgram> program_;
  std::vector<std::unique_ptr<GpuMesh>> meshes_;
  std::unique_ptr<GpuMesh> cube_, sphere_, grid_, lines_;
  bool scene_dirty_ = true;
  bool show_skeleton_ = false;
  int selected_character_ = -1;
  int selected_bone_ = -1;
  int selected_object_ = -1;
  glm::vec3 target_{0.0f, 0.9f, 0.0f};
  float distance_ = 5.0f;
  float yaw_ = 0.6f;
  float pitch_ = 0.35f;
  QPoint last_mouse_;
  glm::mat4 projection_{1.0f};
  double last_paint_ms_ = 0.0;
  uint64_t paint_count_ = 0;
  std::vector<float> line_scratch_;
  bool cull_enabled_ = false;
  int model_location_ = -1, color_location_ = -1, lit_location_ = -1;
  int view_projection_location_ = -1;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_VIEW3D_HPP
