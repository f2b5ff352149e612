#include "task_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QCompleter>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QScrollArea>
#include <QStringListModel>
#include <QStyle>
#include <QToolButton>
#include <QVBoxLayout>

#include <cmath>

#include "live/host/scheduler.hpp"
#include "task_file_writer.hpp"

namespace live::studio {

namespace {

constexpr double kMaxTime = 1e6;  // as task files

QDoubleSpinBox* seconds_box(QWidget* parent) {
  auto* box = new QDoubleSpinBox(parent);
  box->setRange(0.0, kMaxTime);
  box->setDecimals(3);
  box->setSingleStep(0.5);
  box->setSuffix(" s");
  return box;
}

// Completes the last name of a comma-separated list ("LeftArm, Righ" offers "RightArm"), inline:
// the rest of the name is written in, selected, and typing goes on over it. A popup would cover
// the fields below and take the next click to close itself.
class NameListCompleter : public QCompleter {
 public:
  NameListCompleter(QStringList names, QObject* parent) : QCompleter(parent) {
    // Sorted, so that the first name completed is the alphabetical one, as the user reads it.
    names.sort(Qt::CaseInsensitive);
    setModel(new QStringListModel(names, this));
    setModelSorting(QCompleter::CaseInsensitivelySortedModel);
    setCaseSensitivity(Qt::CaseInsensitive);
    setCompletionMode(QCompleter::InlineCompletion);
  }

  QStringList splitPath(const QString& path) const override {
    return {path.mid(last_item_start(path))};
  }

  QString pathFromIndex(const QModelIndex& index) const override {
    // The names before the last, as typed (the prefix is the line's whole text), and the
    // completed last one.
    const QString typed = completionPrefix();
    return typed.left(last_item_start(typed)) + QCompleter::pathFromIndex(index);
  }

 private:
  static int last_item_start(const QString& text) {
    int start = static_cast<int>(text.lastIndexOf(',')) + 1;
    while (start < text.size() && text[start].isSpace())
      ++start;
    return start;
  }
};

}  // namespace

void WeightPlot::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(250, 250, 250));
  painter.setPen(QColor(200, 200, 200));
  painter.drawRect(rect().adjusted(0, 0, -1, -1));
  const TaskSpec& spec = spec_;
  // An open end shows ten seconds.
  const double end = std::isfinite(spec.end) ? spec.end : spec.start + 10.0;
  double stop = spec.end;
  if (std::isfinite(spec.kill_at)) stop = std::min(stop, spec.kill_at + spec.fade_out);
  const int samples = std::max(8, width() / 2);
  std::vector<double> weights(static_cast<size_t>(samples) + 1);
  double top = 1e-9;
  for (int k = 0; k <= samples; ++k) {
    const double t = spec.start + (end - spec.start) * k / samples;
    weights[static_cast<size_t>(k)] = spec.weight.evaluate(normalised_time(spec, t)) *
                                      fade_factor(t, spec.start, stop, spec.fade_in, spec.fade_out);
    top = std::max(top, weights[static_cast<size_t>(k)]);
  }
  QPainterPath path;
  for (int k = 0; k <= samples; ++k) {
    const QPointF p(4 + (width() - 8.0) * k / samples,
                    height() - 4 - (height() - 16.0) * weights[static_cast<size_t>(k)] / top);
    if (k == 0)
      path.moveTo(p);
    else
      path.lineTo(p);
  }
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(QPen(QColor(30, 60, 160), 2));
  painter.drawPath(path);
  painter.setPen(Qt::darkGray);
  painter.drawText(QPointF(6, 12), QString("max %1").arg(top, 0, 'g', 3));
}

