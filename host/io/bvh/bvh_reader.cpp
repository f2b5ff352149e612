// The BVH reader: a hand-written scanner over the text (no copy of it, no allocation per word),
// then the conversion of what it read into a skeleton and a clip.
//
// Columns count bytes from 1 (a tab is one column). A line ends at LF, CRLF or a lone CR.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <new>
#include <unordered_map>

#include "live/host/files.hpp"
#include "live/io/bvh.hpp"

namespace live::io {

std::string_view bvh_channel_name(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::x_position:
      return "Xposition";
    case BvhChannel::y_position:
      return "Yposition";
    case BvhChannel::z_position:
      return "Zposition";
    case BvhChannel::x_rotation:
      return "Xrotation";
    case BvhChannel::y_rotation:
      return "Yrotation";
    case BvhChannel::z_rotation:
      return "Zrotation";
  }
  return "?";
}

namespace {

constexpr size_t kQuotedLength = 40;  // how much of a bad word an error shows

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

struct Word {
  std::string_view text;  // empty at the end of the file (or of the line, for next_on_line)
  uint32_t line = 0;
  uint32_t column = 0;
  bool empty() const { return text.empty(); }
};

// Shows a word as found, quoted, with bytes that are not printable ASCII escaped.
std::string quote(std::string_view text) {
  std::string out = "\"";
  const size_t shown = std::min(text.size(), kQuotedLength);
  for (size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
    }
  }
  if (text.size() > shown) out += "...";
  out += '"';
  return out;
}

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  // The next word, across line ends.
  Word next() {
    skip(true);
    return word();
  }
  // The next word on the current line; an empty word at the line's end.
  Word next_on_line() {
    skip(false);
    if (pos_ < text_.size() && (text_[pos_] == '\n' || text_[pos_] == '\r')) return here();
    return word();
  }
  // Where the scanner stands (after the last word read): for "found the end of the line".
  Word here() const { return Word{{}, line_, column()}; }
  bool at_end_of_file() {
    skip(true);
    return pos_ >= text_.size();
  }
  size_t remaining_bytes() const { return text_.size() - pos_; }

  Error error(const Word& at, const std::string& what) const {
    return Error{
        source_ + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": " + what,
        std::to_string(at.line) + ":" + std::to_string(at.column)};
  }
  // "expected X, found Y", Y being the word (or the end of the file or line).
  Error expected(const Word& found, const std::string& what, bool on_line = false) const {
    return error(found, "expected " + what + ", found " + describe(found, on_line));
  }
  static std::string describe(const Word& found, bool on_line) {
    if (found.empty()) return on_line ? "the end of the line" : "the end of the file";
    return quote(found.text);
  }
  bool word_too_long() const { return too_long_; }

 private:
  uint32_t column() const { return static_cast<uint32_t>(pos_ - line_start_ + 1); }

  void skip(bool across_lines) {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      const char c = text_[pos_];
      if (c == '\n' || c == '\r') {
        if (!across_lines) return;
        ++pos_;
        if (c == '\r' && pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
        ++line_;
        line_start_ = pos_;
      } else {
        ++pos_;
      }
    }
  }

  Word word() {
    Word w{{}, line_, column()};
    const size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) {
      ++pos_;
      // A word this long is no name or number: stop here rather than scan gigabytes.
      if (pos_ - start > kBvhMaxWordLength) {
        too_long_ = true;
        break;
      }
    }
    w.text = text_.substr(start, pos_ - start);
    return w;
  }

  std::string_view text_;
  const std::string& source_;
  size_t pos_ = 0;
  size_t line_start_ = 0;
  uint32_t line_ = 1;
  bool too_long_ = false;
};

