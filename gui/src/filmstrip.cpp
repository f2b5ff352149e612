#include "filmstrip.hpp"

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QPainter>
#include <QRegularExpression>

#include <algorithm>
#include <cmath>

#include "commands.hpp"
#include "document.hpp"
#include "live/host/demo.hpp"
#include "live/host/task_file.hpp"
#include "scene_renderer.hpp"
#include "task_list_model.hpp"
#include "view3d.hpp"

namespace live::studio {

namespace {

constexpr double kMaxTime = 86400.0;  // a day of animation: more is a typo
constexpr size_t kMaxFrames = 64;
constexpr int kMinFrameSide = 32, kMaxFrameSide = 4096;
constexpr float kPi = 3.14159265f;

struct View {
  const char* name;
  float yaw, pitch;  // radians
};
// The humanoid faces +Z, its left is +X; a camera at yaw 0 is in front of it.
constexpr View kViews[] = {{"front-right", -0.6f, 0.22f},
                           {"front", 0.0f, 0.2f},
                           {"front-left", 0.6f, 0.22f},
                           {"left", 0.5f * kPi, 0.15f},
                           {"back-left", kPi - 0.75f, 0.25f},
                           {"back", kPi, 0.2f},
                           {"back-right", -kPi + 0.75f, 0.25f},
                           {"right", -0.5f * kPi, 0.15f},
                           {"top", 0.6f, 1.2f}};

// The box around the first character's joints now, grown by the body around them (about the
// head's height above the head joint, a hand beyond the wrists), with the ground in it.
bool character_box(const Session& session, glm::vec3& low, glm::vec3& high) {
  if (session.character_count() == 0) return false;
  const Pose& pose = session.scheduler(0).pose();
  low = glm::vec3(1e9f);
  high = glm::vec3(-1e9f);
  for (uint32_t b = 0; b < pose.bone_count(); ++b) {
    low = glm::min(low, pose.world_position(b));
    high = glm::max(high, pose.world_position(b));
  }
  if (low.x > high.x) return false;
  low -= glm::vec3(0.25f);
  high += glm::vec3(0.25f);
  low.y = std::min(low.y, 0.0f);
  return true;
}

Status load_run(Document& document, const FilmstripSettings& settings,
                const PluginRegistry& plugins) {
  if (!settings.scene.empty()) {
    if (Status opened = document.open_scene(settings.scene); !opened) return opened;
  }
  if (settings.tasks == "builtin:demo") {
    auto demo = parse_task_file(embedded_demo_tasks(), kEmbeddedDemoName, plugins);
    if (!demo) return demo.error();
    document.set_task_file(std::move(demo.value()));
  } else if (!settings.tasks.empty()) {
    if (Status opened = document.open_task_file(settings.tasks); !opened) return opened;
  }
  document.set_fps(settings.fps);
  // As `live run`: with neither tasks nor orders, the default run.
  std::vector<std::string> orders = settings.orders;
  if (orders.empty() && settings.tasks.empty()) orders = default_orders();
  if (orders.empty()) return success();
  document.set_order_scripts(settings.scripts);
  auto result = document.run_orders(settings.decision, orders);
  if (!result) return result.error();
  document.make_ids_unique(result.value().tasks);
  AddTasksCommand(document, std::move(result.value().tasks), "orders",
                  std::move(result.value().kills))
      .redo();
  return success();
}

// The time in a frame's corner, on a dark band that any background leaves readable.
void label(QImage& frame, const QString& text) {
  QPainter painter(&frame);
  painter.setRenderHint(QPainter::Antialiasing);
  QFont font = painter.font();
  font.setPixelSize(std::max(12, frame.height() / 24));
  font.setBold(true);
  painter.setFont(font);
  const QRect box = painter.fontMetrics().boundingRect(text).adjusted(-8, -4, 8, 4);
  const QRect placed(8, frame.height() - box.height() - 8, box.width(), box.height());
  painter.fillRect(placed, QColor(0, 0, 0, 150));
  painter.setPen(Qt::white);
  painter.drawText(placed, Qt::AlignCenter, text);
}

}  // namespace

const std::vector<std::string>& filmstrip_views() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const View& view : kViews)
      all.emplace_back(view.name);
    return all;
  }();
  return names;
}

Result<std::vector<double>> parse_times(const QString& text) {
  const QStringList parts = text.split(',', Qt::KeepEmptyParts);
  std::vector<double> times;
  for (const QString& part : parts) {
    bool ok = false;
    const double t = part.trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(t) || t < 0.0 || t > kMaxTime)
      return Error{"expected seconds from 0 to " + std::to_string(static_cast<int>(kMaxTime)) +
                   " separated by commas, such as 0,1.5,3, found \"" + part.toStdString() + "\""};
    times.push_back(t);
  }
  if (times.size() > kMaxFrames)
    return Error{"expected at most " + std::to_string(kMaxFrames) + " times, found " +
                 std::to_string(times.size())};
  return times;
}

