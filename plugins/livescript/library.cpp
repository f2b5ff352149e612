// The loaded scripts: loading (parse, check, replace or append) and matching an order against
// their patterns.
#include <string>

#include "livescript_ast.hpp"

namespace live::livescript {
namespace {

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}
bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

std::string quoted(const std::string& text) {
  return "\"" + text + "\"";
}

Diagnostic diagnostic(live_log_level level, const std::string& file, Place place,
                      std::string message) {
  Diagnostic out;
  out.level = level;
  out.file = file;
  out.line = place.line;
  out.column = place.column;
  out.message = std::move(message);
  return out;
}

// An object the order names and the scene lacks is the order's fault, not the script's: the
// message has no script place, and lists the scene's objects with the closest one.
void report_unknown_object(const std::string& name, Environment& environment) {
  Diagnostic out;
  out.message = live::sdk::unknown_object_message(name, environment.object_names());
  environment.report(out);
}

}  // namespace

std::string Diagnostic::text() const {
  std::string out = file;
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on ":" + std::to_string().
  if (line > 0) {
    out += ':';
    out += std::to_string(line);
    if (column > 0) {
      out += ':';
      out += std::to_string(column);
    }
  }
  return out.empty() ? message : out + ": " + message;
}

Library::Library() = default;
Library::~Library() = default;

bool Library::load(const std::string& file_name, std::string_view source, DiagnosticSink& sink) {
  if (source.size() > kMaxScriptBytes) {
    sink.report(diagnostic(LIVE_LOG_ERROR, file_name, Place{},
                           "expected a script of " + std::to_string(kMaxScriptBytes) +
                               " bytes at most, found " + std::to_string(source.size())));
    return false;
  }
  size_t replaced = scripts_.size();
  for (size_t i = 0; i < scripts_.size(); ++i) {
    if (scripts_[i]->file == file_name) replaced = i;
  }
  if (replaced == scripts_.size() && scripts_.size() >= kMaxScripts) {
    sink.report(diagnostic(
        LIVE_LOG_ERROR, file_name, Place{},
        "expected " + std::to_string(kMaxScripts) + " scripts at most in a unit, found one more"));
    return false;
  }
  std::unique_ptr<Script> script;
  try {
    script = parse_script(file_name, source);
  } catch (const ScriptError& error) {
    sink.report(diagnostic(LIVE_LOG_ERROR, file_name, error.place, error.message));
    return false;
  }
  // Scripts are tried in the order they were loaded: say which pattern another script shadows.
  for (const Order& order : script->orders) {
    for (const Pattern& pattern : order.patterns) {
      for (size_t i = 0; i < scripts_.size(); ++i) {
        if (i == replaced) continue;
        for (const Order& other : scripts_[i]->orders) {
          for (const Pattern& p : other.patterns) {
            if (p.text != pattern.text) continue;
            const bool first = i < replaced;
            sink.report(diagnostic(LIVE_LOG_WARNING, file_name, pattern.place,
                                   "the pattern " + quoted(pattern.text) + " is declared by " +
                                       scripts_[i]->file + ":" + std::to_string(p.place.line) +
                                       " too; " + (first ? "that one" : "this one") +
                                       " is tried first"));
          }
        }
      }
    }
  }
  if (replaced < scripts_.size()) {
    scripts_[replaced] = std::move(script);
  } else {
    scripts_.push_back(std::move(script));
  }
  rebuild_patterns();
  return true;
}

void Library::rebuild_patterns() {
  patterns_.clear();
  for (const auto& script : scripts_) {
    for (const Order& order : script->orders) {
      for (const Pattern& pattern : order.patterns)
        patterns_.push_back(pattern.text);
    }
  }
}

Outcome Library::handle(std::string_view order_text, Environment& environment) const {
  const std::string text = normalize_order(order_text);
  for (const auto& script : scripts_) {
    for (const Order& order : script->orders) {
      for (const Pattern& pattern : order.patterns) {
        if (!pattern.has_object) {
          if (text != pattern.text) continue;
          std::optional<ObjectInfo> object;
          if (pattern.binds_object) {
            object = environment.find_object(pattern.bound_object);
            if (!object) {
              report_unknown_object(pattern.bound_object, environment);
              return Outcome::failed;
            }
          }
          return run_order(*script, order, std::move(object), environment);
        }
        if (text.size() <= pattern.prefix.size() + pattern.suffix.size() ||
            !starts_with(text, pattern.prefix) || !ends_with(text, pattern.suffix)) {
          continue;
        }
        const std::string name = text.substr(
            pattern.prefix.size(), text.size() - pattern.prefix.size() - pattern.suffix.size());
        const bool has_article = starts_with(name, "the ");
        std::optional<ObjectInfo> object = environment.find_object(name);
        if (!object && has_article) object = environment.find_object(name.substr(4));
        if (!object) {
          // "walk to the box and sit down" is two orders, which the host splits when no
          // pattern takes the whole.
          if (name.find(" and ") != std::string::npos ||
              name.find(", then ") != std::string::npos) {
            continue;
          }
          report_unknown_object(has_article ? name.substr(4) : name, environment);
          return Outcome::failed;
        }
        return run_order(*script, order, std::move(object), environment);
      }
    }
  }
  return Outcome::no_match;
}

}  // namespace live::livescript
