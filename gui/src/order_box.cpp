#include "order_box.hpp"

#include <QComboBox>
#include <QCompleter>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "document.hpp"

namespace live::studio {

OrderBox::OrderBox(const Document& document, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  unit_ = new QComboBox(this);
  for (const std::string& unit : document.decision_units())
    unit_->addItem(QString::fromStdString(unit));
  order_ = new QLineEdit(this);
  order_->setPlaceholderText("walk to the red box");
  order_->setCompleter(new QCompleter(
      {"walk to the red box", "grasp the red box", "go to the chair and sit down"}, order_));
  send_ = new QPushButton("Send", this);
  row->addWidget(unit_);
  row->addWidget(order_, 1);
  row->addWidget(send_);
  layout->addLayout(row);
  result_ = new QLabel(this);
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(result_);
  layout->addStretch();
  if (unit_->count() == 0) {
    set_result("No decision unit was loaded (see Plugins).", true);
    send_->setEnabled(false);
  }
  auto send = [this] {
    if (!order_->text().trimmed().isEmpty()) emit order_requested(unit(), order_->text());
  };
  connect(send_, &QPushButton::clicked, this, send);
  connect(order_, &QLineEdit::returnPressed, this, send);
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

}  // namespace live::studio
