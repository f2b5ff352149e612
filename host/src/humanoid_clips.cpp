// The built-in humanoid's own clips. Each is a few hand-set poses per bone (angles in degrees,
// the way an animator keys them) between which the clip interpolates; the walk's and the wave's
// curves are smooth periodic functions sampled as keys, so that the cycle closes exactly.
//
// The humanoid's rest is a T-pose facing +Z with identity rest rotations, so a local rotation is
// the turn from the T-pose: the arms lie along +-X (Rz(-+90) brings them down), the legs hang
// along -Y (Rx(-a) swings a thigh forward, Rx(+a) folds a shin back).
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "live/host/humanoid.hpp"

namespace live {

namespace {

constexpr float kPi = 3.14159265358979f;

glm::quat rx(float degrees) {
  return glm::angleAxis(glm::radians(degrees), glm::vec3(1, 0, 0));
}
glm::quat ry(float degrees) {
  return glm::angleAxis(glm::radians(degrees), glm::vec3(0, 1, 0));
}
glm::quat rz(float degrees) {
  return glm::angleAxis(glm::radians(degrees), glm::vec3(0, 0, 1));
}

// The arm hanging at the side (a few degrees away from the body) and then swung about X.
glm::quat arm_down(float side, float swing_degrees) {
  return rx(swing_degrees) * rz(-side * 80.0f);
}
// The elbow bends the forearm forward: a turn about Y, negative on the left.
glm::quat elbow(float side, float degrees) {
  return ry(-side * degrees);
}

// Builds a clip from per-bone functions of time sampled at `keys` + 1 times over [0, span].
class ClipBuilder {
 public:
  ClipBuilder(std::string name, float span, int keys) : span_(span), keys_(keys) {
    clip_.name = std::move(name);
    clip_.source = "builtin:humanoid";
    clip_.frame_rate = static_cast<float>(keys) / span;
  }

  void rotation(const std::string& bone, const std::function<glm::quat(float)>& at) {
    Track& track = add(bone, TrackTarget::rotation);
    glm::quat previous(1, 0, 0, 0);
    for (int k = 0; k <= keys_; ++k) {
      glm::quat q = glm::normalize(at(time(k)));
      if (glm::dot(q, previous) < 0.0f) q = -q;  // one hemisphere, so keys slerp the short way
      previous = q;
      track.values.insert(track.values.end(), {q.x, q.y, q.z, q.w});
    }
  }

  void translation(const std::string& bone, const std::function<glm::vec3(float)>& at) {
    Track& track = add(bone, TrackTarget::translation);
    for (int k = 0; k <= keys_; ++k) {
      const glm::vec3 v = at(time(k));
      track.values.insert(track.values.end(), {v.x, v.y, v.z});
    }
  }

  Clip build() { return std::move(clip_); }

 private:
  float time(int k) const { return span_ * static_cast<float>(k) / static_cast<float>(keys_); }

  Track& add(const std::string& bone, TrackTarget target) {
    uint32_t index = 0;
    while (index < clip_.bone_names.size() && clip_.bone_names[index] != bone)
      ++index;
    if (index == clip_.bone_names.size()) clip_.bone_names.push_back(bone);
    Track& track = clip_.tracks.emplace_back();
    track.bone = index;
    track.target = target;
    track.interpolation = Interpolation::linear;
    for (int k = 0; k <= keys_; ++k)
      track.times.push_back(time(k));
    return track;
  }

