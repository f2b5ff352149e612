// A filmstrip: a run rendered at a few times, the frames side by side in one PNG, each labelled
// with its time. The run is the one `live run` makes of the same scene, tasks and orders (with
// neither, the default run: walk to the red box, then grasp it); the frames are drawn by the 3D
// view's SceneRenderer into an offscreen framebuffer, so it needs OpenGL (a display: under
// `xvfb-run -a` on a machine without one).
//
//   live-studio --render out.png (--at 0,1.5,3,4.5 | --frames N) [--order TEXT]... [--tasks F]
//               [--scene F] [--size WxH] [--view NAME] [--capsules] [--skeleton]
#ifndef LIVE_STUDIO_FILMSTRIP_HPP
#define LIVE_STUDIO_FILMSTRIP_HPP

#include <QImage>
#include <QSize>
#include <QString>
#include <QStringList>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "live/host/plugins.hpp"
#include "live/host/result.hpp"

namespace live::studio {

struct FilmstripSettings {
  std::vector<double> times;  // seconds, one frame each, in this order
  // With no times: this many frames, evenly from 0 to the end of the run (its last task's end
  // and two seconds more, as `live run` goes on), so a strip follows a run whatever it lasts.
  int frames = 0;
  std::filesystem::path scene;      // empty: the embedded scene
  std::filesystem::path tasks;      // a task file, "builtin:demo", or empty
  std::vector<std::string> orders;  // for the decision unit, one after the other
  std::string decision = "livescript";
  std::vector<std::filesystem::path> scripts;  // order scripts loaded after the unit's own
  QSize frame_size{360, 480};                  // pixels per frame
  double fps = 30.0;
  // Where the camera looks from, as the first character stands at rest (it faces +Z): front,
  // back, left, right (its sides), front-left, front-right (the default), back-left, back-right
  // or top. It follows the character at a fixed distance.
  std::string view = "front-right";
  bool capsules = false;  // the shape layer's solids instead of the body
  bool skeleton = false;
};

// The views --view accepts.
const std::vector<std::string>& filmstrip_views();

struct Filmstrip {
  QImage image;
  std::vector<double> times;  // each frame's, as computed (whole frames of the run's rate)
};

// The strip. Errors name the file or the part of the settings that is wrong.
Result<Filmstrip> render_filmstrip(const FilmstripSettings& settings,
                                   const PluginRegistry& plugins);

// Command-line values: "0,1.5,3" (seconds, at least one, each from 0 to a day) and "360x480".
// Errors say what was expected and what was found.
Result<std::vector<double>> parse_times(const QString& text);
Result<QSize> parse_frame_size(const QString& text);

}  // namespace live::studio

#endif  // LIVE_STUDIO_FILMSTRIP_HPP
