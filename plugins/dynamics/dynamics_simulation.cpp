#include "dynamics_simulation.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace live::dynamics {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A joint's own oscillation (sqrt(k / I) for its solid alone) is kept within half a radian per
// substep, well inside the semi-implicit Euler integrator's limit of 2.
constexpr double kStiffnessCap = 0.25;
// The base's acceleration is a finite difference of the kinematic pose: a pose that jumps would
// give a spike that no body could take, so it is bounded (20 g).
constexpr double kMaxBaseAcceleration = 200.0;
// The dampers' conjugate gradient (Simulation::damp()): at most this many steps, fewer once every
// damper's law holds to this speed (m/s along a contact, rad/s about a joint axis).
constexpr int kDampingIterations = 6;
constexpr double kDampingTolerance = 1e-3;
// Passes of that solve that let go of points that would pull and bring friction back onto
// Coulomb's cone (beyond it by more than this fraction).
constexpr int kContactPasses = 2;
constexpr double kFrictionSlack = 1e-3;
// The ground (Simulation::gather_contacts()): each point of a bone of mass m that is in the ground
// is a damper of kContactDamping m / h along the normal towards a target speed out of the ground:
// kContactRecovery of its depth per substep, at most kMaxRecovery (slowly, so it leaves no speed
// that would throw the body off the ground again). Along the ground, a viscous friction of
// kFrictionDamping m / h, bounded by Coulomb's cone. A point only pushes, never pulls.
constexpr double kContactDamping = 4.0;
constexpr double kContactRecovery = 0.1;
constexpr double kMaxRecovery = 0.2;  // m/s: the fastest a point is driven out of the ground
constexpr double kFrictionDamping = 4.0;

btVector3 bt(const glm::dvec3& v) {
  return btVector3(v.x, v.y, v.z);
}
btQuaternion bt(const glm::dquat& q) {
  return btQuaternion(q.x, q.y, q.z, q.w);
}
glm::dvec3 to_glm(const btVector3& v) {
  return glm::dvec3(v.x(), v.y(), v.z());
}
glm::dquat to_glm(const btQuaternion& q) {
  return glm::dquat(q.w(), q.x(), q.y(), q.z());
}

glm::dquat unit_or_identity(const glm::dquat& q) {
  const double length = glm::length(q);
  if (!(length > 1e-12) || !std::isfinite(length)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  return q / length;
}

// The rotation vector (axis times angle, angle in [0, pi]) of a unit quaternion.
glm::dvec3 rotation_vector(glm::dquat q) {
  if (q.w < 0.0) q = -q;
  const glm::dvec3 v(q.x, q.y, q.z);
  const double s = glm::length(v);
  if (s < 1e-12) return 2.0 * v;  // the small-angle limit
  return v * (2.0 * std::atan2(s, q.w) / s);
}

glm::dquat rotation_between(const glm::dvec3& from, const glm::dvec3& to) {
  const glm::dvec3 a = glm::normalize(from), b = glm::normalize(to);
  const double d = glm::dot(a, b);
  if (d > 1.0 - 1e-12) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  if (d < -1.0 + 1e-12) {
    const glm::dvec3 side = std::fabs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 axis = glm::normalize(glm::cross(a, side));
    return glm::dquat(0.0, axis.x, axis.y, axis.z);
  }
  const glm::dvec3 c = glm::cross(a, b);
  return glm::normalize(glm::dquat(1.0 + d, c.x, c.y, c.z));
}

glm::dquat to_dquat(const live_quat& q) {
  return unit_or_identity(glm::dquat(q.w, q.x, q.y, q.z));
}
glm::dvec3 to_dvec3(const live_vec3& v) {
  return glm::dvec3(v.x, v.y, v.z);
}

}  // namespace

CharacterBody character_body(const live_skeleton& skeleton,
                             const live_bone_properties* properties) {
  CharacterBody body;
  body.bones.resize(skeleton.bone_count);
  for (uint32_t b = 0; b < skeleton.bone_count; ++b) {
    body.names.push_back(skeleton.bone_names[b] != nullptr ? skeleton.bone_names[b] : "");
    BoneBody& bone = body.bones[b];
    bone.parent = skeleton.parents[b];
    bone.offset = to_dvec3(skeleton.rest_offsets[b]);
    bone.rest_rotation = to_dquat(skeleton.rest_rotations[b]);
    if (properties != nullptr) {
      const live_bone_properties& p = properties[b];
      bone.mass = p.mass > 0.0f && std::isfinite(p.mass) ? p.mass : 1.0;
      bone.stiffness = std::max(0.0, static_cast<double>(p.stiffness));
      bone.damping = std::max(0.0, static_cast<double>(p.damping));
      bone.limit = live::ik::limit_from(p);
      bone.shape = p.shape == LIVE_SHAPE_BOX ? LIVE_SHAPE_BOX : LIVE_SHAPE_CAPSULE;
      bone.shape_size = glm::max(to_dvec3(p.shape_size), glm::dvec3(0.0));
      bone.shape_center = to_dvec3(p.shape_center);
      const glm::dvec3 axis = to_dvec3(p.twist_axis);
      bone.shape_axis = glm::length(axis) > 1e-9 ? glm::normalize(axis) : glm::dvec3(0, 1, 0);
      if (bone.shape == LIVE_SHAPE_CAPSULE && !(bone.shape_size.x > 0.0)) bone.shape_size.x = 0.02;
      if (bone.shape == LIVE_SHAPE_BOX)
        bone.shape_size = glm::max(bone.shape_size, glm::dvec3(0.01));
      continue;
    }
    // Without the host's properties: a thin capsule from the joint to the first child.
    glm::dvec3 child(0.0, 0.1, 0.0);
    for (uint32_t c = b + 1; c < skeleton.bone_count; ++c) {
      if (skeleton.parents[c] == static_cast<int32_t>(b)) {
        const glm::dvec3 offset = to_dvec3(skeleton.rest_offsets[c]);
        if (glm::length(offset) > 1e-6) child = offset;
        break;
      }
    }
    const double length = glm::length(child);
    bone.mass = 1.0;
    bone.stiffness = 30.0 + 20.0 * bone.mass;
    bone.damping = 0.1 * bone.stiffness;
    bone.shape = LIVE_SHAPE_CAPSULE;
    const double radius = std::min(0.04, 0.25 * length);
    bone.shape_size = glm::dvec3(radius, std::max(0.0, length - 2.0 * radius), 0.0);
    bone.shape_center = 0.5 * child;
    bone.shape_axis = child / length;
  }
  return body;
}

glm::dvec3 bone_inertia(const BoneBody& bone) {
  const double m = bone.mass;
  if (bone.shape == LIVE_SHAPE_BOX) {
    const glm::dvec3 s = bone.shape_size * bone.shape_size;
    return m / 12.0 * glm::dvec3(s.y + s.z, s.x + s.z, s.x + s.y);
  }
  // A capsule: a cylinder of length h and two hemispheres of radius r, mass shared by volume.
  const double r = bone.shape_size.x, h = bone.shape_size.y;
  const double cylinder = kPi * r * r * h, sphere = 4.0 / 3.0 * kPi * r * r * r;
  const double mc = m * cylinder / (cylinder + sphere), ms = m - mc;
  const double along = mc * r * r / 2.0 + ms * 2.0 * r * r / 5.0;
  const double across = mc * (r * r / 4.0 + h * h / 12.0) +
                        ms * (2.0 * r * r / 5.0 + h * h / 4.0 + 3.0 * h * r / 8.0);
  // I = across (E - a a^T) + along a a^T, its diagonal.
  const glm::dvec3 a = bone.shape_axis;
  return across * (glm::dvec3(1.0) - a * a) + along * a * a;
}

