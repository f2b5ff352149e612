// The filmstrip (live-studio --render) under Xvfb with Mesa's software OpenGL, and what it
// shows of the built-in humanoid: one continuous body where the capsules are beads apart.
#include <QDir>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "filmstrip.hpp"
#include "image_measures.hpp"
#include "main_window.hpp"

using namespace live;
using namespace live::studio;
using test::figure_mask;
using test::pieces;

namespace {

void write(const QString& path, const QByteArray& text) {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly)) qFatal("cannot write %s", qPrintable(path));
  file.write(text);
}

}  // namespace

class TestFilmstrip : public QObject {
  Q_OBJECT

  PluginRegistry plugins_;
  QTemporaryDir dir_;
  QString alone_scene_, no_tasks_;

  // The humanoid alone, standing at rest, seen from the front.
  FilmstripSettings alone(bool capsules) const {
    FilmstripSettings settings;
    settings.scene = alone_scene_.toStdString();
    settings.tasks = no_tasks_.toStdString();
    settings.times = {0.0};
    settings.view = "front";
    settings.frame_size = QSize(400, 560);
    settings.capsules = capsules;
    return settings;
  }

 private slots:
  void initTestCase() {
    load_plugins(plugins_, {LIVE_PLUGIN_DIR});
    QVERIFY(dir_.isValid());
    alone_scene_ = dir_.filePath("alone.json");
    write(alone_scene_, R"({ "characters": [ { "name": "bob" } ] })");
    no_tasks_ = dir_.filePath("no_tasks.json");
    write(no_tasks_, R"({ "tasks": [] })");
  }

  // The default run (walk to the red box, grasp it) at four times: four frames side by side,
  // each a picture (not blank), the figure moving between them; the same strip every time.
  void renders_the_default_run_side_by_side() {
    FilmstripSettings settings;
    settings.times = {0.0, 0.6, 1.5, 3.0};
    settings.frame_size = QSize(240, 320);
    auto strip = render_filmstrip(settings, plugins_);
    QVERIFY2(strip.ok(), strip.ok() ? "" : strip.error().message.c_str());
    const QImage& image = strip.value().image;
    QCOMPARE(image.size(), QSize(4 * 240 + 3 * 2, 320));
    QCOMPARE(strip.value().times, (std::vector<double>{0.0, 0.6, 1.5, 3.0}));
    std::vector<QImage> frames;
    for (int f = 0; f < 4; ++f) {
      frames.push_back(image.copy(f * 242, 0, 240, 320));
      const auto figure = pieces(figure_mask(frames.back()), 240, 320);
      QVERIFY2(!figure.empty() && figure.front() > 800, qPrintable(QString::number(f)));
    }
    for (int f = 1; f < 4; ++f)
      QVERIFY(frames[f] != frames[f - 1]);
    // The time in each frame's corner: white text on a dark band.
    int white = 0;
    for (int y = 320 - 40; y < 320; ++y)
      for (int x = 0; x < 120; ++x)
        white += qGray(frames[2].pixel(x, y)) > 240 ? 1 : 0;
    QVERIFY2(white > 30, qPrintable(QString::number(white)));
    QDir().mkpath(LIVE_ARTEFACT_DIR);
    QVERIFY(image.save(QString(LIVE_ARTEFACT_DIR) + "/filmstrip.png"));

    auto again = render_filmstrip(settings, plugins_);
    QVERIFY(again.ok());
    QCOMPARE(again.value().image, image);
  }

  // --frames spreads the frames over the whole run: the demo tasks end at 30 s, so 32 s.
  void frames_span_the_run() {
    FilmstripSettings settings;
    settings.tasks = "builtin:demo";
    settings.frames = 3;
    settings.frame_size = QSize(64, 64);
    auto strip = render_filmstrip(settings, plugins_);
    QVERIFY2(strip.ok(), strip.ok() ? "" : strip.error().message.c_str());
    QCOMPARE(strip.value().times, (std::vector<double>{0.0, 16.0, 32.0}));
  }

