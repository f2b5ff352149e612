// Pictures of what a first-time user sees, under Xvfb with Mesa's software OpenGL, written to
// <build>/artefacts/: the first run (Getting started shown by itself), the task editor after an
// undo, the Orders panel while an object's name is typed, and the body mid-walk (beside the same
// frame as capsules). Each picture is checked for what it is meant to show before it is written.
#include <QDir>
#include <QDockWidget>
#include <QLineEdit>
#include <QListWidget>
#include <QTemporaryDir>
#include <QtTest>

#include "image_measures.hpp"
#include "main_window.hpp"
#include "order_box.hpp"
#include "task_editor.hpp"
#include "view3d.hpp"

using namespace live;
using namespace live::studio;

namespace {

QString artefact(const QString& name) {
  QDir().mkpath(LIVE_ARTEFACT_DIR);
  return QString(LIVE_ARTEFACT_DIR) + "/" + name;
}

QStringList texts(const QListWidget& list) {
  QStringList out;
  for (int i = 0; i < list.count(); ++i)
    out << list.item(i)->text();
  return out;
}

}  // namespace

class TestScreenshots : public QObject {
  Q_OBJECT

  PluginRegistry plugins_;
  QTemporaryDir settings_dir_;
  std::unique_ptr<MainWindow> window_;

  MainWindow& window() { return *window_; }
  Document& doc() { return window_->document(); }

  // A window as on a user's first start: settings in an empty temporary file, not the user's.
  void open_first_run() {
    StudioOptions options;
    options.settings_file = settings_dir_.filePath("first-run.ini");
    window_ = std::make_unique<MainWindow>(plugins_, options);
    window_->error_handler = [](const QString& message) { qWarning("%s", qPrintable(message)); };
    window_->unsaved_handler = [](const QString&) { return QMessageBox::Discard; };
    window_->resize(1280, 800);
    window_->show();
  }

  void save(const QImage& image, const QString& name) {
    const QString file = artefact(name);
    QVERIFY2(image.save(file), qPrintable(file));
    qInfo("screenshot: %s", qPrintable(file));
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    load_plugins(plugins_, {LIVE_PLUGIN_DIR});
    QVERIFY2(plugins_.find_mcm("pose").descriptor != nullptr, "the pose plugin was not found");
    QVERIFY(settings_dir_.isValid());
  }

  void init() { open_first_run(); }
  void cleanup() {
    window_.reset();
    QFile::remove(settings_dir_.filePath("first-run.ini"));
  }

  void first_run() {
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    QDockWidget* help = window().getting_started_dock();
    QVERIFY(help->isVisible());
    QTRY_VERIFY(!help->visibleRegion().isEmpty());  // raised over the editor, not a hidden tab
    QVERIFY(window().view()->isValid());
    const QImage shot = window().screenshot();
    save(shot, "first-run.png");
    // The README's picture (docs/live-studio.png is a copy): smaller, to keep the repository so
    // (a 256-colour palette turned the body green).
    save(shot.scaledToWidth(shot.width() * 3 / 4, Qt::SmoothTransformation), "first-run-small.png");
  }

  void editor_after_undo() {
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    TaskEditor& editor = *window().editor();
    const int raise = doc().index_of("raise-left-arm");
    QVERIFY(raise >= 0);
    window().select_task(raise);
    window().findChild<QDockWidget*>("editor_dock")->raise();
    TaskSpec edited = doc().tasks()[size_t(raise)];
    const double end = edited.end;
    edited.end = end - 4.0;
    editor.set_spec(edited);
    window().action("apply_task")->trigger();
    QCOMPARE(doc().tasks()[size_t(raise)].end, end - 4.0);
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks()[size_t(raise)].end, end);
    TaskSpec shown;
    QString error;
    QVERIFY2(editor.read(shown, &error), qPrintable(error));
    QCOMPARE(shown.end, end);  // the form follows the undo
    QTest::qWait(50);
    QVERIFY(!editor.visibleRegion().isEmpty());
    save(window().screenshot(), "editor-after-undo.png");
  }

  void orders_panel() {
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    OrderBox& box = *window().order_box();
    QVERIFY(texts(*box.orders_list()).contains("walk to <object>"));
    QVERIFY(texts(*box.objects_list()).contains("chair"));
    window().activateWindow();
    box.order_line()->setFocus();
    QTRY_VERIFY(box.order_line()->hasFocus());  // a line edit hears its completer only then
    QTest::keyClicks(box.order_line(), "walk to the ch");
    QCOMPARE(box.order_line()->text(), QString("walk to the chair"));  // completed inline
    QVERIFY(!box.visibleRegion().isEmpty());
    save(window().screenshot(), "orders-panel.png");
  }

  // The figure walking to the red box, 0.6 s in: one piece of body where the same frame's
  // capsules are beads apart.
  void body_mid_walk() {
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    doc().set_task_file(TaskFile{});
    QVERIFY(window().send_order("livescript", "walk to the red box"));
    doc().seek(0.6);
    View3D& view = *window().view();
    view.frame_selection();
    view.camera().yaw = 1.3f;  // from the figure's left: the stand is not between
    view.camera().distance *= 0.7f;
    const QImage body = view.render_image();
    QCOMPARE(view.renderer().gpu_skinned_meshes(), 1);  // the body, skinned by the shader
    window().action("show_capsules")->trigger();
    const QImage capsules = view.render_image();
    window().action("show_capsules")->trigger();
    QVERIFY(!view.show_capsules());
    // The largest piece is the figure; the capsules break it up (the stand and boxes are the
    // same pieces in both).
    const std::vector<int> body_pieces = test::pieces(body), bead_pieces = test::pieces(capsules);
    QVERIFY(!body_pieces.empty() && !bead_pieces.empty());
    QVERIFY2(bead_pieces.size() >= body_pieces.size() + 3,
             qPrintable(QString("%1 body pieces, %2 with capsules")
                            .arg(body_pieces.size())
                            .arg(bead_pieces.size())));
    QVERIFY2(body_pieces.front() > bead_pieces.front(),
             qPrintable(QString("%1 %2").arg(body_pieces.front()).arg(bead_pieces.front())));
    save(body, "body-mid-walk.png");
    save(capsules, "capsules-mid-walk.png");
    QTest::qWait(50);
    save(window().screenshot(), "walking.png");
  }
};

QTEST_MAIN(TestScreenshots)
#include "test_screenshots.moc"
