#include "live/host/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "json_reader.hpp"
#include "live/host/euler.hpp"
#include "live/host/scheduler.hpp"

namespace live {

namespace {

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, pattern, a, b, c);
  return buffer;
}

nlohmann::json time_value(double t) {
  if (std::isinf(t)) return nullptr;
  // Frame times such as 1/30 print as 0.0333333333; round to microseconds for people.
  return std::round(t * 1e6) / 1e6;
}

std::string escape_xml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const char* state_color(live_task_state state) {
  switch (state) {
    case LIVE_TASK_START:
      return "#f2c744";
    case LIVE_TASK_RUN:
      return "#4caf50";
    case LIVE_TASK_STANDBY:
      return "#b0b7bf";
    default:
      return "none";
  }
}

}  // namespace

TimelineRecorder::TimelineRecorder(const Session& session) : session_(session) {
  task_rows_.resize(session.character_count());
  events_recorded_.assign(session.character_count(), 0);
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    const Skeleton& skeleton = session.scheduler(c).skeleton();
    bone_offsets_.push_back(static_cast<uint32_t>(bones_.size()));
    for (uint32_t b = 0; b < skeleton.bone_count(); ++b) {
      bones_.push_back(BoneTimeline{session.scene().characters[c].name, skeleton.bone_name(b), {}});
    }
  }
  open_.resize(bones_.size());
  add_new_tasks();
}

void TimelineRecorder::add_new_tasks() {
  for (uint32_t c = 0; c < session_.character_count(); ++c) {
    const Scheduler& scheduler = session_.scheduler(c);
    while (task_rows_[c].size() < scheduler.task_count()) {
      const TaskSpec& spec = scheduler.task_spec(static_cast<uint32_t>(task_rows_[c].size()));
      TaskTimeline task;
      task.id = spec.id;
      task.mcm = spec.mcm;
      task.character = session_.scene().characters[c].name;
      task.priority = spec.priority;
      task.start = spec.start;
      task.end = spec.end;
      task.weight = spec.weight;
      task.fade_in = spec.fade_in;
      task.fade_out = spec.fade_out;
      task.kill_at = spec.kill_at;
      task.states.push_back(StateInterval{LIVE_TASK_WAIT, 0.0, 0.0});
      task_rows_[c].push_back(tasks_.size());
      tasks_.push_back(std::move(task));
    }
  }
}

void TimelineRecorder::close(size_t row, double to) {
  OpenWinners& open = open_[row];
  if (open.tasks.empty()) return;
  WinnerInterval interval;
  interval.from = open.from;
  interval.to = to;
  interval.first_rotation = open.first_rotation;
  interval.last_rotation = open.last_rotation;
  interval.middle_rotation = open.samples.empty()
                                 ? open.first_rotation
                                 : open.samples[std::min<size_t>(open.samples.size() - 1,
                                                                 (open.frames / 2) / open.stride)];
  const uint32_t character =
      static_cast<uint32_t>(std::upper_bound(bone_offsets_.begin(), bone_offsets_.end(), row) -
                            bone_offsets_.begin() - 1);
  for (uint32_t task : open.tasks) {
    interval.tasks.push_back(session_.scheduler(character).task_spec(task).id);
  }
  bones_[row].winners.push_back(std::move(interval));
  open.tasks.clear();
}

void TimelineRecorder::copy_statuses() {
  if (session_.task_status_version() == status_version_) return;
  status_version_ = session_.task_status_version();
  for (TaskTimeline& task : tasks_) {
    const std::string* status = session_.task_status(task.id);
    task.status = status != nullptr ? *status : std::string();
  }
}

