#include "document.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "live/host/demo.hpp"
#include "live/host/idle.hpp"
#include "live/io/gltf_export.hpp"
#include "live/io/load.hpp"
#include "task_file_writer.hpp"

namespace live::studio {

namespace fs = std::filesystem;

namespace {

// How far an order may run by itself before it counts as endless (as `live run`).
constexpr double kMaxOrderRun = 600.0;

std::shared_ptr<Character> clone_character(const Character& source) {
  auto copy = std::make_shared<Character>();
  copy->name = source.name;
  copy->source = source.source;
  copy->skeleton = source.skeleton;
  copy->rest_root_translation = source.rest_root_translation;
  copy->shape = source.shape;
  copy->body = source.body;
  copy->bone_properties = source.bone_properties;
  copy->end_sites = source.end_sites;
  copy->warnings = source.warnings;
  copy->idle = source.idle;
  for (size_t c = 0; c < source.library.size(); ++c)
    (void)copy->library.add(source.library.at(c));
  return copy;
}

uint64_t frame_at(double time, double fps) {
  return time <= 0.0 ? 0 : static_cast<uint64_t>(std::llround(time * fps));
}

}  // namespace

Scene clone_scene(const Scene& scene) {
  Scene copy;
  copy.source = scene.source;
  copy.objects = scene.objects;
  for (const SceneCharacter& character : scene.characters) {
    SceneCharacter c = character;
    c.character = clone_character(*character.character);
    c.skeleton = c.character->skeleton;
    copy.characters.push_back(std::move(c));
  }
  return copy;
}

Scene crowd_scene(const Scene& scene, size_t count) {
  Scene crowd = clone_scene(scene);
  if (crowd.characters.empty()) return crowd;
  const SceneCharacter first = crowd.characters.front();
  crowd.characters.resize(1);
  for (size_t i = 1; i < count; ++i) {
    SceneCharacter c = first;
    c.character = clone_character(*first.character);
    c.name = first.name + "_" + std::to_string(i + 1);
    c.character->name = c.name;
    const glm::vec3 offset(1.5f * static_cast<float>(i), 0.0f, 0.0f);
    c.position += offset;
    c.rest_root_translation += offset;
    crowd.characters.push_back(std::move(c));
  }
  return crowd;
}

Result<TaskFile> demo_tasks(const Scene& scene, const PluginRegistry& plugins) {
  auto demo = parse_task_file(embedded_demo_tasks(), kEmbeddedDemoName, plugins);
  if (!demo || scene.characters.size() <= 1) return demo;
  TaskFile file = demo.value();
  file.tasks.clear();
  for (size_t c = 0; c < scene.characters.size(); ++c) {
    for (TaskSpec task : demo.value().tasks) {
      task.character = scene.characters[c].name;
      if (c > 0) {
        // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "_" + std::to_string().
        task.id += '_';
        task.id += std::to_string(c + 1);
      }
      file.tasks.push_back(std::move(task));
    }
  }
  return file;
}

void load_plugins(PluginRegistry& registry, const std::vector<fs::path>& extra) {
  registry.load_search_path(plugin_search_path(extra, current_program_path()), extra.size());
}

Document::Document(const PluginRegistry& plugins, QObject* parent)
    : QObject(parent), plugins_(plugins), scene_(default_scene()) {
  rebuild();
}

Document::~Document() {
  timeline_.reset();
  session_.reset();
}

Status Document::open_scene(const fs::path& file) {
  SceneLoaders loaders;
  loaders.character = [](const std::string& model) { return io::load_character(model); };
  loaders.clips = [](const fs::path& path) { return io::load_clips(path); };
  auto scene = load_scene(file, loaders);
  if (!scene) return scene.error();
  set_scene(std::move(scene.value()), file);
  return success();
}

void Document::set_scene(Scene scene, fs::path file) {
  scene_ = std::move(scene);
  scene_file_ = std::move(file);
  rebuild();
  emit scene_changed();
  emit tasks_changed();
}

Status Document::open_task_file(const fs::path& file) {
  auto loaded = load_task_file(file, plugins_);
  if (!loaded) return loaded.error();
  set_task_file(std::move(loaded.value()), file);
  return success();
}

void Document::set_task_file(TaskFile file, fs::path path) {
  file_ = std::move(file);
  order_of_.clear();
  task_file_path_ = std::move(path);
  timeline_.reset();
  session_.reset();
  rebuild();
  set_modified(false);
  emit tasks_changed();
}

std::string Document::task_file_text() const {
  return format_task_file(file_, plugins_);
}

Status Document::save_task_file(const fs::path& file) {
  // Written beside and renamed, so a failed save never leaves half a file in place.
  const fs::path temporary = file.string() + ".saving";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << task_file_text();
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      return Error{file.string() + ": cannot write the file"};
    }
  }
  std::error_code renamed;
  fs::rename(temporary, file, renamed);
  if (renamed) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return Error{file.string() + ": " + renamed.message()};
  }
  file_.source = file.string();
  task_file_path_ = file;
  set_modified(false);
  // The recordings' files go with the task file, as `live run --tasks` would write them; their
  // errors come through recording_saved, the task file itself is saved.
  (void)bake_recordings();
  return success();
}

