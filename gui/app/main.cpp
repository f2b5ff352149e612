// live-studio: the LIVE GUI. `live-studio [--plugin-path DIR]... [--scene FILE] [--script FILE]...
// [TASKS.json]`, or, without a window, a filmstrip of a run: `live-studio --render out.png
// (--at 0,1.5,3 | --frames N) [--order TEXT]... [--tasks F] [--scene F] [--size WxH] [--view
// NAME]` (filmstrip.hpp).
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QGuiApplication>
#include <QMessageBox>
#include <QSaveFile>
#include <QSurfaceFormat>

#include <cstdio>
#include <optional>

#include "filmstrip.hpp"
#include "live/host/version.hpp"
#include "main_window.hpp"
#include "view3d.hpp"

namespace {

// LIVE's exit codes (as `live`): 0 success, 1 failure, 2 usage error.
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

struct CommandLine {
  QStringList plugin_paths;
  QString scene;
  QStringList scripts;
  QString tasks;
  // --render: a filmstrip instead of the window.
  QString render;
  live::studio::FilmstripSettings filmstrip;
};

int usage_error(const QString& message) {
  std::fprintf(stderr, "live-studio: %s\n(see live-studio --help)\n", qPrintable(message));
  return kExitUsage;
}

// The filmstrip's options, checked before anything is loaded.
std::optional<int> read_render_options(const QCommandLineParser& parser, CommandLine& out) {
  const QStringList render_only = {"at",   "order",    "tasks",    "decision", "size",
                                   "view", "capsules", "skeleton", "fps"};
  if (!parser.isSet("render")) {
    for (const QString& option : render_only)
      if (parser.isSet(option)) return usage_error("--" + option + " is an option of --render");
    return std::nullopt;
  }
  out.render = parser.value("render");
  if (QFileInfo(out.render).suffix().compare("png", Qt::CaseInsensitive) != 0)
    return usage_error("--render: expected a .png file name, found \"" + out.render + "\"");
  if (!parser.positionalArguments().isEmpty())
    return usage_error("--render takes its task file as --tasks FILE, found \"" +
                       parser.positionalArguments().front() + "\"");
  live::studio::FilmstripSettings& strip = out.filmstrip;
  if (parser.isSet("at") == parser.isSet("frames"))
    return usage_error("--render needs either --at TIMES (such as 0,1.5,3) or --frames N");
  if (parser.isSet("at")) {
    auto times = live::studio::parse_times(parser.value("at"));
    if (!times) return usage_error("--at: " + QString::fromStdString(times.error().message));
    strip.times = times.value();
  } else {
    bool ok = false;
    strip.frames = parser.value("frames").toInt(&ok);
    if (!ok || strip.frames < 1 || strip.frames > 64)
      return usage_error("--frames: expected a number of frames from 1 to 64, found \"" +
                         parser.value("frames") + "\"");
  }
  if (parser.isSet("size")) {
    auto size = live::studio::parse_frame_size(parser.value("size"));
    if (!size) return usage_error("--size: " + QString::fromStdString(size.error().message));
    strip.frame_size = size.value();
  }
  if (parser.isSet("view")) {
    strip.view = parser.value("view").toStdString();
    const auto& views = live::studio::filmstrip_views();
    if (std::find(views.begin(), views.end(), strip.view) == views.end()) {
      QStringList names;
      for (const std::string& name : views)
        names << QString::fromStdString(name);
      return usage_error("--view: expected " + names.join(", ") + ", found \"" +
                         parser.value("view") + "\"");
    }
  }
  if (parser.isSet("fps")) {
    bool ok = false;
    strip.fps = parser.value("fps").toDouble(&ok);
    if (!ok || !(strip.fps > 0.0 && strip.fps <= 1000.0))
      return usage_error("--fps: expected frames per second in (0, 1000], found \"" +
                         parser.value("fps") + "\"");
  }
  for (const QString& order : parser.values("order")) {
    if (order.trimmed().isEmpty()) return usage_error("--order: expected an order, found \"\"");
    strip.orders.push_back(order.toStdString());
  }
  strip.tasks = parser.value("tasks").toStdString();
  if (parser.isSet("decision")) strip.decision = parser.value("decision").toStdString();
  strip.capsules = parser.isSet("capsules");
  strip.skeleton = parser.isSet("skeleton");
  return std::nullopt;
}

// Reads the command line under a QCoreApplication, before any QApplication exists: --help,
// --version and usage errors must work without a display (a QApplication aborts without one).
// Returns the exit code when the program should stop here.
std::optional<int> parse_command_line(int argc, char** argv, CommandLine& out) {
  QCoreApplication core(argc, argv);
  QCoreApplication::setApplicationName("live-studio");
  QCoreApplication::setApplicationVersion(live::kVersion);
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "LIVE studio: compose tasks, watch them blend on the timeline.\n"
      "With --render, no window: a run rendered at the times --at gives, side by side in one "
      "PNG (it needs OpenGL, so a display: under xvfb-run -a without one).");
  const QCommandLineOption help = parser.addHelpOption();
  const QCommandLineOption version = parser.addVersionOption();
  parser.addOptions({
      {"plugin-path", "A folder (or file) of plugins, searched first.", "path"},
      {"scene", "A scene file (JSON); default: the embedded scene.", "file"},
      {"script", "An order script for the decision unit, loaded after its own (repeatable).",
       "file"},
      {"render", "Render a filmstrip of a run to this PNG and exit.", "file.png"},
      {"at", "--render: the times of its frames, in seconds (0,1.5,3).", "times"},
      {"frames",
       "--render, instead of --at: this many frames, evenly from the start of the run to its "
       "end.",
       "n"},
      {"order",
       "--render: an order for the decision unit (repeatable, run one after the other); with "
       "neither orders nor tasks, the default run (walk to the red box, then grasp it).",
       "text"},
      {"tasks", "--render: a task file (JSON) or builtin:demo.", "file"},
      {"decision", "--render: the decision unit, livescript (default) or lua.", "unit"},
      {"size", "--render: each frame's width and height in pixels (default 360x480).", "WxH"},
      {"view",
       "--render: where the camera is, seen from the first character at rest: front, back, "
       "left, right, front-left, front-right (default), back-left, back-right or top; it "
       "follows the character.",
       "name"},
      {"fps", "--render: frames per second of the run (default 30).", "n"},
      {"capsules", "--render: the shape layer's capsules instead of the body."},
      {"skeleton", "--render: the skeleton over the figure."},
  });
  parser.addPositionalArgument("tasks", "A task file to open (JSON); default: the demo.");
  if (!parser.parse(QCoreApplication::arguments())) return usage_error(parser.errorText());
  // --help-all adds Qt's options: let Qt print them (it exits with 0). Without a display only
  // Qt Core's are known here, not QGuiApplication's (-platform...).
  if (parser.isSet("help-all")) parser.process(QCoreApplication::arguments());
  if (parser.isSet(help)) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return 0;
  }
  if (parser.isSet(version)) {
    std::printf("live-studio %s\n", live::kVersion);
    return 0;
  }
  if (const std::optional<int> stop = read_render_options(parser, out)) return stop;
  if (parser.positionalArguments().size() > 1) {
    return usage_error(QString("expected at most one task file, found %1 arguments")
                           .arg(parser.positionalArguments().size()));
  }
  out.plugin_paths = parser.values("plugin-path");
  out.scene = parser.value("scene");
  out.scripts = parser.values("script");
  if (!parser.positionalArguments().isEmpty()) out.tasks = parser.positionalArguments().front();
  return std::nullopt;
}

