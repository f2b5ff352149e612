// `live run`: tasks on a scene for a duration at a frame rate; writes the poses, the timeline
// (JSON and SVG) and a summary under one folder.
#include <unistd.h>
#include <live/cpp/params.hpp>

#include <cmath>
#include <fstream>
#include <iostream>

#include <boost/program_options.hpp>

#include "commands.hpp"
#include "live/host/demo.hpp"
#include "live/host/files.hpp"
#include "live/host/idle.hpp"
#include "live/host/motion_report.hpp"
#include "live/host/orders.hpp"
#include "live/host/plugin_calls.hpp"
#include "live/host/pose_csv.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live/host/task_file.hpp"
#include "live/host/timeline.hpp"
#include "live/io/load.hpp"

namespace live::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

constexpr double kMaxFps = 1000.0;
constexpr double kMaxDuration = 1e5;  // seconds: more than a day of animation is a typo

struct RunOptions {
  std::string scene;
  std::string tasks;
  double duration = 0.0;  // 0: from the tasks
  double fps = 30.0;
  std::string blend_mode;
  std::string output = "live-output";
  std::string dump_poses;
  std::string timeline;
  std::string metrics;
  std::vector<std::string> plugin_paths;
  std::string glb;                  // --out: the run as binary glTF
  std::string bvh;                  // --bvh: the run as BVH
  std::string character;            // which character --out and --bvh write; default: the first
  std::vector<std::string> orders;  // for the decision unit, run one after the other
  std::string decision = "livescript";
  std::vector<std::string> scripts;  // order libraries loaded after the unit's own
  bool no_idle = false;              // no idle task under the others (idle.hpp)
  bool quiet = false;
};

// How long a run with orders may go on by itself when no --duration bounds it.
constexpr double kMaxOrderRun = 600.0;

constexpr const char* kBuiltinDemo = "builtin:demo";

bool has_extension(const std::string& name, std::string_view extension) {
  return name.size() > extension.size() &&
         name.compare(name.size() - extension.size(), extension.size(), extension) == 0;
}

Status write_bytes(const fs::path& file, const std::vector<uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return Error{file.string() + ": writing failed"};
  return success();
}

// The end of the last finite task (or kill), plus two seconds to show the ends; ten seconds when
// every task is open-ended.
double default_duration(const TaskFile& file) {
  double last = 0.0;
  for (const TaskSpec& task : file.tasks) {
    if (std::isfinite(task.end)) last = std::max(last, task.end);
    if (std::isfinite(task.kill_at)) last = std::max(last, task.kill_at + task.fade_out);
    last = std::max(last, task.start);
  }
  return last > 0.0 ? last + 2.0 : 10.0;
}

class ProgressBar {
 public:
  ProgressBar(uint64_t total, bool enabled) : total_(total), enabled_(enabled && total > 0) {}
  void update(uint64_t done) {
    if (!enabled_) return;
    const int percent = static_cast<int>(100 * done / total_);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    const int filled = percent / 4;
    std::cerr << "\r[" << std::string(filled, '#') << std::string(25 - filled, ' ') << "] "
              << percent << "% " << std::flush;
  }
  void done() {
    if (enabled_) std::cerr << "\r" << std::string(40, ' ') << "\r" << std::flush;
  }

 private:
  uint64_t total_;
  bool enabled_;
  int last_percent_ = -1;
};

int fail(const std::string& message) {
  std::cerr << "error: " << message << "\n";
  return kExitFailure;
}

