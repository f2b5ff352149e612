#include "replay.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "spacemouse.hpp"

namespace live::capture {

namespace {

struct Token {
  std::string_view text;
  size_t column = 0;  // 1-based
};

// The words of one line (a comment cut off), with their columns.
std::vector<Token> tokens_of(std::string_view line) {
  std::vector<Token> tokens;
  const size_t comment = line.find('#');
  if (comment != std::string_view::npos) line = line.substr(0, comment);
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
      ++i;
    const size_t begin = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t')
      ++i;
    if (i > begin) tokens.push_back(Token{line.substr(begin, i - begin), begin + 1});
  }
  return tokens;
}

std::string quoted(std::string_view text) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "lit" + std::string.
  std::string out = "\"";
  out += text.substr(0, 40);
  out += text.size() > 40 ? "...\"" : "\"";
  return out;
}

bool parse_double(std::string_view text, double& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

bool parse_hex(std::string_view text, size_t digits, uint32_t& value) {
  if (text.size() != digits) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, 16);
  return ec == std::errc() && ptr == end;
}

bool parse_count(std::string_view text, uint32_t& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

class Parser {
 public:
  Parser(const std::string& file, Replay& out, std::string& error)
      : file_(file), out_(out), error_(error) {}

  bool run(std::string_view text) {
    out_ = Replay{};
    out_.file = file_;
    size_t begin = 0;
    bool header = false, device = false;
    double last_time = 0.0;
    bool unplugged = false;
    while (begin <= text.size()) {
      size_t end = text.find('\n', begin);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(begin, end - begin);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      ++line_;
      begin = end + 1;
      const std::vector<Token> tokens = tokens_of(line);
      if (tokens.empty()) continue;
      line_end_ = line.size() + 1;
      last_line_ = line_;
      if (!header) {
        if (tokens.size() != 2 || tokens[0].text != "live-replay" || tokens[1].text != "1") {
          return fail(tokens[0].column,
                      "expected the header 'live-replay 1' (a LIVE replay file, version 1), "
                      "found " +
                          quoted(line));
        }
        header = true;
        continue;
      }
      const std::string_view word = tokens[0].text;
      if (word == "device") {
        if (device) return fail(tokens[0].column, "expected one device line, found a second");
        if (!read_device(tokens, line)) return false;
        device = true;
        continue;
      }
      if (word == "sensors") {
        if (!device) return fail(tokens[0].column, "expected the device line before 'sensors'");
        if (!out_.events.empty()) {
          return fail(tokens[0].column, "expected 'sensors' before the first event");
        }
        if (out_.kind != DeviceKind::tracker) {
          return fail(tokens[0].column, "expected 'sensors' only for a tracker, found it for a " +
                                            std::string(device_kind_name(out_.kind)));
        }
        uint32_t count = 0;
        if (tokens.size() != 2 || !parse_count(tokens[1].text, count) || count < 1 ||
            count > kMaxSensors) {
          return fail(tokens.size() > 1 ? tokens[1].column : line_end_,
                      "expected a sensor count from 1 to " + std::to_string(kMaxSensors) +
                          ", found " + (tokens.size() > 1 ? quoted(tokens[1].text) : "nothing"));
        }
        out_.sensors = count;
        continue;
      }
      // An event: TIME KIND ...
      if (!device) {
        return fail(tokens[0].column,
                    "expected the device line ('device KIND VENDOR PRODUCT "
                    "NAME') before the first event, found " +
                        quoted(word));
      }
      double time = 0.0;
      if (!parse_double(word, time) || time < 0.0) {
        return fail(tokens[0].column,
                    "expected a time in seconds (a number of 0 or more) or a keyword, found " +
                        quoted(word));
      }
      if (time < last_time) {
        return fail(tokens[0].column, "expected a time of " + format(last_time) +
                                          " s or later (times never decrease), found " +
                                          quoted(word));
      }
      last_time = time;
      if (tokens.size() < 2) return fail(line_end_, "expected an event after the time, found none");
      const std::string_view kind = tokens[1].text;
      ReplayEvent event;
      event.time = time;
      if (kind == "report") {
        if (!read_report(tokens, event)) return false;
      } else if (kind == "reading") {
        if (!read_reading(tokens, event)) return false;
      } else if (kind == "unplug" || kind == "replug") {
        if (tokens.size() > 2) return fail(tokens[2].column, "expected the end of the line");
        const bool unplug = kind == "unplug";
        if (unplug == unplugged) {
          return fail(tokens[1].column, unplug
                                            ? "expected 'replug': the device is already unplugged"
                                            : "expected 'unplug' first: the device is plugged in");
        }
        unplugged = unplug;
        event.kind = unplug ? EventKind::unplug : EventKind::replug;
      } else {
        return fail(tokens[1].column,
                    "expected an event (report, reading, unplug or replug), found " + quoted(kind));
      }
      out_.events.push_back(event);
    }
    // What is missing at the end is reported at the end of the last line that said something.
    line_ = std::max<size_t>(last_line_, 1);
    if (!header) return fail(1, "expected the header 'live-replay 1', found an empty file");
    if (!device) return fail(line_end_, "expected a device line, found the end of the file");
    return true;
  }

 private:
  static std::string format(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
  }

  bool fail(size_t column, const std::string& message) {
    error_ = file_ + ":" + std::to_string(line_) + ":" + std::to_string(column) + ": " + message;
    return false;
  }

  bool read_device(const std::vector<Token>& tokens, std::string_view line) {
    if (tokens.size() < 4) {
      return fail(tokens.size() > 1 ? tokens.back().column + tokens.back().text.size() : line_end_,
                  "expected 'device KIND VENDOR PRODUCT [NAME]', found too few words");
    }
    const std::string_view kind = tokens[1].text;
    if (kind == "spacemouse") {
      out_.kind = DeviceKind::spacemouse;
    } else if (kind == "tracker") {
      out_.kind = DeviceKind::tracker;
    } else if (kind == "hid") {
      out_.kind = DeviceKind::hid;
    } else {
      return fail(tokens[1].column,
                  "expected a device kind (spacemouse, tracker or hid), found " + quoted(kind));
    }
    uint32_t vendor = 0, product = 0;
    if (!parse_hex(tokens[2].text, 4, vendor)) {
      return fail(tokens[2].column,
                  "expected a vendor id of 4 hex digits (256f), found " + quoted(tokens[2].text));
    }
    if (!parse_hex(tokens[3].text, 4, product)) {
      return fail(tokens[3].column,
                  "expected a product id of 4 hex digits (c635), found " + quoted(tokens[3].text));
    }
    out_.vendor = static_cast<uint16_t>(vendor);
    out_.product = static_cast<uint16_t>(product);
    if (tokens.size() > 4) {
      const size_t from = tokens[4].column - 1;
      const Token& last = tokens.back();
      out_.name = std::string(line.substr(from, last.column - 1 + last.text.size() - from));
    }
    return true;
  }

  bool read_report(const std::vector<Token>& tokens, ReplayEvent& event) {
    if (out_.kind == DeviceKind::tracker) {
      return fail(tokens[1].column, "expected 'reading' events from a tracker, found a report");
    }
    if (tokens.size() < 3) return fail(line_end_, "expected the report's bytes in hex, found none");
    if (tokens.size() - 2 > kMaxReportSize) {
      return fail(tokens[2 + kMaxReportSize].column,
                  "expected at most " + std::to_string(kMaxReportSize) +
                      " bytes in a report, found " + std::to_string(tokens.size() - 2));
    }
    event.kind = EventKind::report;
    event.offset = static_cast<uint32_t>(out_.bytes.size());
    event.size = static_cast<uint32_t>(tokens.size() - 2);
    for (size_t i = 2; i < tokens.size(); ++i) {
      uint32_t byte = 0;
      if (!parse_hex(tokens[i].text, 2, byte)) {
        return fail(tokens[i].column,
                    "expected a byte as 2 hex digits (0a), found " + quoted(tokens[i].text));
      }
      out_.bytes.push_back(static_cast<uint8_t>(byte));
    }
    return true;
  }

  bool read_reading(const std::vector<Token>& tokens, ReplayEvent& event) {
    if (out_.kind != DeviceKind::tracker) {
      return fail(tokens[1].column, std::string("expected reports from a ") +
                                        device_kind_name(out_.kind) + ", found a reading");
    }
    if (tokens.size() != 10) {
      return fail(tokens.size() > 10 ? tokens[10].column : line_end_,
                  "expected 'TIME reading SENSOR x y z qx qy qz qw' (8 values after 'reading'), "
                  "found " +
                      std::to_string(tokens.size() - 2));
    }
    uint32_t sensor = 0;
    if (!parse_count(tokens[2].text, sensor) || sensor >= out_.sensors) {
      return fail(tokens[2].column, "expected a sensor from 0 to " +
                                        std::to_string(out_.sensors - 1) + " (the file has " +
                                        std::to_string(out_.sensors) + "), found " +
                                        quoted(tokens[2].text));
    }
    double numbers[7];
    for (int i = 0; i < 7; ++i) {
      if (!parse_double(tokens[3 + i].text, numbers[i])) {
        return fail(tokens[3 + i].column, "expected a number, found " + quoted(tokens[3 + i].text));
      }
    }
    const double norm = std::sqrt(numbers[3] * numbers[3] + numbers[4] * numbers[4] +
                                  numbers[5] * numbers[5] + numbers[6] * numbers[6]);
    if (!(std::fabs(norm - 1.0) <= 1e-3)) {
      return fail(tokens[6].column,
                  "expected a unit quaternion qx qy qz qw, found one of length " + format(norm));
    }
    event.kind = EventKind::reading;
    event.sensor = sensor;
    event.offset = static_cast<uint32_t>(out_.values.size());
    for (int i = 0; i < 7; ++i)
      out_.values.push_back(i >= 3 ? numbers[i] / norm : numbers[i]);
    return true;
  }

  const std::string& file_;
  Replay& out_;
  std::string& error_;
  size_t line_ = 0;
  size_t last_line_ = 0;  // the last line with words
  size_t line_end_ = 1;   // the column just past the current line, for "found nothing"
};

}  // namespace