fs::path Document::recording_file(const TaskFile::Record& record) {
  std::error_code ignored;
  const fs::path file(record.save);
  return file.is_absolute() ? file : fs::absolute(file, ignored);
}

bool Document::write_recording_file(const TaskFile::Record& record, const Session& session,
                                    size_t recording) {
  const Clip* clip = session.recorded_clip(recording);
  if (clip == nullptr) return false;
  const fs::path file = recording_file(record);
  const QString name = QString::fromStdString(file.string());
  const Character& character =
      *session.scene().characters[session.recording_character(recording)].character;
  auto bytes = io::format_clip_file(file, character, *clip);
  if (!bytes) {
    emit recording_saved(name, QString::fromStdString(bytes.error().message));
    return true;
  }
  const size_t hash = std::hash<std::string_view>{}(
      std::string_view(reinterpret_cast<const char*>(bytes.value().data()), bytes.value().size()));
  std::error_code ignored;
  const auto known = written_hashes_.find(file.string());
  if (known != written_hashes_.end() && known->second == hash && fs::exists(file, ignored))
    return true;
  if (Status saved = io::save_clip_file(file, character, *clip); !saved) {
    emit recording_saved(name, QString::fromStdString(saved.error().message));
    return true;
  }
  written_hashes_[file.string()] = hash;
  emit recording_saved(name, QString());
  return true;
}

void Document::save_finished_recordings() {
  for (size_t r = 0; r < file_.records.size() && r < recordings_.size(); ++r) {
    if (recording_written_[r] || file_.records[r].save.empty() || !recordings_[r]) continue;
    recording_written_[r] = write_recording_file(file_.records[r], *session_, *recordings_[r]);
  }
}

Status Document::bake_recordings() {
  double last = -1.0;
  for (const TaskFile::Record& record : file_.records)
    if (!record.save.empty()) last = std::max(last, record.spec.end);
  if (last < 0.0) return success();
  Run run = build_run(file_.tasks, true);
  Session& session = *run.session;
  // An open recording ends with the run: the tasks' duration then.
  const uint64_t frames = frame_at(std::isfinite(last) ? last : duration(), fps_) + 1;
  for (uint64_t f = 0; f < frames; ++f)
    session.step();
  session.finish();
  for (size_t r = 0; r < file_.records.size(); ++r) {
    if (file_.records[r].save.empty() || !run.recordings[r]) continue;
    if (!write_recording_file(file_.records[r], session, *run.recordings[r]))
      return Error{recording_file(file_.records[r]).string() + ": the recording kept no frame"};
  }
  return success();
}

void Document::set_modified(bool modified) {
  if (modified_ == modified) return;
  modified_ = modified;
  emit modified_changed(modified);
}

Status Document::check_task(const TaskSpec& spec) const {
  Session probe(clone_scene(scene_), plugins_, SessionSettings{fps_, BlendMode::quaternion, {}},
                [](live_log_level, const std::string&) {});
  auto added = probe.add_task(spec);
  if (!added) return added.error();
  return success();
}

std::string Document::unique_id(const std::string& base) const {
  if (index_of(base) < 0) return base;
  for (int n = 2;; ++n) {
    std::string id = base + "_" + std::to_string(n);
    if (index_of(id) < 0) return id;
  }
}

