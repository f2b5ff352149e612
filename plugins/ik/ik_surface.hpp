// Where a hand goes to lie on an object: the point of the object's surface that faces a viewer
// (the chain's root), and the surface's outward normal there. A small job with plain inputs and
// outputs; the ik MCM's `contact: "surface"` puts its effector off that point along the normal and
// turns the palm against it.
//
//   - box (and a mesh, by its bounding box): the face whose plane the viewer stands furthest in
//     front of (the face that looks at the character; the top for a low box seen from above),
//     at the point of that face nearest the approach point, kept `margin` inside the face's
//     edges (at its centre when the face is narrower than twice the margin);
//   - sphere: the surface point nearest the approach point;
//   - capsule (along its local y, size.y the cylinder's length): the same, from the nearest point
//     of its axis.
// An approach point at the centre (no direction to go by) uses the viewer's direction instead.
#ifndef LIVE_PLUGINS_IK_IK_SURFACE_HPP
#define LIVE_PLUGINS_IK_IK_SURFACE_HPP

#include <live/host.h>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace live::ik {

struct SurfaceObject {
  uint32_t shape = LIVE_SHAPE_BOX;  // a live_shape
  glm::dvec3 size{0.0};             // as live_scene_object::size
  glm::dvec3 position{0.0};         // world, its centre
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
};

struct SurfacePoint {
  glm::dvec3 point{0.0};             // world, on the surface
  glm::dvec3 normal{0.0, 1.0, 0.0};  // world, unit, outwards
};

SurfacePoint surface_point(const SurfaceObject& object, const glm::dvec3& viewer,
                           const glm::dvec3& approach, double margin);

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_IK_SURFACE_HPP
