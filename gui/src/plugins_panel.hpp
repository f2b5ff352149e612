// What the plugin loader found: each library with its generators and decision units, and each
// library it skipped with the reason.
#ifndef LIVE_STUDIO_PLUGINS_PANEL_HPP
#define LIVE_STUDIO_PLUGINS_PANEL_HPP

#include <QTreeWidget>

#include "live/host/plugins.hpp"

namespace live::studio {

class PluginsPanel : public QTreeWidget {
 public:
  explicit PluginsPanel(const PluginRegistry& plugins, QWidget* parent = nullptr);
  void rebuild();
  // Wide enough for every name whole and the start of the descriptions beside them, so the
  // dock opens readable.
  QSize sizeHint() const override;

 private:
  const PluginRegistry& plugins_;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_PLUGINS_PANEL_HPP
