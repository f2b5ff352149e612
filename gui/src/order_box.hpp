// The order box: an order for the decision unit ("walk to the red box"), the unit (script
// language) that splits it into tasks, and what came back. It lists the orders the unit
// understands (as `live orders` does) and the scene's objects, completes them as they are
// typed, and asks where an order goes while tasks of earlier orders still run.
#ifndef LIVE_STUDIO_ORDER_BOX_HPP
#define LIVE_STUDIO_ORDER_BOX_HPP

#include <QStringList>
#include <QWidget>

#include "document.hpp"

class QComboBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QPushButton;
class QRadioButton;

namespace live::studio {

class OrderBox : public QWidget {
  Q_OBJECT

 public:
  explicit OrderBox(Document& document, QWidget* parent = nullptr);

  QLineEdit* order_line() const { return order_; }
  QComboBox* unit_box() const { return unit_; }
  QListWidget* orders_list() const { return orders_; }
  QListWidget* objects_list() const { return objects_; }
  QString unit() const;
  void set_result(const QString& text, bool error);
  QString result() const;

  // After the earlier orders' tasks (the default) or in their place.
  OrderPlacement placement() const;
  void set_placement(OrderPlacement placement);
  // The phrases the order line completes: each order with each object ("walk to the chair").
  QStringList completions() const;

 signals:
  void order_requested(const QString& unit, const QString& order);

 private:
  // The unit's orders and the scene's objects, again (another unit, scene or script).
  void refresh_lists();
  // Whether earlier orders' tasks still run, and so whether the choice applies now.
  void refresh_earlier();
  // A double-clicked order goes into the line, its <object> selected to be typed over; a
  // double-clicked object takes the place of <object>, or ends the line.
  void insert_order(const QString& pattern);
  void insert_object(const QString& name);

  Document& document_;
  QComboBox* unit_ = nullptr;
  QLineEdit* order_ = nullptr;
  QPushButton* send_ = nullptr;
  QLabel* result_ = nullptr;
  QListWidget* orders_ = nullptr;
  QListWidget* objects_ = nullptr;
  QLabel* earlier_ = nullptr;
  QRadioButton* after_ = nullptr;
  QRadioButton* replace_ = nullptr;
  QStringList completions_;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_ORDER_BOX_HPP
