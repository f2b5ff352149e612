// What the command-line tests share: a fresh working folder per test, a way to run `live` in it,
// and readers for what `live run` writes (the pose CSV, the timeline JSON).
#ifndef LIVE_TESTS_CLI_CLI_TEST_HPP
#define LIVE_TESTS_CLI_CLI_TEST_HPP

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "cli_terminal.hpp"
#include "live_test.hpp"
#include "run_process.hpp"

namespace live::test::cli {

namespace fs = std::filesystem;

// `live` is quick; under the sanitizers it is a few times slower. A hang is a failure, not a wait.
inline constexpr double kTimeoutSeconds = 120.0;

// The 21 bones of the built-in humanoid, in the order the issue lists them.
inline constexpr int kHumanoidBones = 21;

inline std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_file(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

inline fs::path task_fixture(const std::string& name) {
  return data_dir() / "tasks" / name;
}
inline fs::path scene_fixture(const std::string& name) {
  return data_dir() / "scenes" / name;
}

// Every file and folder under `root`, relative to it, sorted: what a run left behind.
inline std::vector<std::string> tree(const fs::path& root) {
  std::vector<std::string> entries;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    entries.push_back(fs::relative(entry.path(), root).generic_string());
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

using live::test::lines_of;

inline std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> fields;
  size_t begin = 0;
  while (true) {
    const size_t end = text.find(separator, begin);
    fields.push_back(text.substr(begin, end - begin));
    if (end == std::string::npos) return fields;
    begin = end + 1;
  }
}

// Whether `text` is exactly `pattern`, where each '#' in the pattern stands for one or more
// digits. (std::regex would do, but GCC 12 warns inside <regex> when built with the sanitizers.)
inline bool matches(const std::string& text, const std::string& pattern) {
  size_t t = 0;
  for (char p : pattern) {
    if (p != '#') {
      if (t >= text.size() || text[t] != p) return false;
      ++t;
      continue;
    }
    const size_t first = t;
    while (t < text.size() && std::isdigit(static_cast<unsigned char>(text[t])))
      ++t;
    if (t == first) return false;
  }
  return t == text.size();
}

// The text with leading and trailing spaces removed and each run of spaces made one.
inline std::string squeeze_spaces(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// A folder of its own under the system's temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "live-cli-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Each test runs `live` in a fresh, empty working folder.
class CliTest : public ::testing::Test {
 protected:
  const fs::path& work() const { return dir_.path(); }

  // Runs `live` with `args` in the test's folder. LIVE_PLUGIN_PATH is removed unless `env` sets
  // it, so that the caller's shell cannot change which plugins a test sees.
  ProcessResult live(std::vector<std::string> args, EnvironmentChanges env = {}) {
    args.insert(args.begin(), live_binary().string());
    env.emplace("LIVE_PLUGIN_PATH", std::nullopt);
    return run_process(args, kTimeoutSeconds, work(), env);
  }

  // A run that must succeed; everything it said is shown if it does not.
  ProcessResult live_ok(std::vector<std::string> args) {
    ProcessResult result = live(std::move(args));
    EXPECT_EQ(result.exit_code, 0) << result.describe();
    return result;
  }

 private:
  TempDir dir_;
};

inline double parse_double(const std::string& text) {
  double value = std::nan("");
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nan("");
  return value;
}

struct PoseRow {
  long frame = -1;
  double time = 0.0;
  std::string character;
  std::string bone;
  glm::dquat q{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 p{0.0};
};

inline constexpr const char* kPoseHeader = "frame,time,character,bone,qx,qy,qz,qw,px,py,pz";

// The rows of a pose CSV; a malformed line fails the test that reads it.
struct PoseTable {
  std::string header;
  std::vector<PoseRow> rows;
  std::map<std::tuple<long, std::string, std::string>, size_t> index;

  const PoseRow& at(long frame, const std::string& bone,
                    const std::string& character = "humanoid") const {
    static const PoseRow missing;
    const auto found = index.find({frame, character, bone});
    EXPECT_NE(found, index.end()) << "no row for frame " << frame << " " << character << "."
                                  << bone;
    return found == index.end() ? missing : rows[found->second];
  }
  long last_frame() const { return rows.empty() ? -1 : rows.back().frame; }
};

inline PoseTable read_poses(const fs::path& file) {
  PoseTable table;
  const std::vector<std::string> lines = lines_of(read_file(file));
  if (lines.empty()) {
    ADD_FAILURE() << file << " is empty";
    return table;
  }
  table.header = lines.front();
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i], ',');
    if (f.size() != 11) {
      ADD_FAILURE() << file << " line " << i + 1 << " has " << f.size() << " fields: " << lines[i];
      continue;
    }
    PoseRow row;
    row.frame = std::stol(f[0]);
    row.time = parse_double(f[1]);
    row.character = f[2];
    row.bone = f[3];
    row.q =
        glm::dquat(parse_double(f[7]), parse_double(f[4]), parse_double(f[5]), parse_double(f[6]));
    row.p = glm::dvec3(parse_double(f[8]), parse_double(f[9]), parse_double(f[10]));
    for (size_t k = 4; k < 11; ++k) {
      EXPECT_TRUE(std::isfinite(parse_double(f[k]))) << file << " line " << i + 1 << ": " << f[k];
    }
    table.index[{row.frame, row.character, row.bone}] = table.rows.size();
    table.rows.push_back(std::move(row));
  }
  return table;
}

inline nlohmann::json read_json(const fs::path& file) {
  try {
    return nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << file << " is not JSON: " << e.what();
    return nlohmann::json();
  }
}

// Rx(x) Ry(y) Rz(z) from degrees: the XYZ convention the pose MCM documents, built here from
// axis rotations rather than from the host's own conversion.
inline glm::dquat xyz_degrees(double x, double y, double z) {
  const double r = std::acos(-1.0) / 180.0;
  return glm::angleAxis(x * r, glm::dvec3(1, 0, 0)) * glm::angleAxis(y * r, glm::dvec3(0, 1, 0)) *
         glm::angleAxis(z * r, glm::dvec3(0, 0, 1));
}

// The angle in degrees between two rotations, whatever the signs of the quaternions.
inline double degrees_between(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat r = glm::conjugate(glm::normalize(a)) * glm::normalize(b);
  return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::fabs(r.w)) * 180.0 /
         std::acos(-1.0);
}

// Rotations in a CSV are floats written in their shortest form: equal within float precision.
inline constexpr double kRotationToleranceDegrees = 1e-3;
inline constexpr double kPositionTolerance = 1e-5;  // metres

inline ::testing::AssertionResult same_rotation(const glm::dquat& actual,
                                                const glm::dquat& expected) {
  const double angle = degrees_between(actual, expected);
  if (angle <= kRotationToleranceDegrees) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rotations differ by " << angle << " degrees: found (x, y, z, w) = (" << actual.x
         << ", " << actual.y << ", " << actual.z << ", " << actual.w << "), expected ("
         << expected.x << ", " << expected.y << ", " << expected.z << ", " << expected.w << ")";
}

inline ::testing::AssertionResult same_position(const glm::dvec3& actual,
                                                const glm::dvec3& expected) {
  if (glm::length(actual - expected) <= kPositionTolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "found (" << actual.x << ", " << actual.y << ", " << actual.z << "), expected ("
         << expected.x << ", " << expected.y << ", " << expected.z << ")";
}

}  // namespace live::test::cli

#endif  // LIVE_TESTS_CLI_CLI_TEST_HPP