namespace {

// Bullet's multibody world without collision detection and without its prediction of where each
// body will be at the end of the step (which serves continuous collision detection). The bodies
// touch nothing but the ground, a plane, and Simulation::gather_contacts() tests each solid's
// corners against it directly: Bullet's plane manifolds keep one new point per pass and drop a
// point once it has slid 2 cm, so a sliding box kept losing its corners and falling into the
// ground between passes, and its constraint solver (three rows per point, each set up by a pass
// over the whole body) cost five times the rest of the substep for a lying ragdoll.
class MultiBodyWorld : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  void performDiscreteCollisionDetection() override {}

 protected:
  void predictUnconstraintMotion(btScalar step) override {
    btDiscreteDynamicsWorld::predictUnconstraintMotion(step);
  }
};

}  // namespace

struct Simulation::World {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  MultiBodyWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btVector3 up{0, 1, 0};  // the ground: the plane up . p = height
  double height = 0.0;
  btAlignedObjectArray<btQuaternion> scratch_rotations;
  btAlignedObjectArray<btVector3> scratch_origins;

  explicit World(double ground_height) : height(ground_height) {
    world.setGravity(btVector3(0, 0, 0));  // each bone gets its own gravity (BoneDrive)
  }
};

struct Simulation::Island {
  btMultiBodyDynamicsWorld* world = nullptr;
  uint32_t root = 0;       // the active subtree's root bone
  int32_t base_bone = -1;  // its kinematic parent, or -1 when the root bone is the floating base
  std::unique_ptr<btMultiBody> body;
  std::vector<uint32_t> link_bone;   // per link
  std::vector<uint8_t> link_active;  // per link: a spherical joint (1) or a fixed kinematic one (0)
  // Per link and axis: the inertia its joint turns (see set_active()), and what it bounds.
  std::vector<glm::dvec3> joint_inertia, stiffness_cap, limit_stiffness, stop_damping;
  std::vector<std::unique_ptr<btCollisionShape>> child_shapes;
  std::vector<std::unique_ptr<btCompoundShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // links, then the base
  mutable std::vector<btVector3> scratch_omega, scratch_velocity;   // for energy()
  // A point of a solid that may touch the ground: a corner of a box, or the centre of one of a
  // capsule's end spheres with its radius, in its collider's frame; and the forces its contact's
  // dampers last had (normal, tangents), which the next substep's solve starts from.
  struct Feature {
    int link = -1;
    btVector3 local{0, 0, 0};
    double radius = 0.0;
    double mass = 0.0;  // its bone's
    double force[3] = {0.0, 0.0, 0.0};
  };
  std::vector<Feature> features;  // of the solids that touch the ground
  // A feature in the ground this substep.
  struct Contact {
    btVector3 point{0, 0, 0};  // on the link's surface, world axes
    btVector3 direction[3];    // the ground's normal, then two tangents
    // Its Jacobian: the generalised velocities it depends on (the base's, its joint's and its
    // ancestors'), `jacobian_index[c * (6 + dofs)]` on, the same for its three rows.
    uint32_t entries = 0;
    double sliding[2] = {0.0, 0.0};  // a sliding point's friction along the tangents, else 0
    Feature* cache = nullptr;
  };
  std::vector<Contact> contacts;  // capacity: one per feature
  size_t contact_count = 0;
  // The dampers' implicit solve (Simulation::damp()), per row: first one per degree of freedom
  // of the joints, then three per contact (its normal and tangents). Per row: the damping (with
  // the springs' h K) and its root, its target speed, the preconditioner, the conjugate
  // gradient's vectors. `torque` is per degree of freedom; `jacobian` holds each
  // contact row's Jacobian (6 + dofs, the base's first, as Bullet's generalised vectors);
  // `force`, `response` and `predicted` hold a generalised force, M^-1 of it and a velocity.
  // Sized when the island is built: a substep allocates nothing.
  std::vector<double> damping, root_damping, target, preconditioner, solution, residual, direction,
      product, preconditioned, torque, jacobian, predicted;
  std::vector<double> joint_damper;  // per dof: the dampers' torques of the last substep
  std::vector<uint32_t> jacobian_index;
  std::vector<double> generalized;  // 6 + dofs: the forces on the body as generalised forces
  std::vector<btVector3> subtree_force, subtree_moment;  // per link, for damp()
  btAlignedObjectArray<btScalar> force, response, scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  std::vector<btVector3> link_force;  // per link: the force given this substep, world axes
  btVector3 base_force{0, 0, 0};      // a floating base's
  bool in_world = false;
  bool failed = false;

  void remove() {
    if (!in_world) return;
    for (auto& collider : colliders)
      world->removeCollisionObject(collider.get());
    world->removeMultiBody(body.get());
    in_world = false;
  }
  ~Island() { remove(); }
};

Simulation::Simulation(CharacterBody body, SimulationSettings settings)
    : body_(std::move(body)), settings_(settings) {
  const uint32_t n = body_.bone_count();
  active_.assign(n, 0);
  drives_.assign(n, BoneDrive{});
  for (uint32_t b = 0; b < n; ++b)
    drives_[b].target = body_.bones[b].rest_rotation;
  island_of_.assign(n, -1);
  link_of_.assign(n, -1);
  pending_impulse_.assign(n, glm::dvec3(0.0));
  kinematic_local_.resize(n);
  for (uint32_t b = 0; b < n; ++b)
    kinematic_local_[b] = body_.bones[b].rest_rotation;
  world_rotation_now_.assign(n, glm::dquat(1.0, 0.0, 0.0, 0.0));
  joint_now_.assign(n, glm::dvec3(0.0));
  joint_velocity_.assign(n, glm::dvec3(0.0));
  joint_acceleration_.assign(n, glm::dvec3(0.0));
  world_ = std::make_unique<World>(settings_.ground_height);
  std::vector<glm::dquat> rest(kinematic_local_);
  forward_kinematics(KinematicPose{rest, glm::dvec3(0.0)});
  world_rotation_before_ = world_rotation_now_;
  joint_before_ = joint_now_;
}

Simulation::~Simulation() {
  islands_.clear();  // out of the world before the world goes
}

void Simulation::set_substep_rate(double rate) {
  if (rate == settings_.substep_rate) return;
  settings_.substep_rate = rate;
  time_ = 0.0;
  substeps_ = 0;
}

uint32_t Simulation::active_count() const {
  return static_cast<uint32_t>(std::count(active_.begin(), active_.end(), uint8_t{1}));
}

void Simulation::forward_kinematics(const KinematicPose& pose) {
  const uint32_t n = body_.bone_count();
  root_now_ = pose.root_translation;
  for (uint32_t b = 0; b < n; ++b) {
    kinematic_local_[b] =
        b < pose.local_rotations.size() ? pose.local_rotations[b] : body_.bones[b].rest_rotation;
    const int32_t p = body_.bones[b].parent;
    if (p < 0) {
      world_rotation_now_[b] = kinematic_local_[b];
      joint_now_[b] = root_now_;
    } else {
      world_rotation_now_[b] = world_rotation_now_[p] * kinematic_local_[b];
      joint_now_[b] = joint_now_[p] + world_rotation_now_[p] * body_.bones[b].offset;
    }
  }
}

double Simulation::bone_stiffness(uint32_t bone) const {
  return body_.bones[bone].stiffness * drives_[bone].stiffness_scale;
}

