// The window as a first-time user drives it (issue 24, fix 4), offscreen: the task editor's bone
// completion and form, the docks' widths, the task table's numbers, bar drags snapped to frames,
// the bone filter on New and Open, the status bar after a success, the timeline's clipping and
// the transport's glyphs.
#include <QAbstractButton>
#include <QAbstractScrollArea>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QScrollArea>
#include <QScrollBar>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QToolButton>
#include <QTreeWidgetItemIterator>
#include <QtTest>

#include <cmath>

#include "main_window.hpp"
#include "plugins_panel.hpp"
#include "scene_tree.hpp"
#include "studio_test.hpp"
#include "task_editor.hpp"
#include "task_list_model.hpp"
#include "timeline_widget.hpp"
#include "transport.hpp"

using namespace live;
using namespace live::studio;

class TestEditing : public QObject {
  Q_OBJECT

  PluginRegistry plugins_;
  std::unique_ptr<MainWindow> window_;
  QStringList errors_;
  QTemporaryDir dir_;

  MainWindow& window() { return *window_; }
  Document& doc() { return window_->document(); }
  TaskEditor& editor() { return *window_->editor(); }
  template <class T>
  T* editor_child(const char* name) {
    T* child = editor().findChild<T*>(name);
    if (child == nullptr) qFatal("the editor has no %s", name);
    return child;
  }

 private slots:
  void initTestCase() {
    QVERIFY2(test::load_test_plugins(plugins_), "the pose plugin was not found");
  }

  void init() {
    window_ = test::make_window(plugins_, errors_, QMessageBox::Discard);
    window_->resize(1500, 950);
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  }

  void cleanup() {
    window_->document().set_modified(false);
    window_.reset();
  }

  // The bones field completes the last name inline, with no popup to cover the Start field or
  // take the next click: the digit typed after clicking Start lands in Start.
  void bone_names_complete_without_a_popup() {
    window().select_task(-1);
    auto* bones = editor_child<QLineEdit>("task_bones");
    auto* start = editor_child<QDoubleSpinBox>("task_start");
    bones->setFocus();
    QTest::keyClicks(bones, "LeftArm, RightFo");
    QCOMPARE(QApplication::activePopupWidget(), nullptr);
    // The rest of the name is written in and selected; End accepts it.
    QCOMPARE(bones->text(), QString("LeftArm, RightFoot"));
    QCOMPARE(bones->selectedText(), QString("ot"));
    QTest::keyClick(bones, Qt::Key_End);
    QCOMPARE(bones->text(), QString("LeftArm, RightFoot"));

    start->setValue(0.0);
    QLineEdit* start_line = start->findChild<QLineEdit*>();
    QTest::mouseClick(start_line, Qt::LeftButton);
    QTRY_VERIFY(start_line->hasFocus());
    start_line->selectAll();
    QTest::keyClicks(start_line, "3");
    start->interpretText();
    QCOMPARE(start->value(), 3.0);
    QCOMPARE(bones->text(), QString("LeftArm, RightFoot"));

    TaskSpec spec;
    QString error;
    QVERIFY2(editor().read(spec, &error), qPrintable(error));
    QCOMPARE(spec.bones, (std::vector<std::string>{"LeftArm", "RightFoot"}));

    // The Add menu lists the groups and bones and appends the one chosen.
    auto* picker = editor_child<QToolButton>("task_bones_picker");
    QAction* hand = nullptr;
    QAction* legs = nullptr;
    for (QAction* action : picker->menu()->actions()) {
      if (action->text() == "LeftHand") hand = action;
      if (action->menu() != nullptr)
        for (QAction* group : action->menu()->actions())
          if (group->text() == "legs") legs = group;
    }
    QVERIFY(hand != nullptr && legs != nullptr);
    hand->trigger();
    legs->trigger();
    QCOMPARE(bones->text(), QString("LeftArm, RightFoot, LeftHand, legs"));
  }