void Document::make_ids_unique(std::vector<TaskSpec>& tasks) const {
  std::vector<std::string> taken;
  for (TaskSpec& task : tasks) {
    std::string id = unique_id(task.id);
    for (int n = 2; std::find(taken.begin(), taken.end(), id) != taken.end(); ++n)
      id = unique_id(task.id + "_" + std::to_string(n));
    task.id = id;
    taken.push_back(id);
  }
}

int Document::index_of(const std::string& id) const {
  for (size_t i = 0; i < file_.tasks.size(); ++i)
    if (file_.tasks[i].id == id) return static_cast<int>(i);
  return -1;
}

void Document::touch() {
  rebuild();
  set_modified(true);
  emit tasks_changed();
}

void Document::insert_task(size_t index, TaskSpec spec) {
  index = std::min(index, file_.tasks.size());
  file_.tasks.insert(file_.tasks.begin() + static_cast<std::ptrdiff_t>(index), std::move(spec));
  touch();
}

void Document::remove_task(size_t index) {
  if (index >= file_.tasks.size()) return;
  file_.tasks.erase(file_.tasks.begin() + static_cast<std::ptrdiff_t>(index));
  touch();
}

void Document::replace_task(size_t index, TaskSpec spec) {
  if (index >= file_.tasks.size()) return;
  file_.tasks[index] = std::move(spec);
  touch();
}

void Document::insert_record(size_t index, TaskFile::Record record) {
  index = std::min(index, file_.records.size());
  file_.records.insert(file_.records.begin() + static_cast<std::ptrdiff_t>(index),
                       std::move(record));
  touch();
}

void Document::remove_record(size_t index) {
  if (index >= file_.records.size()) return;
  file_.records.erase(file_.records.begin() + static_cast<std::ptrdiff_t>(index));
  touch();
}

void Document::set_blend_mode(std::optional<BlendMode> mode) {
  file_.blend_mode = mode;
  touch();
}

void Document::set_fps(double fps) {
  if (!(fps > 0.0) || fps == fps_) return;
  const double now = time();
  fps_ = fps;
  timeline_.reset();
  session_.reset();
  rebuild();
  seek(now);
  emit tasks_changed();
}

double Document::time() const {
  return session_ ? session_->time() : 0.0;
}

double Document::duration() const {
  double last = 0.0;
  bool any = false;
  for (const TaskSpec& task : file_.tasks) {
    if (std::isfinite(task.end)) last = std::max(last, task.end), any = true;
    if (std::isfinite(task.kill_at))
      last = std::max(last, task.kill_at + task.fade_out), any = true;
    last = std::max(last, task.start);
  }
  for (const TaskFile::Record& record : file_.records) {
    if (std::isfinite(record.spec.end)) last = std::max(last, record.spec.end), any = true;
  }
  return any || last > 0.0 ? last + 2.0 : 10.0;
}

Document::Run Document::build_run(const std::vector<TaskSpec>& tasks, bool with_records) const {
  SessionSettings settings;
  settings.fps = fps_;
  settings.blend_mode = file_.blend_mode.value_or(BlendMode::quaternion);
  settings.euler_order = file_.euler_order.value_or(EulerOrder::XYZ);
  Run run;
  run.session = std::make_unique<Session>(clone_scene(scene_), plugins_, settings,
                                          [](live_log_level, const std::string&) {});
  for (const TaskSpec& spec : tasks) {
    auto added = run.session->add_task(spec);
    if (added) {
      run.refs.emplace_back(added.value());
      run.refusals.emplace_back();
    } else {
      run.refs.emplace_back(std::nullopt);
      const Error& error = added.error();
      run.refusals.push_back(error.where.empty() ? error.message
                                                 : error.where + ": " + error.message);
    }
  }
  if (with_records) {
    for (const TaskFile::Record& record : file_.records) {
      auto added = run.session->add_recording(record.spec);
      run.recordings.push_back(added ? std::optional<size_t>(added.value()) : std::nullopt);
    }
  }
  // The idle under the list's tasks, as `live run` keeps it.
  if (file_.idle) {
    if (auto idle = add_idle_tasks(*run.session, plugins_); !idle)
      run.idle_refusal = idle.error().message;
  }
  return run;
}