TaskEditor::TaskEditor(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* outer = new QVBoxLayout(this);
  scroll_ = new QScrollArea(this);
  QScrollArea* scroll = scroll_;
  scroll->setWidgetResizable(true);
  // Up and down only: the form narrows to the dock (compact fields, long rows wrapped), and the
  // dock cannot get narrower than the form (fit_width), so no label is ever cut.
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* inner = new QWidget(scroll);
  auto* form = new QFormLayout(inner);
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  scroll->setWidget(inner);
  outer->addWidget(scroll);

  id_ = new QLineEdit(inner);
  id_->setObjectName("task_id");
  form->addRow("Id", id_);
  mcm_ = new QComboBox(inner);
  mcm_->setObjectName("task_mcm");
  for (const LoadedPlugin& plugin : document_.plugins().loaded())
    for (const live_mcm_descriptor* mcm : plugin.mcms)
      mcm_->addItem(QString::fromUtf8(mcm->name) + " (" + mcm->id + ")", QString(mcm->id));
  form->addRow("Generator", mcm_);
  character_ = new QComboBox(inner);
  form->addRow("Character", character_);
  bones_ = new QLineEdit(inner);
  bones_->setObjectName("task_bones");
  bones_->setPlaceholderText("bones or groups, comma separated");
  bones_picker_ = new QToolButton(inner);
  bones_picker_->setObjectName("task_bones_picker");
  bones_picker_->setText("Add");
  bones_picker_->setToolTip("Add a bone or group of the character");
  bones_picker_->setPopupMode(QToolButton::InstantPopup);
  bones_picker_->setMenu(new QMenu(bones_picker_));
  connect(bones_picker_->menu(), &QMenu::triggered, this, [this](QAction* action) {
    const QString current = bones_->text().trimmed();
    bones_->setText(current.isEmpty() || current.endsWith(',') ? current + action->text()
                                                               : current + ", " + action->text());
  });
  auto* bones_row = new QHBoxLayout;
  bones_row->addWidget(bones_, 1);
  bones_row->addWidget(bones_picker_);
  form->addRow("Bones", bones_row);
  start_ = seconds_box(inner);
  start_->setObjectName("task_start");
  form->addRow("Start", start_);
  auto* end_row = new QHBoxLayout;
  end_ = seconds_box(inner);
  end_->setObjectName("task_end");
  open_end_ = new QCheckBox("open", inner);
  end_row->addWidget(end_);
  end_row->addWidget(open_end_);
  form->addRow("End", end_row);
  priority_ = new QComboBox(inner);
  priority_->addItems({"base", "low", "medium", "high"});
  priority_->setObjectName("task_priority");
  form->addRow("Priority", priority_);
  shape_ = new QComboBox(inner);
  for (live_weight_shape shape : {LIVE_WEIGHT_CONSTANT, LIVE_WEIGHT_RISE, LIVE_WEIGHT_EASE_IN,
                                  LIVE_WEIGHT_BELL, LIVE_WEIGHT_KEYS})
    shape_->addItem(weight_shape_name(shape), static_cast<int>(shape));
  form->addRow("Weight", shape_);
  weight_ = new QDoubleSpinBox(inner);
  weight_->setRange(0.0, 1e6);
  weight_->setDecimals(3);
  weight_->setValue(1.0);
  form->addRow("Weight scale", weight_);
  keys_ = new QLineEdit(inner);
  keys_->setPlaceholderText("[[u, w], ...] for keys");
  form->addRow("Weight keys", keys_);
  plot_ = new WeightPlot(inner);
  form->addRow(plot_);
  fade_in_ = seconds_box(inner);
  form->addRow("Fade in", fade_in_);
  fade_out_ = seconds_box(inner);
  form->addRow("Fade out", fade_out_);
  auto* kill_row = new QHBoxLayout;
  kill_at_ = seconds_box(inner);
  kill_planned_ = new QCheckBox("planned", inner);
  kill_row->addWidget(kill_at_);
  kill_row->addWidget(kill_planned_);
  form->addRow("Kill at", kill_row);
  params_ = new ParamEditor(inner);
  form->addRow(new QLabel("<b>Parameters</b>", inner));
  form->addRow(params_);

  message_ = new QLabel(this);
  message_->setWordWrap(true);
  message_->setObjectName("task_message");
  outer->addWidget(message_);
  auto* buttons = new QHBoxLayout;
  apply_ = new QPushButton("Apply", this);
  auto* add = new QPushButton("Add as new", this);
  kill_ = new QPushButton("Kill now", this);
  remove_ = new QPushButton("Remove", this);
  for (QPushButton* button : {apply_, add, kill_, remove_})
    buttons->addWidget(button);
  outer->addLayout(buttons);

  for (QWidget* field :
       std::initializer_list<QWidget*>{mcm_, character_, priority_, shape_, start_, end_, weight_,
                                       fade_in_, fade_out_, kill_at_})
    make_compact(field);
  connect(mcm_, &QComboBox::currentIndexChanged, this, &TaskEditor::mcm_changed);
  connect(character_, &QComboBox::currentIndexChanged, this, &TaskEditor::refresh_context);
  for (QDoubleSpinBox* box : {start_, end_, weight_, fade_in_, fade_out_, kill_at_})
    connect(box, &QDoubleSpinBox::valueChanged, this, &TaskEditor::refresh_plot);
  for (QCheckBox* box : {open_end_, kill_planned_})
    connect(box, &QCheckBox::toggled, this, &TaskEditor::refresh_plot);
  connect(shape_, &QComboBox::currentIndexChanged, this, &TaskEditor::refresh_plot);
  connect(keys_, &QLineEdit::textEdited, this, &TaskEditor::refresh_plot);
  connect(open_end_, &QCheckBox::toggled, end_, &QWidget::setDisabled);
  connect(kill_planned_, &QCheckBox::toggled, kill_at_, &QWidget::setEnabled);
  auto read_and = [this](auto&& then) {
    TaskSpec spec;
    QString error;
    if (!read(spec, &error)) {
      set_message(error, true);
      return;
    }
    then(spec);
  };
  connect(apply_, &QPushButton::clicked, this, [this, read_and] {
    if (index_ < 0) {
      read_and([this](const TaskSpec& spec) { emit add_requested(spec); });
      return;
    }
    read_and([this](const TaskSpec& spec) { emit apply_requested(index_, spec); });
  });
  connect(add, &QPushButton::clicked, this, [this, read_and] {
    read_and([this](const TaskSpec& spec) { emit add_requested(spec); });
  });
  connect(kill_, &QPushButton::clicked, this, [this] {
    if (index_ >= 0) emit kill_requested(index_);
  });
  connect(remove_, &QPushButton::clicked, this, [this] {
    if (index_ >= 0) emit remove_requested(index_);
  });
  connect(&document_, &Document::scene_changed, this, [this] { show_task(-1); });
  connect(&document_, &Document::tasks_changed, this, &TaskEditor::follow_document);
  show_task(-1);
}