  // The task editor's form fits its dock: no sideways scrolling, every label whole (it read
  // "enerator"), for each generator's parameters.
  void the_editor_form_fits_its_dock_with_whole_labels() {
    auto* scroll = editor().findChild<QScrollArea*>();
    QVERIFY(scroll != nullptr);
    QComboBox* mcm = editor().mcm_box();
    auto* dock = window().findChild<QDockWidget*>("editor_dock");
    // As the window opens, and with the dock dragged narrow.
    for (int m = 0; m < 2 * mcm->count(); ++m) {
      if (m == mcm->count()) {
        window().resizeDocks({dock}, {dock->minimumSizeHint().width()}, Qt::Horizontal);
        QApplication::processEvents();
      }
      mcm->setCurrentIndex(m % mcm->count());
      QApplication::processEvents();
      const QString which = QString("%1 at %2 px").arg(mcm->currentText()).arg(dock->width());
      QVERIFY2(!scroll->horizontalScrollBar()->isVisible(), qPrintable(which));
      QCOMPARE(scroll->horizontalScrollBar()->value(), 0);
      QWidget* inner = scroll->widget();
      QVERIFY2(inner->width() <= scroll->viewport()->width(),
               qPrintable(QString("%1: form %2 px in %3 px")
                              .arg(which)
                              .arg(inner->width())
                              .arg(scroll->viewport()->width())));
      for (QLabel* label : inner->findChildren<QLabel*>()) {
        if (!label->isVisibleTo(inner) || label->text().isEmpty()) continue;
        const QRect shown(label->mapTo(scroll->viewport(), QPoint(0, 0)), label->size());
        QVERIFY2(shown.left() >= 0 && shown.right() < scroll->viewport()->width(),
                 qPrintable(which + ": " + label->text()));
        if (label->wordWrap()) continue;
        QVERIFY2(label->width() >= label->sizeHint().width(),
                 qPrintable(QString("%1: label \"%2\" %3 px of %4")
                                .arg(which, label->text())
                                .arg(label->width())
                                .arg(label->sizeHint().width())));
      }
    }
  }

  // The Plugins dock shows each plugin's name and the start of its description.
  void the_plugins_dock_is_wide_enough_to_read() {
    auto* dock = window().findChild<QDockWidget*>("plugins_dock");
    dock->raise();
    QApplication::processEvents();
    PluginsPanel& panel = *window().plugins_panel();
    QVERIFY(panel.isVisible());
    panel.expandAll();
    QApplication::processEvents();
    const int name_column = panel.columnWidth(0);
    // Every name whole: its indentation and its text within the first column.
    for (QTreeWidgetItemIterator it(&panel); *it; ++it) {
      int depth = 1;  // the root items are indented too (decorated)
      for (QTreeWidgetItem* up = (*it)->parent(); up != nullptr; up = up->parent())
        ++depth;
      const int needed =
          depth * panel.indentation() + panel.fontMetrics().horizontalAdvance((*it)->text(0));
      QVERIFY2(
          needed <= name_column,
          qPrintable(QString("%1: %2 px of %3").arg((*it)->text(0)).arg(needed).arg(name_column)));
    }
    // At least 20 characters of the description beside the names.
    const int room = panel.viewport()->width() - name_column;
    const int wanted = panel.fontMetrics().horizontalAdvance(QString(20, 'n'));
    QVERIFY2(room >= wanted, qPrintable(QString("%1 px left for the details, %2 wanted; dock %3 px")
                                            .arg(room)
                                            .arg(wanted)
                                            .arg(dock->width())));
  }