void Simulation::set_active(std::span<const uint8_t> active, const KinematicPose& pose) {
  const uint32_t n = body_.bone_count();
  // What the active bones keep: their joint's rotation and velocity, or the floating base's.
  std::vector<glm::dquat> kept_rotation(n);
  std::vector<glm::dvec3> kept_velocity(n, glm::dvec3(0.0));
  std::vector<uint8_t> kept(n, 0);
  btTransform base_transform;
  btVector3 base_velocity(0, 0, 0), base_omega(0, 0, 0);
  bool kept_base = false;
  for (const auto& island : islands_) {
    if (island->failed) continue;
    btMultiBody& mb = *island->body;
    for (size_t i = 0; i < island->link_bone.size(); ++i) {
      if (!island->link_active[i]) continue;
      const uint32_t bone = island->link_bone[i];
      const btScalar* q = mb.getJointPosMultiDof(static_cast<int>(i));
      const btScalar* w = mb.getJointVelMultiDof(static_cast<int>(i));
      kept_rotation[bone] = glm::dquat(q[3], q[0], q[1], q[2]);
      kept_velocity[bone] = glm::dvec3(w[0], w[1], w[2]);
      kept[bone] = 1;
    }
    if (island->base_bone < 0) {
      base_transform = mb.getBaseWorldTransform();
      base_velocity = mb.getBaseVel();
      base_omega = mb.getBaseOmega();
      kept_base = true;
    }
  }
  islands_.clear();
  for (uint32_t b = 0; b < n; ++b)
    active_[b] = b < active.size() && active[b] ? 1 : 0;
  if (!kept_base) kept[0] = 0;
  // The kinematic pose is the caller's; its history (velocities) goes on from the last step, or,
  // before the first step, starts here at rest.
  if (last_dt_ == 0.0) {
    forward_kinematics(pose);
    world_rotation_before_ = world_rotation_now_;
    joint_before_ = joint_now_;
    std::fill(joint_velocity_.begin(), joint_velocity_.end(), glm::dvec3(0.0));
  }
  for (uint32_t b = 0; b < n; ++b)
    kinematic_local_[b] =
        b < pose.local_rotations.size() ? pose.local_rotations[b] : body_.bones[b].rest_rotation;
  std::fill(island_of_.begin(), island_of_.end(), -1);
  std::fill(link_of_.begin(), link_of_.end(), -1);
  std::fill(pending_impulse_.begin(), pending_impulse_.end(), glm::dvec3(0.0));
  failure_.clear();

  // Islands: each active bone without an active ancestor roots one; every bone below it, active
  // or not, belongs to it.
  std::vector<int32_t> owner(n, -1);
  std::vector<uint32_t> roots;
  for (uint32_t b = 0; b < n; ++b) {
    const int32_t p = body_.bones[b].parent;
    if (p >= 0 && owner[p] >= 0) {
      owner[b] = owner[p];
    } else if (active_[b]) {
      owner[b] = static_cast<int32_t>(roots.size());
      roots.push_back(b);
    }
  }
  btMultiBodyDynamicsWorld& world = world_->world;
  for (size_t r = 0; r < roots.size(); ++r) {
    auto island = std::make_unique<Island>();
    island->world = &world;
    island->root = roots[r];
    island->base_bone = body_.bones[roots[r]].parent;
    const bool floating = island->base_bone < 0;
    for (uint32_t b = 0; b < n; ++b) {
      if (owner[b] != static_cast<int32_t>(r) || (floating && b == island->root)) continue;
      link_of_[b] = static_cast<int32_t>(island->link_bone.size());
      island->link_bone.push_back(b);
      island->link_active.push_back(active_[b]);
    }
    for (uint32_t b = 0; b < n; ++b)
      if (owner[b] == static_cast<int32_t>(r)) island_of_[b] = static_cast<int32_t>(r);
    const int links = static_cast<int>(island->link_bone.size());
    const BoneBody& root = body_.bones[island->root];
    island->body =
        floating
            ? std::make_unique<btMultiBody>(links, root.mass, bt(bone_inertia(root)), false, false)
            : std::make_unique<btMultiBody>(links, 1.0, btVector3(1, 1, 1), true, false);
    btMultiBody& mb = *island->body;
    const double h = 1.0 / settings_.substep_rate;
    for (int i = 0; i < links; ++i) {
      const uint32_t b = island->link_bone[i];
      const BoneBody& bone = body_.bones[b];
      const int32_t p = bone.parent;
      const bool parent_is_base =
          p == island->base_bone || (floating && p == int32_t(island->root));
      const int parent_link = parent_is_base ? -1 : link_of_[p];
      // The base of a hanging island is the parent's joint frame; any other parent is its centre
      // of mass.
      const glm::dvec3 parent_com =
          (parent_is_base && !floating) ? glm::dvec3(0.0) : body_.bones[p].shape_center;
      const glm::dvec3 inertia = bone_inertia(bone);
      if (island->link_active[i]) {
        mb.setupSpherical(i, bone.mass, bt(inertia), parent_link,
                          bt(glm::conjugate(bone.rest_rotation)), bt(bone.offset - parent_com),
                          bt(bone.shape_center), true);
      } else {
        mb.setupFixed(i, bone.mass, bt(inertia), parent_link,
                      bt(glm::conjugate(kinematic_local_[b])), bt(bone.offset - parent_com),
                      bt(bone.shape_center), true);
      }
      // The inertia the joint turns, per axis: the solid's own about its joint (parallel axes),
      // in series with its parent's about the same point when the parent moves too (a heavy head
      // on a light neck turns the neck as much as the head).
      const glm::dvec3 d = bone.shape_center;
      glm::dvec3 about_joint = inertia + bone.mass * (glm::dvec3(glm::dot(d, d)) - d * d);
      if (!(parent_is_base && !floating)) {
        const BoneBody& parent = body_.bones[p];
        const glm::dvec3 e = bone.offset - parent.shape_center;
        const glm::dvec3 parent_about =
            bone_inertia(parent) + parent.mass * (glm::dvec3(glm::dot(e, e)) - e * e);
        about_joint = about_joint * parent_about / (about_joint + parent_about);
      }
      island->joint_inertia.push_back(about_joint);
      island->stiffness_cap.push_back(kStiffnessCap * about_joint / (h * h));
      island->limit_stiffness.push_back(kStiffnessCap * about_joint / (h * h));
      island->stop_damping.push_back(about_joint / h);
    }
    mb.finalizeMultiDof();
    mb.setLinearDamping(0);
    mb.setAngularDamping(0);
    mb.setUseGyroTerm(true);
    mb.setMaxCoordinateVelocity(btScalar(1e4));  // the blow-up check bounds speeds instead
    mb.setHasSelfCollision(false);
    mb.setCanSleep(false);
    // The starting state.
    if (floating) {
      if (kept_base) {
        mb.setBaseWorldTransform(base_transform);
        mb.setBaseVel(base_velocity);
        mb.setBaseOmega(base_omega);
      } else {
        const glm::dquat rotation = kinematic_local_[island->root];
        btTransform tr;
        tr.setRotation(bt(rotation));
        tr.setOrigin(bt(pose.root_translation + rotation * root.shape_center));
        mb.setBaseWorldTransform(tr);
      }
    } else {
      btTransform tr;
      tr.setRotation(bt(world_rotation_now_[island->base_bone]));
      tr.setOrigin(bt(joint_now_[island->base_bone]));
      mb.setBaseWorldTransform(tr);
    }
    for (int i = 0; i < links; ++i) {
      if (!island->link_active[i]) continue;
      const uint32_t b = island->link_bone[i];
      const glm::dquat q = kept[b] ? kept_rotation[b]
                                   : unit_or_identity(glm::conjugate(body_.bones[b].rest_rotation) *
                                                      kinematic_local_[b]);
      const double position[4] = {q.x, q.y, q.z, q.w};
      const double velocity[3] = {kept_velocity[b].x, kept_velocity[b].y, kept_velocity[b].z};
      mb.setJointPosMultiDof(i, position);
      mb.setJointVelMultiDof(i, velocity);
    }
    world.addMultiBody(&mb);
    // Colliders: each link and a floating base touch the ground through one.
    auto add_collider = [&](int link, uint32_t b) {
      const BoneBody& bone = body_.bones[b];
      // The solid in the bone's frame, about its centre of mass (a capsule turned from Bullet's
      // Y axis onto its own inside a compound). Nothing collides with it (see MultiBodyWorld):
      // it is the collider's shape for Bullet's bookkeeping; the ground meets the features below.
      std::unique_ptr<btCollisionShape> solid;
      std::unique_ptr<btCompoundShape> compound;
      const glm::dvec3 axis = bone.shape_axis;
      const double r = bone.shape_size.x, length = bone.shape_size.y;
      if (bone.shape == LIVE_SHAPE_BOX) {
        solid = std::make_unique<btBoxShape>(bt(0.5 * bone.shape_size));
      } else {
        solid = std::make_unique<btCapsuleShape>(r, length);
        compound = std::make_unique<btCompoundShape>(false, 1);
        compound->addChildShape(btTransform(bt(rotation_between(glm::dvec3(0, 1, 0), axis))),
                                solid.get());
      }
      auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, link);
      collider->setCollisionShape(compound ? compound.get() : solid.get());
      // In the world for Bullet's islands; it collides with nothing (see MultiBodyWorld).
      world.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, 0);
      if (drives_[b].ground) {
        Island::Feature feature;
        feature.link = link;
        feature.mass = bone.mass;
        if (bone.shape == LIVE_SHAPE_BOX) {
          const glm::dvec3 half = 0.5 * bone.shape_size;
          for (int corner = 0; corner < 8; ++corner) {
            feature.local = btVector3(corner & 1 ? half.x : -half.x, corner & 2 ? half.y : -half.y,
                                      corner & 4 ? half.z : -half.z);
            island->features.push_back(feature);
          }
        } else {
          feature.radius = r;
          for (const double end : {-0.5, 0.5}) {
            feature.local = bt(end * length * axis);
            island->features.push_back(feature);
          }
        }
      }
      if (link < 0) {
        mb.setBaseCollider(collider.get());
      } else {
        mb.getLink(link).m_collider = collider.get();
      }
      island->child_shapes.push_back(std::move(solid));
      if (compound) island->shapes.push_back(std::move(compound));
      island->colliders.push_back(std::move(collider));
    };
    for (int i = 0; i < links; ++i)
      add_collider(i, island->link_bone[i]);
    if (floating) add_collider(-1, island->root);
    const size_t dofs = static_cast<size_t>(mb.getNumDofs());
    const size_t most_contacts = island->features.size();
    const size_t rows = dofs + 3 * most_contacts;
    island->contacts.assign(most_contacts, Island::Contact{});
    for (std::vector<double>* v : {&island->damping, &island->root_damping, &island->target,
                                   &island->preconditioner, &island->solution, &island->residual,
                                   &island->direction, &island->product, &island->preconditioned})
      v->assign(rows, 0.0);
    island->torque.assign(dofs, 0.0);
    island->joint_damper.assign(dofs, 0.0);
    island->jacobian.assign(3 * most_contacts * (6 + dofs), 0.0);
    island->jacobian_index.assign(most_contacts * (6 + dofs), 0);
    island->predicted.assign(6 + dofs, 0.0);
    island->generalized.assign(6 + dofs, 0.0);
    island->link_force.assign(links, btVector3(0, 0, 0));
    island->subtree_force.assign(links, btVector3(0, 0, 0));
    island->subtree_moment.assign(links, btVector3(0, 0, 0));
    island->force.resize(static_cast<int>(6 + dofs), 0.0);
    island->response.resize(static_cast<int>(6 + dofs), 0.0);
    // The largest sizes Bullet gives its scratch space, so that a substep never allocates.
    island->scratch_r.resize(static_cast<int>(2 * dofs + 7), 0.0);
    island->scratch_v.resize(8 * links + 6, btVector3(0, 0, 0));
    island->scratch_m.resize(4 * links + 4, btMatrix3x3::getIdentity());
    island->in_world = true;
    island->scratch_omega.assign(links + 1, btVector3(0, 0, 0));
    island->scratch_velocity.assign(links + 1, btVector3(0, 0, 0));
    mb.forwardKinematics(world_->scratch_rotations, world_->scratch_origins);
    mb.updateCollisionObjectWorldTransforms(world_->scratch_rotations, world_->scratch_origins);
    // The articulated inertias that damp() uses are Bullet's from its last forward dynamics; a
    // pass of no time computes them for the first substep without moving anything.
    mb.clearForcesAndTorques();
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(
        0.0, island->scratch_r, island->scratch_v, island->scratch_m, false, false, false);
    islands_.push_back(std::move(island));
  }
}

