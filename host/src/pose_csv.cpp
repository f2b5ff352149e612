#include "live/host/pose_csv.hpp"

#include <live/cpp/params.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "live/host/files.hpp"

namespace live {

namespace {

template <class T>
void append_number(std::string& line, T value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line.append(buffer, result.ptr);
}

// A name as a CSV field: quoted (with quotes doubled) only when it holds a comma, a quote or a
// line break, so that ordinary names read as they are.
void append_field(std::string& line, const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) {
    line += text;
    return;
  }
  line += '"';
  for (char c : text) {
    if (c == '"') line += '"';
    line += c;
  }
  line += '"';
}

}  // namespace

PoseCsvWriter::~PoseCsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

Status PoseCsvWriter::open(const std::filesystem::path& file) {
  file_ = std::fopen(file.c_str(), "wb");
  if (file_ == nullptr)
    return Error{file.string() + ": cannot be written: " + std::strerror(errno)};
  path_ = file;
  std::fputs(kPoseCsvHeader, file_);
  std::fputc('\n', file_);
  return success();
}

void PoseCsvWriter::write_frame(const Session& session) {
  for (uint32_t c = 0; c < session.character_count(); ++c) {
    const Scheduler& scheduler = session.scheduler(c);
    const Pose& pose = scheduler.pose();
    write_pose(session.frame(), session.time(), session.scene().characters[c].name,
               scheduler.skeleton(), pose.local_rotations, pose.world_matrices);
  }
}

void PoseCsvWriter::write_pose(uint64_t frame, double time, const std::string& character,
                               const Skeleton& skeleton, std::span<const live_quat> local_rotations,
                               std::span<const live_mat4> world_matrices) {
  if (file_ == nullptr) return;
  for (uint32_t b = 0; b < skeleton.bone_count(); ++b) {
    line_.clear();
    append_number(line_, frame);
    line_ += ',';
    append_number(line_, time);
    line_ += ',';
    append_field(line_, character);
    line_ += ',';
    append_field(line_, skeleton.bone_name(b));
    const live_quat& q = local_rotations[b];
    const glm::vec3 p = translation_of(world_matrices[b]);
    for (float x : {q.x, q.y, q.z, q.w, p.x, p.y, p.z}) {
      line_ += ',';
      append_number(line_, x);
    }
    line_ += '\n';
    std::fwrite(line_.data(), 1, line_.size(), file_);
  }
}

Status PoseCsvWriter::close() {
  if (file_ == nullptr) return success();
  const bool failed = std::ferror(file_) != 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed || !closed) return Error{path_.string() + ": writing failed"};
  return success();
}

namespace {

constexpr const char* kColumns[] = {"frame", "time", "character", "bone", "qx", "qy",
                                    "qz",    "qw",   "px",        "py",   "pz"};
constexpr size_t kColumnCount = sizeof kColumns / sizeof kColumns[0];

// The fields of one CSV line, split at the commas outside quotes ("" inside quotes is a quote);
// false when a quote is left open.
bool split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.assign(1, std::string());
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"' && fields.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return !quoted;
}

template <class T>
bool parse_number(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  return error == std::errc() && ptr == end;
}

// What the reader keeps of one character while the rows come.
struct CharacterRows {
  const Skeleton* skeleton = nullptr;
  MotionFrames frames;
  std::vector<uint32_t> row_lines;   // per frame and bone: the line that gave it, 0 for none
  std::vector<double> frame_times;   // per frame: its time, from its first row
  std::vector<uint32_t> time_lines;  // per frame: the line that gave its time
};

class PoseCsvReader {
 public:
  PoseCsvReader(const std::string& source, const Scene& scene) : source_(source), scene_(scene) {
    rows_.resize(scene.characters.size());
    for (size_t c = 0; c < scene.characters.size(); ++c) {
      rows_[c].skeleton = scene.characters[c].skeleton.get();
      rows_[c].frames.bone_count = rows_[c].skeleton->bone_count();
    }
  }

  Result<PoseDump> read(std::string_view text, double fps);