// Numbers as BVH writers print them: `-1.5`, `.0083333`, `+2`, `1e-3`; the whole word.
bool parse_double(std::string_view text, double& value) {
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  if (text.empty() || text[0] == '+') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (ptr != end) return false;
  if (ec == std::errc::result_out_of_range) {
    // Underflow (`1e-400`) is zero; overflow is refused as not finite.
    const size_t e = text.find_first_of("eE");
    if (e != std::string_view::npos && e + 1 < text.size() && text[e + 1] == '-') {
      value = 0.0;
      return true;
    }
    value = std::numeric_limits<double>::infinity();
    return true;
  }
  return ec == std::errc();
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : scan_(text, source) {}

  Result<BvhFile> run() {
    if (auto status = hierarchy(); !status) return status.error();
    if (auto status = motion(); !status) return status.error();
    return std::move(file_);
  }

 private:
  // A word, or the error for a word longer than any name or number.
  Result<Word> next(bool on_line = false) {
    const Word w = on_line ? scan_.next_on_line() : scan_.next();
    if (scan_.word_too_long())
      return scan_.error(w, "expected a word of at most " + std::to_string(kBvhMaxWordLength) +
                                " bytes, found a longer one starting " + quote(w.text));
    return w;
  }

  Result<double> number(const Word& w, const char* what, bool on_line = false) {
    double value = 0.0;
    if (w.empty() || !parse_double(w.text, value))
      return scan_.expected(w, std::string("a number (") + what + ")", on_line);
    if (!std::isfinite(value) || !std::isfinite(static_cast<float>(value)))
      return scan_.expected(w, std::string("a finite number (") + what + ")", on_line);
    return value;
  }

  Result<uint64_t> count(const Word& w, const char* what) {
    uint64_t value = 0;
    const char* end = w.text.data() + w.text.size();
    const auto [ptr, ec] = std::from_chars(w.text.data(), end, value);
    if (w.empty() || ec != std::errc() || ptr != end)
      return scan_.expected(w, std::string("a whole number (") + what + ")");
    return value;
  }

  Status hierarchy() {
    auto w = next();
    if (!w) return w.error();
    if (!equals_ignoring_case(w.value().text, "HIERARCHY"))
      return scan_.expected(w.value(), "HIERARCHY");
    w = next();
    if (!w) return w.error();
    if (!equals_ignoring_case(w.value().text, "ROOT")) return scan_.expected(w.value(), "ROOT");
    if (auto status = joint(w.value(), -1); !status) return status;

    // The blocks below the root: an explicit stack, so deep nesting cannot overflow ours.
    struct Block {
      int32_t joint;  // the joint, or the joint an End Site ends
      bool end_site;
      bool has_offset;
      bool has_channels;
      uint32_t line;
    };
    std::vector<Block> stack;
    stack.push_back({0, false, false, false, w.value().line});
    while (!stack.empty()) {
      w = next();
      if (!w) return w.error();
      const Word word = w.value();
      Block& block = stack.back();
      const std::string owner = block.end_site
                                    ? "the End Site of \"" + file_.joints[block.joint].name + "\""
                                    : "joint \"" + file_.joints[block.joint].name + "\"";
      if (equals_ignoring_case(word.text, "OFFSET")) {
        if (block.has_offset) return scan_.error(word, "a second OFFSET in " + owner);
        block.has_offset = true;
        glm::dvec3 offset;
        for (int axis = 0; axis < 3; ++axis) {
          auto n = next();
          if (!n) return n.error();
          auto value = number(n.value(), "an OFFSET coordinate");
          if (!value) return value.error();
          offset[axis] = value.value();
        }
        if (block.end_site)
          file_.end_sites.back().offset = offset;
        else
          file_.joints[block.joint].offset = offset;
      } else if (!block.end_site && equals_ignoring_case(word.text, "CHANNELS")) {
        if (block.has_channels) return scan_.error(word, "a second CHANNELS in " + owner);
        block.has_channels = true;
        if (auto status = channels(file_.joints[block.joint]); !status) return status;
      } else if (!block.end_site && equals_ignoring_case(word.text, "JOINT")) {
        if (stack.size() >= kBvhMaxDepth)
          return scan_.error(word, "expected joints nested at most " +
                                       std::to_string(kBvhMaxDepth) + " deep, found deeper");
        const int32_t parent = block.joint;
        if (auto status = joint(word, parent); !status) return status;
        stack.push_back(
            {static_cast<int32_t>(file_.joints.size() - 1), false, false, false, word.line});
      } else if (!block.end_site && equals_ignoring_case(word.text, "End")) {
        auto site = next();
        if (!site) return site.error();
        if (!equals_ignoring_case(site.value().text, "Site"))
          return scan_.expected(site.value(), "Site after End");
        if (auto status = open_brace(); !status) return status;
        file_.end_sites.push_back(BvhEndSite{static_cast<uint32_t>(block.joint), {}});
        stack.push_back({block.joint, true, false, false, word.line});
      } else if (word.text == "}") {
        if (!block.has_offset) return scan_.expected(word, "OFFSET in " + owner + " before }");
        stack.pop_back();
      } else {
        std::string what =
            block.end_site ? "OFFSET or }" : "OFFSET, CHANNELS, JOINT, End Site or }";
        what += " (in " + owner + ", opened at line " + std::to_string(block.line) + ")";
        return scan_.expected(word, what);
      }
    }

    w = next();
    if (!w) return w.error();
    if (equals_ignoring_case(w.value().text, "ROOT"))
      return scan_.error(w.value(),
                         "expected MOTION, found a second ROOT: LIVE reads one "
                         "skeleton per BVH file (the first ROOT is \"" +
                             file_.joints[0].name + "\" at line " +
                             std::to_string(file_.joints[0].line) + ")");
    if (!equals_ignoring_case(w.value().text, "MOTION"))
      return scan_.expected(w.value(), "MOTION after the hierarchy");
    return success();
  }

  Status open_brace() {
    auto w = next();
    if (!w) return w.error();
    if (w.value().text != "{") return scan_.expected(w.value(), "{");
    return success();
  }

  // ROOT or JOINT `keyword` was read: the name, then "{".
  Status joint(const Word& keyword, int32_t parent) {
    auto name = next();
    if (!name) return name.error();
    const Word n = name.value();
    if (n.empty() || n.text == "{" || n.text == "}")
      return scan_.expected(n, "a joint name after " + std::string(keyword.text));
    if (file_.joints.size() >= kBvhMaxJoints)
      return scan_.error(
          n, "expected at most " + std::to_string(kBvhMaxJoints) + " joints, found more");
    const std::string joint_name(n.text);
    const auto [it, inserted] = names_.emplace(joint_name, n.line);
    if (!inserted)
      return scan_.error(n, "a second joint named \"" + joint_name + "\" (the first is at line " +
                                std::to_string(it->second) + "): joint names must be unique");
    BvhJoint joint;
    joint.name = joint_name;
    joint.parent = parent;
    joint.line = keyword.line;
    file_.joints.push_back(std::move(joint));
    return open_brace();
  }

  Status channels(BvhJoint& joint) {
    auto w = next();
    if (!w) return w.error();
    auto n = count(w.value(), "the number of channels");
    if (!n) return n.error();
    if (n.value() > 6) return scan_.expected(w.value(), "a channel count from 0 to 6");
    joint.first_value = file_.channel_count;
    for (uint64_t i = 0; i < n.value(); ++i) {
      w = next();
      if (!w) return w.error();
      const Word word = w.value();
      bool known = false;
      for (int c = 0; c < 6; ++c) {
        const auto channel = static_cast<BvhChannel>(c);
        if (!equals_ignoring_case(word.text, bvh_channel_name(channel))) continue;
        if (std::find(joint.channels.begin(), joint.channels.end(), channel) !=
            joint.channels.end())
          return scan_.error(word, "channel " + std::string(bvh_channel_name(channel)) +
                                       " listed twice for joint \"" + joint.name + "\"");
        joint.channels.push_back(channel);
        known = true;
        break;
      }
      if (!known)
        return scan_.expected(word,
                              "a channel name (Xposition, Yposition, Zposition, "
                              "Xrotation, Yrotation or Zrotation; " +
                                  std::to_string(n.value()) + " announced)");
    }
    file_.channel_count += static_cast<uint32_t>(n.value());
    return success();
  }

  // "Frames: 12" (also "Frames:12"), then "Frame Time: .0083333", then the frame lines.
  Status motion() {
    auto w = next();
    if (!w) return w.error();
    Word frames_word = w.value();
    std::string_view rest;
    if (frames_word.text.size() >= 7 &&
        equals_ignoring_case(frames_word.text.substr(0, 7), "Frames:"))
      rest = frames_word.text.substr(7);
    else
      return scan_.expected(frames_word, "Frames:");
    Word count_word{rest, frames_word.line, frames_word.column + 7};
    if (rest.empty()) {
      w = next();
      if (!w) return w.error();
      count_word = w.value();
    }
    auto frames = count(count_word, "the number of frames");
    if (!frames) return frames.error();
    if (frames.value() > kBvhMaxFrames ||
        frames.value() * std::max<uint64_t>(file_.channel_count, 1) > kBvhMaxValues)
      return scan_.expected(count_word, "at most " + std::to_string(kBvhMaxFrames) +
                                            " frames and " + std::to_string(kBvhMaxValues) +
                                            " values (" + std::to_string(file_.channel_count) +
                                            " channels per frame)");
    file_.frame_count = static_cast<uint32_t>(frames.value());
    const uint32_t frames_line = frames_word.line;

    w = next();
    if (!w) return w.error();
    if (!equals_ignoring_case(w.value().text, "Frame"))
      return scan_.expected(w.value(), "Frame Time:");
    w = next();
    if (!w) return w.error();
    Word time_word = w.value();
    if (time_word.text.size() < 5 || !equals_ignoring_case(time_word.text.substr(0, 5), "Time:"))
      return scan_.expected(time_word, "Time: after Frame");
    Word value_word{time_word.text.substr(5), time_word.line, time_word.column + 5};
    if (value_word.text.empty()) {
      w = next();
      if (!w) return w.error();
      value_word = w.value();
    }
    auto frame_time = number(value_word, "the Frame Time in seconds");
    if (!frame_time) return frame_time.error();
    // Above a microsecond and below an hour: anything else is no frame time but a broken file.
    if (!(frame_time.value() >= 1e-6 && frame_time.value() <= 3600.0))
      return scan_.expected(value_word, "a Frame Time above 0 (from 1e-6 to 3600 seconds)");
    file_.frame_time = frame_time.value();

    const uint32_t channels = file_.channel_count;
    if (channels > 0) {
      // Each value takes at least two bytes: a file too short for its Frames reserves no more
      // than it holds.
      const uint64_t announced = uint64_t{file_.frame_count} * channels;
      file_.values.reserve(static_cast<size_t>(
          std::min<uint64_t>(announced, scan_.remaining_bytes() / 2 + channels)));
      for (uint32_t frame = 0; frame < file_.frame_count; ++frame) {
        if (scan_.at_end_of_file())
          return scan_.error(scan_.here(), "expected " + std::to_string(file_.frame_count) +
                                               " frame lines (Frames: at line " +
                                               std::to_string(frames_line) + "), found " +
                                               std::to_string(frame) + ": the motion is truncated");
        if (auto status = frame_line(frame); !status) return status;
      }
    }
    if (!scan_.at_end_of_file()) {
      auto extra = next();
      if (!extra) return extra.error();
      return scan_.error(extra.value(),
                         "expected the end of the file after " + std::to_string(file_.frame_count) +
                             " frames (Frames: at line " + std::to_string(frames_line) +
                             "), found more: " + quote(extra.value().text));
    }
    return success();
  }

  Status frame_line(uint32_t frame) {
    const uint32_t channels = file_.channel_count;
    uint32_t found = 0;
    Word first_extra;
    for (;;) {
      auto w = next(true);
      if (!w) return w.error();
      const Word word = w.value();
      if (word.empty()) break;
      if (found < channels) {
        auto value = number(word, "a channel value", true);
        if (!value) return value.error();
        file_.values.push_back(static_cast<float>(value.value()));
      } else if (found == channels) {
        first_extra = word;
      }
      // Counting on past the expected number only to say how many there were; the line is
      // already in memory, so this cannot grow anything.
      if (found == std::numeric_limits<uint32_t>::max()) break;
      ++found;
    }
    if (found != channels) {
      const Word at = found > channels ? first_extra : scan_.here();
      return scan_.error(at, "expected " + std::to_string(channels) +
                                 " values on the line of frame " + std::to_string(frame) +
                                 " (one per channel), found " + std::to_string(found));
    }
    return success();
  }

  Scanner scan_;
  BvhFile file_;
  std::unordered_map<std::string, uint32_t> names_;  // joint name -> line
};