void Simulation::place_bases(double s) {
  for (const auto& island : islands_) {
    if (island->failed) continue;
    btMultiBody& mb = *island->body;
    if (island->base_bone >= 0) {
      const uint32_t p = static_cast<uint32_t>(island->base_bone);
      btTransform tr;
      tr.setRotation(bt(glm::slerp(world_rotation_before_[p], world_rotation_now_[p], s)));
      tr.setOrigin(bt(glm::mix(joint_before_[p], joint_now_[p], s)));
      mb.setBaseWorldTransform(tr);
    }
    for (size_t i = 0; i < island->link_bone.size(); ++i) {
      if (island->link_active[i]) continue;
      mb.getLink(static_cast<int>(i)).m_zeroRotParentToThis =
          bt(glm::conjugate(kinematic_local_[island->link_bone[i]]));
    }
  }
}

void Simulation::substep() {
  const double h = 1.0 / settings_.substep_rate;
  for (const auto& island : islands_) {
    if (island->failed) continue;
    btMultiBody& mb = *island->body;
    mb.clearForcesAndTorques();
    const BoneDrive& root_drive = drives_[island->root];
    const glm::dvec3 base_acceleration =
        island->base_bone >= 0 ? joint_acceleration_[island->base_bone] : glm::dvec3(0.0);
    if (island->base_bone < 0) {
      const uint32_t b = island->root;
      island->base_force = bt(body_.bones[b].mass * drives_[b].gravity + pending_impulse_[b] / h);
      mb.addBaseForce(island->base_force);
      pending_impulse_[b] = glm::dvec3(0.0);
    }
    for (size_t k = 0; k < island->link_bone.size(); ++k) {
      const int i = static_cast<int>(k);
      const uint32_t b = island->link_bone[k];
      const BoneBody& bone = body_.bones[b];
      const BoneDrive& drive = island->link_active[k] ? drives_[b] : root_drive;
      island->link_force[k] =
          bt(bone.mass * (drive.gravity - base_acceleration) + pending_impulse_[b] / h);
      mb.addLinkForce(i, island->link_force[k]);
      pending_impulse_[b] = glm::dvec3(0.0);
      if (!island->link_active[k]) continue;
      const btScalar* qp = mb.getJointPosMultiDof(i);
      const glm::dquat q = unit_or_identity(glm::dquat(qp[3], qp[0], qp[1], qp[2]));
      // The muscle: a spring towards the target, in the bone's frame (the joint's axes).
      const glm::dquat target = unit_or_identity(glm::conjugate(bone.rest_rotation) * drive.target);
      const glm::dvec3 stiffness =
          glm::min(glm::dvec3(bone_stiffness(b)), island->stiffness_cap[k]);
      glm::dvec3 torque = stiffness * rotation_vector(glm::conjugate(q) * target);
      glm::dvec3 damping(bone.damping * drive.damping_scale);
      glm::dvec3 spring = stiffness;
      // The limit: a stiff spring back inside it, critically damped while the joint is outside.
      const glm::dquat allowed = live::ik::clamp_to_limit(bone.limit, q);
      const glm::dvec3 over = rotation_vector(glm::conjugate(q) * allowed);
      if (glm::dot(over, over) > 1e-18) {
        torque += island->limit_stiffness[k] * over;
        damping += island->stop_damping[k];
        spring += island->limit_stiffness[k];
      }
      // The springs are stiff for the step too: their pull over the substep, -K h w', is taken
      // with the dampers at the end velocity (see damp()), so a stiff arm cannot overshoot.
      damping += h * spring;
      const size_t dof = static_cast<size_t>(mb.getLink(i).m_dofOffset);
      for (int a = 0; a < 3; ++a) {
        island->damping[dof + a] = damping[a];
        island->target[dof + a] = 0.0;
        island->preconditioner[dof + a] =
            1.0 / (1.0 + damping[a] * h / island->joint_inertia[k][a]);
        island->torque[dof + a] = torque[a];
      }
    }
    gather_contacts(*island, h);
    // The dampers' torques add to the springs'. Bullet's addJointTorqueMultiDof(link, array)
    // replaces the joint's torque rather than adding to it: one call per joint, with the sum.
    damp(*island, h);
    for (size_t k = 0; k < island->link_bone.size(); ++k) {
      if (!island->link_active[k]) continue;
      const int i = static_cast<int>(k);
      mb.addJointTorqueMultiDof(i, &island->torque[static_cast<size_t>(mb.getLink(i).m_dofOffset)]);
    }
    push_contacts(*island);
  }
  world_->world.stepSimulation(h, 0, h);
  for (const auto& island : islands_)
    if (!island->failed) check_island(*island);
}

