// The built-in humanoid: a 21-bone character that needs no file, LIVE's embedded default.
//
// It stands in a T-pose facing +Z (glTF's front), Y up, so its left is +X. Hips are at 0.95 m.
#ifndef LIVE_HOST_HUMANOID_HPP
#define LIVE_HOST_HUMANOID_HPP

#include <memory>
#include <vector>

#include "live/host/body_mesh.hpp"
#include "live/host/character.hpp"
#include "live/host/clip.hpp"
#include "live/host/skeleton.hpp"

namespace live {

SkeletonSettings humanoid_settings();

// Built once; shared by every character that uses it.
std::shared_ptr<const Skeleton> builtin_humanoid();

// A new character on the built-in humanoid: its skeleton, a shape layer of one rigid capsule or
// box per bone, its body (humanoid_body()), muscle defaults and joint limits; its library is
// empty.
std::shared_ptr<Character> make_humanoid_character(const std::string& name = "humanoid");

// The humanoid's body: one continuous skinned mesh (BodyMeshSettings) in its rest pose, made
// from its bones' rest positions and a table of girths (humanoid_body.cpp). Made on the first
// call (a few milliseconds) and shared by every humanoid after: the same mesh, bit for bit.
std::shared_ptr<const Mesh> humanoid_body();
// The parts it is made of, for tests and for anyone who wants another resolution.
BodyMeshSettings humanoid_body_settings();

// The clips the built-in humanoid ships with, keyed by hand (humanoid_clips.cpp) so that the
// default scene's orders (docs/orders.md) need no file: "walk" (a closed cycle of two steps that
// moves the root 1.4 m along +Z), "stand" (arms down), "sit" (turns nothing, steps back 0.4 m
// onto a seat 0.45 m high), "reach" (the right arm forward) and "wave" (a closed cycle).
std::vector<Clip> make_humanoid_clips();

// The built-in humanoid as every scene and command has it: make_humanoid_character() with
// make_humanoid_clips() in its library, so that the orders work on any scene that uses it.
std::shared_ptr<Character> make_humanoid_with_clips(const std::string& name = "humanoid");

// Where the humanoid's root stands at rest.
inline constexpr glm::vec3 kHumanoidRootHeight{0.0f, 0.95f, 0.0f};

}  // namespace live

#endif  // LIVE_HOST_HUMANOID_HPP