// The bounding box of the rest skeleton (every joint and End Site at zero rotation), file units.
void rest_extent(const BvhFile& file, glm::dvec3& low, glm::dvec3& high) {
  std::vector<glm::dvec3> world(file.joints.size());
  low = glm::dvec3(std::numeric_limits<double>::max());
  high = -low;
  for (size_t j = 0; j < file.joints.size(); ++j) {
    const BvhJoint& joint = file.joints[j];
    world[j] = joint.parent < 0 ? joint.offset : world[joint.parent] + joint.offset;
    low = glm::min(low, world[j]);
    high = glm::max(high, world[j]);
  }
  for (const BvhEndSite& site : file.end_sites) {
    const glm::dvec3 p = world[site.joint] + site.offset;
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  if (file.joints.empty()) low = high = glm::dvec3(0.0);
}

std::string format_number(double value, int precision) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
  return buffer;
}

// Where a joint's values sit on a frame line: its rotation channels in their listed order (the
// axes not listed after them, at zero: R = R_first * R_second * R_third is the Euler order they
// spell) and its position channels per axis.
struct JointChannels {
  EulerOrder order = EulerOrder::XYZ;
  int rotation_axes[3] = {0, 0, 0};
  int rotation_slots[3] = {0, 0, 0};
  int rotations = 0;
  int position_slots[3] = {-1, -1, -1};