namespace {

// The rows of the Jacobian that give the velocity of `point` (on link `link`, -1 for the base)
// along each of three `directions` from the generalised velocity of a multibody (6 + dofs, the
// base's angular then linear velocity in world axes, then each joint's), as `entries` indices of
// the generalised velocities it depends on and, for each direction, their coefficients (`rows`,
// `stride` apart). A spherical joint's velocity is the angular velocity of its link relative to
// its parent, in the link's axes, so its coefficients are the moment arm (point - pivot) x
// direction in those axes (the transpose of the moment a force has about the joint, as in
// Simulation::damp()). A fixed base does not move: no entries.
uint32_t contact_jacobian(const btMultiBody& mb, int link, const btVector3& point,
                          const btVector3* directions, uint32_t* index, double* rows,
                          size_t stride) {
  uint32_t entries = 0;
  if (!mb.hasFixedBase()) {
    for (int k = 0; k < 3; ++k) {
      const btVector3 arm = (point - mb.getBasePos()).cross(directions[k]);
      for (int a = 0; a < 3; ++a) {
        rows[k * stride + static_cast<size_t>(a)] = arm[a];
        rows[k * stride + 3 + static_cast<size_t>(a)] = directions[k][a];
      }
    }
    for (uint32_t a = 0; a < 6; ++a)
      index[a] = a;
    entries = 6;
  }
  for (int i = link; i >= 0; i = mb.getParent(i)) {
    const btMultibodyLink& joint = mb.getLink(i);
    if (joint.m_dofCount == 0) continue;
    const btTransform& frame = joint.m_collider->getWorldTransform();
    const btVector3 pivot = frame.getOrigin() - frame.getBasis() * joint.m_dVector;
    for (int k = 0; k < 3; ++k) {
      const btVector3 arm = frame.getBasis().transpose() * (point - pivot).cross(directions[k]);
      for (int a = 0; a < joint.m_dofCount; ++a)
        rows[k * stride + entries + static_cast<size_t>(a)] = arm[a];
    }
    for (int a = 0; a < joint.m_dofCount; ++a)
      index[entries + static_cast<uint32_t>(a)] = static_cast<uint32_t>(6 + joint.m_dofOffset + a);
    entries += static_cast<uint32_t>(joint.m_dofCount);
  }
  return entries;
}

// The velocities along a contact's three rows (coefficients `stride` apart): their
// coefficients times the generalised vector's entries.
void gather(const double* rows, const uint32_t* index, uint32_t entries, size_t stride,
            const double* vector, double* along) {
  double a0 = 0.0, a1 = 0.0, a2 = 0.0;
  for (uint32_t e = 0; e < entries; ++e) {
    const double v = vector[index[e]];
    a0 += rows[e] * v;
    a1 += rows[stride + e] * v;
    a2 += rows[2 * stride + e] * v;
  }
  along[0] = a0;
  along[1] = a1;
  along[2] = a2;
}

// Forces along a contact's three rows as a generalised force, added to `vector`.
void scatter(const double* rows, const uint32_t* index, uint32_t entries, size_t stride,
             const double* scale, double* vector) {
  for (uint32_t e = 0; e < entries; ++e)
    vector[index[e]] +=
        scale[0] * rows[e] + scale[1] * rows[stride + e] + scale[2] * rows[2 * stride + e];
}

}  // namespace

void Simulation::gather_contacts(Island& island, double h) {
  island.contact_count = 0;
  btMultiBody& mb = *island.body;
  const size_t dofs = island.torque.size();
  const size_t width = 6 + dofs;
  const btVector3& up = world_->up;
  for (Island::Feature& feature : island.features) {
    const btMultiBodyLinkCollider& collider =
        feature.link >= 0 ? *mb.getLink(feature.link).m_collider : *mb.getBaseCollider();
    // The feature's lowest point, and its height over the ground.
    const btVector3 at = collider.getWorldTransform() * feature.local - feature.radius * up;
    const double gap = up.dot(at) - world_->height;
    // A point near the ground but not in it does nothing. (Letting it brake a body that would
    // reach the ground within the substep, as speculative contacts do, made the humanoid's light
    // joints blow up when its points came and went between substeps.)
    if (!(gap < 0.0)) {
      feature.force[0] = feature.force[1] = feature.force[2] = 0.0;
      continue;
    }
    const size_t c = island.contact_count++;
    Island::Contact& contact = island.contacts[c];
    contact.cache = &feature;
    contact.point = at;
    contact.direction[0] = up;
    btPlaneSpace1(contact.direction[0], contact.direction[1], contact.direction[2]);
    contact.entries =
        contact_jacobian(mb, feature.link, contact.point, contact.direction,
                         &island.jacobian_index[c * width], &island.jacobian[3 * c * width], width);
    for (size_t k = 0; k < 3; ++k) {
      const size_t row = dofs + 3 * c + k;
      island.damping[row] = (k == 0 ? kContactDamping : kFrictionDamping) * feature.mass / h;
      island.target[row] = k == 0 ? std::min(-kContactRecovery * gap / h, kMaxRecovery) : 0.0;
      island.preconditioner[row] = 1.0 / (1.0 + island.damping[row] * h / feature.mass);
    }
  }
}

