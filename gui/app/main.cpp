// live-studio: the LIVE GUI. `live-studio [--plugin-path DIR]... [--scene FILE] [--script FILE]...
// [TASKS.json]`.
#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QSurfaceFormat>

#include <cstdio>
#include <optional>

#include "live/host/version.hpp"
#include "main_window.hpp"
#include "view3d.hpp"

namespace {

// LIVE's exit codes (as `live`): 0 success, 1 failure, 2 usage error.
constexpr int kExitUsage = 2;

struct CommandLine {
  QStringList plugin_paths;
  QString scene;
  QStringList scripts;
  QString tasks;
};

// Reads the command line under a QCoreApplication, before any QApplication exists: --help,
// --version and usage errors must work without a display (a QApplication aborts without one).
// Returns the exit code when the program should stop here.
std::optional<int> parse_command_line(int argc, char** argv, CommandLine& out) {
  QCoreApplication core(argc, argv);
  QCoreApplication::setApplicationName("live-studio");
  QCoreApplication::setApplicationVersion(live::kVersion);
  QCommandLineParser parser;
  parser.setApplicationDescription("LIVE studio: compose tasks, watch them blend on the timeline.");
  const QCommandLineOption help = parser.addHelpOption();
  const QCommandLineOption version = parser.addVersionOption();
  const QCommandLineOption plugin_path("plugin-path",
                                       "A folder (or file) of plugins, searched first.", "path");
  const QCommandLineOption scene("scene", "A scene file (JSON); default: the embedded scene.",
                                 "file");
  const QCommandLineOption script(
      "script", "An order script for the decision unit, loaded after its own (repeatable).",
      "file");
  parser.addOption(plugin_path);
  parser.addOption(scene);
  parser.addOption(script);
  parser.addPositionalArgument("tasks", "A task file to open (JSON); default: the demo.");
  if (!parser.parse(QCoreApplication::arguments())) {
    std::fprintf(stderr, "live-studio: %s\n(see live-studio --help)\n",
                 qPrintable(parser.errorText()));
    return kExitUsage;
  }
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
  if (parser.positionalArguments().size() > 1) {
    std::fprintf(stderr,
                 "live-studio: expected at most one task file, found %lld arguments\n(see "
                 "live-studio --help)\n",
                 static_cast<long long>(parser.positionalArguments().size()));
    return kExitUsage;
  }
  out.plugin_paths = parser.values(plugin_path);
  out.scene = parser.value(scene);
  out.scripts = parser.values(script);
  if (!parser.positionalArguments().isEmpty()) out.tasks = parser.positionalArguments().front();
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine command_line;
  if (const std::optional<int> exit_code = parse_command_line(argc, argv, command_line))
    return *exit_code;

  QSurfaceFormat::setDefaultFormat(live::studio::view_surface_format());
  QApplication app(argc, argv);
  QApplication::setApplicationName("live-studio");
  QApplication::setApplicationVersion(live::kVersion);
  QApplication::setOrganizationName("LIVE");

  live::PluginRegistry plugins;
  std::vector<std::filesystem::path> extra;
  for (const QString& path : command_line.plugin_paths)
    extra.emplace_back(path.toStdString());
  live::studio::load_plugins(plugins, extra);

  live::studio::MainWindow window(plugins);
  std::vector<std::filesystem::path> scripts;
  for (const QString& file : command_line.scripts)
    scripts.emplace_back(file.toStdString());
  window.document().set_order_scripts(std::move(scripts));
  if (!command_line.scene.isEmpty()) window.open_scene(command_line.scene.toStdString());
  if (!command_line.tasks.isEmpty()) window.open_task_file(command_line.tasks.toStdString());
  window.show();
  return app.exec();
}
