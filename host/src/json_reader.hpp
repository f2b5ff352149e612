// Reading JSON files with messages that name the file, the JSON path, what was expected and
// what was found: `tasks.json: tasks[2].priority: expected low, medium or high, found "urgent"`.
#ifndef LIVE_HOST_JSON_READER_HPP
#define LIVE_HOST_JSON_READER_HPP

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "live/host/result.hpp"

namespace live::jsonio {

using nlohmann::json;

// How a value reads in a message: 3, "text", an object, an array of 2, null.
inline std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return value.dump();
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return value.dump();
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array of " + std::to_string(value.size());
    default:
      return "a value of another kind";
  }
}

inline std::string index_path(const std::string& path, size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

inline std::string key_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  Error fail(const std::string& path, const std::string& message) const {
    // Without a source (a task a decision unit asks for: the caller names the order) the message
    // starts at the path.
    return Error{
        (source_.empty() ? "" : source_ + ": ") + (path.empty() ? "" : path + ": ") + message,
        path};
  }
  Error expected(const std::string& path, const std::string& what, const json& found) const {
    return fail(path, "expected " + what + ", found " + describe(found));
  }

  // Parses text; a syntax error names the line and the column.
  Result<nlohmann::json> parse(std::string_view text) const {
    try {
      return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::parse_error& e) {
      std::string detail = e.what();
      const size_t colon = detail.find(": ", detail.find("parse error"));
      if (colon != std::string::npos) detail = detail.substr(colon + 2);
      return Error{place(text, e.byte > 0 ? e.byte - 1 : 0) + ": malformed JSON: " + detail};
    } catch (const nlohmann::json::exception& e) {
      // A number too large for a double ("number overflow parsing '1e999'") comes without a
      // position: find the token it quotes.
      std::string detail = e.what();
      const size_t bracket = detail.find("] ");
      if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
      size_t offset = std::string_view::npos;
      const size_t open = detail.find('\'');
      const size_t close = detail.rfind('\'');
      if (open != std::string::npos && close > open) {
        offset = text.find(detail.substr(open + 1, close - open - 1));
      }
      return Error{(offset == std::string_view::npos ? source_ : place(text, offset)) +
                   ": malformed JSON: " + detail};
    }
  }

  // Refuses keys outside `allowed`, so that a misspelt key is not silently ignored.
  std::optional<Error> check_keys(const json& object, const std::string& path,
                                  std::initializer_list<std::string_view> allowed) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      for (std::string_view key : allowed)
        known = known || it.key() == key;
      if (!known) {
        std::string list;
        for (std::string_view key : allowed)
          list += (list.empty() ? "" : ", ") + std::string(key);
        return fail(key_path(path, it.key()), "unknown key; expected one of " + list);
      }
    }
    return std::nullopt;
  }

  Result<double> number(const json& value, const std::string& path, double min_value,
                        double max_value) const {
    if (!value.is_number()) return expected(path, "a number", value);
    const double x = value.get<double>();
    if (!std::isfinite(x) || x < min_value || x > max_value) {
      return expected(path, "a number in [" + format(min_value) + ", " + format(max_value) + "]",
                      value);
    }
    return x;
  }

  Result<std::string> text(const json& value, const std::string& path) const {
    if (!value.is_string()) return expected(path, "a text", value);
    return value.get<std::string>();
  }

  // "file:line:column" of a byte offset in text.
  std::string place(std::string_view text, size_t offset) const {
    size_t line = 1, column = 1;
    for (size_t i = 0; i < offset && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return source_ + ":" + std::to_string(line) + ":" + std::to_string(column);
  }

  static std::string format(double x) {
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", x);
    return buffer;
  }

 private:
  std::string source_;
};

}  // namespace live::jsonio

#endif  // LIVE_HOST_JSON_READER_HPP
