// Task files: the JSON that `live run --tasks` reads and the GUI saves.
//
//   { "blend_mode": "euler", "euler_order": "XYZ",
//     "tasks": [ { "id": "t1", "mcm": "pose", "bones": ["RightForeArm"], "start": 2, "end": 30,
//                  "priority": "low", "weight": { "shape": "constant", "value": 1 },
//                  "fade_in": 0, "fade_out": 0, "kill_at": 12, "character": "humanoid",
//                  "params": { "euler_deg": [30, 0, 0], "order": "XYZ" } } ],
//     "record": [ { "clip": "wave", "bones": ["right_arm"], "start": 1, "end": 3,
//                   "character": "humanoid", "save": "wave.glb" } ],
//     "idle": false }
//
// A record entry keeps the final pose of its bones (default: all) between start and end as a
// clip in the character's library; `save` (optional, .glb or .bvh, relative to the current
// directory) also writes that clip to a file when the run ends. `idle` (default true): whether
// the host keeps each character's idle under the tasks (idle.hpp).
//
// Every error names the file, the JSON path (tasks[2].priority), what was expected and what was
// found. Parameters are checked against the MCM's declarations here; the bones, the character and
// the MCM's own checks come when the tasks are added to a Session.
#ifndef LIVE_HOST_TASK_FILE_HPP
#define LIVE_HOST_TASK_FILE_HPP

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/blend.hpp"
#include "live/host/plugins.hpp"
#include "live/host/recorder.hpp"
#include "live/host/result.hpp"
#include "live/host/session.hpp"
#include "live/host/task.hpp"

namespace live {

struct TaskFile {
  std::string source;  // the file name, for messages
  std::optional<BlendMode> blend_mode;
  std::optional<EulerOrder> euler_order;
  std::vector<TaskSpec> tasks;
  struct Record {
    RecordSpec spec;
    std::string save;  // a file for the clip, or empty
  };
  std::vector<Record> records;
  bool idle = true;  // the host keeps each character's idle (idle.hpp)
};

Result<TaskFile> parse_task_file(std::string_view text, const std::string& source,
                                 const PluginRegistry& plugins);
// One task object, as in a task file's "tasks" array, given as JSON text (the decision unit
// builds one per script request); errors name `source` and start at `path`.
Result<TaskSpec> parse_task(std::string_view task_json, const std::string& source,
                            const std::string& path, const PluginRegistry& plugins);
Result<TaskFile> load_task_file(const std::filesystem::path& file, const PluginRegistry& plugins);

// Adds every task of the file to the session, stopping at the first refusal, whose message then
// names the file and the JSON path of the refused field.
Result<std::vector<TaskRef>> add_tasks(Session& session, const TaskFile& file);
// The same for the file's record entries; returns the session's recording indices.
Result<std::vector<size_t>> add_records(Session& session, const TaskFile& file);

}  // namespace live

#endif  // LIVE_HOST_TASK_FILE_HPP