 private:
  Error at(size_t line, const std::string& what) const {
    return Error{source_ + ": line " + std::to_string(line) + ": " + what};
  }
  Error at(size_t line, size_t field, const std::string& what) const {
    return Error{source_ + ": line " + std::to_string(line) + ", column " +
                 std::to_string(columns_[field] + 1) + " (" + kColumns[field] + "): " + what};
  }
  Status read_header(const std::string& line);
  Status read_row(size_t line_number, size_t max_frames);
  Status check_complete() const;
  Result<double> frame_rate(double given) const;

  const std::string& source_;
  const Scene& scene_;
  size_t columns_[kColumnCount] = {};
  size_t header_fields_ = 0;
  std::vector<std::string> fields_;
  std::vector<CharacterRows> rows_;
};

Status PoseCsvReader::read_header(const std::string& line) {
  if (!split_fields(line, fields_)) return at(1, "a quote is not closed");
  header_fields_ = fields_.size();
  for (size_t k = 0; k < kColumnCount; ++k) {
    const auto found = std::find(fields_.begin(), fields_.end(), kColumns[k]);
    if (found == fields_.end())
      return at(1, std::string("missing column \"") + kColumns[k] + "\"; expected a header with " +
                       kPoseCsvHeader);
    columns_[k] = static_cast<size_t>(found - fields_.begin());
  }
  return success();
}

Status PoseCsvReader::read_row(size_t line_number, size_t max_frames) {
  if (fields_.size() != header_fields_)
    return at(line_number, "expected " + std::to_string(header_fields_) +
                               " fields as the header has, found " +
                               std::to_string(fields_.size()));
  auto field = [&](size_t k) -> const std::string& { return fields_[columns_[k]]; };
  uint64_t frame = 0;
  if (!parse_number(field(0), frame))
    return at(line_number, 0, "expected a frame number (0, 1, ...), found \"" + field(0) + "\"");
  if (frame >= max_frames)
    return at(line_number, 0,
              "frame " + field(0) + " is beyond what a file of " + std::to_string(max_frames) +
                  " lines can hold");
  double time = 0.0;
  if (!parse_number(field(1), time) || !std::isfinite(time) || time < 0.0)
    return at(line_number, 1, "expected a time in seconds, found \"" + field(1) + "\"");
  const int character = scene_.character_index(field(2));
  if (character < 0) {
    std::string names;
    for (const SceneCharacter& c : scene_.characters)
      names += (names.empty() ? "" : ", ") + c.name;
    return at(line_number, 2,
              "the scene " + scene_.source + " has no character \"" + field(2) + "\" (it has " +
                  names + ")");
  }
  CharacterRows& rows = rows_[static_cast<size_t>(character)];
  const std::optional<uint32_t> bone = rows.skeleton->find_bone(field(3));
  if (!bone)
    return at(line_number, 3, "character \"" + field(2) + "\" has no bone \"" + field(3) + "\"");
  float values[7];
  for (size_t k = 0; k < 7; ++k)
    if (!parse_number(field(4 + k), values[k]) || !std::isfinite(values[k]))
      return at(line_number, 4 + k, "expected a number, found \"" + field(4 + k) + "\"");
  const live_quat q{values[0], values[1], values[2], values[3]};
  if (std::fabs(std::sqrt(dot(q, q)) - 1.0f) > 1e-3f)
    return at(line_number, 4, "expected a unit quaternion in qx, qy, qz, qw");
  const uint32_t n = rows.frames.bone_count;
  if (frame >= rows.frame_times.size()) {
    rows.frame_times.resize(frame + 1, -1.0);
    rows.time_lines.resize(frame + 1, 0);
    rows.row_lines.resize((frame + 1) * n, 0);
    rows.frames.local_rotations.resize((frame + 1) * n, kIdentityQuat);
    rows.frames.world_positions.resize((frame + 1) * n);
  }
  const size_t slot = frame * n + *bone;
  if (rows.row_lines[slot] != 0)
    return at(line_number, "a second row for frame " + field(0) + " of \"" + field(2) + "\"." +
                               field(3) + " (the first is on line " +
                               std::to_string(rows.row_lines[slot]) + ")");
  if (rows.time_lines[frame] == 0) {
    rows.frame_times[frame] = time;
    rows.time_lines[frame] = static_cast<uint32_t>(line_number);
  } else if (rows.frame_times[frame] != time) {
    return at(line_number, 1,
              "frame " + field(0) + " is at " + field(1) + " s here but at " +
                  sdk::format_number(rows.frame_times[frame]) + " s on line " +
                  std::to_string(rows.time_lines[frame]));
  }
  rows.row_lines[slot] = static_cast<uint32_t>(line_number);
  rows.frames.local_rotations[slot] = q;
  rows.frames.world_positions[slot] = glm::vec3(values[4], values[5], values[6]);
  return success();
}

