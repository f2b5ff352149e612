// The Orders panel for a first-time user (issue 24), offscreen: the orders the decision unit
// understands and the scene's objects listed, completed as they are typed, written by a double
// click; and the choice for an order that comes while earlier orders' tasks still run.
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QRadioButton>
#include <QtTest>

#include <cmath>

#include "live/host/orders.hpp"
#include "main_window.hpp"
#include "order_box.hpp"
#include "studio_test.hpp"

using namespace live;
using namespace live::studio;

class TestOrders : public QObject {
  Q_OBJECT

  PluginRegistry plugins_;
  std::unique_ptr<MainWindow> window_;
  QStringList errors_;

  MainWindow& window() { return *window_; }
  Document& doc() { return window_->document(); }
  OrderBox& box() { return *window_->order_box(); }

  static QStringList texts(const QListWidget& list) {
    QStringList out;
    for (int i = 0; i < list.count(); ++i)
      out << list.item(i)->text();
    return out;
  }

  // The order's own tasks, by index, after `before`.
  std::vector<size_t> added_since(size_t before) const {
    std::vector<size_t> added;
    for (size_t i = before; i < window_->document().tasks().size(); ++i)
      added.push_back(i);
    return added;
  }

 private slots:
  void initTestCase() {
    QVERIFY2(test::load_test_plugins(plugins_), "the pose plugin was not found");
    QVERIFY2(plugins_.find_mcm("playback").descriptor != nullptr, "no playback plugin");
  }

  void init() {
    window_ = test::make_window(plugins_, errors_, QMessageBox::Discard);
    // The orders on the embedded scene alone, as `live run --order` does them.
    window_->document().set_task_file(TaskFile{});
    window_->show();
  }

  void cleanup() {
    window_->document().set_modified(false);
    window_.reset();
  }

  // What the unit understands, as `live orders` lists it, and the objects of the scene.
  void the_panel_lists_the_orders_and_the_objects() {
    for (const char* unit : {"livescript", "lua"}) {
      box().unit_box()->setCurrentText(unit);
      Session probe(clone_scene(doc().scene()), plugins_, SessionSettings{});
      auto decision = DecisionUnit::create(probe, plugins_, unit);
      QVERIFY2(decision.ok(), decision.ok() ? "" : decision.error().message.c_str());
      QStringList expected;
      for (const std::string& order : decision.value()->orders())
        expected << QString::fromStdString(order);
      QCOMPARE(texts(*box().orders_list()), expected);
      QVERIFY(expected.contains("walk to <object>"));
      QVERIFY(expected.contains("sit down"));
    }
    QCOMPARE(texts(*box().objects_list()), (QStringList{"stand", "red box", "chair"}));
    // Another scene's objects replace them.
    QTemporaryDir dir;
    const QString scene = dir.filePath("scene.json");
    QFile file(scene);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({ "characters": [ { "name": "bob" } ],
                    "objects": [ { "name": "ball", "shape": "sphere", "size": [0.1, 0.1, 0.1],
                                   "position": [0, 1, 1] } ] })");
    file.close();
    QVERIFY(window().open_scene(scene.toStdString()));
    QCOMPARE(texts(*box().objects_list()), QStringList{"ball"});
    QVERIFY(box().completions().contains("grasp the ball"));
  }

  // Typing any start of an order with an object completes it in the line, without a popup.
  void object_names_complete_as_they_are_typed() {
    QLineEdit& line = *box().order_line();
    QVERIFY(QTest::qWaitForWindowExposed(&window()));
    window().activateWindow();
    line.setFocus();
    // A line edit hears its completer only while it has the focus.
    QTRY_VERIFY(line.hasFocus());
    QTest::keyClicks(&line, "walk to the ch");
    QCOMPARE(QApplication::activePopupWidget(), nullptr);
    QCOMPARE(line.text(), QString("walk to the chair"));
    line.clear();
    QTest::keyClicks(&line, "grasp the r");
    QCOMPARE(line.text(), QString("grasp the red box"));
    line.clear();
    QTest::keyClicks(&line, "sit on c");
    QCOMPARE(line.text(), QString("sit on chair"));
    QVERIFY(box().completions().contains("look at the stand"));
    QVERIFY(box().completions().contains("wave"));

    // A double click writes an order, its object slot selected; an object fills the slot.
    line.clear();
    const auto patterns = box().orders_list()->findItems("grasp <object>", Qt::MatchExactly);
    QCOMPARE(patterns.size(), 1);
    emit box().orders_list()->itemDoubleClicked(patterns.front());
    QCOMPARE(line.text(), QString("grasp <object>"));
    QCOMPARE(line.selectedText(), QString("<object>"));
    const auto objects = box().objects_list()->findItems("red box", Qt::MatchExactly);
    emit box().objects_list()->itemDoubleClicked(objects.front());
    QCOMPARE(line.text(), QString("grasp the red box"));
  }

