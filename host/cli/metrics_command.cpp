// `live metrics POSES.csv`: the motion report of `live run` (foot slide, depth below the ground,
// joint-limit violations, angular speed, task figures) computed from any pose dump, on the scene
// it was computed on, with the task boundaries and figures of its timeline.json when given.
#include <live/cpp/params.hpp>

#include <cmath>
#include <fstream>
#include <iostream>

#include <boost/program_options.hpp>

#include "commands.hpp"
#include "live/host/files.hpp"
#include "live/host/motion_report.hpp"
#include "live/host/pose_csv.hpp"
#include "live/host/timeline.hpp"

namespace live::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr double kMaxFps = 1000.0;

struct MetricsOptions {
  std::string poses;
  std::string scene;
  std::string timeline;
  double fps = 0.0;  // 0: from the time column
  std::string out;
  bool quiet = false;
};

int fail(const std::string& message) {
  std::cerr << "error: " << message << "\n";
  return kExitFailure;
}

// The timeline's tasks and bones must name the scene's characters and bones.
Status check_timeline(const TimelineFile& timeline, const std::string& source, const Scene& scene) {
  for (size_t t = 0; t < timeline.tasks.size(); ++t)
    if (scene.find_character(timeline.tasks[t].character) == nullptr)
      return Error{source + ": tasks[" + std::to_string(t) + "].character: the scene " +
                   scene.source + " has no character \"" + timeline.tasks[t].character + "\""};
  for (size_t b = 0; b < timeline.bones.size(); ++b) {
    const BoneTimeline& bone = timeline.bones[b];
    const SceneCharacter* character = scene.find_character(bone.character);
    const std::string at = source + ": bones[" + std::to_string(b) + "]";
    if (character == nullptr)
      return Error{at + ".character: the scene " + scene.source + " has no character \"" +
                   bone.character + "\""};
    if (!character->skeleton->find_bone(bone.bone))
      return Error{at + ".bone: character \"" + bone.character + "\" has no bone \"" + bone.bone +
                   "\""};
  }
  return success();
}

Result<MetricsOptions> parse_options(const std::vector<std::string>& args, bool& help) {
  MetricsOptions options;
  po::options_description described(
      "Usage: live metrics POSES.csv [options]\n\nThe motion report of a pose dump (the columns "
      "of live run --dump-poses), as live run writes it in metrics.json and summary.txt.\n\n"
      "Options");
  described.add_options()("help,h", "this help")("poses", po::value(&options.poses),
                                                 "the pose dump (CSV)")(
      "scene", po::value(&options.scene),
      "the scene the poses were computed on (JSON); default: the embedded scene")(
      "timeline", po::value(&options.timeline),
      "the run's timeline.json: the task boundaries (for angular speed at them) and the tasks' "
      "figures")("fps", po::value(&options.fps),
                 "frames per second; default: from the time column")(
      "out,o", po::value(&options.out), "also write the report here (JSON, as metrics.json)")(
      "quiet,q", po::bool_switch(&options.quiet), "print only where the report went");
  po::positional_options_description positional;
  positional.add("poses", 1);
  po::variables_map values;
  try {
    po::store(po::command_line_parser(args).options(described).positional(positional).run(),
              values);
    po::notify(values);
  } catch (const po::error& e) {
    return Error{std::string(e.what())};
  }
  help = values.count("help") != 0;
  if (help) {
    std::cout << described << "\n";
    return options;
  }
  if (options.poses.empty()) return Error{"expected a pose dump, POSES.csv"};
  if (values.count("fps") && !(options.fps > 0.0 && options.fps <= kMaxFps))
    return Error{"--fps: expected a number in (0, " + sdk::format_number(kMaxFps) + "], found " +
                 sdk::format_number(options.fps)};
  return options;
}

}  // namespace

int metrics_command(const std::vector<std::string>& args) {
  bool help = false;
  auto parsed = parse_options(args, help);
  if (!parsed) {
    std::cerr << "live metrics: " << parsed.error().message << "\nTry `live metrics --help`.\n";
    return kExitUsage;
  }
  if (help) return kExitOk;
  const MetricsOptions& options = parsed.value();

  Result<Scene> scene = load_scene_file(options.scene);
  if (!scene) return fail(scene.error().message);
  auto dump = read_pose_csv(options.poses, scene.value(), options.fps);
  if (!dump) return fail(dump.error().message);
  TimelineFile timeline;
  if (!options.timeline.empty()) {
    auto text = read_text_file(options.timeline);
    if (!text) return fail(text.error().message);
    auto read = parse_timeline_json(text.value(), options.timeline);
    if (!read) return fail(read.error().message);
    timeline = std::move(read.value());
    if (Status checked = check_timeline(timeline, options.timeline, scene.value()); !checked)
      return fail(checked.error().message);
    if (timeline.fps > 0.0 && std::fabs(timeline.fps - dump.value().fps) > 1e-6 * timeline.fps)
      return fail(options.timeline + ": fps: " + sdk::format_number(timeline.fps) + ", but " +
                  options.poses + " is at " + sdk::format_number(dump.value().fps) + " fps");
  }
  std::vector<const BoneTimeline*> bones;
  for (const BoneTimeline& bone : timeline.bones)
    bones.push_back(&bone);
  auto report = make_motion_report(scene.value(), dump.value().fps, dump.value().characters,
                                   timeline.tasks, bones);
  if (!report) return fail(report.error().message);
  if (report.value().characters.empty())
    return fail(options.poses + ": no row names a character of the scene");

  if (!options.out.empty()) {
    OutputFiles outputs;
    auto temporary = outputs.add(options.out);
    if (!temporary) return fail(temporary.error().message);
    std::ofstream out(temporary.value(), std::ios::binary);
    out << motion_report_json(report.value());
    out.close();
    if (!out) return fail(options.out + ": writing failed");
    if (Status committed = outputs.commit(); !committed) return fail(committed.error().message);
  }
  if (!options.quiet) std::cout << motion_summary(report.value());
  if (!options.out.empty()) std::cout << "Report: " << options.out << "\n";
  return kExitOk;
}

}  // namespace live::cli
