#include "live/host/idle.hpp"

#include <set>
#include <string>

#include "json_reader.hpp"
#include "live/host/task_file.hpp"

namespace live {

namespace {

using nlohmann::json;

std::string unused_id(const Session& session, const std::string& base) {
  std::set<std::string> taken;
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    const Scheduler& scheduler = session.scheduler(c);
    for (uint32_t t = 0; t < scheduler.task_count(); ++t)
      taken.insert(scheduler.task_spec(t).id);
  }
  if (taken.count(base) == 0) return base;
  for (int n = 2;; ++n) {
    std::string id = base + "-" + std::to_string(n);
    if (taken.count(id) == 0) return id;
  }
}

// The first of the description's clips the library holds, or empty.
std::string first_clip(const IdleDescription& idle, const Character& character) {
  for (const std::string& clip : idle.clips)
    if (character.library.find(clip) != nullptr) return clip;
  return {};
}

std::string clip_list(const std::vector<std::string>& clips) {
  std::string list;
  for (const std::string& clip : clips)
    list += (list.empty() ? "\"" : ", \"") + clip + "\"";
  return list;
}

}  // namespace

Result<std::vector<TaskRef>> add_idle_tasks(Session& session, const PluginRegistry& plugins) {
  std::vector<TaskRef> added;
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    const SceneCharacter& placed = session.scene().characters[c];
    if (!placed.character->idle) continue;
    const IdleDescription& idle = *placed.character->idle;
    const std::string who = "the idle of character '" + placed.name + "' (described by " +
                            (idle.source.empty() ? std::string("its model") : idle.source) + ")";
    const std::string off = "; --no-idle or \"idle\": false in the task file turns it off";
    json params = json::parse(idle.params, nullptr, false);
    if (!params.is_object()) return Error{who + ": its params are not a JSON object" + off};
    if (!idle.clip_param.empty()) {
      const std::string clip = first_clip(idle, *placed.character);
      if (clip.empty()) {
        if (!idle.required) continue;  // a default that does not apply: no idle
        return Error{who + ": expected a clip of its library named " + clip_list(idle.clips) +
                     ", found none" + off};
      }
      params[idle.clip_param] = clip;
    }
    json task;
    task["id"] = unused_id(session, kIdleTaskId);
    task["mcm"] = idle.mcm;
    task["character"] = placed.name;
    task["bones"] = idle.bones;
    task["start"] = 0;
    task["priority"] = priority_name(LIVE_PRIORITY_BASE);
    task["params"] = std::move(params);
    auto spec = parse_task(task.dump(), who, "idle", plugins);
    if (!spec) return Error{spec.error().message + off};
    auto ref = session.add_task(spec.value());
    if (!ref) {
      const std::string where = ref.error().where.empty() ? "" : ref.error().where + ": ";
      return Error{who + ": " + where + ref.error().message + off};
    }
    added.push_back(ref.value());
  }
  return added;
}

}  // namespace live