void TaskEditor::follow_document() {
  if (index_ < 0) return;
  if (static_cast<size_t>(index_) >= document_.tasks().size()) {
    show_task(-1);
    return;
  }
  if (!same_task(document_.tasks()[static_cast<size_t>(index_)], shown_, document_.plugins()))
    show_task(index_);
}

void TaskEditor::set_message(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? "color: #b00020" : "color: #1b5e20");
}

void TaskEditor::refresh_context() {
  const ParamContext context =
      param_context(document_.scene(), std::max(0, character_->currentIndex()));
  // The line edit deletes the completer it had, its child.
  bones_->setCompleter(new NameListCompleter(context.bones, bones_));
  // The same names in a menu, for a user who does not know them yet.
  QMenu* menu = bones_picker_->menu();
  menu->clear();
  const Scene& scene = document_.scene();
  const int character = std::max(0, character_->currentIndex());
  if (static_cast<size_t>(character) < scene.characters.size()) {
    const Skeleton& skeleton = *scene.characters[static_cast<size_t>(character)].skeleton;
    QMenu* groups = menu->addMenu("Groups");
    for (const BoneGroup& group : skeleton.groups())
      groups->addAction(QString::fromStdString(group.name));
    menu->addSeparator();
    for (uint32_t b = 0; b < skeleton.bone_count(); ++b)
      menu->addAction(QString::fromStdString(skeleton.bone_name(b)));
  }
}

void TaskEditor::mcm_changed() {
  const PluginRegistry::McmRef ref =
      document_.plugins().find_mcm(mcm_->currentData().toString().toStdString());
  params_->set_descriptor(
      ref.descriptor, param_context(document_.scene(), std::max(0, character_->currentIndex())));
  fit_width();
  refresh_plot();
}

void TaskEditor::fit_width() {
  QWidget* inner = scroll_->widget();
  inner->layout()->activate();
  const int scrollbar = scroll_->style()->pixelMetric(QStyle::PM_ScrollBarExtent);
  scroll_->setMinimumWidth(inner->minimumSizeHint().width() + scrollbar +
                           2 * scroll_->frameWidth());
}

void TaskEditor::refresh_plot() {
  TaskSpec spec;
  if (read(spec, nullptr)) plot_->set_task(spec);
}

void TaskEditor::set_bones_text(const QString& text) {
  bones_->setText(text);
}

void TaskEditor::set_spec(const TaskSpec& spec) {
  id_->setText(QString::fromStdString(spec.id));
  const int mcm = mcm_->findData(QString::fromStdString(spec.mcm));
  {
    const QSignalBlocker block(mcm_);
    mcm_->setCurrentIndex(mcm);
  }
  character_->setCurrentIndex(
      spec.character.empty() ? 0 : std::max(0, document_.scene().character_index(spec.character)));
  mcm_changed();
  QStringList bones;
  for (const std::string& bone : spec.bones)
    bones << QString::fromStdString(bone);
  bones_->setText(bones.join(", "));
  start_->setValue(spec.start);
  open_end_->setChecked(!std::isfinite(spec.end));
  end_->setValue(std::isfinite(spec.end) ? spec.end : spec.start + 10.0);
  priority_->setCurrentText(priority_name(spec.priority));
  shape_->setCurrentIndex(shape_->findData(static_cast<int>(spec.weight.shape)));
  weight_->setValue(spec.weight.value);
  std::vector<double> keys;
  for (const auto& [u, w] : spec.weight.keys)
    keys.insert(keys.end(), {u, w});
  keys_->setText(keys.empty() ? QString() : format_number_list(keys, 2));
  fade_in_->setValue(spec.fade_in);
  fade_out_->setValue(spec.fade_out);
  kill_planned_->setChecked(std::isfinite(spec.kill_at));
  kill_at_->setEnabled(std::isfinite(spec.kill_at));
  kill_at_->setValue(std::isfinite(spec.kill_at) ? spec.kill_at : 0.0);
  params_->set_values(spec.params);
  refresh_plot();
}

