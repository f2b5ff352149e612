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
#include <string_view>
#include <vector>

#include "live/host/motion_metrics.hpp"
#include "live/host/result.hpp"
#include "live/host/scene.hpp"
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

// A pose dump read back, for `live metrics`: the frames of each character of `scene` (parallel
// to its characters; a character the file does not name has none). Columns are found by their
// header names, so that columns appended after these do not matter, and rows may come in any
// order, but every frame from 0 to the last must have one row per bone of its character. The
// frame rate is `fps` when given (> 0), else the one the time column gives (frame / time),
// which every row must then agree with. Errors name the file, the line and the column
// (`poses.csv: line 12, column 4 (bone): ...`).
struct PoseDump {
  double fps = 0.0;
  std::vector<MotionFrames> characters;
};
Result<PoseDump> parse_pose_csv(std::string_view text, const std::string& source,
                                const Scene& scene, double fps = 0.0);
Result<PoseDump> read_pose_csv(const std::filesystem::path& file, const Scene& scene,
                               double fps = 0.0);

}  // namespace live

#endif  // LIVE_HOST_POSE_CSV_HPP