  // An order sent while an earlier order's walk still runs waits for it, by default: the
  // second walk starts when the first is over, not on top of it.
  void an_order_waits_for_the_earlier_orders_tasks() {
    auto* earlier = box().findChild<QLabel*>("order_earlier");
    auto* after = box().findChild<QRadioButton*>("order_after_earlier");
    QVERIFY(!after->isEnabled());  // nothing earlier yet
    QVERIFY2(window().send_order("livescript", "walk to the red box"),
             qPrintable(window().last_error()));
    const std::vector<size_t> first = added_since(0);
    QVERIFY(!first.empty());
    QVERIFY(after->isEnabled());
    QVERIFY(after->isChecked());
    QVERIFY2(earlier->text().contains(QString::fromStdString(doc().tasks()[first.front()].id)),
             qPrintable(earlier->text()));
    for (size_t i : first)
      QVERIFY(doc().order_of(doc().tasks()[i].id) != nullptr);

    // When is the first order over: the last of its tasks with an end reaches KILL.
    doc().seek(1.0);
    QCOMPARE(doc().unfinished_order_tasks().size(), first.size());
    QVERIFY2(window().send_order("livescript", "walk to the chair"),
             qPrintable(window().last_error()));
    const std::vector<size_t> second = added_since(first.size());
    QVERIFY(!second.empty());
    double first_over = 0.0;
    doc().seek(60.0);
    for (size_t i : first) {
      const int row = doc().timeline_row(i);
      QVERIFY(row >= 0);
      for (const StateInterval& state : doc().timeline().tasks()[size_t(row)].states)
        if (state.state == LIVE_TASK_KILL && std::isfinite(doc().tasks()[i].end))
          first_over = std::max(first_over, state.from);
    }
    QVERIFY(first_over > 1.0);
    double second_start = 1e9;
    for (size_t i : second)
      second_start = std::min(second_start, doc().tasks()[i].start);
    QVERIFY2(second_start >= first_over - 1e-9,
             qPrintable(QString("second order from %1 s, first over at %2 s")
                            .arg(second_start)
                            .arg(first_over)));
    // Nothing of the first order was killed to make room.
    for (size_t i : first)
      QVERIFY(std::isinf(doc().tasks()[i].kill_at) || doc().tasks()[i].kill_at > 1.0);
  }

  // Or it replaces them: the earlier order's unfinished tasks are killed now and it starts now;
  // undo takes the kills back.
  void an_order_can_replace_the_earlier_orders_tasks() {
    QVERIFY2(window().send_order("livescript", "walk to the red box"),
             qPrintable(window().last_error()));
    const std::vector<size_t> first = added_since(0);
    doc().seek(1.0);
    box().set_placement(OrderPlacement::replace_earlier);
    QVERIFY2(window().send_order("livescript", "walk to the chair"),
             qPrintable(window().last_error()));
    for (size_t i : first)
      QCOMPARE(doc().tasks()[i].kill_at, 1.0);
    const std::vector<size_t> second = added_since(first.size());
    QVERIFY(!second.empty());
    // It starts at once (its first task on the next frame), not after the first walk.
    const double frame = 1.0 / doc().fps();
    double second_start = 1e9;
    for (size_t i : second)
      second_start = std::min(second_start, doc().tasks()[i].start);
    QVERIFY2(second_start <= 1.0 + frame + 1e-9, qPrintable(QString::number(second_start)));
    // The panel says what it killed.
    QVERIFY2(box().result().contains("kills " + QString::fromStdString(doc().tasks()[first[0]].id)),
             qPrintable(box().result()));
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks().size(), first.size());
    for (size_t i : first)
      QVERIFY(std::isinf(doc().tasks()[i].kill_at));
  }

  // An order about an object the scene lacks is answered with the host's message as it comes.
  void an_unknown_object_is_answered_with_the_hosts_message() {
    Session probe(clone_scene(doc().scene()), plugins_, SessionSettings{});
    auto decision = DecisionUnit::create(probe, plugins_, "livescript");
    QVERIFY(decision.ok());
    auto expected = decision.value()->handle("walk to the blue thing", 0.0);
    QVERIFY(!expected.ok());
    QVERIFY(!window().send_order("livescript", "walk to the blue thing"));
    QCOMPARE(box().result(), QString::fromStdString(expected.error().message));
    QVERIFY(doc().tasks().empty());
  }
};

QTEST_MAIN(TestOrders)
#include "test_orders.moc"
