// livescript: LIVE's own small line-oriented order language (README.md has the grammar).
//
// The parser and the interpreter, with no host: a Library parses scripts into checked order
// definitions, and handle() runs the first one whose pattern matches an order against an
// Environment (the scene to read, where tasks and messages go). The plugin
// (livescript_plugin.cpp) is this library behind the C ABI of live/decision.h; the tests drive it
// directly.
#ifndef LIVE_LIVESCRIPT_HPP
#define LIVE_LIVESCRIPT_HPP

#include <live/common.h>
#include <live/params.h>
#include <live/task.h>
#include <live/cpp/decision.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace live::livescript {

// What one script or one order may cost at most. Scripts have no loops, so a script's size bounds
// an order's work; the step budget says so explicitly and keeps the bound when the limits change.
inline constexpr size_t kMaxScriptBytes = 256 * 1024;
inline constexpr size_t kMaxScripts = 64;
inline constexpr uint32_t kMaxExpressionDepth = 200;  // nested operators, calls and lists
inline constexpr uint32_t kMaxBlockDepth = 32;        // `if` inside `if`
inline constexpr uint64_t kMaxSteps = 100000;         // statements + expression nodes per order
inline constexpr size_t kMaxTextLength = 65536;       // characters of a text value

struct Diagnostic {
  live_log_level level = LIVE_LOG_ERROR;
  std::string file;
  uint32_t line = 0;  // from 1; 0 when unknown
  uint32_t column = 0;
  std::string message;

  // "file:line:column: message", or the message alone when it is about no script.
  std::string text() const;
};

class DiagnosticSink {
 public:
  virtual ~DiagnosticSink() = default;
  virtual void report(const Diagnostic& diagnostic) = 0;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

// What a script reads of the scene.
struct CharacterInfo {
  std::string name;
  Vec3 position;  // where its root stands (y = 0)
  double heading_deg = 0;
  double root_height = 0;
};
struct ObjectInfo {
  std::string name;
  Vec3 position;
  Vec3 size;
  std::string shape;  // "box", "sphere", "capsule", "mesh"
};
struct ClipInfo {
  std::string name;
  double duration = 0;
  Vec3 root_displacement;
};

// A task parameter as the script wrote it, typed from the value (the script does not see the
// MCM's declarations): a number is FLOAT, true/false BOOL, a text STRING, a list of numbers
// FLOAT_ARRAY, a list of texts STRING_LIST. The host converts to the declared type. The SDK's
// types, so that the plugin hands them to the host as they are.
using ParamValue = live::sdk::TaskParam;
// A task statement, evaluated; its params in the order written.
using TaskRequest = live::sdk::TaskRequest;
// Why the host refused a task: its message, and the parameter at fault (or empty).
using Refusal = live::sdk::Refusal;

// The scene a script reads and the host it asks for tasks. Answers are looked up when the script
// asks, so an order sees the scene as it is when it runs.
class Environment : public DiagnosticSink {
 public:
  virtual std::optional<CharacterInfo> first_character() = 0;
  virtual std::optional<ObjectInfo> find_object(const std::string& name) = 0;
  // The names of the scene's objects, for the message about an object it lacks.
  virtual std::vector<std::string> object_names() = 0;
  // A clip of the first character's library.
  virtual std::optional<ClipInfo> find_clip(const std::string& name) = 0;
  // nullopt when the host took the task; else why it refused.
  virtual std::optional<Refusal> add_task(const TaskRequest& request) = 0;
  // Kills a task of this order (by its name) or any task (by its id) at `time` after `now`.
  virtual std::optional<Refusal> kill_task(const std::string& name, double time) = 0;
};

enum class Outcome {
  done,      // the order ran (its tasks, if any, were added)
  no_match,  // no pattern of the loaded scripts matches it
  failed     // an error diagnostic says why
};

struct Script;

// The loaded scripts and their orders.
class Library {
 public:
  Library();
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  // Parses and checks a script. On success its orders are added after those loaded before, or
  // replace the orders of an earlier script of the same file name, in its place. On failure
  // nothing changes and the first error goes to `sink` (file, line, column, expected and found).
  bool load(const std::string& file_name, std::string_view source, DiagnosticSink& sink);

  // Every pattern, in the order they are tried ("walk to <object>").
  const std::vector<std::string>& patterns() const { return patterns_; }

  // Normalises the order (as the host does), runs the first order whose pattern matches it, and
  // reports what it says (info, warnings, errors with the script's line) to `environment`.
  Outcome handle(std::string_view order, Environment& environment) const;

 private:
  void rebuild_patterns();

  std::vector<std::unique_ptr<Script>> scripts_;
  std::vector<std::string> patterns_;
};

// Trimmed, lower case, one space between words, no final '.' or '!' (docs/orders.md): the
// host's own normalisation, from the SDK.
using live::sdk::normalize_order;

}  // namespace live::livescript

#endif  // LIVE_LIVESCRIPT_HPP