Status PoseCsvReader::check_complete() const {
  for (size_t c = 0; c < rows_.size(); ++c) {
    const CharacterRows& rows = rows_[c];
    const uint32_t n = rows.frames.bone_count;
    for (size_t slot = 0; slot < rows.row_lines.size(); ++slot)
      if (rows.row_lines[slot] == 0)
        return Error{source_ + ": frame " + std::to_string(slot / n) + " of \"" +
                     scene_.characters[c].name + "\" has no row for bone \"" +
                     rows.skeleton->bone_name(static_cast<uint32_t>(slot % n)) + "\""};
  }
  return success();
}

// The given rate, or the one of the time column (the last frame's number over its time, a
// whole number when it is one to a millionth), which every frame's time must then agree with.
Result<double> PoseCsvReader::frame_rate(double given) const {
  if (given > 0.0) return given;
  size_t last_frame = 0;
  double last_time = 0.0;
  for (const CharacterRows& rows : rows_)
    if (rows.frame_times.size() > last_frame + 1) {
      last_frame = rows.frame_times.size() - 1;
      last_time = rows.frame_times.back();
    }
  if (last_frame == 0)
    return Error{source_ + ": one frame only, whose time gives no frame rate: give --fps"};
  if (!(last_time > 0.0))
    return Error{source_ + ": frame " + std::to_string(last_frame) +
                 " is at 0 s, which gives no frame rate: give --fps"};
  double fps = static_cast<double>(last_frame) / last_time;
  if (std::fabs(fps - std::round(fps)) <= 1e-6 * fps) fps = std::round(fps);
  for (const CharacterRows& rows : rows_)
    for (size_t f = 0; f < rows.frame_times.size(); ++f) {
      const double expected = static_cast<double>(f) / fps;
      if (std::fabs(rows.frame_times[f] - expected) > 1e-6)
        return at(rows.time_lines[f], 1,
                  "frame " + std::to_string(f) + " at " + sdk::format_number(rows.frame_times[f]) +
                      " s does not match the rate of the last frame (" + sdk::format_number(fps) +
                      " fps: " + sdk::format_number(expected) + " s); give --fps to ignore times");
    }
  return fps;
}

Result<PoseDump> PoseCsvReader::read(std::string_view text, double fps) {
  std::vector<std::string_view> lines;
  for (size_t begin = 0; begin < text.size();) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    begin = end + 1;
  }
  if (lines.empty() || lines[0].empty())
    return Error{source_ + ": line 1: expected the header " + kPoseCsvHeader};
  if (Status header = read_header(std::string(lines[0])); !header) return header.error();
  size_t rows = 0;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    if (!split_fields(lines[i], fields_)) return at(i + 1, "a quote is not closed");
    if (Status row = read_row(i + 1, lines.size()); !row) return row.error();
    ++rows;
  }
  if (rows == 0) return Error{source_ + ": no row after the header"};
  if (Status complete = check_complete(); !complete) return complete.error();
  auto rate = frame_rate(fps);
  if (!rate) return rate.error();
  PoseDump dump;
  dump.fps = rate.value();
  for (CharacterRows& rows : rows_)
    dump.characters.push_back(std::move(rows.frames));
  return dump;
}

}  // namespace

Result<PoseDump> parse_pose_csv(std::string_view text, const std::string& source,
                                const Scene& scene, double fps) {
  PoseCsvReader reader(source, scene);
  return reader.read(text, fps);
}

Result<PoseDump> read_pose_csv(const std::filesystem::path& file, const Scene& scene, double fps) {
  auto text = read_text_file(file);
  if (!text) return text.error();
  return parse_pose_csv(text.value(), file.string(), scene, fps);
}

}  // namespace live
