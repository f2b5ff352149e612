// The per-frame pose dump of `live run --dump-poses`: one row per frame and bone,
//   frame,time,character,bone,qx,qy,qz,qw,px,py,pz
// q is the bone's final local rotation, p its joint's world position in metres. Numbers are
// written in their shortest exact form, so equal runs give equal files, byte for byte.
#ifndef LIVE_HOST_POSE_CSV_HPP
#define LIVE_HOST_POSE_CSV_HPP

#include <cstdio>
#include <filesystem>
#include <span>
#include <string>

#include "live/host/result.hpp"
#include "live/host/session.hpp"

namespace live {

inline constexpr const char* kPoseCsvHeader = "frame,time,character,bone,qx,qy,qz,qw,px,py,pz";

class PoseCsvWriter {
 public:
  PoseCsvWriter() = default;
  ~PoseCsvWriter();
  PoseCsvWriter(const PoseCsvWriter&) = delete;
  PoseCsvWriter& operator=(const PoseCsvWriter&) = delete;

  Status open(const std::filesystem::path& file);
  // Appends the last computed frame of every character.
  void write_frame(const Session& session);
  // Appends one character's pose: the rows of `live clip dump`, in the same columns (the world
  // positions are the matrices' translations).
  void write_pose(uint64_t frame, double time, const std::string& character,
                  const Skeleton& skeleton, std::span<const live_quat> local_rotations,
                  std::span<const live_mat4> world_matrices);
  Status close();

 private:
  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  std::string line_;
};

}  // namespace live

#endif  // LIVE_HOST_POSE_CSV_HPP
