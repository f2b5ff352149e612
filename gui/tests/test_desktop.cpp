// live-studio as a desktop program (issue 24), offscreen: the first run's Getting started page,
// Help and About, the standard shortcuts listed in the menus, recent files, and the window's
// layout remembered between starts. Settings live in a temporary INI file, never the user's.
#include <QApplication>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QtTest>

#include <map>

#include "main_window.hpp"

using namespace live;
using namespace live::studio;

class TestDesktop : public QObject {
  Q_OBJECT

  PluginRegistry plugins_;
  QTemporaryDir dir_;

  QString settings_file() const { return dir_.filePath("live-studio.ini"); }

  std::unique_ptr<MainWindow> open_window() {
    StudioOptions options;
    options.gl_view = false;
    options.settings_file = settings_file();
    auto window = std::make_unique<MainWindow>(plugins_, options);
    window->error_handler = [](const QString& message) { qWarning("%s", qPrintable(message)); };
    window->unsaved_handler = [](const QString&) { return QMessageBox::Discard; };
    window->show();
    if (!QTest::qWaitForWindowExposed(window.get())) qWarning("the window was not exposed");
    return window;
  }

  static QMenu* menu(MainWindow& window, const QString& title) {
    for (QAction* action : window.menuBar()->actions())
      if (action->menu() != nullptr && action->text().remove('&') == title) return action->menu();
    return nullptr;
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    load_plugins(plugins_, {LIVE_PLUGIN_DIR});
    QVERIFY(dir_.isValid());
  }

  void init() { QFile::remove(settings_file()); }

  // Getting started opens by itself on the first run only; Help > Getting started (F1) brings
  // it back.
  void the_first_run_explains_itself() {
    {
      auto window = open_window();
      QDockWidget* help = window->getting_started_dock();
      QVERIFY(help->isVisible());
      QTRY_VERIFY(!help->visibleRegion().isEmpty());  // its tab raised over the editor's
      auto* page = help->findChild<QTextBrowser*>("getting_started");
      QVERIFY(page != nullptr);
      const QString text = page->toPlainText();
      for (const char* topic : {"Play the demo", "walk to the red box", "Ctrl+Z", "bend-elbow-40"})
        QVERIFY2(text.contains(topic), topic);
      help->close();
      QVERIFY(window->close());
    }
    auto window = open_window();
    QDockWidget* help = window->getting_started_dock();
    QVERIFY(!help->isVisible());
    QAction* action = window->action("getting_started");
    QVERIFY(action != nullptr);
    QCOMPARE(action->shortcut(), QKeySequence(QKeySequence::HelpContents));
    action->trigger();
    QVERIFY(help->isVisible());
    QVERIFY(!help->visibleRegion().isEmpty());  // raised over the editor's tab
    // Open but behind the editor's tab: F1 brings it forward again.
    window->findChild<QDockWidget*>("editor_dock")->raise();
    QTRY_VERIFY(help->visibleRegion().isEmpty());
    action->trigger();
    QTRY_VERIFY(!help->visibleRegion().isEmpty());
    window->close();
  }

  void about_says_what_and_which_version() {
    auto window = open_window();
    window->action("about")->trigger();
    QMessageBox* box = nullptr;
    QTRY_VERIFY((box = window->findChild<QMessageBox*>("about_box")) != nullptr);
    QVERIFY(box->isVisible());
    QVERIFY2(box->text().contains("live-studio 0."), qPrintable(box->text()));
    QVERIFY(box->text().contains("Co-operative and concurrent blending"));
    QVERIFY(window->action("about_qt") != nullptr);
    box->close();
    window->close();
  }

