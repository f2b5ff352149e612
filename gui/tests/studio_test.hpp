// What the offscreen GUI suites share: the real plugins, and a window without its 3D view that
// remembers nothing and reports its errors to the test instead of a dialog.
#ifndef LIVE_STUDIO_TESTS_STUDIO_TEST_HPP
#define LIVE_STUDIO_TESTS_STUDIO_TEST_HPP

#include <QMessageBox>
#include <QStandardPaths>
#include <QStringList>

#include <memory>

#include "main_window.hpp"

namespace live::studio::test {

// The plugins of plugins/, as built; false when the pose plugin is not among them.
inline bool load_test_plugins(PluginRegistry& plugins) {
  QStandardPaths::setTestModeEnabled(true);
  load_plugins(plugins, {LIVE_PLUGIN_DIR});
  return plugins.find_mcm("pose").descriptor != nullptr;
}

// Errors go to `errors`; the question about unsaved work gets `unsaved`.
inline std::unique_ptr<MainWindow> make_window(const PluginRegistry& plugins, QStringList& errors,
                                               QMessageBox::StandardButton unsaved) {
  StudioOptions options;
  options.gl_view = false;
  options.remember = false;
  auto window = std::make_unique<MainWindow>(plugins, options);
  window->error_handler = [&errors](const QString& message) { errors << message; };
  window->unsaved_handler = [unsaved](const QString&) { return unsaved; };
  errors.clear();
  return window;
}

}  // namespace live::studio::test

#endif  // LIVE_STUDIO_TESTS_STUDIO_TEST_HPP