void TimelineRecorder::record() {
  add_new_tasks();
  copy_statuses();
  const double time = session_.time();
  for (uint32_t c = 0; c < session_.character_count(); ++c) {
    const Scheduler& scheduler = session_.scheduler(c);
    for (const TaskEvent& event : scheduler.events()) {
      TaskTimeline& task = tasks_[task_rows_[c][event.task]];
      task.states.back().to = event.time;
      task.states.push_back(StateInterval{event.to, event.time, event.time});
      if (event.to == LIVE_TASK_KILL) task.error = scheduler.task_error(event.task);
    }
    events_recorded_[c] = scheduler.events().size();
    const Pose& pose = scheduler.pose();
    for (uint32_t b = 0; b < scheduler.skeleton().bone_count(); ++b) {
      const size_t row = bone_offsets_[c] + b;
      scheduler.bone_winners(b, scratch_);
      OpenWinners& open = open_[row];
      if (scratch_ != open.tasks) {
        close(row, time);
        if (!scratch_.empty()) {
          open.tasks = scratch_;
          open.from = time;
          open.first_rotation = pose.local_rotations[b];
          open.samples.clear();
          open.samples.reserve(kMaxSamples);
          open.frames = 0;
          open.stride = 1;
        }
      }
      if (open.tasks.empty()) continue;
      if (open.frames % open.stride == 0) {
        if (open.samples.size() == kMaxSamples) {
          for (size_t k = 0; k < kMaxSamples / 2; ++k)
            open.samples[k] = open.samples[2 * k];
          open.samples.resize(kMaxSamples / 2);
          open.stride *= 2;
        }
        if (open.frames % open.stride == 0) open.samples.push_back(pose.local_rotations[b]);
      }
      ++open.frames;
      open.last_rotation = pose.local_rotations[b];
    }
  }
  end_time_ = time;
}

void TimelineRecorder::finish(double end_time) {
  end_time_ = end_time;
  copy_statuses();  // what the generators said as their tasks ended at shutdown
  for (TaskTimeline& task : tasks_) {
    const Session::TaskMetrics* metrics = session_.task_metrics(task.id);
    task.metrics = metrics != nullptr ? *metrics : Session::TaskMetrics{};
  }
  // The tasks ended at shutdown (Session::finish) change state after the last frame.
  for (uint32_t c = 0; c < session_.character_count(); ++c) {
    const std::span<const TaskEvent> events = session_.scheduler(c).events();
    for (size_t e = events_recorded_[c]; e < events.size(); ++e) {
      TaskTimeline& task = tasks_[task_rows_[c][events[e].task]];
      task.states.back().to = end_time;
      task.states.push_back(StateInterval{events[e].to, end_time, end_time});
    }
    events_recorded_[c] = events.size();
  }
  for (TaskTimeline& task : tasks_)
    task.states.back().to = std::max(task.states.back().to, end_time);
  for (size_t row = 0; row < bones_.size(); ++row)
    close(row, end_time);
}

std::vector<const BoneTimeline*> TimelineRecorder::driven_bones() const {
  std::vector<const BoneTimeline*> driven;
  for (const BoneTimeline& bone : bones_) {
    if (!bone.winners.empty()) driven.push_back(&bone);
  }
  return driven;
}

std::string TimelineRecorder::to_json() const {
  nlohmann::json root;
  root["fps"] = session_.settings().fps;
  root["duration"] = time_value(end_time_);
  root["blend_mode"] = blend_mode_name(session_.settings().blend_mode);
  root["tasks"] = nlohmann::json::array();
  for (const TaskTimeline& task : tasks_) {
    nlohmann::json t;
    t["id"] = task.id;
    t["mcm"] = task.mcm;
    t["character"] = task.character;
    t["priority"] = priority_name(task.priority);
    t["start"] = time_value(task.start);
    t["end"] = time_value(task.end);
    t["fade_in"] = time_value(task.fade_in);
    t["fade_out"] = time_value(task.fade_out);
    t["kill_at"] = time_value(task.kill_at);
    t["states"] = nlohmann::json::array();
    for (const StateInterval& s : task.states) {
      // The KILL state lasts to the end of the run; WAIT before a start is kept, even if empty
      // intervals are not.
      if (s.to <= s.from && s.state != LIVE_TASK_KILL) continue;
      t["states"].push_back({{"state", task_state_name(s.state)},
                             {"from", time_value(s.from)},
                             {"to", time_value(s.to)}});
    }
    if (!task.error.empty()) t["error"] = task.error;
    if (!task.status.empty()) t["status"] = task.status;
    if (!task.metrics.empty()) {
      t["metrics"] = nlohmann::json::object();
      for (const auto& [name, value] : task.metrics)
        t["metrics"][name] = value;
    }
    root["tasks"].push_back(std::move(t));
  }
  root["bones"] = nlohmann::json::array();
  for (const BoneTimeline* bone : driven_bones()) {
    nlohmann::json b;
    b["character"] = bone->character;
    b["bone"] = bone->bone;
    b["winners"] = nlohmann::json::array();
    for (const WinnerInterval& w : bone->winners) {
      b["winners"].push_back(
          {{"from", time_value(w.from)}, {"to", time_value(w.to)}, {"tasks", w.tasks}});
    }
    root["bones"].push_back(std::move(b));
  }
  return root.dump(2) + "\n";
}