  // A bar's end dragged lands on a frame, and its undo step says it resized the task; the body
  // dragged moves the task (by whole frames, its planned kill with it).
  void dragged_bars_snap_to_frames_and_name_their_undo_step() {
    TimelineWidget& timeline = *window().timeline();
    timeline.set_view(0.0, 32.0);
    const size_t task = size_t(doc().index_of("raise-left-arm"));  // 4-14 s
    const double fps = doc().fps();
    auto on_a_frame = [&](double t) { return std::abs(t * fps - std::round(t * fps)) < 1e-6; };
    const QRectF bar = timeline.bar_of(task)->rect;
    const int y = static_cast<int>(bar.center().y());
    // 20.02 s is not a frame at 30 fps.
    const int x = static_cast<int>(std::lround(timeline.time_to_x(20.02)));
    QVERIFY(!on_a_frame(timeline.x_to_time(x)));
    QTest::mousePress(&timeline, Qt::LeftButton, {}, QPoint(int(std::lround(bar.right())), y));
    QTest::mouseMove(&timeline, QPoint(x, y));
    QTest::mouseRelease(&timeline, Qt::LeftButton, {}, QPoint(x, y));
    const double end = doc().tasks()[task].end;
    QVERIFY2(on_a_frame(end), qPrintable(QString::number(end, 'g', 12)));
    const double pixel = 32.0 / (timeline.width() - TimelineWidget::kLabelWidth - 8);
    QVERIFY(std::abs(end - 20.02) <= pixel + 0.5 / fps);
    QCOMPARE(doc().tasks()[task].start, 4.0);
    QCOMPARE(window().undo_stack().undoText(), QString("Resize task raise-left-arm"));

    // The body dragged 3 s to the right, from a point that is not on a frame either.
    TaskSpec killed = doc().tasks()[task];
    killed.kill_at = 12.0;
    QVERIFY(window().apply_task(int(task), killed));
    const QRectF moved_bar = timeline.bar_of(task)->rect;
    const QPoint grab(static_cast<int>(std::lround(timeline.time_to_x(9.013))), y);
    const QPoint drop(
        grab.x() + static_cast<int>(std::lround(timeline.time_to_x(3.0) - timeline.time_to_x(0.0))),
        y);
    QVERIFY(moved_bar.contains(grab));
    QTest::mousePress(&timeline, Qt::LeftButton, {}, grab);
    QTest::mouseMove(&timeline, QPoint(grab.x() + 2, y));  // under the drag distance
    QTest::mouseMove(&timeline, drop);
    QTest::mouseRelease(&timeline, Qt::LeftButton, {}, drop);
    const TaskSpec& after = doc().tasks()[task];
    QVERIFY2(on_a_frame(after.start), qPrintable(QString::number(after.start, 'g', 12)));
    QVERIFY(std::abs(after.start - 7.0) <= pixel + 0.5 / fps);
    QVERIFY(std::abs((after.end - after.start) - (end - 4.0)) < 1e-9);  // the same length
    QVERIFY(std::abs(after.kill_at - (12.0 + after.start - 4.0)) < 1e-9);
    QCOMPARE(window().undo_stack().undoText(), QString("Move task raise-left-arm"));
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks()[task].start, 4.0);
    QCOMPARE(doc().tasks()[task].kill_at, 12.0);

