// live-studio: the LIVE GUI. `live-studio [--plugin-path DIR]... [--scene FILE] [TASKS.json]`.
#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QSurfaceFormat>

#include "main_window.hpp"

int main(int argc, char** argv) {
  QSurfaceFormat format;
  format.setDepthBufferSize(24);
  format.setSamples(4);
  QSurfaceFormat::setDefaultFormat(format);
  QApplication app(argc, argv);
  QApplication::setApplicationName("live-studio");
  QApplication::setOrganizationName("LIVE");

  QCommandLineParser parser;
  parser.setApplicationDescription("LIVE studio: compose tasks, watch them blend on the timeline.");
  parser.addHelpOption();
  const QCommandLineOption plugin_path("plugin-path",
                                       "A folder (or file) of plugins, searched first.", "path");
  const QCommandLineOption scene("scene", "A scene file (JSON); default: the embedded scene.",
                                 "file");
  parser.addOption(plugin_path);
  parser.addOption(scene);
  parser.addPositionalArgument("tasks", "A task file to open (JSON); default: the demo.");
  parser.process(app);

  live::PluginRegistry plugins;
  std::vector<std::filesystem::path> extra;
  for (const QString& path : parser.values(plugin_path))
    extra.emplace_back(path.toStdString());
  live::studio::load_plugins(plugins, extra);

  live::studio::MainWindow window(plugins);
  if (parser.isSet(scene)) window.open_scene(parser.value(scene).toStdString());
  if (!parser.positionalArguments().isEmpty())
    window.open_task_file(parser.positionalArguments().front().toStdString());
  window.show();
  return app.exec();
}