std::string TimelineRecorder::to_svg() const {
  // One lane per priority (high on top) after the paper's Figure 5; tasks that overlap in time
  // within a lane get rows of their own.
  const double duration = std::max(end_time_, 1e-6);
  const int left = 150, right = 30, top = 40, row_height = 34, lane_gap = 14, width = 1000;
  const double plot = width - left - right;
  auto x_of = [&](double t) { return left + plot * std::clamp(t / duration, 0.0, 1.0); };

  struct Placed {
    const TaskTimeline* task;
    int lane;
    int row;
  };
  std::vector<Placed> placed;
  int lane_rows[3] = {0, 0, 0};
  for (int lane = 0; lane < 3; ++lane) {
    const live_priority priority = static_cast<live_priority>(2 - lane);
    std::vector<double> row_ends;
    for (const TaskTimeline& task : tasks_) {
      if (task.priority != priority) continue;
      const double begin = task.start;
      const double end = std::isinf(task.end) ? duration : task.end;
      int row = 0;
      while (row < static_cast<int>(row_ends.size()) && row_ends[row] > begin)
        ++row;
      if (row == static_cast<int>(row_ends.size())) row_ends.push_back(end);
      row_ends[row] = end;
      placed.push_back(Placed{&task, lane, row});
    }
    lane_rows[lane] = std::max<int>(1, static_cast<int>(row_ends.size()));
  }
  int lane_y[3];
  int y = top;
  for (int lane = 0; lane < 3; ++lane) {
    lane_y[lane] = y;
    y += lane_rows[lane] * row_height + lane_gap;
  }
  const int axis_y = y;
  const int height = axis_y + 70;
  float max_weight = 0.0f;
  for (const TaskTimeline& task : tasks_) {
    for (int k = 0; k <= 50; ++k)
      max_weight = std::max(max_weight, task.weight.evaluate(k / 50.0));
  }
  if (max_weight <= 0.0f) max_weight = 1.0f;

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << left << "\" y=\"22\" font-size=\"15\">LIVE task timeline ("
      << blend_mode_name(session_.settings().blend_mode) << " blending)</text>\n";
  const char* lane_names[3] = {"high", "medium", "low"};
  for (int lane = 0; lane < 3; ++lane) {
    const int h = lane_rows[lane] * row_height;
    svg << "<rect x=\"" << left << "\" y=\"" << lane_y[lane] << "\" width=\"" << plot
        << "\" height=\"" << h << "\" fill=\"#f5f6f8\"/>\n";
    svg << "<text x=\"10\" y=\"" << lane_y[lane] + h / 2 + 4 << "\">priority " << lane_names[lane]
        << "</text>\n";
  }
  for (const Placed& p : placed) {
    const TaskTimeline& task = *p.task;
    const int bar_y = lane_y[p.lane] + p.row * row_height + 4;
    const int bar_h = row_height - 8;
    for (const StateInterval& s : task.states) {
      if (s.to <= s.from || std::string(state_color(s.state)) == "none") continue;
      svg << "<rect x=\"" << format("%.2f", x_of(s.from)) << "\" y=\"" << bar_y << "\" width=\""
          << format("%.2f", std::max(0.5, x_of(s.to) - x_of(s.from))) << "\" height=\"" << bar_h
          << "\" fill=\"" << state_color(s.state) << "\"><title>" << escape_xml(task.id) << " "
          << task_state_name(s.state) << format(" %.2f-%.2f s", s.from, s.to)
          << "</title></rect>\n";
    }
    // The planned interval, outlined, with the weight function drawn inside, times the fades
    // (so that a hand-over shows as one ramp going down while the other goes up).
    const double end = std::isinf(task.end) ? duration : task.end;
    const double fade_end =
        std::isfinite(task.kill_at) ? std::min(task.end, task.kill_at + task.fade_out) : task.end;
    svg << "<rect x=\"" << format("%.2f", x_of(task.start)) << "\" y=\"" << bar_y << "\" width=\""
        << format("%.2f", std::max(0.5, x_of(end) - x_of(task.start))) << "\" height=\"" << bar_h
        << "\" fill=\"none\" stroke=\"#333\"/>\n";
    svg << "<polyline fill=\"none\" stroke=\"#1f3c88\" stroke-width=\"1.5\" points=\"";
    for (int k = 0; k <= 80; ++k) {
      const double u = k / 80.0;
      const double t = task.start + u * (end - task.start);
      const double w = task.weight.evaluate(std::isinf(task.end) ? 0.0 : u) *
                       fade_factor(t, task.start, fade_end, task.fade_in, task.fade_out) /
                       max_weight;
      svg << format("%.2f,%.2f ", x_of(t), bar_y + bar_h - 2 - w * (bar_h - 4));
    }
    svg << "\"/>\n";
    svg << "<text x=\"" << format("%.2f", x_of(task.start) + 4) << "\" y=\"" << bar_y + 13 << "\">"
        << escape_xml(task.id) << " (" << escape_xml(task.mcm) << ")"
        << (task.status.empty() ? std::string() : ": " + escape_xml(task.status)) << "</text>\n";
  }
  // Time axis with a tick every "nice" step.
  svg << "<line x1=\"" << left << "\" y1=\"" << axis_y << "\" x2=\"" << left + plot << "\" y2=\""
      << axis_y << "\" stroke=\"#333\"/>\n";
  double step = 1.0;
  for (double s : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0}) {
    step = s;
    if (duration / s <= 16) break;
  }
  for (double t = 0.0; t <= duration + 1e-9; t += step) {
    svg << "<line x1=\"" << format("%.2f", x_of(t)) << "\" y1=\"" << axis_y << "\" x2=\""
        << format("%.2f", x_of(t)) << "\" y2=\"" << axis_y + 5 << "\" stroke=\"#333\"/>"
        << "<text x=\"" << format("%.2f", x_of(t)) << "\" y=\"" << axis_y + 18
        << "\" text-anchor=\"middle\">" << format("%g", t) << "</text>\n";
  }
  svg << "<text x=\"" << left + plot / 2 << "\" y=\"" << axis_y + 34
      << "\" text-anchor=\"middle\">time (s)</text>\n";
  int legend_x = left;
  for (live_task_state s : {LIVE_TASK_START, LIVE_TASK_RUN, LIVE_TASK_STANDBY}) {
    svg << "<rect x=\"" << legend_x << "\" y=\"" << axis_y + 46
        << "\" width=\"14\" height=\"14\" fill=\"" << state_color(s) << "\"/><text x=\""
        << legend_x + 20 << "\" y=\"" << axis_y + 57 << "\">" << task_state_name(s) << "</text>\n";
    legend_x += 110;
  }
  svg << "<polyline points=\"" << legend_x << "," << axis_y + 57 << " " << legend_x + 14 << ","
      << axis_y + 49 << "\" stroke=\"#1f3c88\" stroke-width=\"1.5\"/><text x=\"" << legend_x + 20
      << "\" y=\"" << axis_y + 57 << "\">weight function</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