Result<QSize> parse_frame_size(const QString& text) {
  static const QRegularExpression pattern("^(\\d{1,5})x(\\d{1,5})$");
  const QRegularExpressionMatch match = pattern.match(text.trimmed());
  const int width = match.hasMatch() ? match.captured(1).toInt() : 0;
  const int height = match.hasMatch() ? match.captured(2).toInt() : 0;
  if (width < kMinFrameSide || height < kMinFrameSide || width > kMaxFrameSide ||
      height > kMaxFrameSide)
    return Error{"expected a frame's width and height in pixels, from " +
                 std::to_string(kMinFrameSide) + " to " + std::to_string(kMaxFrameSide) +
                 ", such as 360x480, found \"" + text.toStdString() + "\""};
  return QSize(width, height);
}

Result<Filmstrip> render_filmstrip(const FilmstripSettings& given, const PluginRegistry& plugins) {
  FilmstripSettings settings = given;
  if (settings.times.empty() && !(settings.frames >= 1 && settings.frames <= int(kMaxFrames)))
    return Error{"times: expected at least one time, or from 1 to " + std::to_string(kMaxFrames) +
                 " frames"};
  const auto view = std::find_if(std::begin(kViews), std::end(kViews),
                                 [&](const View& v) { return settings.view == v.name; });
  if (view == std::end(kViews)) return Error{"view: unknown view \"" + settings.view + "\""};
  const QSize size = settings.frame_size;

  Document document(plugins);
  if (Status loaded = load_run(document, settings, plugins); !loaded) return loaded.error();
  if (settings.times.empty()) {
    const double end = document.duration();
    for (int f = 0; f < settings.frames; ++f)
      settings.times.push_back(settings.frames == 1 ? 0.0 : end * f / (settings.frames - 1));
  }

  // One camera for the strip, following the first character: its side and distance fixed (the
  // distance that fits the character at every time, over the same height), so frames compare.
  Camera camera;
  camera.yaw = view->yaw;
  camera.pitch = view->pitch;
  std::vector<std::pair<glm::vec3, glm::vec3>> boxes;
  float bottom = 1e9f, top = -1e9f;
  for (double time : settings.times) {
    document.seek(time);
    glm::vec3 low(-1.0f), high(1.0f);
    character_box(document.session(), low, high);
    boxes.emplace_back(low, high);
    bottom = std::min(bottom, low.y);
    top = std::max(top, high.y);
  }
  float distance = 0.5f;
  for (auto& [low, high] : boxes) {
    low.y = bottom;
    high.y = top;
    camera.frame(low, high, size);
    distance = std::max(distance, camera.distance);
  }

  QSurfaceFormat format = view_surface_format();
  QOffscreenSurface surface;
  surface.setFormat(format);
  surface.create();
  QOpenGLContext context;
  context.setFormat(format);
  if (!context.create() || !surface.isValid() || !context.makeCurrent(&surface))
    return Error{"could not make an OpenGL context (render under a display, or xvfb-run -a)"};
  Filmstrip strip;
  {
    SceneRenderer renderer;
    QString shader_error;
    if (!renderer.initialize(&shader_error)) return Error{shader_error.toStdString()};
    renderer.set_scene(document.scene());
    QOpenGLFramebufferObjectFormat target_format;
    target_format.setAttachment(QOpenGLFramebufferObject::Depth);
    target_format.setSamples(4);  // offline: the smoother edges cost nothing that matters
    QOpenGLFramebufferObject target(size, target_format);
    RenderOptions options;
    options.show_capsules = settings.capsules;
    options.show_skeleton = settings.skeleton;
    constexpr int kGap = 2;
    const int count = static_cast<int>(settings.times.size());
    strip.image =
        QImage(count * size.width() + (count - 1) * kGap, size.height(), QImage::Format_RGB32);
    strip.image.fill(Qt::white);
    QPainter painter(&strip.image);
    for (int f = 0; f < count; ++f) {
      document.seek(settings.times[static_cast<size_t>(f)]);
      camera.target =
          0.5f * (boxes[static_cast<size_t>(f)].first + boxes[static_cast<size_t>(f)].second);
      camera.distance = distance;
      target.bind();
      renderer.render(document.scene(), document.session(), document.time(), camera, options, size);
      target.release();
      QImage frame = target.toImage().convertToFormat(QImage::Format_RGB32);
      label(frame, QString("t = %1 s").arg(document.time(), 0, 'f', 2));
      strip.times.push_back(document.time());
      painter.drawImage(f * (size.width() + kGap), 0, frame);
    }
    painter.end();
    renderer.release();
  }
  context.doneCurrent();
  return strip;
}

}  // namespace live::studio
