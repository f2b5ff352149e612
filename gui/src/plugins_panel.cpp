#include "plugins_panel.hpp"

#include <QHeaderView>
#include <QStyle>
#include <QTreeWidgetItemIterator>

#include <algorithm>

namespace live::studio {

PluginsPanel::PluginsPanel(const PluginRegistry& plugins, QWidget* parent)
    : QTreeWidget(parent), plugins_(plugins) {
  setHeaderLabels({"Plugin", "Detail"});
  header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  rebuild();
}

QSize PluginsPanel::sizeHint() const {
  constexpr int kDetailCharacters = 28;
  int names = 0;
  for (QTreeWidgetItemIterator it(const_cast<PluginsPanel*>(this)); *it; ++it) {
    int depth = 1;  // root items are indented by their decoration
    for (QTreeWidgetItem* up = (*it)->parent(); up != nullptr; up = up->parent())
      ++depth;
    names =
        std::max(names, depth * indentation() + fontMetrics().horizontalAdvance((*it)->text(0)));
  }
  const int details = fontMetrics().horizontalAdvance(QString(kDetailCharacters, 'n'));
  const int scrollbar = style()->pixelMetric(QStyle::PM_ScrollBarExtent);
  return {names + 16 + details + scrollbar + 2 * frameWidth(), QTreeWidget::sizeHint().height()};
}

void PluginsPanel::rebuild() {
  clear();
  auto* loaded = new QTreeWidgetItem(this, {QString("Loaded (%1)").arg(plugins_.loaded().size())});
  for (const LoadedPlugin& plugin : plugins_.loaded()) {
    const live_plugin_descriptor* d = plugin.descriptor;
    auto* item = new QTreeWidgetItem(loaded, {QString::fromUtf8(d != nullptr ? d->id : "?"),
                                              QString::fromStdString(plugin.file.string())});
    item->setToolTip(1, QString::fromStdString(plugin.file.string()));
    for (const live_mcm_descriptor* mcm : plugin.mcms) {
      auto* m = new QTreeWidgetItem(
          item, {QString("MCM %1").arg(mcm->id), QString::fromUtf8(mcm->description)});
      for (uint32_t p = 0; p < mcm->param_count; ++p)
        new QTreeWidgetItem(m, {QString::fromUtf8(mcm->params[p].id),
                                QString::fromUtf8(mcm->params[p].description)});
    }
    for (const live_decision_descriptor* unit : plugin.decision_units)
      new QTreeWidgetItem(
          item, {QString("decision unit %1").arg(unit->id), QString::fromUtf8(unit->description)});
    if (plugin.device_factory != nullptr) new QTreeWidgetItem(item, {"input devices"});
  }
  auto* skipped =
      new QTreeWidgetItem(this, {QString("Skipped (%1)").arg(plugins_.skipped().size())});
  for (const SkippedPlugin& plugin : plugins_.skipped()) {
    auto* item =
        new QTreeWidgetItem(skipped, {QString::fromStdString(plugin.file.filename().string()),
                                      QString::fromStdString(plugin.reason)});
    item->setToolTip(1, QString::fromStdString(plugin.file.string() + ": " + plugin.reason));
  }
  // The folders in the detail column, so that a long path does not widen the names.
  auto* searched = new QTreeWidgetItem(this, {"Searched"});
  int order = 0;
  for (const auto& path : plugins_.searched()) {
    auto* item = new QTreeWidgetItem(
        searched, {QString("folder %1").arg(++order), QString::fromStdString(path.string())});
    item->setToolTip(1, QString::fromStdString(path.string()));
  }
  loaded->setExpanded(true);
  skipped->setExpanded(true);
}

}  // namespace live::studio