namespace {

using jsonio::json;

// A time of timeline.json: seconds, or null for none (an open end, no kill).
Result<double> read_time(const jsonio::Reader& reader, const json& object, const std::string& path,
                         const char* key, bool required, double absent) {
  const std::string at = jsonio::key_path(path, key);
  if (!object.contains(key)) {
    if (required) return reader.fail(path, std::string("expected the key \"") + key + "\"");
    return absent;
  }
  if (object[key].is_null()) return kOpenEnd;
  return reader.number(object[key], at, 0.0, 1e9);
}

Result<std::string> read_text(const jsonio::Reader& reader, const json& object,
                              const std::string& path, const char* key) {
  if (!object.contains(key))
    return reader.fail(path, std::string("expected the key \"") + key + "\"");
  return reader.text(object[key], jsonio::key_path(path, key));
}

Result<StateInterval> read_state(const jsonio::Reader& reader, const json& value,
                                 const std::string& path) {
  if (!value.is_object()) return reader.expected(path, "an object", value);
  auto name = read_text(reader, value, path, "state");
  if (!name) return name.error();
  StateInterval interval;
  bool known = false;
  for (int s = LIVE_TASK_WAIT; s <= LIVE_TASK_KILL; ++s)
    if (name.value() == task_state_name(static_cast<live_task_state>(s))) {
      interval.state = static_cast<live_task_state>(s);
      known = true;
    }
  if (!known)
    return reader.expected(jsonio::key_path(path, "state"), "WAIT, START, RUN, STANDBY or KILL",
                           value["state"]);
  auto from = read_time(reader, value, path, "from", true, 0.0);
  if (!from) return from.error();
  auto to = read_time(reader, value, path, "to", true, 0.0);
  if (!to) return to.error();
  interval.from = from.value();
  interval.to = to.value();
  return interval;
}

Result<TaskTimeline> read_task(const jsonio::Reader& reader, const json& value,
                               const std::string& path) {
  if (!value.is_object()) return reader.expected(path, "an object", value);
  TaskTimeline task;
  for (auto [key, target] : {std::pair{"id", &task.id}, std::pair{"mcm", &task.mcm},
                             std::pair{"character", &task.character}}) {
    auto text = read_text(reader, value, path, key);
    if (!text) return text.error();
    *target = text.value();
  }
  auto priority = read_text(reader, value, path, "priority");
  if (!priority) return priority.error();
  const std::optional<live_priority> parsed_priority = parse_priority(priority.value());
  if (!parsed_priority)
    return reader.expected(jsonio::key_path(path, "priority"), "low, medium or high",
                           value["priority"]);
  task.priority = *parsed_priority;
  struct Time {
    const char* key;
    double* target;
    bool required;
    double absent;
  };
  for (const Time& time :
       {Time{"start", &task.start, true, 0.0}, Time{"end", &task.end, true, 0.0},
        Time{"fade_in", &task.fade_in, false, 0.0}, Time{"fade_out", &task.fade_out, false, 0.0},
        Time{"kill_at", &task.kill_at, false, kOpenEnd}}) {
    auto read = read_time(reader, value, path, time.key, time.required, time.absent);
    if (!read) return read.error();
    *time.target = read.value();
  }
  const std::string states_path = jsonio::key_path(path, "states");
  if (!value.contains("states") || !value["states"].is_array())
    return reader.expected(states_path, "an array of states",
                           value.contains("states") ? value["states"] : json());
  for (size_t i = 0; i < value["states"].size(); ++i) {
    auto state = read_state(reader, value["states"][i], jsonio::index_path(states_path, i));
    if (!state) return state.error();
    task.states.push_back(state.value());
  }
  if (value.contains("metrics")) {
    const std::string metrics_path = jsonio::key_path(path, "metrics");
    if (!value["metrics"].is_object())
      return reader.expected(metrics_path, "an object of figures", value["metrics"]);
    for (auto it = value["metrics"].begin(); it != value["metrics"].end(); ++it) {
      auto figure =
          reader.number(it.value(), jsonio::key_path(metrics_path, it.key()), -1e300, 1e300);
      if (!figure) return figure.error();
      task.metrics.push_back({it.key(), figure.value()});
    }
  }
  return task;
}

Result<BoneTimeline> read_bone(const jsonio::Reader& reader, const json& value,
                               const std::string& path) {
  if (!value.is_object()) return reader.expected(path, "an object", value);
  BoneTimeline bone;
  for (auto [key, target] :
       {std::pair{"character", &bone.character}, std::pair{"bone", &bone.bone}}) {
    auto text = read_text(reader, value, path, key);
    if (!text) return text.error();
    *target = text.value();
  }
  const std::string winners_path = jsonio::key_path(path, "winners");
  if (!value.contains("winners") || !value["winners"].is_array())
    return reader.expected(winners_path, "an array of intervals",
                           value.contains("winners") ? value["winners"] : json());
  for (size_t i = 0; i < value["winners"].size(); ++i) {
    const json& w = value["winners"][i];
    const std::string at = jsonio::index_path(winners_path, i);
    if (!w.is_object()) return reader.expected(at, "an object", w);
    WinnerInterval interval;
    auto from = read_time(reader, w, at, "from", true, 0.0);
    if (!from) return from.error();
    auto to = read_time(reader, w, at, "to", true, 0.0);
    if (!to) return to.error();
    interval.from = from.value();
    interval.to = to.value();
    const std::string tasks_path = jsonio::key_path(at, "tasks");
    if (!w.contains("tasks") || !w["tasks"].is_array())
      return reader.expected(tasks_path, "an array of task ids",
                             w.contains("tasks") ? w["tasks"] : json());
    for (size_t t = 0; t < w["tasks"].size(); ++t) {
      auto id = reader.text(w["tasks"][t], jsonio::index_path(tasks_path, t));
      if (!id) return id.error();
      interval.tasks.push_back(id.value());
    }
    bone.winners.push_back(std::move(interval));
  }
  return bone;
}

}  // namespace