  // The body is one piece on screen, head to feet and hand to hand; the capsules it replaces
  // are beads with gaps at the neck, knees and torso. Mid-walk too.
  void the_body_reads_as_one_figure() {
    auto body = render_filmstrip(alone(false), plugins_);
    QVERIFY2(body.ok(), body.ok() ? "" : body.error().message.c_str());
    const QImage& image = body.value().image;
    const std::vector<bool> mask = figure_mask(image);
    const std::vector<int> figure = pieces(mask, image.width(), image.height());
    QVERIFY(!figure.empty());
    QCOMPARE(figure.size(), size_t{1});
    // As wide (hand to hand) as tall, standing in a T.
    int left = image.width(), right = 0, top = image.height(), bottom = 0;
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        if (mask[static_cast<size_t>(y) * image.width() + x]) {
          left = std::min(left, x), right = std::max(right, x);
          top = std::min(top, y), bottom = std::max(bottom, y);
        }
    const double aspect = double(right - left) / double(bottom - top);
    QVERIFY2(aspect > 0.8 && aspect < 1.25, qPrintable(QString::number(aspect)));
    QDir().mkpath(LIVE_ARTEFACT_DIR);
    image.save(QString(LIVE_ARTEFACT_DIR) + "/body-front.png");

    auto capsules = render_filmstrip(alone(true), plugins_);
    QVERIFY(capsules.ok());
    const std::vector<int> beads =
        pieces(figure_mask(capsules.value().image), image.width(), image.height());
    QVERIFY2(beads.size() >= 5, qPrintable(QString::number(beads.size())));

    FilmstripSettings walking;
    walking.times = {0.6};
    walking.view = "right";
    walking.frame_size = QSize(300, 400);
    auto walk = render_filmstrip(walking, plugins_);
    QVERIFY(walk.ok());
    // The tallest piece is the figure (the stand and the box are other pieces).
    const std::vector<bool> moving = figure_mask(walk.value().image);
    const std::vector<int> parts = pieces(moving, 300, 400);
    QVERIFY(!parts.empty());
    QVERIFY2(parts.front() > 2000, qPrintable(QString::number(parts.front())));
  }

  void bad_settings_are_refused_with_what_is_wrong() {
    FilmstripSettings settings = alone(false);
    settings.scene = dir_.filePath("missing.json").toStdString();
    auto missing = render_filmstrip(settings, plugins_);
    QVERIFY(!missing.ok());
    QVERIFY2(QString::fromStdString(missing.error().message).contains("missing.json"),
             missing.error().message.c_str());
    settings = FilmstripSettings();
    settings.times = {1.0};
    settings.orders = {"juggle three flaming torches"};
    auto order = render_filmstrip(settings, plugins_);
    QVERIFY(!order.ok());
    QVERIFY2(QString::fromStdString(order.error().message).contains("juggle"),
             order.error().message.c_str());
    settings.orders.clear();
    settings.view = "sideways";
    QVERIFY(!render_filmstrip(settings, plugins_).ok());
    settings = FilmstripSettings();
    QVERIFY(!render_filmstrip(settings, plugins_).ok());  // no time, no frames

    QVERIFY(parse_times("0, 1.5,3").ok());
    QCOMPARE(parse_times("0, 1.5,3").value(), (std::vector<double>{0.0, 1.5, 3.0}));
    for (const char* bad : {"", "1,,2", "x", "-1", "nan", "1e9"}) {
      auto times = parse_times(bad);
      QVERIFY2(!times.ok(), bad);
      QVERIFY2(QString::fromStdString(times.error().message).startsWith("expected seconds"),
               times.error().message.c_str());
    }
    QCOMPARE(parse_frame_size("320x240").value(), QSize(320, 240));
    for (const char* bad : {"320", "10x10", "320x240x3", "big", "5000x300"})
      QVERIFY2(!parse_frame_size(bad).ok(), bad);
  }

  // The program: a PNG written (and nothing else), or exit 1 with the file named.
  void the_program_writes_the_png_or_says_why_not() {
    const QString png = dir_.filePath("strip.png");
    QProcess process;
    process.start(LIVE_STUDIO_PROGRAM,
                  {"--plugin-path", LIVE_PLUGIN_DIR, "--render", png, "--at", "0,1", "--size",
                   "120x160", "--order", "walk to the chair"});
    QVERIFY(process.waitForFinished(120000));
    QVERIFY2(process.exitCode() == 0, process.readAllStandardError().constData());
    QVERIFY(QString(process.readAllStandardOutput()).contains("strip.png"));
    QImage image(png);
    QCOMPARE(image.size(), QSize(2 * 120 + 2, 160));
    // Written under a temporary name and renamed: nothing else is left in the folder.
    QCOMPARE(QDir(dir_.path()).entryList(QDir::Files),
             (QStringList{"alone.json", "no_tasks.json", "strip.png"}));

    process.start(LIVE_STUDIO_PROGRAM,
                  {"--plugin-path", LIVE_PLUGIN_DIR, "--render", dir_.filePath("no.png"), "--at",
                   "0", "--scene", dir_.filePath("absent.json")});
    QVERIFY(process.waitForFinished(120000));
    QCOMPARE(process.exitCode(), 1);
    const QString error = process.readAllStandardError();
    QVERIFY2(error.contains("absent.json"), qPrintable(error));
    QVERIFY(!QFileInfo::exists(dir_.filePath("no.png")));
  }
};

QTEST_MAIN(TestFilmstrip)
#include "test_filmstrip.moc"
