// The idle the host always keeps: for every character whose description names one
// (Character::idle, character.hpp), a base-priority task that runs from frame 0 for the whole run
// under every other task, so that no bone shows the rest pose unless a task asks for it. The
// task is built from the description alone (its MCM, bones and parameters, and the first of its
// clips the library has), as a task file's task would be: the host knows nothing of the MCM.
#ifndef LIVE_HOST_IDLE_HPP
#define LIVE_HOST_IDLE_HPP

#include <vector>

#include "live/host/plugins.hpp"
#include "live/host/result.hpp"
#include "live/host/session.hpp"

namespace live {

// The id of a character's idle task: "idle", or "idle-2", "idle-3"... when the session already
// has a task of that id.
inline constexpr const char* kIdleTaskId = "idle";

// Adds the idle task of every character that has one: priority base, start 0, open end, on the
// description's bones. Call it once, before the first step (after the task file's tasks, whose
// ids it leaves alone). A description whose default does not apply (the humanoid's `idle` or
// `stand` clip missing from its library) adds nothing; one that names a clip the library lacks,
// or whose task the MCM refuses, is an error naming the character and the description, and
// what turns the idle off.
Result<std::vector<TaskRef>> add_idle_tasks(Session& session, const PluginRegistry& plugins);

}  // namespace live

#endif  // LIVE_HOST_IDLE_HPP
