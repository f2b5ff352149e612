#include "task_list_model.hpp"

#include <QBrush>

#include <cmath>

#include "timeline_widget.hpp"

namespace live::studio {

QString format_seconds(double seconds) {
  QString text = QString::number(seconds, 'f', 3);
  while (text.endsWith('0'))
    text.chop(1);
  if (text.endsWith('.')) text.chop(1);
  if (text == "-0") text = "0";
  return text + " s";
}

TaskListModel::TaskListModel(Document& document, QObject* parent)
    : QAbstractTableModel(parent), document_(document) {
  rows_ = static_cast<int>(document_.tasks().size());
  connect(&document_, &Document::tasks_changed, this, [this] {
    beginResetModel();
    rows_ = static_cast<int>(document_.tasks().size());
    endResetModel();
  });
  // Only the rows whose state changed repaint: a table redrawn every frame costs the window a
  // whole composition.
  connect(&document_, &Document::time_changed, this, [this] {
    states_.resize(static_cast<size_t>(rows_), LIVE_TASK_WAIT);
    for (int row = 0; row < rows_; ++row) {
      const live_task_state state = document_.task_state(static_cast<size_t>(row));
      if (states_[static_cast<size_t>(row)] == state) continue;
      states_[static_cast<size_t>(row)] = state;
      emit dataChanged(index(row, kState), index(row, kState));
    }
  });
}

int TaskListModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : rows_;
}

int TaskListModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant TaskListModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rows_) return {};
  const size_t row = static_cast<size_t>(index.row());
  const TaskSpec& spec = document_.tasks()[row];
  const bool refused = !document_.task_ref(row).has_value();
  if (role == Qt::ToolTipRole && refused)
    return QString::fromStdString(document_.task_refusal(row));
  if (role == Qt::BackgroundRole && index.column() == kState && !refused)
    return QBrush(TimelineWidget::state_color(document_.task_state(row)));
  if (role == Qt::UserRole && index.column() == kStart) return spec.start;
  if (role == Qt::UserRole && index.column() == kEnd) return spec.end;
  if (role == Qt::TextAlignmentRole && (index.column() == kStart || index.column() == kEnd))
    return QVariant(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case kId:
      return QString::fromStdString(spec.id);
    case kMcm:
      return QString::fromStdString(spec.mcm);
    case kBones: {
      QStringList bones;
      for (const std::string& bone : spec.bones)
        bones << QString::fromStdString(bone);
      return bones.join(", ");
    }
    case kStart:
      return format_seconds(spec.start);
    case kEnd:
      return std::isfinite(spec.end) ? format_seconds(spec.end) : QString("open");
    case kPriority:
      return QString(priority_name(spec.priority));
    case kState:
      return refused ? QString("refused") : QString(task_state_name(document_.task_state(row)));
  }
  return {};
}

QVariant TaskListModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole || orientation != Qt::Horizontal) return {};
  static const char* names[] = {"Id", "Generator", "Bones", "Start", "End", "Priority", "State"};
  return section >= 0 && section < kColumnCount ? QVariant(names[section]) : QVariant();
}

}  // namespace live::studio
