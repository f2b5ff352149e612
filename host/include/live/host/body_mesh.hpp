// One continuous skinned mesh of a whole figure, made from simple solids placed on its bones.
//
// Each part is a solid in model space at rest: a round cone (two spheres along a segment and the
// cone that joins them, with an elliptic cross-section) or a rounded box. Their distance fields
// are merged with a smooth minimum, so that neighbouring parts melt into one surface instead of
// touching at points (the bead mannequin the shape layer's capsules make), and the surface is
// polygonised on a regular grid (surface nets: one vertex per cell the surface crosses, one quad
// per grid edge it crosses), each vertex pulled onto the surface and given the field's gradient
// as its normal, so the mesh shades smoothly. Each vertex is skinned to the bone of the part
// nearest to it, blended with that bone's parent and children where their parts are nearly as
// near (a smooth weight across each joint); bones that are not neighbours in the skeleton never
// share a vertex, so legs swing apart freely.
//
// Everything is computed in a fixed order in single precision: the same settings give the same
// mesh, bit for bit. For the built-in humanoid this takes a few milliseconds (bench_body).
#ifndef LIVE_HOST_BODY_MESH_HPP
#define LIVE_HOST_BODY_MESH_HPP

#include <string>
#include <vector>

#include "live/host/character.hpp"
#include "live/host/math.hpp"
#include "live/host/result.hpp"
#include "live/host/skeleton.hpp"

namespace live {

struct BodyPartSettings {
  enum class Shape { round_cone, rounded_box };

  std::string bone;  // the bone its vertices follow
  Shape shape = Shape::round_cone;
  // round_cone: from `from` (radius `radius_from`) to `to` (`radius_to`), metres, model space.
  glm::vec3 from{0.0f};
  glm::vec3 to{0.0f};
  float radius_from = 0.05f;
  float radius_to = 0.05f;
  // The cross-section is an ellipse: its radius times `width` along `side` (made perpendicular
  // to the cone's axis) and times `depth` across both.
  glm::vec3 side{1.0f, 0.0f, 0.0f};
  float width = 1.0f;
  float depth = 1.0f;
  // rounded_box: along the model's axes, its edges rounded by `rounding`.
  glm::vec3 center{0.0f};
  glm::vec3 half_size{0.1f};
  float rounding = 0.02f;
  // How far it melts into the parts before it, metres; negative: BodyMeshSettings::blend. Two
  // parts melt by swelling where they meet (by a quarter of this): a limb's parts meet their
  // neighbours in a line and want little, the torso's want much.
  float blend = -1.0f;
};

struct BodyMeshSettings {
  std::string name = "body";
  std::vector<BodyPartSettings> parts;
  float cell = 0.01f;    // the grid's spacing, metres: the mesh's detail
  float blend = 0.025f;  // parts closer than this melt into each other, metres (see the parts')
  // How far (metres of distance to the nearest part) a neighbouring bone's weight reaches.
  float weight_reach = 0.03f;
  glm::vec4 color{0.78f, 0.66f, 0.56f, 1.0f};

  // The mesh, skinned to `skeleton` (its bones named by the parts), in the model space the
  // parts were placed in. Errors name the field (`parts[3].bone`).
  Result<Mesh> create(const Skeleton& skeleton) const;
};

}  // namespace live

#endif  // LIVE_HOST_BODY_MESH_HPP