  bool has_position() const {
    return position_slots[0] >= 0 || position_slots[1] >= 0 || position_slots[2] >= 0;
  }
};

JointChannels channels_of(const BvhJoint& joint) {
  JointChannels listed;
  for (size_t c = 0; c < joint.channels.size(); ++c) {
    const int channel = static_cast<int>(joint.channels[c]);
    const int slot = static_cast<int>(joint.first_value + c);
    if (channel >= 3) {
      listed.rotation_axes[listed.rotations] = channel - 3;
      listed.rotation_slots[listed.rotations] = slot;
      ++listed.rotations;
    } else {
      listed.position_slots[channel] = slot;
    }
  }
  if (listed.rotations > 0) {
    int order_axes[3];
    int count = 0;
    for (int r = 0; r < listed.rotations; ++r)
      order_axes[count++] = listed.rotation_axes[r];
    for (int axis = 0; axis < 3; ++axis)
      if (std::find(order_axes, order_axes + count, axis) == order_axes + count)
        order_axes[count++] = axis;
    const char name[4] = {char('X' + order_axes[0]), char('X' + order_axes[1]),
                          char('X' + order_axes[2]), 0};
    sdk::parse_euler_order(name, listed.order);
  }
  return listed;
}

// The joint's rotation on a frame line (identity without rotation channels).
live_quat joint_rotation(const JointChannels& listed, const float* line) {
  if (listed.rotations == 0) return kIdentityQuat;
  glm::dvec3 radians(0.0);
  for (int r = 0; r < listed.rotations; ++r)
    radians[listed.rotation_axes[r]] = line[listed.rotation_slots[r]] * sdk::kDegreesToRadians;
  return euler_to_quat(radians, listed.order);
}

