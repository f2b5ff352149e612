// The surface job (ik_surface.hpp) on its own: which face of a box looks at the viewer, the point
// kept inside it, a turned box, a sphere and a capsule.
#include <gtest/gtest.h>

#include <cmath>

#include "ik_surface.hpp"

namespace live::ik {
namespace {

SurfaceObject box(glm::dvec3 size, glm::dvec3 position) {
  SurfaceObject object;
  object.shape = LIVE_SHAPE_BOX;
  object.size = size;
  object.position = position;
  return object;
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tolerance = 1e-12) {
  EXPECT_LT(glm::length(a - b), tolerance)
      << a.x << " " << a.y << " " << a.z << " vs " << b.x << " " << b.y << " " << b.z;
}

TEST(IkSurface, TheBoxFaceLookingAtTheViewerAtTheApproachsNearestPoint) {
  // The default scene's red box, seen from a character 0.45 m in front of it (-Z side).
  const SurfaceObject red = box(glm::dvec3(0.2), glm::dvec3(0.3, 1.0, 1.6));
  const SurfacePoint on =
      surface_point(red, glm::dvec3(0.3, 1.2, 1.15), glm::dvec3(0.32, 1.03, 1.2), 0.035);
  expect_near(on.normal, glm::dvec3(0, 0, -1));
  expect_near(on.point, glm::dvec3(0.32, 1.03, 1.5));
}

TEST(IkSurface, ThePointStaysTheMarginInsideTheFacesEdges) {
  const SurfaceObject red = box(glm::dvec3(0.2), glm::dvec3(0.3, 1.0, 1.6));
  // An approach far to the right and above: the face's corner, 3.5 cm in from both edges.
  const SurfacePoint on =
      surface_point(red, glm::dvec3(0.3, 1.2, 1.15), glm::dvec3(-0.4, 1.4, 1.2), 0.035);
  expect_near(on.point, glm::dvec3(0.2 + 0.035, 1.1 - 0.035, 1.5));
  // A face narrower than twice the margin: its centre line.
  const SurfaceObject slab = box(glm::dvec3(0.05, 0.5, 0.5), glm::dvec3(0, 1, 0));
  const SurfacePoint top =
      surface_point(slab, glm::dvec3(0, 1, -2), glm::dvec3(0.3, 1.1, 0), 0.035);
  expect_near(top.normal, glm::dvec3(0, 0, -1));
  EXPECT_NEAR(top.point.x, 0.0, 1e-12);
}

TEST(IkSurface, ALowBoxSeenFromAboveOffersItsTop) {
  const SurfaceObject table = box(glm::dvec3(0.8, 0.04, 0.6), glm::dvec3(0, 0.75, 0.5));
  const SurfacePoint on =
      surface_point(table, glm::dvec3(0, 1.3, 0.0), glm::dvec3(0.1, 1.0, 0.4), 0.02);
  expect_near(on.normal, glm::dvec3(0, 1, 0));
  expect_near(on.point, glm::dvec3(0.1, 0.77, 0.4));
}

TEST(IkSurface, ATurnedBoxOffersItsTurnedFace) {
  SurfaceObject turned = box(glm::dvec3(0.2), glm::dvec3(0, 1, 1));
  turned.rotation = glm::angleAxis(3.14159265358979323846 / 4, glm::dvec3(0, 1, 0));
  const SurfacePoint on = surface_point(turned, glm::dvec3(0, 1, 0), glm::dvec3(0, 1, 0.5), 0.0);
  // Seen from -Z, the faces at 45 degrees tie; either way the normal is a turned axis, and the
  // point lies on that face's plane, 0.1 m from the centre along it.
  EXPECT_NEAR(std::fabs(on.normal.x), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(on.normal.z, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(glm::dot(on.point - turned.position, on.normal), 0.1, 1e-12);
}

TEST(IkSurface, SpheresAndCapsulesOfferTheirNearestPoint) {
  SurfaceObject ball;
  ball.shape = LIVE_SHAPE_SPHERE;
  ball.size = glm::dvec3(0.1, 0, 0);
  ball.position = glm::dvec3(0, 1, 1);
  const SurfacePoint on = surface_point(ball, glm::dvec3(0, 1, 0), glm::dvec3(0, 1.3, 1), 0.03);
  expect_near(on.normal, glm::dvec3(0, 1, 0));
  expect_near(on.point, glm::dvec3(0, 1.1, 1));
  // An approach at the centre gives no direction: the viewer's is taken.
  const SurfacePoint centre = surface_point(ball, glm::dvec3(0, 1, 0), ball.position, 0.03);
  expect_near(centre.normal, glm::dvec3(0, 0, -1));

  SurfaceObject bar;
  bar.shape = LIVE_SHAPE_CAPSULE;
  bar.size = glm::dvec3(0.02, 0.6, 0);  // a vertical bar: 0.6 m of cylinder, 2 cm thick
  bar.position = glm::dvec3(0, 1, 0.5);
  const SurfacePoint grip = surface_point(bar, glm::dvec3(0, 1, 0), glm::dvec3(0.1, 1.1, 0.3), 0.0);
  expect_near(grip.normal, glm::normalize(glm::dvec3(0.1, 0, -0.2)));
  expect_near(grip.point, glm::dvec3(0, 1.1, 0.5) + 0.02 * grip.normal);
  // Beyond the cylinder's end: the cap's sphere.
  const SurfacePoint cap = surface_point(bar, glm::dvec3(0, 1, 0), glm::dvec3(0, 1.6, 0.5), 0.0);
  expect_near(cap.normal, glm::dvec3(0, 1, 0));
  expect_near(cap.point, glm::dvec3(0, 1.32, 0.5));
}

}  // namespace
}  // namespace live::ik