void Document::rebuild() {
  const uint64_t target = session_ ? session_->frame() : 0;
  timeline_.reset();
  Run run = build_run(file_.tasks, true);
  session_ = std::move(run.session);
  refs_ = std::move(run.refs);
  refusals_ = std::move(run.refusals);
  idle_refusal_ = std::move(run.idle_refusal);
  recordings_ = std::move(run.recordings);
  recording_written_.assign(recordings_.size(), false);
  timeline_ = std::make_unique<TimelineRecorder>(*session_);
  ++run_generation_;
  do {
    session_->step();
    timeline_->record();
  } while (session_->frame() < target);
  timeline_rows_.assign(file_.tasks.size(), -1);
  const auto& rows = timeline_->tasks();
  for (size_t i = 0; i < file_.tasks.size(); ++i) {
    if (!refs_[i]) continue;
    for (size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].id == file_.tasks[i].id) timeline_rows_[i] = static_cast<int>(r);
    }
  }
  save_finished_recordings();
  emit time_changed();
}

void Document::step() {
  session_->step();
  timeline_->record();
  save_finished_recordings();
  emit time_changed();
}

void Document::seek(double time) {
  if (!session_) return;
  const uint64_t target = frame_at(time, fps_);
  if (target < session_->frame()) {
    // Replaying from 0 is the only way back: a Session only moves forwards.
    timeline_.reset();
    session_.reset();
    rebuild();
  }
  while (session_->frame() < target) {
    session_->step();
    timeline_->record();
  }
  save_finished_recordings();
  emit time_changed();
}

live_task_state Document::task_state(size_t index) const {
  if (index >= refs_.size() || !refs_[index]) return LIVE_TASK_KILL;
  const TaskRef ref = *refs_[index];
  return session_->scheduler(ref.character).task_state(ref.task);
}

int Document::timeline_row(size_t index) const {
  return index < timeline_rows_.size() ? timeline_rows_[index] : -1;
}

int Document::task_character(size_t index) const {
  if (index >= file_.tasks.size()) return -1;
  const std::string& name = file_.tasks[index].character;
  if (name.empty()) return scene_.characters.empty() ? -1 : 0;
  return scene_.character_index(name);
}

std::vector<uint32_t> Document::task_bones(size_t index) const {
  const int character = task_character(index);
  if (character < 0) return {};
  auto resolved =
      scene_.characters[static_cast<size_t>(character)].skeleton->resolve(file_.tasks[index].bones);
  return resolved ? resolved.value() : std::vector<uint32_t>{};
}

std::vector<std::string> Document::decision_units() const {
  std::vector<std::string> units;
  for (const LoadedPlugin& plugin : plugins_.loaded())
    for (const live_decision_descriptor* unit : plugin.decision_units)
      units.emplace_back(unit->id);
  return units;
}

const std::string* Document::order_of(const std::string& task_id) const {
  const auto found = order_of_.find(task_id);
  return found == order_of_.end() ? nullptr : &found->second;
}

void Document::set_order_of(const std::string& task_id, const std::string& order) {
  order_of_[task_id] = order;
}

void Document::forget_order_of(const std::string& task_id) {
  order_of_.erase(task_id);
}

std::vector<size_t> Document::unfinished_order_tasks() const {
  std::vector<size_t> unfinished;
  for (size_t i = 0; i < file_.tasks.size(); ++i)
    if (order_of(file_.tasks[i].id) != nullptr && refs_[i] && task_state(i) != LIVE_TASK_KILL)
      unfinished.push_back(i);
  return unfinished;
}

Result<std::vector<std::string>> Document::order_patterns(const std::string& unit) const {
  Session probe(clone_scene(scene_), plugins_, SessionSettings{fps_, BlendMode::quaternion, {}},
                [](live_log_level, const std::string&) {});
  auto created = DecisionUnit::create(probe, plugins_, unit);
  if (!created) return created.error();
  for (const fs::path& script : order_scripts_) {
    if (Status loaded = created.value()->load_script_file(script); !loaded) return loaded.error();
  }
  return created.value()->orders();
}

Result<OrderResult> Document::run_order(const std::string& unit, const std::string& order,
                                        OrderPlacement placement) const {
  return run_orders(unit, {order}, placement);
}