// The joint's translation from its parent on a frame line, file units: the OFFSET, with the
// position channels added to it or in its place; axes without a channel keep the OFFSET's.
glm::dvec3 joint_translation(const BvhJoint& joint, const JointChannels& listed, const float* line,
                             bool add_to_offset) {
  glm::dvec3 v = joint.offset;
  for (int axis = 0; axis < 3; ++axis) {
    const int slot = listed.position_slots[axis];
    if (slot >= 0) v[axis] = add_to_offset ? v[axis] + line[slot] : double(line[slot]);
  }
  return v;
}

// How position channels are read: per joint, added to its OFFSET or in its place.
struct PositionReading {
  bool add_root = false;    // the root's
  bool add_joints = false;  // every other joint's
  bool add(size_t joint) const { return joint == 0 ? add_root : add_joints; }
};

// The axis the figure stands along: the one its rest skeleton hangs furthest down from the root
// along (the legs), Y or Z (MakeHuman and Animated Drawings write Z-up files).
int up_axis(const BvhFile& file) {
  std::vector<glm::dvec3> world(file.joints.size());
  glm::dvec3 low(0.0);
  for (size_t j = 0; j < file.joints.size(); ++j) {
    const BvhJoint& joint = file.joints[j];
    world[j] = joint.parent < 0 ? glm::dvec3(0.0) : world[joint.parent] + joint.offset;
    low = glm::min(low, world[j]);
  }
  for (const BvhEndSite& site : file.end_sites)
    low = glm::min(low, world[site.joint] + site.offset);
  return low.z < low.y ? 2 : 1;
}

// Per frame, the height along `up` (file units) of the lowest joint or End Site, with the root's
// channels read either way and the other joints' as `joints_added` says.
struct LowestPoints {
  std::vector<double> root_replaced, root_added;
};