    // A click on the body selects and changes nothing.
    const int steps = window().undo_stack().count();
    QTest::mouseClick(&timeline, Qt::LeftButton, {}, grab);
    QCOMPARE(window().undo_stack().count(), steps);
    QCOMPARE(window().selected_task(), int(task));
  }

  // A bone chosen in the scene tree filters the timeline; New, Open and Open scene start
  // without the filter (it hid every task of the new list, with nothing to say why).
  void the_bone_filter_is_reset_by_new_and_open() {
    const Skeleton& skeleton = *doc().scene().characters[0].skeleton;
    const int forearm = static_cast<int>(*skeleton.find_bone("RightForeArm"));
    TimelineWidget& timeline = *window().timeline();
    auto filter = [&] {
      window().scene_tree()->select_bone(0, forearm);
      QCOMPARE(timeline.filter_bone(), forearm);
    };
    const QString tasks = dir_.filePath("tasks.json");
    QVERIFY(window().save_task_file(tasks.toStdString()));

    filter();
    window().action("new")->trigger();
    QCOMPARE(timeline.filter_bone(), -1);
    QVERIFY(window().scene_tree()->selectedItems().isEmpty());

    filter();
    QVERIFY(window().open_task_file(tasks.toStdString()));
    QCOMPARE(timeline.filter_bone(), -1);
    QCOMPARE(timeline.bars().size(), doc().tasks().size());

    filter();
    const QString scene = dir_.filePath("scene.json");
    QFile file(scene);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({ "characters": [ { "name": "bob" } ] })");
    file.close();
    QVERIFY2(window().open_scene(scene.toStdString()), qPrintable(errors_.join("\n")));
    QCOMPARE(timeline.filter_bone(), -1);
  }

  // An error stays in the status bar only until something succeeds.
  void a_later_success_clears_the_status_bar_error() {
    QVERIFY(!window().send_order("livescript", "juggle three flaming torches"));
    const QString failed = window().statusBar()->currentMessage();
    QVERIFY(!failed.isEmpty());
    QCOMPARE(failed, window().last_error());
    QVERIFY2(window().send_order("livescript", "walk to the red box"),
             qPrintable(window().last_error()));
    QVERIFY2(!window().statusBar()->currentMessage().contains(failed),
             qPrintable(window().statusBar()->currentMessage()));
    QVERIFY2(window().statusBar()->currentMessage().contains("walk to the red box"),
             qPrintable(window().statusBar()->currentMessage()));
    // Every kind of edit says what it did: here a removal after another error.
    QVERIFY(!window().remove_task(-1));
    QVERIFY(window().remove_task(0));
    QVERIFY2(window().statusBar()->currentMessage().startsWith("Remove task"),
             qPrintable(window().statusBar()->currentMessage()));
  }

  // Bars, their curves and names stay in the plot area when the view is panned or zoomed: the
  // lane labels' column is the same as with every bar in view.
  void bars_stay_out_of_the_lane_labels_when_panned_or_zoomed() {
    TimelineWidget& timeline = *window().timeline();
    window().select_task(doc().index_of("raise-left-arm"));  // a thick outline too
    auto labels = [&](double from, double to) {
      timeline.set_view(from, to);
      const QImage image = timeline.grab().toImage();
      const qreal ratio = image.devicePixelRatio();
      return image.copy(QRect(0, int(TimelineWidget::kAxisHeight * ratio),
                              int((TimelineWidget::kLabelWidth - 1) * ratio),
                              image.height() - int(TimelineWidget::kAxisHeight * ratio)));
    };
    const QImage fitted = labels(0.0, 32.0);
    // Bars start at 0, 2, 4, 8, 10 and 20 s: panned to 6 s and zoomed to 9-11 s, several begin
    // left of the view.
    QCOMPARE(labels(6.0, 38.0), fitted);
    QCOMPARE(labels(9.0, 11.0), fitted);
    // The name of a bar that begins left of the view is drawn where it comes into view: some
    // black text lies just right of the labels in the raise-left-arm bar's row.
    timeline.set_view(6.0, 38.0);
    const QImage image = timeline.grab().toImage();
    const QRectF bar = timeline.bar_of(size_t(doc().index_of("raise-left-arm")))->rect;
    int dark = 0;
    for (int x = TimelineWidget::kLabelWidth + 2; x < TimelineWidget::kLabelWidth + 60; ++x)
      for (int y = int(bar.top()) + 4; y < int(bar.bottom()) - 4; ++y)
        dark += qGray(image.pixel(x, y)) < 60 ? 1 : 0;
    QVERIFY2(dark > 10, qPrintable(QString::number(dark)));
  }

  // Every character of the window's menus, buttons and labels exists in the font it is drawn
  // with (the Start and Pause buttons showed a missing-glyph box), and the transport has icons.
  void every_text_has_its_glyphs() {
    QStringList missing;
    auto check = [&](const QString& text, const QFont& font, const QString& where) {
      const QFontMetrics metrics(font);
      for (const char32_t c : text.toUcs4()) {
        if (c == '&' || c == '\t' || c == '\n') continue;
        if (!metrics.inFontUcs4(c))
          missing
              << QString("%1: U+%2 in \"%3\"").arg(where).arg(uint(c), 4, 16, QChar('0')).arg(text);
      }
    };
    // Paused and playing: the play button changes its text.
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) window().player().play();
      for (QAction* action : window().findChildren<QAction*>())
        check(action->text(), action->font(), "action " + action->objectName());
      for (QAbstractButton* button : window().findChildren<QAbstractButton*>())
        check(button->text(), button->font(), "button " + button->objectName());
      for (QLabel* label : window().findChildren<QLabel*>())
        if (label->textFormat() != Qt::RichText) check(label->text(), label->font(), "label");
      for (QAbstractSpinBox* box : window().findChildren<QAbstractSpinBox*>())
        check(box->text(), box->font(), "spin box " + box->objectName());
      window().player().pause();
    }
    QVERIFY2(missing.isEmpty(), qPrintable(missing.join("\n")));
    for (const char* name : {"rewind", "play", "step"}) {
      QAction* action = window().findChild<QAction*>(name);
      QVERIFY2(action != nullptr && !action->icon().isNull(), name);
    }
  }
};

QTEST_MAIN(TestEditing)
#include "test_editing.moc"