Result<TimelineFile> parse_timeline_json(std::string_view text, const std::string& source) {
  const jsonio::Reader reader(source);
  auto parsed = reader.parse(text);
  if (!parsed) return parsed.error();
  const json& root = parsed.value();
  if (!root.is_object()) return reader.expected("", "an object", root);
  TimelineFile file;
  if (root.contains("fps")) {
    auto fps = reader.number(root["fps"], "fps", 1e-6, 1e6);
    if (!fps) return fps.error();
    file.fps = fps.value();
  }
  auto duration = read_time(reader, root, "", "duration", false, 0.0);
  if (!duration) return duration.error();
  file.duration = duration.value();
  for (const char* key : {"tasks", "bones"}) {
    if (!root.contains(key) || !root[key].is_array())
      return reader.expected(key, "an array", root.contains(key) ? root[key] : json());
    for (size_t i = 0; i < root[key].size(); ++i) {
      const std::string path = jsonio::index_path(key, i);
      if (std::string_view(key) == "tasks") {
        auto task = read_task(reader, root[key][i], path);
        if (!task) return task.error();
        file.tasks.push_back(std::move(task.value()));
      } else {
        auto bone = read_bone(reader, root[key][i], path);
        if (!bone) return bone.error();
        file.bones.push_back(std::move(bone.value()));
      }
    }
  }
  return file;
}