Result<OrderResult> Document::run_orders(const std::string& unit,
                                         const std::vector<std::string>& orders,
                                         OrderPlacement placement) const {
  if (orders.empty()) return Error{"no order was given"};
  for (const std::string& order : orders)
    if (normalize_order(order).empty()) return Error{"the order is empty"};
  const std::vector<size_t> earlier = unfinished_order_tasks();
  const double now = time();
  std::vector<TaskSpec> tasks = file_.tasks;
  OrderResult result;
  if (placement == OrderPlacement::replace_earlier) {
    // Killed now in the copy too, so that the order sees the character as they leave it.
    for (size_t index : earlier) {
      tasks[index].kill_at = std::min(tasks[index].kill_at, now);
      result.kills.push_back({tasks[index].id, now});
    }
  }
  Run run = build_run(tasks, false);
  Session& session = *run.session;
  const uint64_t now_frame = session_->frame();
  do {
    session.step();
  } while (session.frame() < now_frame);
  auto created = DecisionUnit::create(session, plugins_, unit);
  if (!created) return created.error();
  DecisionUnit& decision = *created.value();
  for (const fs::path& script : order_scripts_) {
    if (Status loaded = decision.load_script_file(script); !loaded) return loaded.error();
  }
  auto next_time = [&] { return static_cast<double>(session.frame() + 1) / fps_; };
  const double give_up = next_time() + kMaxOrderRun;
  if (placement == OrderPlacement::after_earlier) {
    // As OrderQueue chains orders: the earlier ones' tasks with an end are over first.
    auto earlier_running = [&] {
      for (size_t index : earlier) {
        if (!std::isfinite(tasks[index].end) && !std::isfinite(tasks[index].kill_at)) continue;
        if (!run.refs[index]) continue;
        const TaskRef ref = *run.refs[index];
        if (session.scheduler(ref.character).task_state(ref.task) != LIVE_TASK_KILL) return true;
      }
      return false;
    };
    while (earlier_running()) {
      if (next_time() > give_up)
        return Error{"the earlier orders' tasks were still running " +
                     std::to_string(static_cast<int>(kMaxOrderRun)) +
                     " s from now; replace them instead"};
      session.step();
    }
  }
  OrderQueue queue(decision);
  for (const std::string& order : orders)
    queue.push(order);
  // The orders after the first start when the one before is over: run the copy until then.
  while (true) {
    auto started = queue.update(next_time());
    if (!started) return started.error();
    if (queue.done() || next_time() > give_up) break;
    session.step();
  }
  for (const OrderOutcome& outcome : queue.history())
    for (const TaskSpec& task : outcome.tasks)
      result.tasks.push_back(task);
  if (result.tasks.empty()) return Error{"the order \"" + orders.front() + "\" made no task"};
  // The kills the scripts sent, as the host reports them (by the session's task id, at their
  // exact time): on the order's own tasks they go into their kill_at; on tasks of the list
  // they are part of the edit.
  for (const OrderOutcome& outcome : queue.history()) {
    for (const OrderKill& kill : outcome.kills) {
      auto own = std::find_if(result.tasks.begin(), result.tasks.end(),
                              [&](const TaskSpec& task) { return task.id == kill.task; });
      if (own != result.tasks.end()) {
        own->kill_at = std::min(own->kill_at, kill.time);
      } else if (index_of(kill.task) >= 0) {
        result.kills.push_back({kill.task, kill.time});
      }
    }
  }
  return result;
}

Status Document::export_glb(const fs::path& file, uint32_t character) const {
  if (character >= scene_.characters.size())
    return Error{file.string() + ": the scene has no character " + std::to_string(character)};
  Run run = build_run(file_.tasks, false);
  Session& session = *run.session;
  RecordSpec spec;
  spec.character = scene_.characters[character].name;
  std::string name = "run";
  for (int n = 2; scene_.characters[character].character->library.find(name) != nullptr; ++n)
    name = "run_" + std::to_string(n);
  spec.clip = name;
  auto recording = session.add_recording(spec);
  if (!recording) return Error{file.string() + ": " + recording.error().message};
  const uint64_t frames = frame_at(duration(), fps_) + 1;
  for (uint64_t f = 0; f < frames; ++f)
    session.step();
  session.finish();
  const Clip* clip = session.recorded_clip(recording.value());
  if (clip == nullptr) return Error{file.string() + ": the run kept no frame"};
  const Clip* clips[] = {clip};
  return io::save_glb(file, *session.scene().characters[character].character, clips);
}

}  // namespace live::studio
