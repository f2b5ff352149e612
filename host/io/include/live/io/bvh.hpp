// BVH motion capture: reading a hierarchy and its motion into an ImportedModel, and writing a
// clip of a character as BVH.
#ifndef LIVE_IO_BVH_HPP
#define LIVE_IO_BVH_HPP

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "live/host/character.hpp"
#include "live/host/result.hpp"

namespace live::io {

// What a BVH file says, as written (file units, degrees), before it becomes a skeleton and a clip.
enum class BvhChannel : uint8_t {
  x_position,
  y_position,
  z_position,
  x_rotation,
  y_rotation,
  z_rotation
};
std::string_view bvh_channel_name(BvhChannel channel);  // "Xposition", ...

struct BvhJoint {
  std::string name;
  int32_t parent = -1;               // index in BvhFile::joints, parents first; -1 for the ROOT
  glm::dvec3 offset{0.0};            // file units
  std::vector<BvhChannel> channels;  // as listed, 0 to 6, each at most once
  uint32_t first_value = 0;          // where this joint's values start in a frame line
  uint32_t line = 0;                 // where the ROOT or JOINT keyword is
};

struct BvhEndSite {
  uint32_t joint = 0;
  glm::dvec3 offset{0.0};  // file units
};

struct BvhFile {
  std::vector<BvhJoint> joints;
  std::vector<BvhEndSite> end_sites;
  uint32_t channel_count = 0;  // values per frame line
  uint32_t frame_count = 0;
  double frame_time = 0.0;    // seconds
  std::vector<float> values;  // frame_count * channel_count, frame after frame
};

// Limits past which a file is refused before anything is allocated for it.
inline constexpr uint32_t kBvhMaxJoints = 10000;
inline constexpr uint32_t kBvhMaxDepth = 1000;
inline constexpr uint64_t kBvhMaxValues = 50'000'000;  // frames * channels
inline constexpr uint32_t kBvhMaxFrames = 10'000'000;
inline constexpr size_t kBvhMaxWordLength = 4096;  // a name or a number
inline constexpr uint64_t kBvhMaxFileBytes = uint64_t{2} << 30;

// The syntax alone: the hierarchy, the channels and the frame values. Errors as read_bvh's.
Result<BvhFile> parse_bvh(std::string_view text, const std::string& source);

// Metres per file unit that make the rest skeleton (joints and End Sites) between 0.5 m and 5 m
// across its largest extent: 1, 0.1, 0.01 or 0.001. `extent`, when given, receives that extent in
// file units.
double guess_bvh_scale(const BvhFile& file, double* extent = nullptr);

// What position channels mean. Most writers give the joint's whole local translation (it
// replaces the OFFSET; for the root, its place in the world: ACCAD's root OFFSET is only where
// the capture began); MakeHuman writes changes from the OFFSET, zero at rest.
enum class BvhJointPositions : uint8_t {
  // The joints below the root by the size of their values (near zero: added to the OFFSET); the
  // root by the ground: the reading whose lowest joint or End Site lies nearer zero along the up
  // axis (Y, or Z when the rest skeleton hangs along -Z), the median over the take; the values'
  // size when both stand as near. The warnings say which reading was taken and why.
  automatic,
  replace_offset,  // the values are the translation
  add_to_offset,   // the translation is OFFSET + values
};

struct BvhReadOptions {
  // Metres per file unit. Unset: guessed from the skeleton's size (BVH files are most often in
  // centimetres); the guess is reported in the model's warnings.
  std::optional<float> scale;
  // `automatic` decides the root apart from the other joints; the other two choose for every joint.
  BvhJointPositions joint_positions = BvhJointPositions::automatic;
};

// The skeleton (one bone per ROOT/JOINT, in file order; End Sites kept as EndSite; rest rotations
// identity; rest_root_translation the root's OFFSET), and one clip named after the file's stem
// whose tracks are LINEAR keys, one per frame at i * Frame Time: a rotation track per joint with
// rotation channels (R = R_first * R_second * R_third in the channels' own order, axes without a
// channel at zero), a translation track per joint with position channels (see BvhJointPositions;
// axes without a channel keep the OFFSET's). A file with several ROOTs is refused. Errors name the
// source, the line and the column, and what was expected: `walk.bvh:12:5: expected a number, found
// "abc"`.
Result<ImportedModel> read_bvh(std::string_view text, const std::string& source,
                               const BvhReadOptions& options = {});
Result<ImportedModel> load_bvh(const std::filesystem::path& file,
                               const BvhReadOptions& options = {});

struct BvhWriteOptions {
  float frame_rate = 0.0f;         // 0: the clip's own rate, or 30 Hz when it has none
  float units_per_metre = 100.0f;  // centimetres, as most tools expect
};

// The character's skeleton as a HIERARCHY (the root with 6 channels, other joints with 3 in
// ZXY order, End Sites where the character has them) and `clip` sampled at the frame rate.
Result<std::string> format_bvh(const Character& character, const Clip& clip,
                               const BvhWriteOptions& options = {});
// Written atomically: a temporary file renamed into place.
Status save_bvh(const std::filesystem::path& file, const Character& character, const Clip& clip,
                const BvhWriteOptions& options = {});

}  // namespace live::io

#endif  // LIVE_IO_BVH_HPP
