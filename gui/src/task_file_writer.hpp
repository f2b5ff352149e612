// Writing task files: the JSON that `live run --tasks` and live::parse_task_file read. The host
// has a reader only; this writer lives in the GUI until the host offers one (see README.md).
#ifndef LIVE_STUDIO_TASK_FILE_WRITER_HPP
#define LIVE_STUDIO_TASK_FILE_WRITER_HPP

#include <string>

#include "live/host/plugins.hpp"
#include "live/host/task_file.hpp"

namespace live::studio {

// Every task with its complete parameters (nested arrays for FLOAT_ARRAY parameters whose
// elements hold several numbers, as the MCM declares), open ends and unplanned kills left out.
// parse_task_file(format_task_file(f)) gives f back.
std::string format_task_file(const TaskFile& file, const PluginRegistry& plugins);

// Whether two tasks would be written the same (TaskSpec has no operator==: its parameters are
// compared as the file would hold them).
bool same_task(const TaskSpec& a, const TaskSpec& b, const PluginRegistry& plugins);

}  // namespace live::studio

#endif  // LIVE_STUDIO_TASK_FILE_WRITER_HPP
