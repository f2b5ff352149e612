// Figures of a run's feet, computed as issue 17 defines them, from a pose dump (live run
// --dump-poses): a toe or heel joint is in contact while it is within 2 cm of its standing height
// for at least 0.1 s; a contact's slide is the largest horizontal distance of the joint from where
// the contact began. Also the depth of the joints below their standing heights and the bones'
// angular speeds (of their local rotations, frame to frame) and its jumps.
//
// (The motion report package adds the same figures to the host; these tests keep their own small
// copy until it lands.)
#ifndef LIVE_TESTS_PLANT_FOOT_MOTION_HPP
#define LIVE_TESTS_PLANT_FOOT_MOTION_HPP

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "cli_test.hpp"

namespace live::test::plant {

using cli::PoseTable;

// The built-in humanoid's standing heights (its rest pose: root at 0.95 m): the ankle joints
// (heel) at 0.08 m and the toe joints at 0.02 m.
inline const std::map<std::string, double> kHumanoidFeet = {
    {"LeftFoot", 0.08}, {"RightFoot", 0.08}, {"LeftToe", 0.02}, {"RightToe", 0.02}};

struct Contact {
  std::string joint;
  double start = 0.0, end = 0.0;  // s
  double slide = 0.0;             // m
};

struct FootMotion {
  std::vector<Contact> contacts;
  double median_slide = 0.0, max_slide = 0.0;  // m
  double deepest = 0.0;                        // m below standing height (0 if never below)
  double deepest_time = 0.0;
  double max_angular_speed = 0.0;  // deg/s
  std::string fastest;             // "bone at t s"
  double max_speed_jump = 0.0;     // deg/s, between consecutive frames
  std::string jumpiest;

  std::string describe() const {
    std::string text;
    for (const Contact& c : contacts) {
      text += c.joint + " " + std::to_string(c.start) + "-" + std::to_string(c.end) +
              " s: " + std::to_string(100.0 * c.slide) + " cm\n";
    }
    return text + "fastest " + fastest + ", jumpiest " + jumpiest;
  }
};

inline double angle_deg(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat r = glm::conjugate(a) * b;
  return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::fabs(r.w)) * 180.0 /
         3.14159265358979323846;
}

// The figures over frames [first, last] of `poses` (all frames when last < 0), at `fps`.
inline FootMotion foot_motion(const PoseTable& poses, double fps, long first = 0, long last = -1,
                              const std::map<std::string, double>& feet = kHumanoidFeet) {
  constexpr double kBand = 0.02, kMinContact = 0.1;
  FootMotion m;
  if (last < 0) last = poses.last_frame();
  for (const auto& [joint, standing] : feet) {
    long begun = -1;
    for (long f = first; f <= last + 1; ++f) {
      const bool in = f <= last && std::fabs(poses.at(f, joint).p.y - standing) <= kBand;
      if (f <= last) {
        const double depth = standing - poses.at(f, joint).p.y;
        if (depth > m.deepest) {
          m.deepest = depth;
          m.deepest_time = poses.at(f, joint).time;
        }
      }
      if (in && begun < 0) begun = f;
      if (!in && begun >= 0) {
        const double start = poses.at(begun, joint).time, end = poses.at(f - 1, joint).time;
        if (end - start >= kMinContact - 1e-9) {
          const glm::dvec3 origin = poses.at(begun, joint).p;
          double slide = 0.0;
          for (long k = begun; k < f; ++k) {
            const glm::dvec3 d = poses.at(k, joint).p - origin;
            slide = std::max(slide, std::sqrt(d.x * d.x + d.z * d.z));
          }
          m.contacts.push_back(Contact{joint, start, end, slide});
        }
        begun = -1;
      }
    }
  }
  std::vector<double> slides;
  for (const Contact& c : m.contacts)
    slides.push_back(c.slide);
  std::sort(slides.begin(), slides.end());
  if (!slides.empty()) {
    const size_t n = slides.size();
    m.median_slide = n % 2 ? slides[n / 2] : 0.5 * (slides[n / 2 - 1] + slides[n / 2]);
    m.max_slide = slides.back();
  }
  std::map<std::string, double> previous_speed;
  // Rows come frame by frame, so each bone's previous speed is the previous frame's.
  for (const cli::PoseRow& row : poses.rows) {
    if (row.frame <= first || row.frame > last) continue;
    const double speed = angle_deg(poses.at(row.frame - 1, row.bone).q, row.q) * fps;
    if (speed > m.max_angular_speed) {
      m.max_angular_speed = speed;
      m.fastest = row.bone + " at " + std::to_string(row.time) + " s";
    }
    const auto before = previous_speed.find(row.bone);
    if (before != previous_speed.end() && std::fabs(speed - before->second) > m.max_speed_jump) {
      m.max_speed_jump = std::fabs(speed - before->second);
      m.jumpiest = row.bone + " at " + std::to_string(row.time) + " s";
    }
    previous_speed[row.bone] = speed;
  }
  return m;
}

}  // namespace live::test::plant

#endif  // LIVE_TESTS_PLANT_FOOT_MOTION_HPP
