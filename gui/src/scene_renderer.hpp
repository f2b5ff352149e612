// Draws a scene as a run poses it: the ground, the objects, each character's body (or its shape
// layer's capsules, or a loaded model's meshes) and, on demand, its skeleton. Skinned meshes are
// skinned by the vertex shader from one matrix per joint per frame (on the CPU when a mesh has
// more joints than the shader's uniforms hold).
// It only draws, into whatever framebuffer is bound with a current OpenGL context: the window's
// 3D view (View3D) and the offscreen filmstrip (filmstrip.hpp) share it.
#ifndef LIVE_STUDIO_SCENE_RENDERER_HPP
#define LIVE_STUDIO_SCENE_RENDERER_HPP

#include <QOpenGLBuffer>
#include <QOpenGLFunctions>
#include <QOpenGLShaderProgram>
#include <QSize>

#include <memory>
#include <vector>

#include "live/host/scene.hpp"
#include "live/host/session.hpp"

namespace live::studio {

// An orbit camera: where it looks, from how far, from which side.
struct Camera {
  glm::vec3 target{0.0f, 0.9f, 0.0f};
  float distance = 5.0f;
  float yaw = 0.6f;     // radians about +Y; 0 looks from +Z (the humanoid's front) towards -Z
  float pitch = 0.35f;  // radians above the horizon
  float fov_deg = 45.0f;

  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(QSize pixels) const;
  // Moved back until the box between `low` and `high` fills the view (with a margin).
  void frame(glm::vec3 low, glm::vec3 high, QSize pixels);
};

struct RenderOptions {
  bool show_skeleton = false;
  // The shape layer's solids (what dynamics sees) instead of the body.
  bool show_capsules = false;
  int selected_character = -1;
  int selected_bone = -1;  // drawn in yellow, with its skeleton line
  int selected_object = -1;
};

class SceneRenderer : protected QOpenGLFunctions {
 public:
  SceneRenderer() = default;
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // With the context current: shaders and the shared shapes. False (and `error` set) when the
  // shaders do not link.
  bool initialize(QString* error = nullptr);
  bool initialized() const { return program_ != nullptr; }
  // How many uploaded meshes the vertex shader skins (the others are rigid or CPU-skinned).
  int gpu_skinned_meshes() const;
  // The characters' meshes of `scene` uploaded again (after the scene changed).
  void set_scene(const Scene& scene);
  // Frees what it uploaded; the context must be current.
  void release();

  // Draws `session`'s current poses of `scene` (the scene the session runs a copy of) with the
  // objects where they are at `time`, into `pixels` of the bound framebuffer.
  void render(const Scene& scene, const Session& session, double time, const Camera& camera,
              const RenderOptions& options, QSize pixels);

 private:
  struct GpuMesh {
    QOpenGLBuffer vertices{QOpenGLBuffer::VertexBuffer};
    QOpenGLBuffer indices{QOpenGLBuffer::IndexBuffer};
    int index_count = 0;
    int character = -1;
    bool closed = false;         // a closed, outward-wound mesh: back faces can be culled
    bool body = false;           // the character's body, drawn unless the capsules are asked for
    bool gpu_skinned = false;    // position, normal, joints, weights: skinned by the shader
    const Mesh* mesh = nullptr;  // in the scene's character
    std::vector<float> skinned;  // scratch for CPU skinning, reused every frame
  };
  struct Skin {
    std::vector<glm::mat4> inverse_bind;  // per bone: bind space to the bone
    std::vector<glm::mat4> matrices;      // per bone, this frame: world * inverse bind
  };
  static void fill(QOpenGLBuffer& buffer, const void* data, int bytes);
  void upload(const Mesh& mesh, int character, bool closed, bool body);
  void draw(GpuMesh& mesh, const float* model, const float* color, bool lit);
  void draw_ground();
  void draw_objects(const Scene& scene, double time, const RenderOptions& options);
  void draw_characters(const Session& session, const RenderOptions& options);
  void draw_skeletons(const Session& session, const RenderOptions& options);
  void skin(GpuMesh& gpu, const Skin& skin);
  void initialize_skinning();
  void set_culling(bool closed);  // back faces culled for a closed mesh
  void draw_skinned(GpuMesh& mesh, const Skin& skin, const glm::vec4& color);

  std::unique_ptr<QOpenGLShaderProgram> program_;
  // The skinning shader and its uniforms; no program: every skinned mesh is skinned on the CPU.
  struct SkinnedProgram {
    std::unique_ptr<QOpenGLShaderProgram> program;
    int joint_limit = 0;
    int color = -1, lit = -1, view_projection = -1, eye = -1, joints = -1;
  } skinned_;
  glm::mat4 view_projection_{1.0f};  // this frame's
  glm::vec3 eye_{0.0f};
  std::vector<std::unique_ptr<GpuMesh>> meshes_;
  std::vector<Skin> skins_;  // per character
  std::unique_ptr<GpuMesh> cube_, sphere_, grid_, lines_;
  std::vector<float> line_scratch_;
  bool cull_enabled_ = false;
  int model_location_ = -1, color_location_ = -1, lit_location_ = -1;
  int view_projection_location_ = -1, eye_location_ = -1;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_SCENE_RENDERER_HPP
