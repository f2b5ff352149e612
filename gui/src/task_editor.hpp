// The task editor: the MCM (from the loaded plugins), the bones (names or groups; the scene
// tree's bone with one click), start, end, priority, weight function with a plot of its curve,
// fades, a planned kill, and the MCM's parameters (ParamEditor).
#ifndef LIVE_STUDIO_TASK_EDITOR_HPP
#define LIVE_STUDIO_TASK_EDITOR_HPP

#include <QWidget>

#include "document.hpp"
#include "param_editor.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QScrollArea;
class QToolButton;

namespace live::studio {

// The weight function times the fades over the task's time.
class WeightPlot : public QWidget {
 public:
  explicit WeightPlot(QWidget* parent = nullptr) : QWidget(parent) { setMinimumHeight(60); }
  void set_task(const TaskSpec& spec) {
    spec_ = spec;
    update();
  }
  const TaskSpec& task() const { return spec_; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  TaskSpec spec_;
};

class TaskEditor : public QWidget {
  Q_OBJECT

 public:
  explicit TaskEditor(Document& document, QWidget* parent = nullptr);

  // Shows the task `index` of the document, or a new task's defaults for -1.
  void show_task(int index);
  int task_index() const { return index_; }
  // The task in the form; false (and `error` set) when a field does not parse.
  bool read(TaskSpec& spec, QString* error) const;
  // Fills the form (for a new task, or for tests).
  void set_spec(const TaskSpec& spec);
  void set_bones_text(const QString& text);

  QComboBox* mcm_box() const { return mcm_; }
  ParamEditor* params() const { return params_; }
  WeightPlot* plot() const { return plot_; }
  void set_message(const QString& text, bool error);

 signals:
  void apply_requested(int index, const live::TaskSpec& spec);
  void add_requested(const live::TaskSpec& spec);
  void kill_requested(int index);
  void remove_requested(int index);

 private:
  void mcm_changed();
  void refresh_plot();
  void refresh_context();
  // After any change of the list (an undo, a redo, a drag, an order): the task shown again when
  // the document's copy is no longer what the form was filled from, so Apply never re-applies
  // an edit that was undone. A form whose task did not change keeps what the user typed.
  void follow_document();
  // The scroll area as wide as the form's narrowest layout, so the dock never cuts it.
  void fit_width();

  Document& document_;
  int index_ = -1;
  QScrollArea* scroll_ = nullptr;
  TaskSpec shown_;  // the task the form was filled from
  QLineEdit* id_ = nullptr;
  QComboBox* mcm_ = nullptr;
  QComboBox* character_ = nullptr;
  QLineEdit* bones_ = nullptr;
  QToolButton* bones_picker_ = nullptr;
  QDoubleSpinBox* start_ = nullptr;
  QDoubleSpinBox* end_ = nullptr;
  QCheckBox* open_end_ = nullptr;
  QComboBox* priority_ = nullptr;
  QComboBox* shape_ = nullptr;
  QDoubleSpinBox* weight_ = nullptr;
  QLineEdit* keys_ = nullptr;
  QDoubleSpinBox* fade_in_ = nullptr;
  QDoubleSpinBox* fade_out_ = nullptr;
  QDoubleSpinBox* kill_at_ = nullptr;
  QCheckBox* kill_planned_ = nullptr;
  WeightPlot* plot_ = nullptr;
  ParamEditor* params_ = nullptr;
  QLabel* message_ = nullptr;
  QPushButton* apply_ = nullptr;
  QPushButton* kill_ = nullptr;
  QPushButton* remove_ = nullptr;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_TASK_EDITOR_HPP