LowestPoints lowest_points(const BvhFile& file, const std::vector<JointChannels>& channels,
                           bool joints_added, int up) {
  const size_t joint_count = file.joints.size();
  std::vector<glm::dquat> rotations(joint_count);
  std::vector<glm::dvec3> positions(joint_count);  // with the root at the origin
  LowestPoints lowest;
  lowest.root_replaced.reserve(file.frame_count);
  lowest.root_added.reserve(file.frame_count);
  for (uint32_t f = 0; f < file.frame_count; ++f) {
    const float* line = file.values.data() + size_t{f} * file.channel_count;
    double low = std::numeric_limits<double>::max();
    for (size_t j = 0; j < joint_count; ++j) {
      const BvhJoint& joint = file.joints[j];
      const live_quat q = joint_rotation(channels[j], line);
      const glm::dquat local(q.w, q.x, q.y, q.z);
      if (joint.parent < 0) {
        rotations[j] = local;
        positions[j] = glm::dvec3(0.0);
      } else {
        const glm::dquat& parent = rotations[joint.parent];
        positions[j] = positions[joint.parent] +
                       parent * joint_translation(joint, channels[j], line, joints_added);
        rotations[j] = parent * local;
      }
      low = std::min(low, positions[j][up]);
    }
    for (const BvhEndSite& site : file.end_sites)
      low = std::min(low, positions[site.joint][up] + (rotations[site.joint] * site.offset)[up]);
    // The two readings of the root move the whole figure by its OFFSET, or not.
    lowest.root_replaced.push_back(low +
                                   joint_translation(file.joints[0], channels[0], line, false)[up]);
    lowest.root_added.push_back(low +
                                joint_translation(file.joints[0], channels[0], line, true)[up]);
  }
  return lowest;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// Whether the position values of the joints `joints_from` on look like changes from their
// OFFSETs (small numbers) rather than whole translations (numbers near the offsets).
bool values_nearer_zero_than_offsets(const BvhFile& file, size_t joints_from) {
  double as_change = 0.0, as_translation = 0.0;
  for (size_t j = joints_from; j < file.joints.size(); ++j) {
    const BvhJoint& joint = file.joints[j];
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const int axis = static_cast<int>(joint.channels[c]);
      if (axis >= 3) continue;
      for (uint32_t f = 0; f < file.frame_count; ++f) {
        const double v = file.values[size_t{f} * file.channel_count + joint.first_value + c];
        as_change += v * v;
        as_translation += (v - joint.offset[axis]) * (v - joint.offset[axis]);
      }
    }
  }
  return as_change < as_translation;
}

// The two readings of a joint's position channels differ only where one meets a non-zero OFFSET.
bool readings_differ(const BvhJoint& joint, const JointChannels& channels) {
  for (int axis = 0; axis < 3; ++axis)
    if (channels.position_slots[axis] >= 0 && joint.offset[axis] != 0.0) return true;
  return false;
}

// BvhJointPositions::automatic. Writers disagree on what position channels mean and no header
// says which: ACCAD's root OFFSET is a place in the capture volume and its channels whole
// positions; MakeHuman's are changes from the OFFSETs. A joint below the root barely moves from
// its OFFSET, so the size of its values tells (near zero: changes). The root travels, and there a
// person shows the answer by standing on the ground: the reading whose lowest joint or End Site
// lies nearer zero along the up axis (the median over the take's frames, so that a jump or a fall
// does not decide) is the one the file was written for; when both lie as near (within 1 cm), the
// size of the values decides. Says what was read how, and why.
PositionReading choose_reading(const BvhFile& file, const std::vector<JointChannels>& channels,
                               double scale, const std::string& source,
                               std::vector<std::string>& warnings) {
  PositionReading reading;
  bool joints_differ = false;
  for (size_t j = 1; j < file.joints.size(); ++j)
    joints_differ = joints_differ || readings_differ(file.joints[j], channels[j]);
  if (joints_differ) {
    reading.add_joints = values_nearer_zero_than_offsets(file, 1);
    warnings.push_back(
        source + ": the position channels of the joints below the root read " +
        (reading.add_joints
             ? "as changes added to their OFFSETs: their values lie nearer zero than the "
               "offsets, as MakeHuman writes them"
             : "as whole translations, in place of their OFFSETs: their values lie nearer the "
               "offsets than zero") +
        "; give BvhJointPositions to choose");
  }
  if (file.joints.empty() || !readings_differ(file.joints[0], channels[0])) return reading;

  constexpr double kSameGroundMetres = 0.01;
  const int up = up_axis(file);
  const LowestPoints lowest = lowest_points(file, channels, reading.add_joints, up);
  const double replaced = median(lowest.root_replaced) * scale;
  const double added = median(lowest.root_added) * scale;
  const std::string ground = up == 1 ? "y = 0" : "z = 0 (the skeleton stands along Z)";
  std::string why;
  if (std::fabs(std::fabs(replaced) - std::fabs(added)) < kSameGroundMetres) {
    reading.add_root = file.frame_count > 0 && values_nearer_zero_than_offsets(file, 0);
    why = "both readings stand as near the ground, " + ground +
          " (the lowest joint or End Site at a median of " +
          format_number(reading.add_root ? added : replaced, 3) + " m over the take, against " +
          format_number(reading.add_root ? replaced : added, 3) +
          " m), and the values lie nearer " +
          (reading.add_root ? "zero than the OFFSET" : "the OFFSET than zero");
  } else {
    reading.add_root = std::fabs(added) < std::fabs(replaced);
    why = "so read, the lowest joint or End Site lies nearest the ground, " + ground +
          ", at a median of " + format_number(reading.add_root ? added : replaced, 3) +
          " m over the take, against " + format_number(reading.add_root ? replaced : added, 3) +
          " m read the other way";
  }
  if (reading.add_root)
    warnings.push_back(
        source + ": the root's position channels read as changes added to its OFFSET: " + why +
        "; give BvhJointPositions::replace_offset to read them as whole "
        "translations");
  else
    warnings.push_back(source +
                       ": the root's position channels read as its whole position, in place of "
                       "its OFFSET: " +
                       why + "; give BvhJointPositions::add_to_offset to add them to the OFFSET");
  return reading;
}

