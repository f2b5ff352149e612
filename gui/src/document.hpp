// The document live-studio edits: a scene, the task list (TaskSpecs, as in a task file) and the
// recordings, and the Session that runs them. A Session cannot remove tasks, so every edit
// rebuilds one from the list and replays it to the current time; scheduling and blending stay
// the host's.
#ifndef LIVE_STUDIO_DOCUMENT_HPP
#define LIVE_STUDIO_DOCUMENT_HPP

#include <QObject>
#include <QString>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "live/host/orders.hpp"
#include "live/host/plugins.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live/host/task_file.hpp"
#include "live/host/timeline.hpp"

namespace live::studio {

// A scene whose characters are copies (their clip libraries too), so that a session's
// recordings never reach the original.
Scene clone_scene(const Scene& scene);

// `count` copies of the scene's first character, a metre and a half apart along x, named
// "<name>", "<name>_2", ... (the benchmark's crowd).
Scene crowd_scene(const Scene& scene, size_t count);

// The demo tasks (the embedded Figure 5 demo) once per character of the scene, ids suffixed
// with the character's number after the first.
Result<TaskFile> demo_tasks(const Scene& scene, const PluginRegistry& plugins);

// Loads the plugins the way `live` does: `extra` first, then LIVE_PLUGIN_PATH, then the folder
// beside the program.
void load_plugins(PluginRegistry& registry, const std::vector<std::filesystem::path>& extra);

// What an order gave: the tasks it made, and the kill commands its scripts sent to tasks of the
// list. Kills are part of the edit (kept as the tasks' kill_at), so that every rebuild replays
// them, a save keeps them and an undo takes them back.
struct OrderResult {
  struct Kill {
    std::string task_id;  // a task of the list
    double time = 0.0;    // seconds
  };
  std::vector<TaskSpec> tasks;  // a kill of one of these is already in its kill_at
  std::vector<Kill> kills;
};

// Where an order goes when tasks of earlier orders have not ended yet.
enum class OrderPlacement {
  // It starts once every earlier order task with an end is over (as `live run` chains orders;
  // open-ended ones, such as standing, go on).
  after_earlier,
  // The earlier order tasks still to run are killed now (fading out), and it starts now.
  replace_earlier,
};

class Document : public QObject {
  Q_OBJECT

 public:
  explicit Document(const PluginRegistry& plugins, QObject* parent = nullptr);
  ~Document() override;

  const PluginRegistry& plugins() const { return plugins_; }

  // --- the scene --------------------------------------------------------------------------
  // The file, or empty for the embedded default.
  const std::filesystem::path& scene_file() const { return scene_file_; }
  Status open_scene(const std::filesystem::path& file);
  void set_scene(Scene scene, std::filesystem::path file = {});
  // The scene as loaded (the session runs a copy).
  const Scene& scene() const { return scene_; }

  // --- the task file ----------------------------------------------------------------------
  const TaskFile& task_file() const { return file_; }
  const std::vector<TaskSpec>& tasks() const { return file_.tasks; }
  const std::filesystem::path& task_file_path() const { return task_file_path_; }
  // Replaces tasks and recordings; the undo history belongs to the caller.
  Status open_task_file(const std::filesystem::path& file);
  void set_task_file(TaskFile file, std::filesystem::path path = {});
  Status save_task_file(const std::filesystem::path& file);
  std::string task_file_text() const;
  bool modified() const { return modified_; }
  void set_modified(bool modified);

  // Whether a task can run in this scene (character, bones, the MCM's own checks), without
  // changing anything; the error names the field.
  Status check_task(const TaskSpec& spec) const;
  // An id no task has: `base`, else base_2, base_3, ...
  std::string unique_id(const std::string& base) const;
  // New tasks' ids made unique among the list's and each other's (base_2, base_3, ...).
  void make_ids_unique(std::vector<TaskSpec>& tasks) const;
  int index_of(const std::string& id) const;  // -1 when absent

  // Edits, for the undo commands: each rebuilds the session at the current time.
  void insert_task(size_t index, TaskSpec spec);
  void remove_task(size_t index);
  void replace_task(size_t index, TaskSpec spec);
  void insert_record(size_t index, TaskFile::Record record);
  void remove_record(size_t index);
  void set_blend_mode(std::optional<BlendMode> mode);

  // --- the run ----------------------------------------------------------------------------
  Session& session() { return *session_; }
  const Session& session() const { return *session_; }
  const TimelineRecorder& timeline() const { return *timeline_; }
  double fps() const { return fps_; }
  void set_fps(double fps);
  // The time of the last computed frame.
  double time() const;
  // The end of the last finite task or recording, plus two seconds (ten with none).
  double duration() const;
  // Computes the next frame.
  void step();
  // Moves to `time` (rounded to a frame): forwards by stepping, backwards by replaying.
  void seek(double time);
  // Rebuilds the session from the list and replays it to the current time.
  void rebuild();
  // Counts rebuilds: within one generation the recorded intervals only grow.
  uint64_t run_generation() const { return run_generation_; }

