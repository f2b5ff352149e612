// The real window under Xvfb with Mesa's software OpenGL: it starts, plays the demo, and a
// screenshot of the window (timeline and 3D view) is written as a test artefact.
#include <QDir>
#include <QScreen>
#include <QtTest>

#include <set>

#include "main_window.hpp"
#include "timeline_widget.hpp"
#include "transport.hpp"
#include "view3d.hpp"

using namespace live;
using namespace live::studio;

namespace {

// How many different colours an image holds (up to a cap), and the share of its commonest one.
std::pair<size_t, double> colour_spread(const QImage& image) {
  std::map<QRgb, size_t> counts;
  for (int y = 0; y < image.height(); y += 2)
    for (int x = 0; x < image.width(); x += 2)
      ++counts[image.pixel(x, y)];
  size_t total = 0, top = 0;
  for (const auto& [colour, count] : counts) {
    total += count;
    top = std::max(top, count);
  }
  return {counts.size(), total == 0 ? 1.0 : static_cast<double>(top) / total};
}

}  // namespace

class TestWindowGl : public QObject {
  Q_OBJECT

 private slots:
  void plays_the_demo_and_writes_a_screenshot() {
    PluginRegistry plugins;
    load_plugins(plugins, {LIVE_PLUGIN_DIR});
    StudioOptions options;
    options.remember = false;
    MainWindow window(plugins, options);
    window.resize(1500, 950);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    View3D& view = *window.view();
    QVERIFY(view.isValid());
    view.frame_selection();
    const QImage rest = view.render_image();

    // Play the demo on its own timer until the bow (8-16 s) is under way.
    window.player().set_speed(8.0);
    window.player().play();
    QTRY_VERIFY_WITH_TIMEOUT(window.document().time() >= 10.0, 60000);
    window.player().pause();
    QVERIFY(window.document().task_state(size_t(window.document().index_of("bow"))) ==
            LIVE_TASK_RUN);
    window.action("show_skeleton")->trigger();
    QTest::qWait(100);
    const QImage playing = view.render_image();

    // Not blank: many colours (sky, ground, grid, objects, the lit character), none covering
    // nearly everything; and the character moved between the two frames.
    const auto [colours, top_share] = colour_spread(playing);
    QVERIFY2(colours >= 16, qPrintable(QString::number(colours)));
    QVERIFY2(top_share < 0.9, qPrintable(QString::number(top_share)));
    QCOMPARE(playing.size(), rest.size());
    int changed = 0;
    for (int y = 0; y < playing.height(); y += 2)
      for (int x = 0; x < playing.width(); x += 2)
        changed += playing.pixel(x, y) != rest.pixel(x, y) ? 1 : 0;
    QVERIFY2(changed > 50, qPrintable(QString::number(changed)));

    // What the X server shows where the view is (the view's own window, swapped to the screen),
    // not only what it renders when asked: it must be the scene too.
    QWidget& container = *window.findChild<QWidget*>("view3d");
    const QPoint corner = container.mapToGlobal(QPoint(0, 0));
    const QImage shown =
        window.screen()
            ->grabWindow(0, corner.x(), corner.y(), container.width(), container.height())
            .toImage();
    const auto [shown_colours, shown_top_share] = colour_spread(shown);
    QVERIFY2(shown_colours >= 16, qPrintable(QString::number(shown_colours)));
    QVERIFY2(shown_top_share < 0.9, qPrintable(QString::number(shown_top_share)));

    QDir().mkpath(LIVE_ARTEFACT_DIR);
    const QString file = QString(LIVE_ARTEFACT_DIR) + "/live-studio.png";
    const QImage shot = window.screenshot();
    QVERIFY(shot.save(file));
    QVERIFY(QFileInfo(file).size() > 10000);
    // The screenshot holds the timeline's bars: the RUN green of a running task is in it.
    bool green = false;
    const QColor run = TimelineWidget::state_color(LIVE_TASK_RUN);
    for (int y = 0; y < shot.height() && !green; ++y)
      for (int x = 0; x < shot.width() && !green; ++x)
        green = shot.pixelColor(x, y) == run;
    QVERIFY(green);
    qInfo("screenshot: %s", qPrintable(file));

    // The window's shortcuts still work while the view (a window of its own) has the focus.
    QVERIFY(view.show_skeleton());
    view.requestActivate();
    QTRY_VERIFY(QGuiApplication::focusWindow() == &view);
    QTest::keyClick(&view, Qt::Key_S);
    QVERIFY(!view.show_skeleton());
  }
};

QTEST_MAIN(TestWindowGl)
#include "test_window_gl.moc"