std::vector<std::filesystem::path> paths(const QStringList& names) {
  std::vector<std::filesystem::path> out;
  for (const QString& name : names)
    out.emplace_back(name.toStdString());
  return out;
}

// --render: the filmstrip, written under a temporary name and renamed, and nothing else.
int render(int argc, char** argv, CommandLine& command_line) {
  // Without a display QGuiApplication aborts: say what is needed instead.
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY") &&
      qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
    std::fprintf(stderr,
                 "live-studio: --render needs OpenGL, so a display; there is none (no DISPLAY "
                 "or WAYLAND_DISPLAY): run it under xvfb-run -a\n");
    return kExitFailure;
  }
  QGuiApplication app(argc, argv);
  live::PluginRegistry plugins;
  live::studio::load_plugins(plugins, paths(command_line.plugin_paths));
  live::studio::FilmstripSettings& settings = command_line.filmstrip;
  settings.scene = command_line.scene.toStdString();
  settings.scripts = paths(command_line.scripts);
  auto strip = live::studio::render_filmstrip(settings, plugins);
  if (!strip) {
    std::fprintf(stderr, "error: %s\n", strip.error().message.c_str());
    return kExitFailure;
  }
  QSaveFile file(command_line.render);
  const QImage& image = strip.value().image;
  if (!file.open(QIODevice::WriteOnly) || !image.save(&file, "PNG") || !file.commit()) {
    std::fprintf(stderr, "error: %s: cannot be written: %s\n", qPrintable(command_line.render),
                 qPrintable(file.errorString()));
    return kExitFailure;
  }
  QStringList times;
  for (double time : strip.value().times)
    times << QString::number(time, 'f', 2);
  std::printf("Filmstrip: %s (%dx%d, frames at %s s)\n", qPrintable(command_line.render),
              image.width(), image.height(), qPrintable(times.join(", ")));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine command_line;
  if (const std::optional<int> exit_code = parse_command_line(argc, argv, command_line))
    return *exit_code;

  QSurfaceFormat::setDefaultFormat(live::studio::view_surface_format());
  if (!command_line.render.isEmpty()) return render(argc, argv, command_line);
  QApplication app(argc, argv);
  QApplication::setApplicationName("live-studio");
  QApplication::setApplicationVersion(live::kVersion);
  QApplication::setOrganizationName("LIVE");

  live::PluginRegistry plugins;
  live::studio::load_plugins(plugins, paths(command_line.plugin_paths));

  live::studio::MainWindow window(plugins);
  window.document().set_order_scripts(paths(command_line.scripts));
  if (!command_line.scene.isEmpty()) window.open_scene(command_line.scene.toStdString());
  if (!command_line.tasks.isEmpty()) window.open_task_file(command_line.tasks.toStdString());
  window.show();
  return app.exec();
}
