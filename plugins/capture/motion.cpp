#include "motion.hpp"

#include <cmath>

#include <glm/geometric.hpp>

namespace live::capture {

glm::dquat rotation_over(const glm::dvec3& angular, double dt) {
  const double speed = glm::length(angular);
  if (!(speed * dt > 0.0)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  return glm::angleAxis(speed * dt, angular / speed);
}

glm::dquat integrate_rotation(const glm::dquat& local, const glm::dvec3& angular, double dt,
                              Axes axes, const glm::dquat& parent_world) {
  const glm::dquat turn = rotation_over(angular, dt);
  glm::dquat result;
  switch (axes) {
    case Axes::world:
      // world' = turn * parent * local, and local' = parent^-1 * world'.
      result = glm::conjugate(parent_world) * turn * parent_world * local;
      break;
    case Axes::parent:
      result = turn * local;
      break;
    case Axes::bone:
    default:
      result = local * turn;
      break;
  }
  return glm::normalize(result);
}

glm::dvec3 integrate_translation(const glm::dvec3& root, const glm::dvec3& linear, double dt,
                                 Axes axes, const glm::dquat& bone_world) {
  // The root has no parent: its parent frame is the world's.
  const glm::dvec3 step = linear * dt;
  return root + (axes == Axes::bone ? bone_world * step : step);
}

glm::dquat tracked_rotation(const TrackerCalibration& calibration,
                            const glm::dquat& sensor_rotation, Axes axes,
                            const glm::dquat& parent_world) {
  const glm::dquat& r0 = calibration.sensor_rotation;
  glm::dquat result;
  switch (axes) {
    case Axes::world:
      // The sensor's turn since calibration, in the tracker's (world) frame, on the bone's world
      // orientation of then; the local rotation is what gives it under the parent of now.
      result =
          glm::conjugate(parent_world) * (sensor_rotation * glm::conjugate(r0)) * calibration.world;
      break;
    case Axes::parent:
      result = (sensor_rotation * glm::conjugate(r0)) * calibration.local;
      break;
    case Axes::bone:
    default:
      result = calibration.local * (glm::conjugate(r0) * sensor_rotation);
      break;
  }
  return glm::normalize(result);
}

glm::dvec3 tracked_root(const TrackerCalibration& calibration, const glm::dvec3& sensor_position,
                        double scale, Axes axes) {
  const glm::dvec3 moved = (sensor_position - calibration.sensor_position) * scale;
  if (axes == Axes::bone) {
    return calibration.root +
           calibration.world * (glm::conjugate(calibration.sensor_rotation) * moved);
  }
  return calibration.root + moved;
}

}  // namespace live::capture
