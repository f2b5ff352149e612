// What the playback tests share: a character loaded from a fixture, its clips as the plugin sees
// them (through the host's live.host.character/1 extension of a real Session), and a player.
#ifndef LIVE_TESTS_PLAYBACK_PLAYBACK_TEST_HPP
#define LIVE_TESTS_PLAYBACK_PLAYBACK_TEST_HPP

#include <gtest/gtest.h>
#include <live/character.h>

#include <memory>
#include <string>
#include <vector>

#include "live/host/session.hpp"
#include "live/io/load.hpp"
#include "live_test.hpp"
#include "playback_player.hpp"

namespace live::test::playback {

// A character from a fixture file (a model, plus clip files added to its library), in a session
// that serves its clips and skeleton through the C host API.
class Fixture {
 public:
  explicit Fixture(const std::string& model, const std::vector<std::string>& clip_files = {}) {
    auto character = io::load_character((data_dir() / model).string());
    if (!character) throw std::runtime_error(character.error().message);
    for (const std::string& file : clip_files) {
      auto clips = io::load_clips(data_dir() / file);
      if (!clips) throw std::runtime_error(clips.error().message);
      for (Clip& clip : clips.value()) {
        if (Status added = character.value()->library.add(std::move(clip)); !added)
          throw std::runtime_error(added.error().message);
      }
    }
    Scene scene;
    scene.source = "test";
    SceneCharacter c;
    c.name = "c";
    c.model = model;
    c.character = character.value();
    c.skeleton = c.character->skeleton;
    c.rest_root_translation = c.character->rest_root_translation;
    scene.characters.push_back(std::move(c));
    session_ = std::make_unique<Session>(std::move(scene), plugins_, SessionSettings{});
    const live_host* host = session_->host();
    library_ =
        static_cast<const live_host_character*>(host->get_extension(host, LIVE_HOST_CHARACTER_ID));
    skeleton_ = host->get_skeleton(host, 0);
  }

  const live_skeleton& skeleton() const { return *skeleton_; }

  live_clip_view clip(const std::string& name) const {
    live_clip_view view{};
    if (library_->find_clip(session_->host(), 0, name.c_str(), &view) != LIVE_OK)
      throw std::runtime_error("no clip " + name);
    return view;
  }

  uint32_t bone(const std::string& name) const {
    for (uint32_t b = 0; b < skeleton_->bone_count; ++b)
      if (name == skeleton_->bone_names[b]) return b;
    throw std::runtime_error("no bone " + name);
  }

  std::vector<uint32_t> all_bones() const {
    std::vector<uint32_t> bones(skeleton_->bone_count);
    for (uint32_t b = 0; b < bones.size(); ++b)
      bones[b] = b;
    return bones;
  }

  // A player of `clip` over `bones` (every bone when empty); `share_tables` as PlayerSettings.
  std::unique_ptr<live::playback::ClipPlayer> player(const std::string& clip, bool cyclic,
                                                     std::vector<uint32_t> bones = {},
                                                     double speed = 1.0, double offset = 0.0,
                                                     bool share_tables = true) {
    views_.push_back(std::make_unique<live_clip_view>(this->clip(clip)));
    bones_.push_back(bones.empty() ? all_bones() : std::move(bones));
    live::playback::PlayerSettings settings;
    settings.clip = views_.back().get();
    settings.skeleton = skeleton_;
    settings.bones = bones_.back().data();
    settings.bone_count = static_cast<uint32_t>(bones_.back().size());
    settings.cyclic = cyclic;
    settings.speed = speed;
    settings.offset = offset;
    settings.share_tables = share_tables;
    return std::make_unique<live::playback::ClipPlayer>(settings);
  }

 private:
  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
  const live_host_character* library_ = nullptr;
  const live_skeleton* skeleton_ = nullptr;
  std::vector<std::unique_ptr<live_clip_view>> views_;
  std::vector<std::vector<uint32_t>> bones_;
};

inline double angle(const glm::quat& a, const glm::quat& b) {
  return angle_between(live_quat{a.x, a.y, a.z, a.w}, live_quat{b.x, b.y, b.z, b.w});
}

// A quaternion written x, y, z, w as glTF and the CSV write it.
inline glm::quat xyzw(float x, float y, float z, float w) {
  return glm::quat(w, x, y, z);
}

}  // namespace live::test::playback

#endif  // LIVE_TESTS_PLAYBACK_PLAYBACK_TEST_HPP