void Simulation::push_contacts(Island& island) {
  // The contact forces damp() solved for, as pushes, never pulls, and a friction inside
  // Coulomb's cone, given to the links at their points.
  btMultiBody& mb = *island.body;
  const size_t dofs = island.torque.size();
  for (size_t c = 0; c < island.contact_count; ++c) {
    const Island::Contact& contact = island.contacts[c];
    const double* f = &island.solution[dofs + 3 * c];
    const double normal = std::max(0.0, f[0]);
    double t1 = f[1], t2 = f[2];
    const double tangential = std::sqrt(t1 * t1 + t2 * t2),
                 bound = settings_.ground_friction * normal;
    if (tangential > bound) {
      t1 *= bound / tangential;
      t2 *= bound / tangential;
    }
    const btVector3 force =
        normal * contact.direction[0] + t1 * contact.direction[1] + t2 * contact.direction[2];
    const int link = contact.cache->link;
    if (link < 0) {
      mb.addBaseForce(force);
      mb.addBaseTorque((contact.point - mb.getBasePos()).cross(force));
    } else {
      const btVector3 center = mb.getLink(link).m_collider->getWorldTransform().getOrigin();
      mb.addLinkForce(link, force);
      mb.addLinkTorque(link, (contact.point - center).cross(force));
    }
  }
}