  // Per task of the list: where it runs, or nothing when the session refused it (then why).
  std::optional<TaskRef> task_ref(size_t index) const { return refs_[index]; }
  const std::string& task_refusal(size_t index) const { return refusals_[index]; }
  // Why the host could not keep the characters' idle in the last rebuild (live/host/idle.hpp),
  // or empty; the task file's "idle": false turns it off.
  const std::string& idle_refusal() const { return idle_refusal_; }
  live_task_state task_state(size_t index) const;
  // The row of the task in timeline().tasks(), or -1.
  int timeline_row(size_t index) const;
  // The bones of a task, resolved in its character's skeleton (empty when refused).
  std::vector<uint32_t> task_bones(size_t index) const;
  // The scene character index a task runs on (its character, else the first), or -1.
  int task_character(size_t index) const;

  // --- orders -----------------------------------------------------------------------------
  // The decision units of the loaded plugins.
  std::vector<std::string> decision_units() const;
  // Runs `order` (split at " and " / ", then " as `live run` does) with the unit on a copy of
  // the run, from the current time or, with tasks of earlier orders still to run, as
  // `placement` says, and returns the tasks it made, ready to add. Nothing is changed. The
  // kills the scripts sent are those the host reports in each OrderOutcome, at their exact
  // times; replacing adds the kills of the earlier order tasks (see OrderResult).
  Result<OrderResult> run_order(const std::string& unit, const std::string& order,
                                OrderPlacement placement = OrderPlacement::after_earlier) const;
  // Several orders, one after the other, as `live run --order A --order B` gives them.
  Result<OrderResult> run_orders(const std::string& unit, const std::vector<std::string>& orders,
                                 OrderPlacement placement = OrderPlacement::after_earlier) const;
  // The patterns the unit understands ("walk to <object>"), as `live orders` lists them, with
  // the order scripts loaded.
  Result<std::vector<std::string>> order_patterns(const std::string& unit) const;
  // Which tasks an order made (kept while the list is edited, not in task files): the order's
  // text, or null for a task made otherwise.
  const std::string* order_of(const std::string& task_id) const;
  void set_order_of(const std::string& task_id, const std::string& order);
  void forget_order_of(const std::string& task_id);
  // The tasks of orders that are not over at the current time (waiting, running, or fading
  // out), by index in the list.
  std::vector<size_t> unfinished_order_tasks() const;
  // Order scripts loaded into every decision unit after its own (as `live run --script`).
  void set_order_scripts(std::vector<std::filesystem::path> scripts) {
    order_scripts_ = std::move(scripts);
    emit order_scripts_changed();
  }
  const std::vector<std::filesystem::path>& order_scripts() const { return order_scripts_; }

  // --- recordings' files --------------------------------------------------------------------
  // A record entry's `save` (relative to the current directory, as `live run` reads it) is
  // written when the run passes the recording's end, again whenever an edit changes what it
  // holds, and on save_task_file(). The file as it will be written.
  static std::filesystem::path recording_file(const TaskFile::Record& record);

  // --- export -----------------------------------------------------------------------------
  // Bakes the run from 0 to duration() for `character` and writes binary glTF.
  Status export_glb(const std::filesystem::path& file, uint32_t character) const;

 signals:
  void scene_changed();
  void tasks_changed();  // the list or a task changed; the session was rebuilt
  void time_changed();   // a frame was computed
  void modified_changed(bool modified);
  void order_scripts_changed();
  // A recording's file was written (error empty) or could not be (error says why).
  void recording_saved(const QString& file, const QString& error);

 private:
  struct Run {
    std::unique_ptr<Session> session;
    std::vector<std::optional<TaskRef>> refs;
    std::vector<std::string> refusals;
    std::string idle_refusal;
    std::vector<std::optional<size_t>> recordings;  // per record entry, the session's
  };
  // A session over a copy of the scene with the list's tasks (refused ones left out).
  Run build_run(const std::vector<TaskSpec>& tasks, bool with_records) const;
  void touch();
  // Writes a record's file from the session's recording, unless the file already holds those
  // bytes; false while the recording has no clip yet. Errors come through recording_saved.
  bool write_recording_file(const TaskFile::Record& record, const Session& session,
                            size_t recording);
  // Writes the files of the live run's finished recordings not written in this run yet.
  void save_finished_recordings();
  // Runs a copy to the last recording's end and writes every record's file.
  Status bake_recordings();

  const PluginRegistry& plugins_;
  Scene scene_;
  std::filesystem::path scene_file_;
  TaskFile file_;
  std::filesystem::path task_file_path_;
  bool modified_ = false;
  double fps_ = 30.0;

  std::unique_ptr<Session> session_;
  std::unique_ptr<TimelineRecorder> timeline_;
  std::vector<std::optional<TaskRef>> refs_;
  std::vector<std::string> refusals_;
  std::string idle_refusal_;
  std::vector<int> timeline_rows_;
  std::vector<std::optional<size_t>> recordings_;  // per record entry, in session_
  std::vector<bool> recording_written_;            // per record entry, in this run
  std::map<std::string, size_t> written_hashes_;   // per file, the bytes last written
  uint64_t run_generation_ = 0;
  std::vector<std::filesystem::path> order_scripts_;
  std::map<std::string, std::string> order_of_;  // task id: the order that made it
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_DOCUMENT_HPP
