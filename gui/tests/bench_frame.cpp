// Frame time of live-studio with ten characters playing the demo: a host step, the timeline's
// paint and the 3D view's paint, each measured over a few hundred frames. Run under Xvfb:
//   xvfb-run -a -s "-screen 0 1280x800x24" build/.../bin/gui_bench_frame [--capsules]
// --capsules draws the humanoids' capsules instead of their bodies.
#include <QApplication>
#include <QElapsedTimer>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QTest>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "main_window.hpp"
#include "timeline_widget.hpp"
#include "view3d.hpp"

using namespace live;
using namespace live::studio;

namespace {

struct Stats {
  double median, p95, max;
};

Stats stats(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[ms.size() * 95 / 100], ms.back()};
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  PluginRegistry plugins;
  load_plugins(plugins, {LIVE_PLUGIN_DIR});
  StudioOptions options;
  options.remember = false;
  MainWindow window(plugins, options);
  constexpr size_t kCharacters = 10;
  window.document().set_scene(crowd_scene(window.document().scene(), kCharacters));
  auto tasks = demo_tasks(window.document().scene(), plugins);
  if (!tasks) {
    std::fprintf(stderr, "error: %s\n", tasks.error().message.c_str());
    return 1;
  }
  window.document().set_task_file(tasks.value());
  window.resize(1500, 950);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return 1;
  window.view()->frame_selection();
  for (int a = 1; a < argc; ++a)
    if (std::string(argv[a]) == "--capsules") window.action("show_capsules")->trigger();

  constexpr int kFrames = 300;
  std::vector<double> step_ms, timeline_ms, view_ms, paint_gl_ms, frame_ms;
  QImage canvas(window.timeline()->size(), QImage::Format_ARGB32_Premultiplied);
  QElapsedTimer timer;
  int late_view_paints = 0;
  for (int f = 0; f < kFrames; ++f) {
    timer.start();
    window.document().step();
    step_ms.push_back(timer.nsecsElapsed() / 1e6);
    // The timeline's own painting, into an image: what the widget costs apart from the window.
    timer.start();
    window.timeline()->render(&canvas);
    timeline_ms.push_back(timer.nsecsElapsed() / 1e6);
    // The 3D view's paintGL, finished on the GPU (here Mesa's llvmpipe on the CPU).
    timer.start();
    window.view()->paint_now();
    window.view()->makeCurrent();
    QOpenGLContext::currentContext()->functions()->glFinish();
    view_ms.push_back(timer.nsecsElapsed() / 1e6);
    paint_gl_ms.push_back(window.view()->last_paint_ms());
    // A whole frame as the program runs one: a step, then the event loop paints the widgets
    // that changed and flushes them to the X server, and the view paints and swaps its own
    // window. The view's update comes as an update request the platform may deliver later: when
    // the event loop has not painted it yet, it is painted here, so every frame counts one paint
    // of the view, finished.
    timer.start();
    const uint64_t paints = window.view()->paint_count();
    window.document().step();
    QCoreApplication::sendPostedEvents();
    app.processEvents();
    if (window.view()->paint_count() == paints) {
      window.view()->paint_now();
      ++late_view_paints;
    }
    window.view()->makeCurrent();
    QOpenGLContext::currentContext()->functions()->glFinish();
    frame_ms.push_back(timer.nsecsElapsed() / 1e6);
  }
  // The timeline redrawn whole, as after a state change, a selection or a zoom: its cached
  // picture rebuilt (a selection change is the cheapest way to ask for that).
  std::vector<double> timeline_rebuild_ms;
  for (int r = 0; r < 30; ++r) {
    window.timeline()->set_selected(r % 2 == 0 ? 0 : -1);
    timer.start();
    window.timeline()->render(&canvas);
    timeline_rebuild_ms.push_back(timer.nsecsElapsed() / 1e6);
  }
  // An edit: the session rebuilt from the list and replayed to the current time (10 s).
  std::vector<double> rebuild_ms;
  for (int r = 0; r < 5; ++r) {
    timer.start();
    window.document().rebuild();
    rebuild_ms.push_back(timer.nsecsElapsed() / 1e6);
  }
  std::printf("live-studio frame times, %zu characters, %zu tasks, %d frames (ms)\n", kCharacters,
              window.document().tasks().size(), 2 * kFrames);
  for (const auto& [name, values] :
       {std::pair{"host step", &step_ms}, std::pair{"timeline paint", &timeline_ms},
        std::pair{"timeline rebuilt+paint", &timeline_rebuild_ms},
        std::pair{"3D view paintGL (CPU)", &paint_gl_ms},
        std::pair{"3D view paint+finish", &view_ms}, std::pair{"whole window frame", &frame_ms},
        std::pair{"rebuild+replay to 10 s", &rebuild_ms}}) {
    const Stats s = stats(*values);
    std::printf("  %-24s median %7.3f  p95 %7.3f  max %7.3f\n", name, s.median, s.p95, s.max);
  }
  std::printf("  (the view's update request came after the event loop in %d of %d frames)\n",
              late_view_paints, kFrames);
  const Stats whole = stats(frame_ms);
  std::printf("  => %.0f fps at the median frame (60 fps needs 16.7 ms)\n", 1000.0 / whole.median);
  return 0;
}