void Simulation::damp(Island& island, double h) {
  // The dampers, implicit and coupled: the joints' (C, diagonal per joint axis, with h K of the
  // springs K added: "stable PD") and the ground contacts' (along each contact's normal and
  // tangents), at the end velocity of the substep v' = v + h M^-1 (springs + dampers), for the
  // whole body at once, so a damper much stiffer than its joint's inertia allows at this step
  // (the hand's 3.9 N m s/rad on a twist inertia of 0.0003 kg m^2 is 50 times that at 240 Hz)
  // stops the joint instead of reversing it, the joints of a chain do not throw each other (a
  // stiff shoulder whipping a light hand), and a body that lands on the ground stops without
  // bouncing. Each damper is a row b_i of the generalised velocity (a joint axis, or a contact
  // direction's Jacobian J_i) with damping c_i and a target speed t_i (zero for the joints; the
  // speed out of the ground for a contact's normal): B = diag(sqrt c) [b_i]; the dampers' forces
  // y (times sqrt c) solve (1 + h B M^-1 B^T) y = sqrt c (t - B' v'') with v'' = v + h M^-1
  // (springs, gravity, pushes): symmetric positive definite, solved by a few conjugate gradient
  // steps (preconditioned by each row's own inertia), each one product with M^-1 that Bullet
  // computes in O(links) from the inertias of its last forward dynamics. This replaces Bullet's
  // constraint rows (three per contact point, a motor's three per joint), each of which costs
  // one such product to set up, plus the solver's sweeps. On return, `torque` holds the joints'
  // torques and `solution` each contact row's force (push_contacts() bounds them).
  btMultiBody& mb = *island.body;
  const size_t dofs = island.torque.size();
  const size_t rows = dofs + 3 * island.contact_count;
  const size_t width = 6 + dofs;
  std::vector<double>& x = island.solution;
  std::vector<double>& r = island.residual;
  std::vector<double>& p = island.direction;
  std::vector<double>& ap = island.product;
  std::vector<double>& z = island.preconditioned;
  std::vector<double>& root = island.root_damping;
  const size_t contacts = island.contact_count;
  // Contact c's rows are dofs + 3 c + k for its normal (k = 0) and tangents; their coefficients
  // are `width` apart from island.jacobian[3 c width], on the entries of jacobian_index[c width].
  auto coefficients = [&](size_t c) { return island.jacobian.data() + 3 * c * width; };
  auto indices = [&](size_t c) { return island.jacobian_index.data() + c * width; };
  double* force = &island.force[0];
  const double* response = &island.response[0];
  // The velocity the springs and the forces on the links (gravity, pushes) would give at the end
  // of the substep: the forces as generalised forces (on each joint, the moment about it of the
  // forces on the links it carries, in its link's axes), so that a body held still by its springs
  // against gravity feels no damping. One pass from the leaves: each link's subtree's force and
  // its moment about the base.
  for (size_t d = 0; d < 6; ++d)
    force[d] = 0.0;
  for (size_t d = 0; d < dofs; ++d)
    force[6 + d] = island.torque[d];
  const bool floating = island.base_bone < 0;
  const btVector3 base = mb.getBasePos();
  btVector3 base_torque(0, 0, 0), base_force = floating ? island.base_force : btVector3(0, 0, 0);
  for (int j = 0; j < mb.getNumLinks(); ++j) {
    const btVector3& f = island.link_force[static_cast<size_t>(j)];
    island.subtree_force[static_cast<size_t>(j)] = f;
    island.subtree_moment[static_cast<size_t>(j)] =
        (mb.getLink(j).m_collider->getWorldTransform().getOrigin() - base).cross(f);
  }
  for (int j = mb.getNumLinks() - 1; j >= 0; --j) {
    const size_t k = static_cast<size_t>(j);
    const btVector3& f = island.subtree_force[k];
    const btVector3& m = island.subtree_moment[k];
    const btMultibodyLink& link = mb.getLink(j);
    if (link.m_dofCount > 0) {
      const btTransform& frame = link.m_collider->getWorldTransform();
      const btVector3 pivot = frame.getOrigin() - frame.getBasis() * link.m_dVector;
      const btVector3 moment = frame.getBasis().transpose() * (m - (pivot - base).cross(f));
      for (int a = 0; a < 3; ++a)
        force[6 + link.m_dofOffset + a] += moment[a];
    }
    const int parent = mb.getParent(j);
    if (parent >= 0) {
      island.subtree_force[static_cast<size_t>(parent)] += f;
      island.subtree_moment[static_cast<size_t>(parent)] += m;
    } else {
      base_torque += m;
      base_force += f;
    }
  }
  for (int a = 0; floating && a < 3; ++a) {
    force[a] = base_torque[a];
    force[3 + a] = base_force[a];
  }
  // The forces on the body, kept: each pass of the solve below starts from them.
  for (size_t d = 0; d < width; ++d)
    island.generalized[d] = force[d];
  // The solve starts from the dampers' forces of the last substep (a body at rest, or moving
  // smoothly, needs few steps from there): x0, and the residual b - A x0 =
  // B (target - v - h M^-1 (forces + B^T x0)) - x0 costs the same one product with M^-1 as b.
  for (size_t row = 0; row < rows; ++row)
    root[row] = std::sqrt(island.damping[row]);
  auto start_from = [&](size_t row, double last) {
    x[row] = root[row] > 0.0 ? last / root[row] : 0.0;
  };
  for (size_t d = 0; d < dofs; ++d)
    start_from(d, island.joint_damper[d]);
  for (size_t c = 0; c < contacts; ++c) {
    const Island::Contact& contact = island.contacts[c];
    const size_t row = dofs + 3 * c;
    for (size_t k = 0; k < 3; ++k)
      start_from(row + k, contact.cache->force[k]);
  }
  auto drop_contact = [&](size_t c) {
    const size_t row = dofs + 3 * c;
    island.contacts[c].entries = 0;
    island.contacts[c].sliding[0] = island.contacts[c].sliding[1] = 0.0;
    for (size_t k = 0; k < 3; ++k)
      root[row + k] = x[row + k] = 0.0;
  };
  for (size_t c = 0; c < contacts; ++c)
    island.contacts[c].sliding[0] = island.contacts[c].sliding[1] = 0.0;
  // A row's residual over its root is the speed by which its damper's law fails.
  auto converged = [&]() {
    for (size_t row = 0; row < rows; ++row)
      if (std::fabs(r[row]) > kDampingTolerance * root[row]) return false;
    return true;
  };
  double scaled[3];
  // The dampers are linear, the contacts are not: a point may only push, and its friction stays
  // inside Coulomb's cone. Each pass solves the linear system; a point that would pull is then
  // let go, a point whose friction would leave the cone slides (its friction becomes a given
  // force on the cone, against the way the damper pulled), and the next pass solves again from
  // there (a resting body takes one pass).
  for (int pass = 0; pass < kContactPasses; ++pass) {
    for (size_t d = 0; d < width; ++d)
      force[d] = island.generalized[d];
    for (size_t d = 0; d < dofs; ++d)
      force[6 + d] += root[d] * x[d];
    for (size_t c = 0; c < contacts; ++c) {
      const Island::Contact& contact = island.contacts[c];
      const size_t row = dofs + 3 * c;
      for (size_t k = 0; k < 3; ++k)
        scaled[k] = root[row + k] * x[row + k] + (k > 0 ? contact.sliding[k - 1] : 0.0);
      scatter(coefficients(c), indices(c), contact.entries, width, scaled, force);
    }
    mb.calcAccelerationDeltasMultiDof(force, &island.response[0], island.scratch_r,
                                      island.scratch_v);
    const btScalar* velocity = mb.getVelocityVector();
    for (size_t d = 0; d < width; ++d)
      island.predicted[d] = velocity[d] + h * response[d];
    for (size_t d = 0; d < dofs; ++d)
      r[d] = -root[d] * island.predicted[6 + d] - x[d];
    for (size_t c = 0; c < contacts; ++c) {
      double along[3];
      gather(coefficients(c), indices(c), island.contacts[c].entries, width,
             island.predicted.data(), along);
      const size_t row = dofs + 3 * c;
      if (pass == 0) {
        // Friction, from the point's last normal force and the speed it would slide at: as
        // sticky as its damper while that keeps inside the cone, else weaker, so that a sliding
        // point gets Coulomb's friction from the linear solve without forces beyond the cone
        // that would tip the body first. The force it starts from stays the same.
        const double last_normal = island.contacts[c].cache->force[0];
        const double speed = std::sqrt(along[1] * along[1] + along[2] * along[2]);
        const double bound = settings_.ground_friction * last_normal;
        if (last_normal > 0.0 && island.damping[row + 1] * speed > bound) {
          const double weaker = std::sqrt(std::max(bound / speed, 1e-12));
          // (The preconditioner stays the full damper's: following the weaker one measured 2 %
          // more steps over the humanoid's fall.)
          for (size_t k = 1; k < 3; ++k) {
            const double f = root[row + k] * x[row + k];
            root[row + k] = weaker;
            x[row + k] = f / weaker;
          }
        }
      }
      for (size_t k = 0; k < 3; ++k)
        r[row + k] = root[row + k] * (island.target[row + k] - along[k]) - x[row + k];
    }
    double rz = 0.0;
    for (size_t row = 0; row < rows; ++row) {
      z[row] = island.preconditioner[row] * r[row];
      p[row] = z[row];
      rz += r[row] * z[row];
    }
    for (int iteration = 0; iteration < kDampingIterations && rz > 1e-30 && !converged();
         ++iteration) {
      // A p = p + h B M^-1 B^T p.
      for (size_t d = 0; d < 6; ++d)
        force[d] = 0.0;
      for (size_t d = 0; d < dofs; ++d)
        force[6 + d] = root[d] * p[d];
      for (size_t c = 0; c < contacts; ++c) {
        for (size_t k = 0; k < 3; ++k)
          scaled[k] = root[dofs + 3 * c + k] * p[dofs + 3 * c + k];
        scatter(coefficients(c), indices(c), island.contacts[c].entries, width, scaled, force);
      }
      mb.calcAccelerationDeltasMultiDof(force, &island.response[0], island.scratch_r,
                                        island.scratch_v);
      for (size_t d = 0; d < dofs; ++d)
        ap[d] = p[d] + h * root[d] * response[6 + d];
      for (size_t c = 0; c < contacts; ++c) {
        double along[3];
        gather(coefficients(c), indices(c), island.contacts[c].entries, width, response, along);
        for (size_t k = 0; k < 3; ++k) {
          const size_t row = dofs + 3 * c + k;
          ap[row] = p[row] + h * root[row] * along[k];
        }
      }
      double pap = 0.0;
      for (size_t row = 0; row < rows; ++row)
        pap += p[row] * ap[row];
      if (!(pap > 0.0)) break;
      const double alpha = rz / pap;
      double next = 0.0;
      for (size_t row = 0; row < rows; ++row) {
        x[row] += alpha * p[row];
        r[row] -= alpha * ap[row];
        z[row] = island.preconditioner[row] * r[row];
        next += r[row] * z[row];
      }
      const double beta = next / rz;
      rz = next;
      for (size_t row = 0; row < rows; ++row)
        p[row] = z[row] + beta * p[row];
    }
    // Friction first: a friction beyond the cone distorts the normal forces too, so a point is
    // let go only by a pass whose frictions all kept inside it.
    bool changed = false;
    for (size_t c = 0; c < contacts; ++c) {
      if (island.contacts[c].entries == 0) continue;
      const size_t row = dofs + 3 * c;
      const double normal = root[row] * x[row];
      Island::Contact& contact = island.contacts[c];
      const double t1 = root[row + 1] * x[row + 1] + contact.sliding[0];
      const double t2 = root[row + 2] * x[row + 2] + contact.sliding[1];
      const double friction = std::sqrt(t1 * t1 + t2 * t2);
      const double bound = settings_.ground_friction * std::max(normal, 0.0);
      if (friction > bound * (1.0 + kFrictionSlack)) {
        contact.sliding[0] = t1 * bound / friction;
        contact.sliding[1] = t2 * bound / friction;
        root[row + 1] = root[row + 2] = x[row + 1] = x[row + 2] = 0.0;
        changed = true;
      }
    }
    const bool friction_changed = changed;
    for (size_t c = 0; c < contacts && !friction_changed; ++c) {
      if (island.contacts[c].entries != 0 && root[dofs + 3 * c] * x[dofs + 3 * c] < 0.0) {
        drop_contact(c);
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (size_t d = 0; d < dofs; ++d) {
    island.joint_damper[d] = root[d] * x[d];
    island.torque[d] += island.joint_damper[d];
  }
  for (size_t c = 0; c < contacts; ++c) {
    Island::Feature& cache = *island.contacts[c].cache;
    const size_t row = dofs + 3 * c;
    for (size_t k = 0; k < 3; ++k) {
      x[row + k] = root[row + k] * x[row + k] + (k > 0 ? island.contacts[c].sliding[k - 1] : 0.0);
      cache.force[k] = x[row + k];
    }
  }
}

void Simulation::check_island(Island& island) {
  btMultiBody& mb = *island.body;
  const char* why = nullptr;
  uint32_t where = island.root;
  double value = 0.0;
  if (island.base_bone < 0) {
    const btVector3 p = mb.getBasePos(), v = mb.getBaseVel(), w = mb.getBaseOmega();
    const double speed = v.length(), spin = w.length();
    if (!std::isfinite(p.x() + p.y() + p.z()) || !std::isfinite(speed) || !std::isfinite(spin)) {
      why = "a non-finite position or velocity";
    } else if (speed > settings_.max_base_speed) {
      why = "a speed of %.4g m/s";
      value = speed;
    } else if (spin > settings_.max_joint_speed) {
      why = "a turning speed of %.4g rad/s";
      value = spin;
    }
  }
  for (size_t k = 0; why == nullptr && k < island.link_bone.size(); ++k) {
    if (!island.link_active[k]) continue;
    const btScalar* q = mb.getJointPosMultiDof(static_cast<int>(k));
    const btScalar* w = mb.getJointVelMultiDof(static_cast<int>(k));
    const double speed = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    where = island.link_bone[k];
    if (!std::isfinite(q[0] + q[1] + q[2] + q[3]) || !std::isfinite(speed)) {
      why = "a non-finite rotation or velocity";
    } else if (speed > settings_.max_joint_speed) {
      why = "a joint speed of %.4g rad/s";
      value = speed;
    }
  }
  if (why == nullptr) return;
  island.failed = true;
  island.remove();
  char text[160];
  std::snprintf(text, sizeof text, why, value);
  // Written once per blow-up, which ends the tasks involved: not a per-frame cost.
  auto name = [&](uint32_t bone) {
    return bone < body_.names.size() && !body_.names[bone].empty() ? "'" + body_.names[bone] + "'"
                                                                   : std::to_string(bone);
  };
  char limits[96];
  std::snprintf(limits, sizeof limits, " (the limits: %.4g rad/s, %.4g m/s)",
                settings_.max_joint_speed, settings_.max_base_speed);
  failure_ = "the body from bone " + name(island.root) + " blew up: bone " + name(where) +
             " reached " + text + limits + "; its bones are kinematic again";
}

void Simulation::step(double dt, const KinematicPose& pose) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    forward_kinematics(pose);
    return;
  }
  world_rotation_before_.swap(world_rotation_now_);
  joint_before_.swap(joint_now_);
  forward_kinematics(pose);
  for (uint32_t b = 0; b < body_.bone_count(); ++b) {
    const glm::dvec3 velocity = (joint_now_[b] - joint_before_[b]) / dt;
    glm::dvec3 acceleration = (velocity - joint_velocity_[b]) / dt;
    const double magnitude = glm::length(acceleration);
    if (magnitude > kMaxBaseAcceleration) acceleration *= kMaxBaseAcceleration / magnitude;
    joint_velocity_[b] = velocity;
    // The first step has no velocity before it: no acceleration either.
    joint_acceleration_[b] = last_dt_ == 0.0 ? glm::dvec3(0.0) : acceleration;
  }
  last_dt_ = dt;
  const double rate = settings_.substep_rate;
  const uint64_t target = static_cast<uint64_t>(std::floor((time_ + dt) * rate + 1e-7));
  uint64_t count = target > substeps_ ? target - substeps_ : 0;
  const uint64_t most = static_cast<uint64_t>(std::ceil(settings_.max_step * rate));
  if (count > most) count = most;  // a long gap: the rest is skipped, not simulated
  for (uint64_t k = 0; k < count; ++k) {
    place_bases(static_cast<double>(k + 1) / static_cast<double>(count));
    substep();
  }
  total_substeps_ += count;
  substeps_ = target;
  time_ += dt;
}

void Simulation::push(uint32_t bone, const glm::dvec3& impulse) {
  if (bone < body_.bone_count() && active_[bone]) pending_impulse_[bone] += impulse;
}

bool Simulation::failed(uint32_t bone) const {
  const int32_t island = island_of_[bone];
  return island >= 0 && islands_[island]->failed;
}

glm::dquat Simulation::local_rotation(uint32_t bone) const {
  const int32_t i = island_of_[bone];
  if (!active_[bone] || i < 0 || islands_[i]->failed) return kinematic_local_[bone];
  const btMultiBody& mb = *islands_[i]->body;
  const int32_t link = link_of_[bone];
  if (link < 0) return unit_or_identity(to_glm(mb.getWorldToBaseRot().inverse()));
  const btScalar* q = mb.getJointPosMultiDof(link);
  return unit_or_identity(body_.bones[bone].rest_rotation * glm::dquat(q[3], q[0], q[1], q[2]));
}

glm::dvec3 Simulation::root_translation() const {
  const int32_t i = island_of_[0];
  if (body_.bone_count() == 0 || !active_[0] || i < 0 || islands_[i]->failed) return root_now_;
  const btMultiBody& mb = *islands_[i]->body;
  return to_glm(mb.getBasePos()) -
         to_glm(mb.getWorldToBaseRot().inverse()) * body_.bones[0].shape_center;
}

glm::dquat Simulation::world_rotation(uint32_t bone) const {
  const int32_t i = island_of_[bone];
  if (i < 0 || islands_[i]->failed) return world_rotation_now_[bone];
  const btMultiBody& mb = *islands_[i]->body;
  const int32_t link = link_of_[bone];
  if (link < 0) return unit_or_identity(to_glm(mb.getWorldToBaseRot().inverse()));
  return unit_or_identity(to_glm(mb.getLink(link).m_collider->getWorldTransform().getRotation()));
}

glm::dvec3 Simulation::center_of_mass(uint32_t bone) const {
  const int32_t i = island_of_[bone];
  if (i < 0 || islands_[i]->failed)
    return joint_now_[bone] + world_rotation_now_[bone] * body_.bones[bone].shape_center;
  const btMultiBody& mb = *islands_[i]->body;
  const int32_t link = link_of_[bone];
  if (link < 0) return to_glm(mb.getBasePos());
  return to_glm(mb.getLink(link).m_collider->getWorldTransform().getOrigin());
}

glm::dvec3 Simulation::joint_position(uint32_t bone) const {
  return center_of_mass(bone) - world_rotation(bone) * body_.bones[bone].shape_center;
}

double Simulation::energy() const {
  double total = 0.0;
  for (const auto& island : islands_) {
    if (island->failed) continue;
    const btMultiBody& mb = *island->body;
    std::vector<btVector3>& omega = island->scratch_omega;
    std::vector<btVector3>& velocity = island->scratch_velocity;
    mb.compTreeLinkVelocities(omega.data(), velocity.data());
    // Velocities come in each body's own frame, where its inertia is diagonal.
    auto kinetic = [&](uint32_t bone, size_t index) {
      const BoneBody& b = body_.bones[bone];
      const glm::dvec3 w = to_glm(omega[index]), v = to_glm(velocity[index]);
      return 0.5 * b.mass * glm::dot(v, v) + 0.5 * glm::dot(bone_inertia(b) * w, w);
    };
    auto potential = [&](uint32_t bone, const BoneDrive& drive) {
      return -body_.bones[bone].mass * glm::dot(drive.gravity, center_of_mass(bone));
    };
    if (island->base_bone < 0) {
      total += kinetic(island->root, 0) + potential(island->root, drives_[island->root]);
    }
    for (size_t k = 0; k < island->link_bone.size(); ++k) {
      const uint32_t b = island->link_bone[k];
      const BoneDrive& drive = island->link_active[k] ? drives_[b] : drives_[island->root];
      total += kinetic(b, k + 1) + potential(b, drive);
      if (!island->link_active[k]) continue;
      const btScalar* qp = mb.getJointPosMultiDof(static_cast<int>(k));
      const glm::dquat q = unit_or_identity(glm::dquat(qp[3], qp[0], qp[1], qp[2]));
      const BoneBody& bone = body_.bones[b];
      const glm::dquat target = unit_or_identity(glm::conjugate(bone.rest_rotation) * drive.target);
      const glm::dvec3 stiffness =
          glm::min(glm::dvec3(bone_stiffness(b)), island->stiffness_cap[k]);
      const glm::dvec3 e = rotation_vector(glm::conjugate(q) * target);
      total += 0.5 * glm::dot(stiffness * e, e);
      const glm::dvec3 over =
          rotation_vector(glm::conjugate(q) * live::ik::clamp_to_limit(bone.limit, q));
      total += 0.5 * glm::dot(island->limit_stiffness[k] * over, over);
    }
  }
  return total;
}

}  // namespace live::dynamics
