// The undo commands: every edit of the document goes through one, so each can be undone.
#ifndef LIVE_STUDIO_COMMANDS_HPP
#define LIVE_STUDIO_COMMANDS_HPP

#include <QUndoCommand>

#include <vector>

#include "document.hpp"

namespace live::studio {

// Adds tasks at the end of the list (one from the editor, several from an order), and applies
// the kills an order sent to tasks already there (as their kill_at, so that they replay). The
// tasks of an order (`order` not empty) are marked as the order's (Document::order_of).
class AddTasksCommand : public QUndoCommand {
 public:
  AddTasksCommand(Document& document, std::vector<TaskSpec> tasks, const QString& text,
                  std::vector<OrderResult::Kill> kills = {}, std::string order = {});
  void redo() override;
  void undo() override;

 private:
  Document& document_;
  std::vector<TaskSpec> tasks_;
  std::vector<OrderResult::Kill> kills_;
  std::string order_;
  std::vector<std::pair<size_t, TaskSpec>> killed_before_;  // index, spec before the kill
  size_t first_ = 0;
};

class RemoveTaskCommand : public QUndoCommand {
 public:
  RemoveTaskCommand(Document& document, size_t index);
  void redo() override;
  void undo() override;

 private:
  Document& document_;
  size_t index_;
  TaskSpec removed_;
};

// Any change of one task: an edit in the editor, a bar dragged on the timeline, a kill.
class EditTaskCommand : public QUndoCommand {
 public:
  EditTaskCommand(Document& document, size_t index, TaskSpec after, const QString& text);
  void redo() override;
  void undo() override;

 private:
  Document& document_;
  size_t index_;
  TaskSpec before_, after_;
};

class AddRecordCommand : public QUndoCommand {
 public:
  AddRecordCommand(Document& document, TaskFile::Record record);
  void redo() override;
  void undo() override;

 private:
  Document& document_;
  TaskFile::Record record_;
  size_t index_ = 0;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_COMMANDS_HPP
