// The window as a first-time user drives it (issue 24, fix 4), offscreen: the task editor's bone
// completion and form, the docks' widths, the task table's numbers, bar drags snapped to frames,
// the bone filter on New and Open, the status bar after a success, the timeline's clipping and
// the transport's glyphs.
#include <QAbstractScrollArea>
#include <QApplication>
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
#include <QtTest>

#include <cmath>

#include "main_window.hpp"
#include "plugins_panel.hpp"
#include "scene_tree.hpp"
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
    QStandardPaths::setTestModeEnabled(true);
    load_plugins(plugins_, {LIVE_PLUGIN_DIR});
    QVERIFY2(plugins_.find_mcm("pose").descriptor != nullptr, "the pose plugin was not found");
  }

  void init() {
    StudioOptions options;
    options.gl_view = false;
    options.remember_recent = false;
    window_ = std::make_unique<MainWindow>(plugins_, options);
    window_->error_handler = [this](const QString& message) { errors_ << message; };
    window_->unsaved_handler = [](const QString&) { return QMessageBox::Discard; };
    errors_.clear();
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
};

QTEST_MAIN(TestEditing)
#include "test_editing.moc"