  Clip clip_;
  float span_;
  int keys_;
};

// A smooth step from 0 to 1 over [a, b].
float ease(float t, float a, float b) {
  const float x = std::clamp((t - a) / (b - a), 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

Clip walk_clip() {
  // One cycle: two steps of 0.7 m in 1.1 s (1.27 m/s), left leg forward first.
  constexpr float kPeriod = 1.1f, kStride = 1.4f;
  ClipBuilder clip("walk", kPeriod, 22);
  auto phase = [](float t) { return 2.0f * kPi * t / kPeriod; };
  clip.translation("Hips", [&](float t) {
    // The pelvis is lowest at each heel strike, twice a cycle.
    const float bob = 0.02f * std::cos(2.0f * phase(t));
    return glm::vec3(0.0f, kHumanoidRootHeight.y - 0.03f + bob, kStride * t / kPeriod);
  });
  clip.rotation("Hips", [&](float t) { return ry(6.0f * std::sin(phase(t))); });
  clip.rotation("Spine", [&](float t) { return ry(-4.0f * std::sin(phase(t))) * rx(4.0f); });
  clip.rotation("Chest", [&](float t) { return ry(-4.0f * std::sin(phase(t))); });
  for (float side : {1.0f, -1.0f}) {
    const std::string s = side > 0 ? "Left" : "Right";
    // The right leg is half a cycle behind the left.
    const float lag = side > 0 ? 0.0f : kPi;
    auto leg = [=](float t) { return std::sin(2.0f * kPi * t / kPeriod + lag); };
    clip.rotation(s + "UpLeg", [=](float t) { return rx(-25.0f * leg(t) + 5.0f); });
    clip.rotation(s + "Leg", [=](float t) {
      // The knee folds during the swing, when the thigh comes forward.
      const float swing = std::max(0.0f, std::cos(2.0f * kPi * t / kPeriod + lag));
      return rx(8.0f + 45.0f * swing * swing);
    });
    clip.rotation(s + "Foot", [=](float t) { return rx(-10.0f * leg(t)); });
    // Arms swing against the legs of their side.
    clip.rotation(s + "Arm", [=](float t) { return arm_down(side, 18.0f * leg(t)); });
    clip.rotation(s + "ForeArm", [=](float t) { return elbow(side, 20.0f - 8.0f * leg(t)); });
  }
  return clip.build();
}

Clip stand_clip() {
  ClipBuilder clip("stand", 1.0f, 1);
  clip.rotation("Spine", [](float) { return glm::quat(1, 0, 0, 0); });
  for (float side : {1.0f, -1.0f}) {
    const std::string s = side > 0 ? "Left" : "Right";
    clip.rotation(s + "Arm", [=](float) { return arm_down(side, 0.0f); });
    clip.rotation(s + "ForeArm", [=](float) { return elbow(side, 10.0f); });
    clip.rotation(s + "UpLeg", [](float) { return glm::quat(1, 0, 0, 0); });
    clip.rotation(s + "Leg", [](float) { return rx(3.0f); });
  }
  return clip.build();
}

Clip sit_clip() {
  // Standing, a step back while the knees bend, seated: the pelvis ends 0.4 m behind where it
  // started and 0.51 m high (a 0.45 m seat plus the flesh under the hip joints).
  constexpr float kSpan = 2.0f;
  ClipBuilder clip("sit", kSpan, 20);
  clip.translation("Hips", [](float t) {
    const float back = ease(t, 0.2f, 1.8f), down = ease(t, 0.6f, 1.9f);
    return glm::vec3(0.0f, kHumanoidRootHeight.y + (0.51f - kHumanoidRootHeight.y) * down,
                     -0.4f * back);
  });
  clip.rotation("Hips", [](float) { return glm::quat(1, 0, 0, 0); });
  // The trunk leans forward to balance while the pelvis goes down, then sits up.
  clip.rotation("Spine", [](float t) {
    return rx(25.0f * ease(t, 0.4f, 1.2f) * (1.0f - ease(t, 1.4f, 2.0f)) +
              5.0f * ease(t, 1.4f, 2.0f));
  });
  clip.rotation("Chest", [](float) { return glm::quat(1, 0, 0, 0); });
  for (float side : {1.0f, -1.0f}) {
    const std::string s = side > 0 ? "Left" : "Right";
    clip.rotation(s + "UpLeg", [](float t) { return rx(-90.0f * ease(t, 0.5f, 1.9f)); });
    clip.rotation(s + "Leg", [](float t) { return rx(3.0f + 87.0f * ease(t, 0.5f, 1.9f)); });
    clip.rotation(s + "Foot", [](float) { return glm::quat(1, 0, 0, 0); });
    clip.rotation(s + "Arm", [=](float t) { return arm_down(side, -30.0f * ease(t, 0.8f, 1.9f)); });
    clip.rotation(s + "ForeArm",
                  [=](float t) { return elbow(side, 10.0f + 50.0f * ease(t, 0.8f, 1.9f)); });
  }
  return clip.build();
}

Clip reach_clip() {
  // The right arm from hanging to pointing forward at shoulder height, the elbow nearly straight.
  ClipBuilder clip("reach", 1.0f, 10);
  clip.rotation("RightArm", [](float t) {
    const float u = ease(t, 0.0f, 1.0f);
    return glm::slerp(arm_down(-1.0f, 0.0f), ry(85.0f) * rz(10.0f), u);
  });
  clip.rotation("RightForeArm",
                [](float t) { return elbow(-1.0f, 10.0f + 5.0f * ease(t, 0.0f, 1.0f)); });
  clip.rotation("RightHand", [](float) { return glm::quat(1, 0, 0, 0); });
  return clip.build();
}

Clip wave_clip() {
  // The right arm raised to the side, the forearm swinging out and back once a cycle.
  constexpr float kPeriod = 1.2f;
  ClipBuilder clip("wave", kPeriod, 12);
  clip.rotation("RightArm", [](float) { return rz(-50.0f); });
  clip.rotation("RightForeArm", [](float t) {
    return rz(-50.0f + 25.0f * std::sin(2.0f * kPi * t / kPeriod)) * elbow(-1.0f, 15.0f);
  });
  clip.rotation("RightHand", [](float) { return glm::quat(1, 0, 0, 0); });
  return clip.build();
}

}  // namespace

std::vector<Clip> make_humanoid_clips() {
  std::vector<Clip> clips;
  clips.push_back(walk_clip());
  clips.push_back(stand_clip());
  clips.push_back(sit_clip());
  clips.push_back(reach_clip());
  clips.push_back(wave_clip());
  return clips;
}

std::shared_ptr<Character> make_humanoid_with_clips(const std::string& name) {
  std::shared_ptr<Character> character = make_humanoid_character(name);
  for (Clip& clip : make_humanoid_clips()) {
    if (Status added = character->library.add(std::move(clip)); !added)
      throw std::logic_error("built-in humanoid clip: " + added.error().message);
  }
  return character;
}

}  // namespace live