Result<ImportedModel> convert(BvhFile file, const std::string& source,
                              const BvhReadOptions& options) {
  ImportedModel model;
  model.source = source;
  double scale = 0.0;
  if (options.scale) {
    if (!(std::isfinite(*options.scale) && *options.scale > 0.0f))
      return Error{source + ": the BVH scale must be a positive number of metres per unit, found " +
                   format_number(*options.scale, 6)};
    scale = *options.scale;
  } else {
    double extent = 0.0;
    scale = guess_bvh_scale(file, &extent);
    glm::dvec3 low, high;
    rest_extent(file, low, high);
    const glm::dvec3 size = high - low;
    const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    std::string warning = source + ": no BVH scale given; " + format_number(scale, 3) +
                          " m per unit guessed, so that the rest skeleton's largest extent (" +
                          format_number(extent, 6) + " units, along " + "XYZ"[axis] + ") is " +
                          format_number(extent * scale, 3) +
                          " m, between 0.5 m and 5 m; give bvh_scale to choose another";
    if (axis == 2) warning += " (the largest extent is along Z, not Y: the file may be Z-up)";
    model.warnings.push_back(std::move(warning));
  }

  const size_t joint_count = file.joints.size();
  model.skeleton.bones.reserve(joint_count);
  for (const BvhJoint& joint : file.joints) {
    BoneSettings bone;
    bone.name = joint.name;
    if (joint.parent >= 0) bone.parent = file.joints[joint.parent].name;
    bone.offset = glm::vec3(joint.offset * scale);
    model.skeleton.bones.push_back(std::move(bone));
  }
  // The root's OFFSET is where it stands; its bone offset is kept as well, for writers that
  // need the file's own numbers.
  model.rest_root_translation = glm::vec3(file.joints[0].offset * scale);
  for (const BvhEndSite& site : file.end_sites)
    model.end_sites.push_back(EndSite{site.joint, glm::vec3(site.offset * scale)});

  Clip clip;
  clip.name = std::filesystem::path(source).stem().string();
  clip.source = source;
  clip.frame_rate = static_cast<float>(1.0 / file.frame_time);
  for (const BvhJoint& joint : file.joints)
    clip.bone_names.push_back(joint.name);
  const uint32_t frames = file.frame_count;
  if (frames == 0) {
    model.warnings.push_back(source + ": Frames: 0, the clip \"" + clip.name + "\" has no keys");
    model.clips.push_back(std::move(clip));
    return model;
  }
  std::vector<float> times(frames);
  for (uint32_t f = 0; f < frames; ++f)
    times[f] = static_cast<float>(f * file.frame_time);

  std::vector<JointChannels> channels;
  channels.reserve(joint_count);
  for (const BvhJoint& joint : file.joints)
    channels.push_back(channels_of(joint));
  PositionReading reading;
  reading.add_root = reading.add_joints =
      options.joint_positions == BvhJointPositions::add_to_offset;
  if (options.joint_positions == BvhJointPositions::automatic)
    reading = choose_reading(file, channels, scale, source, model.warnings);

  for (size_t j = 0; j < joint_count; ++j) {
    const BvhJoint& joint = file.joints[j];
    const JointChannels& listed = channels[j];
    if (listed.rotations > 0) {
      Track track;
      track.bone = static_cast<uint32_t>(j);
      track.target = TrackTarget::rotation;
      track.interpolation = Interpolation::linear;
      track.times = times;
      track.values.resize(size_t{frames} * 4);
      live_quat previous = kIdentityQuat;
      for (uint32_t f = 0; f < frames; ++f) {
        live_quat q = joint_rotation(listed, file.values.data() + size_t{f} * file.channel_count);
        // Neighbouring keys in one hemisphere, so that nothing downstream (a plain lerp, a
        // tangent) meets a sign flip that is no motion.
        if (f > 0 && dot(previous, q) < 0.0f) q = live_quat{-q.x, -q.y, -q.z, -q.w};
        previous = q;
        float* out = track.values.data() + size_t{f} * 4;
        out[0] = q.x;
        out[1] = q.y;
        out[2] = q.z;
        out[3] = q.w;
      }
      clip.tracks.push_back(std::move(track));
    }
    if (listed.has_position()) {
      Track track;
      track.bone = static_cast<uint32_t>(j);
      track.target = TrackTarget::translation;
      track.interpolation = Interpolation::linear;
      track.times = times;
      track.values.resize(size_t{frames} * 3);
      for (uint32_t f = 0; f < frames; ++f) {
        const glm::dvec3 v = joint_translation(
            joint, listed, file.values.data() + size_t{f} * file.channel_count, reading.add(j));
        for (int axis = 0; axis < 3; ++axis)
          track.values[size_t{f} * 3 + axis] = static_cast<float>(v[axis] * scale);
      }
      clip.tracks.push_back(std::move(track));
    }
  }
  model.clips.push_back(std::move(clip));
  return model;
}

}  // namespace

