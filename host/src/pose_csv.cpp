#include "live/host/pose_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>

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

}  // namespace live
