#include "commands.hpp"

namespace live::studio {

AddTasksCommand::AddTasksCommand(Document& document, std::vector<TaskSpec> tasks,
                                 const QString& text, std::vector<OrderResult::Kill> kills,
                                 std::string order)
    : QUndoCommand(text),
      document_(document),
      tasks_(std::move(tasks)),
      kills_(std::move(kills)),
      order_(std::move(order)) {}

void AddTasksCommand::redo() {
  killed_before_.clear();
  for (const OrderResult::Kill& kill : kills_) {
    const int index = document_.index_of(kill.task_id);
    if (index < 0) continue;
    TaskSpec spec = document_.tasks()[static_cast<size_t>(index)];
    if (!(kill.time < spec.kill_at)) continue;
    killed_before_.emplace_back(static_cast<size_t>(index), spec);
    spec.kill_at = kill.time;
    document_.replace_task(static_cast<size_t>(index), std::move(spec));
  }
  first_ = document_.tasks().size();
  for (size_t i = 0; i < tasks_.size(); ++i) {
    // Marked first: the views the insertion refreshes then know the task is an order's.
    if (!order_.empty()) document_.set_order_of(tasks_[i].id, order_);
    document_.insert_task(first_ + i, tasks_[i]);
  }
}

void AddTasksCommand::undo() {
  for (size_t i = tasks_.size(); i > 0; --i) {
    document_.remove_task(first_ + i - 1);
    if (!order_.empty()) document_.forget_order_of(tasks_[i - 1].id);
  }
  for (auto it = killed_before_.rbegin(); it != killed_before_.rend(); ++it)
    document_.replace_task(it->first, it->second);
}

RemoveTaskCommand::RemoveTaskCommand(Document& document, size_t index)
    : QUndoCommand(
          QStringLiteral("Remove task %1").arg(QString::fromStdString(document.tasks()[index].id))),
      document_(document),
      index_(index),
      removed_(document.tasks()[index]) {}

void RemoveTaskCommand::redo() {
  document_.remove_task(index_);
}

void RemoveTaskCommand::undo() {
  document_.insert_task(index_, removed_);
}

EditTaskCommand::EditTaskCommand(Document& document, size_t index, TaskSpec after,
                                 const QString& text)
    : QUndoCommand(text),
      document_(document),
      index_(index),
      before_(document.tasks()[index]),
      after_(std::move(after)) {}

void EditTaskCommand::redo() {
  document_.replace_task(index_, after_);
}

void EditTaskCommand::undo() {
  document_.replace_task(index_, before_);
}

AddRecordCommand::AddRecordCommand(Document& document, TaskFile::Record record)
    : QUndoCommand(QStringLiteral("Record %1").arg(QString::fromStdString(record.spec.clip))),
      document_(document),
      record_(std::move(record)) {}

void AddRecordCommand::redo() {
  index_ = document_.task_file().records.size();
  document_.insert_record(index_, record_);
}

void AddRecordCommand::undo() {
  document_.remove_record(index_);
}

}  // namespace live::studio
