#include "order_box.hpp"

#include <QButtonGroup>
#include <QComboBox>
#include <QCompleter>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QRadioButton>
#include <QStringListModel>
#include <QVBoxLayout>

namespace live::studio {

namespace {

constexpr const char* kObjectSlot = "<object>";

}  // namespace

OrderBox::OrderBox(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  unit_ = new QComboBox(this);
  unit_->setObjectName("order_unit");
  unit_->setToolTip("The decision unit: the script language that turns orders into tasks");
  for (const std::string& unit : document.decision_units())
    unit_->addItem(QString::fromStdString(unit));
  order_ = new QLineEdit(this);
  order_->setObjectName("order_line");
  order_->setPlaceholderText("walk to the red box");
  order_->setClearButtonEnabled(true);
  send_ = new QPushButton("Send", this);
  send_->setObjectName("order_send");
  row->addWidget(unit_);
  row->addWidget(order_, 1);
  row->addWidget(send_);
  layout->addLayout(row);
  result_ = new QLabel(this);
  result_->setObjectName("order_result");
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(result_);

  // The choice for an order that comes while earlier orders' tasks still run: stacking both
  // (the old behaviour) sent the figure walking twice.
  earlier_ = new QLabel(this);
  earlier_->setObjectName("order_earlier");
  earlier_->setWordWrap(true);
  layout->addWidget(earlier_);
  auto* choice = new QHBoxLayout;
  after_ = new QRadioButton("Queue after them", this);
  after_->setObjectName("order_after_earlier");
  after_->setToolTip("The order starts when the earlier orders' tasks with an end are over");
  replace_ = new QRadioButton("Replace them", this);
  replace_->setObjectName("order_replace_earlier");
  replace_->setToolTip(
      "The earlier orders' tasks are killed now (they fade out) and the order "
      "starts now");
  auto* group = new QButtonGroup(this);
  group->addButton(after_);
  group->addButton(replace_);
  after_->setChecked(true);
  choice->addWidget(after_);
  choice->addWidget(replace_);
  choice->addStretch();
  layout->addLayout(choice);

  // What can be asked: the unit's orders and the scene's objects, side by side.
  auto* lists = new QGridLayout;
  lists->addWidget(new QLabel("Orders it understands", this), 0, 0);
  lists->addWidget(new QLabel("Objects in the scene", this), 0, 1);
  orders_ = new QListWidget(this);
  orders_->setObjectName("order_patterns");
  orders_->setToolTip("Double-click to write the order");
  objects_ = new QListWidget(this);
  objects_->setObjectName("order_objects");
  objects_->setToolTip("Double-click to name the object in the order");
  lists->addWidget(orders_, 1, 0);
  lists->addWidget(objects_, 1, 1);
  layout->addLayout(lists, 1);

  auto send = [this] {
    if (!order_->text().trimmed().isEmpty()) emit order_requested(unit(), order_->text());
  };
  connect(send_, &QPushButton::clicked, this, send);
  connect(order_, &QLineEdit::returnPressed, this, send);
  connect(unit_, &QComboBox::currentIndexChanged, this, &OrderBox::refresh_lists);
  connect(orders_, &QListWidget::itemDoubleClicked, this,
          [this](QListWidgetItem* item) { insert_order(item->text()); });
  connect(objects_, &QListWidget::itemDoubleClicked, this,
          [this](QListWidgetItem* item) { insert_object(item->text()); });
  connect(&document_, &Document::scene_changed, this, &OrderBox::refresh_lists);
  connect(&document_, &Document::order_scripts_changed, this, &OrderBox::refresh_lists);
  connect(&document_, &Document::tasks_changed, this, &OrderBox::refresh_earlier);
  connect(&document_, &Document::time_changed, this, &OrderBox::refresh_earlier);
  if (unit_->count() == 0) {
    set_result("No decision unit was loaded (see Plugins).", true);
    send_->setEnabled(false);
  }
  refresh_lists();
  refresh_earlier();
}

QString OrderBox::unit() const {
  return unit_->currentText();
}

void OrderBox::set_result(const QString& text, bool error) {
  result_->setText(text);
  result_->setStyleSheet(error ? "color: #b00020" : "color: #1b5e20");
}

QString OrderBox::result() const {
  return result_->text();
}

OrderPlacement OrderBox::placement() const {
  return replace_->isChecked() ? OrderPlacement::replace_earlier : OrderPlacement::after_earlier;
}

void OrderBox::set_placement(OrderPlacement placement) {
  (placement == OrderPlacement::replace_earlier ? replace_ : after_)->setChecked(true);
}

QStringList OrderBox::completions() const {
  return completions_;
}

void OrderBox::refresh_lists() {
  orders_->clear();
  objects_->clear();
  QStringList patterns;
  if (unit_->count() > 0) {
    auto listed = document_.order_patterns(unit().toStdString());
    if (listed) {
      for (const std::string& pattern : listed.value())
        patterns << QString::fromStdString(pattern);
    } else {
      set_result(QString::fromStdString(listed.error().message), true);
    }
  }
  QStringList objects;
  for (const SceneObject& object : document_.scene().objects)
    objects << QString::fromStdString(object.name);
  orders_->addItems(patterns);
  objects_->addItems(objects);
  // Every order with every object, with and without "the": typing any start of one completes
  // it inline (no popup to cover the panel or take the click on Send).
  completions_.clear();
  for (const QString& pattern : patterns) {
    if (!pattern.contains(kObjectSlot)) {
      completions_ << pattern;
      continue;
    }
    for (const QString& object : objects) {
      completions_ << QString(pattern).replace(kObjectSlot, "the " + object);
      completions_ << QString(pattern).replace(kObjectSlot, object);
    }
  }
  completions_.sort(Qt::CaseInsensitive);
  completions_.removeDuplicates();
  auto* completer = new QCompleter(order_);
  completer->setModel(new QStringListModel(completions_, completer));
  completer->setModelSorting(QCompleter::CaseInsensitivelySortedModel);
  completer->setCaseSensitivity(Qt::CaseInsensitive);
  completer->setCompletionMode(QCompleter::InlineCompletion);
  order_->setCompleter(completer);  // the line edit deletes the one it had
}

void OrderBox::refresh_earlier() {
  const std::vector<size_t> earlier = document_.unfinished_order_tasks();
  QStringList ids;
  for (size_t index : earlier)
    ids << QString::fromStdString(document_.tasks()[index].id);
  const QString text =
      ids.isEmpty() ? QString("No earlier order is running: a new one starts now.")
                    : QString("Earlier orders still run (%1). A new order:").arg(ids.join(", "));
  if (earlier_->text() != text) earlier_->setText(text);
  after_->setEnabled(!ids.isEmpty());
  replace_->setEnabled(!ids.isEmpty());
}

void OrderBox::insert_order(const QString& pattern) {
  order_->setText(pattern);
  const int slot = static_cast<int>(pattern.indexOf(kObjectSlot));
  if (slot >= 0) order_->setSelection(slot, static_cast<int>(qstrlen(kObjectSlot)));
  order_->setFocus();
}

void OrderBox::insert_object(const QString& name) {
  QString text = order_->text();
  const int slot = static_cast<int>(text.indexOf(kObjectSlot));
  if (slot >= 0) {
    text.replace(slot, static_cast<int>(qstrlen(kObjectSlot)), "the " + name);
  } else {
    text = text.trimmed().isEmpty() ? "walk to the " + name : text.trimmed() + " the " + name;
  }
  order_->setText(text);
  order_->setFocus();
}

}  // namespace live::studio