void TaskEditor::show_task(int index) {
  {
    const QSignalBlocker block(character_);
    character_->clear();
    for (const SceneCharacter& c : document_.scene().characters)
      character_->addItem(QString::fromStdString(c.name));
  }
  refresh_context();
  index_ = index >= 0 && static_cast<size_t>(index) < document_.tasks().size() ? index : -1;
  apply_->setText(index_ >= 0 ? "Apply" : "Add");
  kill_->setEnabled(index_ >= 0);
  remove_->setEnabled(index_ >= 0);
  set_message(QString(), false);
  if (index_ >= 0) {
    shown_ = document_.tasks()[static_cast<size_t>(index_)];
    set_spec(shown_);
    const std::string& refusal = document_.task_refusal(static_cast<size_t>(index_));
    if (!refusal.empty()) set_message(QString::fromStdString(refusal), true);
    return;
  }
  TaskSpec fresh;
  fresh.id = document_.unique_id("task");
  fresh.mcm = mcm_->count() > 0 ? mcm_->itemData(0).toString().toStdString() : std::string();
  const int pose = mcm_->findData(QString("pose"));
  if (pose >= 0) fresh.mcm = "pose";
  fresh.start = document_.time();
  fresh.end = fresh.start + 5.0;
  const PluginRegistry::McmRef ref = document_.plugins().find_mcm(fresh.mcm);
  if (ref.descriptor != nullptr) fresh.params = ParamSet::defaults(*ref.descriptor);
  set_spec(fresh);
  bones_->clear();
}

bool TaskEditor::read(TaskSpec& spec, QString* error) const {
  auto fail = [&](const QString& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  spec = TaskSpec();
  spec.id = id_->text().trimmed().toStdString();
  if (spec.id.empty()) return fail("id: expected a name for the task");
  spec.mcm = mcm_->currentData().toString().toStdString();
  if (spec.mcm.empty()) return fail("mcm: no motion generator is loaded");
  if (character_->currentIndex() > 0) spec.character = character_->currentText().toStdString();
  for (const QString& bone : bones_->text().split(',', Qt::SkipEmptyParts))
    if (!bone.trimmed().isEmpty()) spec.bones.push_back(bone.trimmed().toStdString());
  spec.start = start_->value();
  spec.end = open_end_->isChecked() ? kOpenEnd : end_->value();
  if (!(spec.end > spec.start))
    return fail(QString("end: expected an end after the start (%1 s)").arg(spec.start));
  spec.priority =
      parse_priority(priority_->currentText().toStdString()).value_or(LIVE_PRIORITY_LOW);
  spec.weight.shape = static_cast<live_weight_shape>(shape_->currentData().toInt());
  spec.weight.value = weight_->value();
  if (spec.weight.shape == LIVE_WEIGHT_KEYS) {
    std::vector<double> numbers;
    if (!parse_number_list(keys_->text(), numbers) || numbers.empty() || numbers.size() % 2 != 0)
      return fail("weight.keys: expected [u, weight] pairs such as [[0, 0], [1, 2]]");
    for (size_t k = 0; k < numbers.size(); k += 2) {
      if (numbers[k] < 0.0 || numbers[k] > 1.0 || numbers[k + 1] < 0.0 ||
          (k > 0 && !(numbers[k] > spec.weight.keys.back().first)))
        return fail("weight.keys: expected u ascending in [0, 1] and weights >= 0");
      spec.weight.keys.emplace_back(numbers[k], numbers[k + 1]);
    }
  }
  if (spec.weight.needs_end() && !std::isfinite(spec.end))
    return fail(QString("weight.shape: \"%1\" is placed on the task's time, so the task needs an "
                        "end")
                    .arg(weight_shape_name(spec.weight.shape)));
  spec.fade_in = fade_in_->value();
  spec.fade_out = fade_out_->value();
  spec.kill_at = kill_planned_->isChecked() ? kill_at_->value() : kOpenEnd;
  return params_->read(spec.params, error);
}

}  // namespace live::studio
