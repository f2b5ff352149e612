// The order box: an order for the decision unit ("walk to the red box"), the unit (script
// language) that splits it into tasks, and what came back.
#ifndef LIVE_STUDIO_ORDER_BOX_HPP
#define LIVE_STUDIO_ORDER_BOX_HPP

#include <QWidget>

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;

namespace live::studio {

class Document;

class OrderBox : public QWidget {
  Q_OBJECT

 public:
  explicit OrderBox(const Document& document, QWidget* parent = nullptr);

  QLineEdit* order_line() const { return order_; }
  QComboBox* unit_box() const { return unit_; }
  QString unit() const;
  void set_result(const QString& text, bool error);
  QString result() const;

 signals:
  void order_requested(const QString& unit, const QString& order);

 private:
  QComboBox* unit_ = nullptr;
  QLineEdit* order_ = nullptr;
  QPushButton* send_ = nullptr;
  QLabel* result_ = nullptr;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_ORDER_BOX_HPP