const char* device_kind_name(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::spacemouse:
      return "spacemouse";
    case DeviceKind::tracker:
      return "tracker";
    case DeviceKind::hid:
      return "hid";
  }
  return "hid";
}

bool parse_replay(std::string_view text, const std::string& file, Replay& out, std::string& error) {
  return Parser(file, out, error).run(text);
}

bool load_replay(const std::string& path, Replay& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot be read (no such file, or no permission)";
    return false;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0 || static_cast<uint64_t>(size) > kMaxReplayBytes) {
    error = path + ": expected a replay of at most " + std::to_string(kMaxReplayBytes >> 20) +
            " MiB, found " + std::to_string(size >> 20) + " MiB";
    return false;
  }
  in.seekg(0);
  std::string text(static_cast<size_t>(size), '\0');
  in.read(text.data(), size);
  if (!in) {
    error = path + ": reading failed";
    return false;
  }
  return parse_replay(text, path, out, error);
}

std::string replay_header(DeviceKind kind, uint16_t vendor, uint16_t product,
                          const std::string& name, const std::string& comment) {
  char ids[16];
  std::snprintf(ids, sizeof ids, "%04x %04x", vendor, product);
  std::string text = "live-replay 1\n";
  if (!comment.empty()) text += "# " + comment + "\n";
  text += std::string("device ") + device_kind_name(kind) + " " + ids;
  // A '#' would start a comment, a line break would end the line: neither belongs in a name.
  std::string clean;
  for (char c : name)
    clean += (c == '#' || c == '\n' || c == '\r') ? ' ' : c;
  if (!clean.empty()) text += " " + clean;
  return text + "\n";
}

std::string replay_report_line(double time, const uint8_t* data, size_t size) {
  char head[32];
  std::snprintf(head, sizeof head, "%.6f report", time);
  std::string line = head;
  for (size_t i = 0; i < size; ++i) {
    char byte[4];
    std::snprintf(byte, sizeof byte, " %02x", data[i]);
    line += byte;
  }
  return line + "\n";
}

std::string replay_event_line(double time, EventKind kind) {
  char line[48];
  std::snprintf(line, sizeof line, "%.6f %s\n", time,
                kind == EventKind::unplug ? "unplug" : "replug");
  return line;
}

}  // namespace live::capture