std::string run_summary(const TimelineRecorder& timeline, EulerOrder order) {
  std::ostringstream out;
  out << "Tasks:\n";
  for (const TaskTimeline& task : timeline.tasks()) {
    out << "  " << task.id << " (" << task.mcm << ", " << priority_name(task.priority) << ", "
        << (std::isinf(task.end) ? format("from %g s, no end", task.start)
                                 : format("%g-%g s", task.start, task.end));
    if (std::isfinite(task.kill_at)) out << format(", killed at %g s", task.kill_at);
    out << "):";
    for (const StateInterval& s : task.states) {
      if (s.to <= s.from && s.state != LIVE_TASK_KILL) continue;
      out << " " << task_state_name(s.state);
      if (s.state != LIVE_TASK_KILL)
        out << format(" %.2f-%.2f", s.from, s.to);
      else
        out << format(" at %.2f", s.from);
    }
    if (!task.error.empty()) out << "\n    failed: " << task.error;
    if (!task.status.empty()) out << "\n    status: " << task.status;
    out << "\n";
  }
  out << "Bones (who won them, and the rotation at the start, middle and end, Euler "
      << euler_order_name(order) << " in degrees):\n";
  auto degrees = [&](const live_quat& q) {
    const glm::dvec3 e = quat_to_euler(q, order) / sdk::kDegreesToRadians;
    auto clean = [](double x) { return std::fabs(x) < 0.05 ? 0.0 : x; };  // no "-0.0"
    return format("(%.1f, %.1f, %.1f)", clean(e.x), clean(e.y), clean(e.z));
  };
  for (const BoneTimeline* bone : timeline.driven_bones()) {
    out << "  " << bone->character << "." << bone->bone << "\n";
    for (const WinnerInterval& w : bone->winners) {
      std::string who;
      for (const std::string& id : w.tasks)
        who += (who.empty() ? "" : " + ") + id;
      out << "    " << format("%6.2f-%6.2f s  ", w.from, w.to) << who << ": ";
      // The rotation at the start, the middle and the end of the interval, each shown once when
      // they are the same.
      std::string shown;
      for (const live_quat* q : {&w.first_rotation, &w.middle_rotation, &w.last_rotation}) {
        const std::string text = degrees(*q);
        if (shown.size() >= text.size() &&
            shown.compare(shown.size() - text.size(), text.size(), text) == 0) {
          continue;
        }
        shown += (shown.empty() ? "" : " -> ") + text;
      }
      out << shown << "\n";
    }
  }
  return out.str();
}

}  // namespace live