Status write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) return Error{file.string() + ": writing failed"};
  return success();
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  report_plugin_crashes();
  RunOptions options;
  // --help names the loaded decision units, so the description is made again once they are.
  const auto describe = [&options](const std::string& decision_text) {
    po::options_description described("Usage: live run [options]\n\nOptions");
    described.add_options()("help,h", "this help")("scene", po::value(&options.scene),
                                                   "scene file (JSON); default: the embedded scene "
                                                   "(built-in humanoid, red box, chair)")(
        "tasks", po::value(&options.tasks),
        "task file (JSON), or builtin:demo (the paper's Figure 5); with neither tasks nor orders, "
        "the orders \"walk to the red box\" then \"grasp the red box\" run")(
        "order", po::value(&options.orders)->composing(),
        "an order for the decision unit (\"walk to the red box\"); repeatable: each runs when "
        "the tasks of the one before have ended")(
        "decision", po::value(&options.decision)->default_value("livescript"),
        decision_text.c_str())(
        "script", po::value(&options.scripts)->composing(),
        "an order library of the decision unit's language, loaded after its own; repeatable")(
        "duration", po::value(&options.duration),
        "seconds to run; default: the last task's end + 2 s (with orders: until they are done, "
        "+ 2 s)")("fps", po::value(&options.fps)->default_value(30.0), "frames per second")(
        "blend-mode", po::value(&options.blend_mode),
        "quaternion or euler; default: the task file's, else quaternion")(
        "output,o", po::value(&options.output)->default_value("live-output"),
        "folder for the outputs: poses.csv, timeline.json, timeline.svg, summary.txt, "
        "metrics.json")("dump-poses", po::value(&options.dump_poses),
                        "write the per-frame poses (CSV) here instead")(
        "timeline", po::value(&options.timeline), "write the timeline (JSON) here instead")(
        "metrics", po::value(&options.metrics),
        "write the motion report (JSON: foot slide, depth, joint limits, angular speed, task "
        "figures) here instead")("plugin-path", po::value(&options.plugin_paths)->composing(),
                                 "a folder (or file) of plugins, searched first; repeatable")(
        "out", po::value(&options.glb),
        "also write the run as binary glTF (.glb): the character's mesh and skin, animated")(
        "bvh", po::value(&options.bvh), "also write the run as BVH (.bvh)")(
        "character", po::value(&options.character),
        "the character --out and --bvh write; default: the scene's first")(
        "no-idle", po::bool_switch(&options.no_idle),
        "keep no idle under the tasks: undriven bones show the rest pose (as a task file's "
        "\"idle\": false)")("quiet,q", po::bool_switch(&options.quiet),
                            "print only where the outputs are");
    return described;
  };
  const po::options_description described =
      describe("the decision unit that runs the orders, by id (--help lists the loaded ones)");
  po::variables_map values;
  try {
    const po::parsed_options parsed = po::command_line_parser(args).options(described).run();
    // Program_options keeps stray words aside silently; a word here is a mistake worth naming.
    const std::vector<std::string> stray =
        po::collect_unrecognized(parsed.options, po::include_positional);
    if (!stray.empty()) {
      std::cerr << "live run: unexpected argument '" << stray.front() << "'"
                << (stray.front().size() > 5 &&
                            stray.front().rfind(".json") == stray.front().size() - 5
                        ? " (did you mean --tasks " + stray.front() + "?)"
                        : std::string())
                << "\n";
      return kExitUsage;
    }
    po::store(parsed, values);
    po::notify(values);
  } catch (const po::error& e) {
    std::cerr << "live run: " << e.what() << "\nTry `live run --help`.\n";
    return kExitUsage;
  }
  if (values.count("help")) {
    PluginRegistry plugins;
    load_plugins(plugins, options.plugin_paths, false);
    std::cout << describe(decision_help(plugins)) << "\n";
    return kExitOk;
  }
  if (!(options.fps > 0.0 && options.fps <= kMaxFps)) {
    std::cerr << "live run: --fps: expected a number in (0, " << kMaxFps << "], found "
              << options.fps << "\n";
    return kExitUsage;
  }
  if (values.count("duration") && !(options.duration > 0.0 && options.duration <= kMaxDuration)) {
    std::cerr << "live run: --duration: expected seconds in (0, " << kMaxDuration << "], found "
              << options.duration << "\n";
    return kExitUsage;
  }
  std::optional<BlendMode> blend_mode;
  if (!options.blend_mode.empty()) {
    blend_mode = parse_blend_mode(options.blend_mode);
    if (!blend_mode) {
      std::cerr << "live run: --blend-mode: expected quaternion or euler, found '"
                << options.blend_mode << "'\n";
      return kExitUsage;
    }
  }

  if (!options.glb.empty() && !has_extension(options.glb, ".glb")) {
    std::cerr << "live run: --out: expected a .glb file name, found '" << options.glb << "'\n";
    return kExitUsage;
  }
  if (!options.bvh.empty() && !has_extension(options.bvh, ".bvh")) {
    std::cerr << "live run: --bvh: expected a .bvh file name, found '" << options.bvh << "'\n";
    return kExitUsage;
  }

  // Everything is read and checked before anything is written.
  PluginRegistry plugins;
  load_plugins(plugins, options.plugin_paths, true);

  Result<Scene> scene = load_scene_file(options.scene);
  if (!scene) return fail(scene.error().message);

  // With neither tasks nor orders, the default run (live/host/demo.hpp).
  if (options.tasks.empty() && options.orders.empty()) options.orders = default_orders();
  // builtin:demo is the paper's Figure 5 demo embedded in the program (assets/demo/tasks.json).
  Result<TaskFile> tasks = options.tasks.empty()
                               ? Result<TaskFile>(TaskFile{"<no task file>", {}, {}, {}, {}})
                           : options.tasks == kBuiltinDemo
                               ? parse_task_file(embedded_demo_tasks(), kEmbeddedDemoName, plugins)
                               : load_task_file(options.tasks, plugins);
  if (!tasks) return fail(tasks.error().message);
  // A clip parameter may name a file ("walk.bvh", "Fox.glb#Run"): its clips join the library.
  if (!options.tasks.empty() && options.tasks != kBuiltinDemo) {
    if (Status resolved = io::resolve_clip_files(tasks.value(), scene.value(), plugins,
                                                 fs::path(options.tasks).parent_path());
        !resolved)
      return fail(resolved.error().message);
  }

  SessionSettings settings;
  settings.fps = options.fps;
  settings.blend_mode =
      blend_mode.value_or(tasks.value().blend_mode.value_or(BlendMode::quaternion));
  settings.euler_order = tasks.value().euler_order.value_or(EulerOrder::XYZ);
  const std::string scene_name = scene.value().source;
  Session session(std::move(scene.value()), plugins, settings);
  auto added = add_tasks(session, tasks.value());
  if (!added) return fail(added.error().message);
  auto records = add_records(session, tasks.value());
  if (!records) return fail(records.error().message);
  // The idle under everything, from frame 0: after the file's tasks, whose ids it leaves alone.
  if (!options.no_idle && tasks.value().idle) {
    if (auto idle = add_idle_tasks(session, plugins); !idle) return fail(idle.error().message);
  }

  // The decision unit and its scripts are checked before the run, the orders as they come.
  std::unique_ptr<DecisionUnit> decision;
  std::optional<OrderQueue> orders;
  if (!options.orders.empty()) {
    auto created = DecisionUnit::create(session, plugins, options.decision);
    if (!created) return fail("--decision: " + created.error().message);
    decision = std::move(created.value());
    for (const std::string& script : options.scripts)
      if (Status loaded = decision->load_script_file(script); !loaded)
        return fail(loaded.error().message);
    orders.emplace(*decision);
    for (const std::string& order : options.orders)
      orders->push(order);
    // The first order comes before the first frame, so its tasks can start at 0.
    auto first = orders->update(0.0);
    if (!first) return fail(first.error().message);
  }

  // --out and --bvh bake the whole run, every bone at every frame, into one clip.
  std::optional<size_t> run_recording;
  uint32_t exported_character = 0;
  if (!options.glb.empty() || !options.bvh.empty()) {
    if (!options.character.empty()) {
      const int index = session.scene().character_index(options.character);
      if (index < 0)
        return fail("--character: the scene has no character named '" + options.character + "'");
      exported_character = static_cast<uint32_t>(index);
    }
    const Character& model = *session.scene().characters[exported_character].character;
    std::string name = "run";
    for (int n = 2; model.library.find(name) != nullptr; ++n)
      name = "run_" + std::to_string(n);
    RecordSpec spec;
    spec.character = session.scene().characters[exported_character].name;
    spec.clip = name;
    auto recording = session.add_recording(spec);
    if (!recording) return fail(recording.error().message);
    run_recording = recording.value();
  }

  // With orders and no --duration, the run goes on until the orders are done, then 2 s more.
  const bool open_run = orders.has_value() && !values.count("duration");
  const double duration = values.count("duration") ? options.duration
                          : open_run               ? kMaxOrderRun
                                                   : default_duration(tasks.value());
  uint64_t frames = static_cast<uint64_t>(std::floor(duration * options.fps + 1e-9)) + 1;

  const fs::path output_dir = options.output;
  const fs::path poses_path =
      options.dump_poses.empty() ? output_dir / "poses.csv" : fs::path(options.dump_poses);
  const fs::path timeline_path =
      options.timeline.empty() ? output_dir / "timeline.json" : fs::path(options.timeline);
  const fs::path svg_path = output_dir / "timeline.svg";
  const fs::path summary_path = output_dir / "summary.txt";
  const fs::path metrics_path =
      options.metrics.empty() ? output_dir / "metrics.json" : fs::path(options.metrics);
  OutputFiles outputs;
  std::vector<fs::path> temporary;
  for (const fs::path& path : {poses_path, timeline_path, svg_path, summary_path, metrics_path}) {
    auto added_output = outputs.add(path);
    if (!added_output) return fail(added_output.error().message);
    temporary.push_back(added_output.value());
  }
  // Clip files: a record entry's `save`, then --out and --bvh.
  struct ClipOutput {
    size_t recording;
    fs::path final_path, temporary;
  };
  std::vector<ClipOutput> clip_outputs;
  for (size_t r = 0; r < records.value().size(); ++r)
    if (!tasks.value().records[r].save.empty())
      clip_outputs.push_back({records.value()[r], tasks.value().records[r].save, {}});
  if (run_recording) {
    if (!options.glb.empty()) clip_outputs.push_back({*run_recording, options.glb, {}});
    if (!options.bvh.empty()) clip_outputs.push_back({*run_recording, options.bvh, {}});
  }
  for (ClipOutput& output : clip_outputs) {
    auto added_output = outputs.add(output.final_path);
    if (!added_output) return fail(added_output.error().message);
    output.temporary = added_output.value();
  }
  PoseCsvWriter poses;
  if (Status opened = poses.open(temporary[0]); !opened) return fail(opened.error().message);

  TimelineRecorder timeline(session);
  MotionRecorder motion(session, frames);
  ProgressBar progress(frames, ::isatty(STDERR_FILENO) && frames > 300);
  std::string order_error;
  double orders_done_at = -1.0;
  for (uint64_t frame = 0; frame < frames; ++frame) {
    session.step();
    timeline.record();
    motion.record();
    poses.write_frame(session);
    progress.update(frame + 1);
    if (!orders || !order_error.empty()) continue;
    // The next order starts at the next frame's time, once the one before is over.
    auto started = orders->update(static_cast<double>(frame + 1) / options.fps);
    if (!started) {
      // The run goes on with what it has, so nothing computed so far is lost.
      order_error = started.error().message;
      std::cerr << "error: " << order_error << "\n";
      continue;
    }
    if (open_run && orders_done_at < 0.0 && orders->done()) {
      orders_done_at = session.time();
      frames = std::min(frames, frame + 1 + static_cast<uint64_t>(std::llround(2.0 * options.fps)));
    }
  }
  progress.done();
  if (open_run && orders_done_at < 0.0 && order_error.empty())
    std::cerr << "warning: the orders were still running after " << kMaxOrderRun
              << " s; the run stopped there (give --duration to run longer)\n";
  session.finish();
  // Files a plugin asked its recordings to be saved to (live.host.recording/1), known only now.
  for (size_t r = 0; r < session.recording_count(); ++r) {
    const std::string& save = session.recording_save_path(r);
    if (save.empty() || session.recorded_clip(r) == nullptr) continue;
    auto added_output = outputs.add(save);
    if (!added_output) return fail(added_output.error().message);
    clip_outputs.push_back({r, save, added_output.value()});
  }
  timeline.finish(session.time());
  if (Status closed = poses.close(); !closed) return fail(closed.error().message);
  const std::vector<const BoneTimeline*> driven = timeline.driven_bones();
  Result<MotionReport> report = make_motion_report(session.scene(), options.fps,
                                                   motion.characters(), timeline.tasks(), driven);
  if (!report) return fail(report.error().message);

  std::string order_summary;
  if (orders) {
    order_summary = "Orders (" + options.decision + "):\n";
    for (const OrderOutcome& outcome : orders->history()) {
      order_summary += "  " + order_for_message(outcome.text) + ":";
      for (const TaskSpec& task : outcome.tasks)
        order_summary += " " + task.id;
      if (outcome.tasks.empty()) order_summary += " no task";
      order_summary += "\n";
    }
    if (!order_error.empty()) order_summary += "  failed: " + order_error + "\n";
  }
  std::string summary =
      "LIVE run: scene " + scene_name + ", " +
      (options.tasks.empty() ? std::string("orders") : "tasks " + tasks.value().source) + "\n" +
      order_summary + std::to_string(frames) + " frames at " + sdk::format_number(options.fps) +
      " fps (" + sdk::format_number(session.time()) + " s), " +
      blend_mode_name(settings.blend_mode) + " blending\n" +
      run_summary(timeline, settings.euler_order) + motion_summary(report.value());
  for (auto [path, text] :
       {std::pair{temporary[1], timeline.to_json()}, std::pair{temporary[2], timeline.to_svg()},
        std::pair{temporary[3], summary},
        std::pair{temporary[4], motion_report_json(report.value())}}) {
    if (Status written = write_text(path, text); !written) return fail(written.error().message);
  }
  for (const ClipOutput& output : clip_outputs) {
    const Clip* clip = session.recorded_clip(output.recording);
    if (clip == nullptr)
      return fail(output.final_path.string() + ": the recording for it kept no frame");
    const Character& model =
        *session.scene().characters[session.recording_character(output.recording)].character;
    auto bytes = io::format_clip_file(output.final_path, model, *clip);
    if (!bytes) return fail(bytes.error().message);
    if (Status written = write_bytes(output.temporary, bytes.value()); !written)
      return fail(written.error().message);
  }
  if (Status committed = outputs.commit(); !committed) return fail(committed.error().message);

  if (!options.quiet) std::cout << summary;
  std::cout << "Outputs: " << poses_path.string() << ", " << timeline_path.string() << ", "
            << svg_path.string() << ", " << summary_path.string() << ", " << metrics_path.string();
  for (const ClipOutput& output : clip_outputs)
    std::cout << ", " << output.final_path.string();
  std::cout << "\n";

  int failed = 0;
  for (const TaskTimeline& task : timeline.tasks()) {
    if (!task.error.empty()) {
      std::cerr << "error: task " << task.id << " failed: " << task.error << "\n";
      ++failed;
    }
  }
  return failed == 0 && order_error.empty() ? kExitOk : kExitFailure;
}

}  // namespace live::cli