  // The usual keys, listed in the menus, and no key bound twice (Qt fires neither of two
  // actions that share one).
  void the_menus_list_the_standard_shortcuts() {
    auto window = open_window();
    const std::map<QString, QKeySequence> standard = {
        {"new", QKeySequence::New},
        {"open_tasks", QKeySequence::Open},
        {"save_tasks", QKeySequence::Save},
        {"save_tasks_as", QKeySequence::SaveAs},
        {"quit", QKeySequence::Quit},
        {"undo", QKeySequence::Undo},
        {"redo", QKeySequence::Redo},
        {"remove_task", QKeySequence::Delete},
        {"getting_started", QKeySequence::HelpContents}};
    for (const auto& [name, keys] : standard) {
      QAction* action = window->action(name);
      QVERIFY2(action != nullptr, qPrintable(name));
      QCOMPARE(action->shortcut(), keys);
    }
    // Every action with a key is in a menu, where the key is shown beside it.
    std::map<QString, QString> owner;
    QStringList in_menus;
    for (QAction* top : window->menuBar()->actions()) {
      if (top->menu() == nullptr) continue;
      QList<QMenu*> menus{top->menu()};
      while (!menus.isEmpty()) {
        QMenu* m = menus.takeFirst();
        for (QAction* action : m->actions()) {
          if (action->menu() != nullptr) menus << action->menu();
          if (action->shortcut().isEmpty()) continue;
          in_menus << action->objectName();
          const QString keys = action->shortcut().toString();
          QVERIFY2(!owner.count(keys) || owner[keys] == action->objectName(),
                   qPrintable(keys + ": " + owner[keys] + " and " + action->objectName()));
          owner[keys] = action->objectName();
        }
      }
    }
    for (const char* name : {"play", "step", "rewind", "record", "show_skeleton", "export_glb"})
      QVERIFY2(in_menus.contains(name), name);
    QMenu* playback = menu(*window, "Playback");
    QVERIFY(playback != nullptr);
    QVERIFY(playback->actions().contains(window->findChild<QAction*>("play")));
    QCOMPARE(window->findChild<QAction*>("play")->shortcut(), QKeySequence(Qt::Key_Space));
    window->close();
  }

  // Opened files come back in File > Open recent, numbered, in the next window too; the list
  // can be cleared.
  void recent_files_are_kept_between_starts() {
    const QString tasks = dir_.filePath("recent.json");
    {
      auto window = open_window();
      QVERIFY(window->save_task_file(tasks.toStdString()));
      window->close();
    }
    auto window = open_window();
    QCOMPARE(window->recent_files().size(), 1);
    QMenu* recent = window->findChild<QMenu*>("recent_menu");
    QVERIFY(recent != nullptr);
    QVERIFY(recent->isEnabled());
    QAction* first = recent->actions().front();
    QCOMPARE(first->text(), QString("&1 recent.json (tasks)"));
    QCOMPARE(first->toolTip(), QFileInfo(tasks).absoluteFilePath());
    first->trigger();
    QCOMPARE(QString::fromStdString(window->document().task_file_path().string()),
             QFileInfo(tasks).absoluteFilePath());
    window->findChild<QAction*>("clear_recent")->trigger();
    QVERIFY(window->recent_files().isEmpty());
    QVERIFY(!recent->isEnabled());
    window->close();
  }

  // Where the docks are, which are shown, and the window's size come back at the next start;
  // View > Reset the layout puts the docks back.
  void the_layout_is_remembered_between_starts() {
    {
      auto window = open_window();
      auto* timeline = window->findChild<QDockWidget*>("timeline_dock");
      auto* plugins = window->findChild<QDockWidget*>("plugins_dock");
      window->addDockWidget(Qt::TopDockWidgetArea, timeline);
      plugins->close();
      window->resize(1200, 800);
      QApplication::processEvents();
      QVERIFY(window->close());
    }
    QSettings saved(settings_file(), QSettings::IniFormat);
    QVERIFY(saved.contains("window/state"));
    QVERIFY(saved.contains("window/geometry"));

    auto window = open_window();
    auto* timeline = window->findChild<QDockWidget*>("timeline_dock");
    QCOMPARE(window->dockWidgetArea(timeline), Qt::TopDockWidgetArea);
    QVERIFY(!window->findChild<QDockWidget*>("plugins_dock")->isVisible());
    QCOMPARE(window->size(), QSize(1200, 800));
    window->action("reset_layout")->trigger();
    QCOMPARE(window->dockWidgetArea(timeline), Qt::BottomDockWidgetArea);
    QVERIFY(!window->findChild<QDockWidget*>("plugins_dock")->isHidden());
    window->close();
  }
};

QTEST_MAIN(TestDesktop)
#include "test_desktop.moc"
