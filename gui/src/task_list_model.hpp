// The document's tasks as a table (id, generator, bones, start, end, priority, state), for the
// task list dock and for tests.
#ifndef LIVE_STUDIO_TASK_LIST_MODEL_HPP
#define LIVE_STUDIO_TASK_LIST_MODEL_HPP

#include <QAbstractTableModel>

#include <vector>

#include "document.hpp"

namespace live::studio {

// Seconds as people read them: to the millisecond, without trailing zeros ("0.533 s", "2 s").
QString format_seconds(double seconds);

class TaskListModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { kId, kMcm, kBones, kStart, kEnd, kPriority, kState, kColumnCount };

  explicit TaskListModel(Document& document, QObject* parent = nullptr);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  // The display role holds text ("0.533 s", "open"); Qt::UserRole the start's and end's seconds.
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

 private:
  Document& document_;
  int rows_ = 0;
  std::vector<live_task_state> states_;  // as last shown
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_TASK_LIST_MODEL_HPP