double guess_bvh_scale(const BvhFile& file, double* extent) {
  glm::dvec3 low, high;
  rest_extent(file, low, high);
  const glm::dvec3 size = high - low;
  const double largest = std::max({size.x, size.y, size.z});
  if (extent != nullptr) *extent = largest;
  // The power of ten closest (on a log scale) to the middle of 0.5 m .. 5 m: the decade that
  // lands the skeleton in that range, when one does.
  constexpr double kScales[] = {1.0, 0.1, 0.01, 0.001};
  if (!(largest > 0.0)) return 1.0;
  const double middle = std::log10(std::sqrt(0.5 * 5.0));
  double best = kScales[0];
  double best_distance = std::numeric_limits<double>::max();
  for (double scale : kScales) {
    const double distance = std::fabs(std::log10(largest * scale) - middle);
    if (distance < best_distance) {
      best_distance = distance;
      best = scale;
    }
  }
  return best;
}

Result<BvhFile> parse_bvh(std::string_view text, const std::string& source) {
  try {
    return Parser(text, source).run();
  } catch (const std::bad_alloc&) {
    return Error{source + ": out of memory while reading the BVH file"};
  } catch (const std::exception& e) {
    return Error{source + ": " + e.what()};
  }
}

Result<ImportedModel> read_bvh(std::string_view text, const std::string& source,
                               const BvhReadOptions& options) {
  try {
    auto file = parse_bvh(text, source);
    if (!file) return file.error();
    return convert(std::move(file.value()), source, options);
  } catch (const std::bad_alloc&) {
    return Error{source + ": out of memory while reading the BVH file"};
  } catch (const std::exception& e) {
    return Error{source + ": " + e.what()};
  }
}

Result<ImportedModel> load_bvh(const std::filesystem::path& file, const BvhReadOptions& options) {
  try {
    std::error_code error;
    const auto bytes = std::filesystem::file_size(file, error);
    if (!error && bytes > kBvhMaxFileBytes)
      return Error{file.string() + ": " + std::to_string(bytes) +
                   " bytes, more than a BVH file LIVE reads (" + std::to_string(kBvhMaxFileBytes) +
                   ")"};
    auto text = read_text_file(file);
    if (!text) return text.error();
    return read_bvh(text.value(), file.string(), options);
  } catch (const std::exception& e) {
    return Error{file.string() + ": " + e.what()};
  }
}

}  // namespace live::io
