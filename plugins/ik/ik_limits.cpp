#include "ik_limits.hpp"

#include <algorithm>
#include <cmath>

namespace live::ik {

namespace {

// Lengths below this are no length.
constexpr double kTiny = 1e-9;
constexpr double kTwoPi = 2.0 * kPi;

glm::dvec3 vector_part(const glm::dquat& q) {
  return glm::dvec3(q.x, q.y, q.z);
}

// The axes of an order, first to last (XYZ: 0, 1, 2), and whether they run cyclically.
void order_axes(sdk::EulerOrder order, int& i, int& j, int& k, double& sign) {
  int axes[3];
  sdk::euler_order_axes(order, axes);
  i = axes[0];
  j = axes[1];
  k = axes[2];
  sign = j == (i + 1) % 3 ? 1.0 : -1.0;
}

// Twist angle about `axis` in [-pi, pi] and swing angle in [0, pi].
void swing_twist_angles(const glm::dquat& swing, const glm::dquat& twist, const glm::dvec3& axis,
                        double& swing_angle, double& twist_angle) {
  const glm::dquat t = twist.w < 0 ? -twist : twist;
  twist_angle = 2.0 * std::atan2(glm::dot(vector_part(t), axis), t.w);
  swing_angle = rotation_angle(swing);
}

bool full_circle(double low, double high) {
  return high - low >= kTwoPi - 1e-9;
}

// The angle a + 2 pi m nearest the range [low, high], and how far it stays outside it.
double nearest_turn(double a, double low, double high, double& outside) {
  outside = 0.0;
  if (full_circle(low, high)) return a;
  double best = a, best_outside = 1e300;
  for (int m = -1; m <= 1; ++m) {
    const double candidate = a + m * kTwoPi;
    const double out = std::max({0.0, low - candidate, candidate - high});
    if (out < best_outside) {
      best_outside = out;
      best = candidate;
    }
  }
  outside = best_outside;
  return best;
}

// A rotation's Euler angles in whichever of its two decompositions lies nearer the ranges: the
// one to_euler() gives (middle angle within [-pi/2, pi/2]) or (a + pi, pi - b, c + pi).
glm::dvec3 euler_nearest(const JointLimit& limit, const glm::dquat& delta) {
  int i, j, k;
  double sign;
  order_axes(limit.order, i, j, k, sign);
  const glm::dvec3 first = to_euler(delta, limit.order);
  glm::dvec3 second = first;
  second[i] += kPi;
  second[j] = kPi - second[j];
  second[k] += kPi;
  glm::dvec3 best = first;
  double best_outside = 1e300;
  for (const glm::dvec3& candidate : {first, second}) {
    glm::dvec3 wrapped;
    double total = 0.0;
    for (int a = 0; a < 3; ++a) {
      double outside;
      wrapped[a] = nearest_turn(candidate[a], limit.euler_min[a], limit.euler_max[a], outside);
      if (full_circle(limit.euler_min[a], limit.euler_max[a]))
        wrapped[a] = std::remainder(wrapped[a], kTwoPi);
      total += outside;
    }
    if (total < best_outside - 1e-12) {
      best_outside = total;
      best = wrapped;
    }
  }
  return best;
}

}  // namespace

glm::dquat axis_angle(const glm::dvec3& unit_axis, double angle) {
  const double s = std::sin(0.5 * angle);
  return glm::dquat(std::cos(0.5 * angle), unit_axis.x * s, unit_axis.y * s, unit_axis.z * s);
}

glm::dquat unit_or_identity(const glm::dquat& q) {
  const double n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  if (std::fabs(n2 - 1.0) < 1e-15) return q;  // unit to rounding already: the common case
  if (!(n2 > kTiny * kTiny) || !(n2 < 1e300)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  const double inverse = 1.0 / std::sqrt(n2);
  return glm::dquat(q.w * inverse, q.x * inverse, q.y * inverse, q.z * inverse);
}

double rotation_angle(const glm::dquat& q) {
  return 2.0 * std::atan2(glm::length(vector_part(q)), std::fabs(q.w));
}

double angle_between(const glm::dquat& a, const glm::dquat& b) {
  return rotation_angle(glm::conjugate(a) * b);
}

glm::dvec3 rotation_log(const glm::dquat& q) {
  const glm::dquat p = q.w < 0 ? -q : q;
  const glm::dvec3 v = vector_part(p);
  const double s = glm::length(v);
  if (s < 1e-12) return 2.0 * v;  // sin(x) ~ x near the identity
  return (2.0 * std::atan2(s, p.w) / s) * v;
}

glm::dquat rotation_exp(const glm::dvec3& v) {
  const double angle = glm::length(v);
  // sin(angle / 2) / angle, by its series where the division loses digits.
  const double k = angle < 1e-6 ? 0.5 - angle * angle / 48.0 : std::sin(0.5 * angle) / angle;
  return glm::dquat(std::cos(0.5 * angle), v.x * k, v.y * k, v.z * k);
}

glm::dvec3 perpendicular(const glm::dvec3& v) {
  const glm::dvec3 a = glm::abs(v);
  const glm::dvec3 axis = a.x <= a.y && a.x <= a.z ? glm::dvec3(1, 0, 0)
                          : a.y <= a.z             ? glm::dvec3(0, 1, 0)
                                                   : glm::dvec3(0, 0, 1);
  return glm::normalize(glm::cross(v, axis));
}

JointLimit limit_from(const live_bone_properties& p) {
  JointLimit limit;
  if (p.limit_kind == LIVE_JOINT_LIMIT_SWING_TWIST) {
    const glm::dvec3 axis(p.twist_axis.x, p.twist_axis.y, p.twist_axis.z);
    const double length = glm::length(axis);
    limit.kind = JointLimit::Kind::swing_twist;
    limit.twist_axis =
        length > kTiny && std::isfinite(length) ? axis / length : glm::dvec3(0, 1, 0);
    limit.swing_max = p.swing_max;
    limit.twist_min = p.twist_min;
    limit.twist_max = p.twist_max;
  } else if (p.limit_kind == LIVE_JOINT_LIMIT_EULER && p.euler_order <= LIVE_EULER_ZYX) {
    limit.kind = JointLimit::Kind::euler;
    // live_euler_order and sdk::EulerOrder list the orders alike.
    limit.order = static_cast<sdk::EulerOrder>(p.euler_order);
    limit.euler_min = glm::dvec3(p.euler_min[0], p.euler_min[1], p.euler_min[2]);
    limit.euler_max = glm::dvec3(p.euler_max[0], p.euler_max[1], p.euler_max[2]);
  }
  return limit;
}

glm::dvec3 to_euler(const glm::dquat& rotation, sdk::EulerOrder order) {
  int i, j, k;
  double s;
  order_axes(order, i, j, k, s);
  const glm::dmat3 r = glm::mat3_cast(unit_or_identity(rotation));
  auto m = [&](int row, int column) { return r[column][row]; };  // GLM is column-major
  glm::dvec3 angles(0.0);
  const double sin_middle = std::clamp(s * m(i, k), -1.0, 1.0);
  angles[j] = std::asin(sin_middle);
  if (std::fabs(sin_middle) < 1.0 - 1e-12) {
    angles[i] = std::atan2(-s * m(j, k), m(k, k));
    angles[k] = std::atan2(-s * m(i, j), m(i, i));
  } else {
    // Gimbal lock: the first and last axes coincide; the last angle is taken as zero.
    angles[i] = std::atan2(s * m(k, j), m(j, j));
    angles[k] = 0.0;
  }
  return angles;
}

glm::dquat from_euler(const glm::dvec3& angles, sdk::EulerOrder order) {
  int axes[3];
  sdk::euler_order_axes(order, axes);
  glm::dquat q(1.0, 0.0, 0.0, 0.0);
  for (int axis : axes) {
    glm::dvec3 unit(0.0);
    unit[axis] = 1.0;
    q = q * axis_angle(unit, angles[axis]);
  }
  return q;
}

void swing_twist(const glm::dquat& rotation, const glm::dvec3& axis, glm::dquat& swing,
                 glm::dquat& twist) {
  const glm::dvec3 along = glm::dot(vector_part(rotation), axis) * axis;
  const glm::dquat raw(rotation.w, along.x, along.y, along.z);
  const double n = std::sqrt(raw.w * raw.w + glm::dot(along, along));
  // A half-turn swing leaves no twist to find: any twist would do, none is simplest.
  twist = n > kTiny ? glm::dquat(raw.w / n, along.x / n, along.y / n, along.z / n)
                    : glm::dquat(1.0, 0.0, 0.0, 0.0);
  swing = rotation * glm::conjugate(twist);
}

glm::dquat clamp_to_limit(const JointLimit& limit, const glm::dquat& delta) {
  if (limit.kind == JointLimit::Kind::none) return delta;
  const LimitParams params(limit);
  glm::dvec3 p = params.from_rotation(delta);
  if (!params.clamp(p)) return delta;
  return unit_or_identity(params.to_rotation(p));
}

bool within_limit(const JointLimit& limit, const glm::dquat& delta, double tolerance) {
  switch (limit.kind) {
    case JointLimit::Kind::none:
      return true;
    case JointLimit::Kind::swing_twist: {
      glm::dquat swing, twist;
      swing_twist(unit_or_identity(delta), limit.twist_axis, swing, twist);
      double swing_angle, twist_angle;
      swing_twist_angles(swing, twist, limit.twist_axis, swing_angle, twist_angle);
      return swing_angle <= limit.swing_max + tolerance &&
             twist_angle >= limit.twist_min - tolerance &&
             twist_angle <= limit.twist_max + tolerance;
    }
    case JointLimit::Kind::euler: {
      const glm::dvec3 angles = euler_nearest(limit, unit_or_identity(delta));
      for (int a = 0; a < 3; ++a) {
        if (full_circle(limit.euler_min[a], limit.euler_max[a])) continue;
        if (angles[a] < limit.euler_min[a] - tolerance ||
            angles[a] > limit.euler_max[a] + tolerance)
          return false;
      }
      return true;
    }
  }
  return true;
}

glm::dquat rotation_between(const glm::dvec3& from, const glm::dvec3& to) {
  // Half-way quaternion: (|f||t| + f.t, f x t), normalised; stable except for opposite vectors.
  const double lengths2 = glm::dot(from, from) * glm::dot(to, to);
  if (!(lengths2 > kTiny * kTiny * kTiny * kTiny)) return glm::dquat(1.0, 0.0, 0.0, 0.0);
  const double lengths = std::sqrt(lengths2);
  const double w = lengths + glm::dot(from, to);
  const glm::dvec3 c = glm::cross(from, to);
  if (w <= 1e-12 * lengths) return axis_angle(perpendicular(from), kPi);
  const double n = 1.0 / std::sqrt(w * w + glm::dot(c, c));
  return glm::dquat(w * n, c.x * n, c.y * n, c.z * n);
}

LimitParams::LimitParams(const JointLimit& limit) : limit_(limit) {
  if (limit_.kind == JointLimit::Kind::swing_twist) {
    u_ = perpendicular(limit_.twist_axis);
    v_ = glm::cross(limit_.twist_axis, u_);
  } else if (limit_.kind == JointLimit::Kind::euler) {
    sdk::euler_order_axes(limit_.order, order_axes_);
  }
}

glm::dvec3 LimitParams::from_rotation(const glm::dquat& delta) const {
  const glm::dquat q = unit_or_identity(delta);
  switch (limit_.kind) {
    case JointLimit::Kind::none:
      return rotation_log(q);
    case JointLimit::Kind::swing_twist: {
      glm::dquat swing, twist;
      swing_twist(q, limit_.twist_axis, swing, twist);
      const glm::dvec3 s = rotation_log(swing);
      const glm::dquat t = twist.w < 0 ? -twist : twist;
      const double twist_angle = 2.0 * std::atan2(glm::dot(vector_part(t), limit_.twist_axis), t.w);
      return glm::dvec3(glm::dot(s, u_), glm::dot(s, v_), twist_angle);
    }
    case JointLimit::Kind::euler:
      return euler_nearest(limit_, q);
  }
  return glm::dvec3(0.0);
}

glm::dquat LimitParams::to_rotation(const glm::dvec3& p) const {
  switch (limit_.kind) {
    case JointLimit::Kind::none:
      return rotation_exp(p);
    case JointLimit::Kind::swing_twist:
      return rotation_exp(p.x * u_ + p.y * v_) * axis_angle(limit_.twist_axis, p.z);
    case JointLimit::Kind::euler:
      return from_euler(p, limit_.order);
  }
  return glm::dquat(1.0, 0.0, 0.0, 0.0);
}

bool LimitParams::clamp(glm::dvec3& p) const {
  const glm::dvec3 before = p;
  switch (limit_.kind) {
    case JointLimit::Kind::none:
      break;
    case JointLimit::Kind::swing_twist: {
      const double swing = std::sqrt(p.x * p.x + p.y * p.y);
      const double swing_max = std::clamp(limit_.swing_max, 0.0, kPi);
      if (swing > swing_max) {
        p.x *= swing_max / swing;
        p.y *= swing_max / swing;
      }
      if (full_circle(limit_.twist_min, limit_.twist_max)) {
        p.z = std::remainder(p.z, kTwoPi);
      } else {
        p.z = std::clamp(p.z, limit_.twist_min, limit_.twist_max);
      }
      break;
    }
    case JointLimit::Kind::euler:
      for (int a = 0; a < 3; ++a) {
        if (full_circle(limit_.euler_min[a], limit_.euler_max[a])) {
          p[a] = std::remainder(p[a], kTwoPi);
        } else {
          p[a] = std::clamp(p[a], limit_.euler_min[a], limit_.euler_max[a]);
        }
      }
      break;
  }
  return p != before;
}

void LimitParams::axes(const glm::dvec3& p, const glm::dquat& frame, glm::dvec3 out[3]) const {
  switch (limit_.kind) {
    case JointLimit::Kind::none:
    case JointLimit::Kind::swing_twist: {
      // The swing's angular velocity is the exponential map's left Jacobian applied to the
      // parameter's direction: exp(s + ds) = exp(J(s) ds) exp(s).
      const glm::dvec3 s = limit_.kind == JointLimit::Kind::none ? p : p.x * u_ + p.y * v_;
      const double a2 = glm::dot(s, s), a = std::sqrt(a2);
      double c1, c2;  // (1 - cos a) / a^2 and (a - sin a) / a^3
      if (a < 1e-4) {
        c1 = 0.5 - a2 / 24.0;
        c2 = 1.0 / 6.0 - a2 / 120.0;
      } else {
        c1 = (1.0 - std::cos(a)) / a2;
        c2 = (a - std::sin(a)) / (a2 * a);
      }
      auto left_jacobian = [&](const glm::dvec3& x) {
        return x + c1 * glm::cross(s, x) + c2 * glm::cross(s, glm::cross(s, x));
      };
      if (limit_.kind == JointLimit::Kind::none) {
        for (int k = 0; k < 3; ++k) {
          glm::dvec3 e(0.0);
          e[k] = 1.0;
          out[k] = frame * left_jacobian(e);
        }
        return;
      }
      out[0] = frame * left_jacobian(u_);
      out[1] = frame * left_jacobian(v_);
      out[2] = frame * (rotation_exp(s) * limit_.twist_axis);
      return;
    }
    case JointLimit::Kind::euler: {
      glm::dquat so_far = frame;
      for (int n = 0; n < 3; ++n) {
        const int axis = order_axes_[n];
        glm::dvec3 e(0.0);
        e[axis] = 1.0;
        out[axis] = so_far * e;
        so_far = so_far * axis_angle(e, p[axis]);
      }
      return;
    }
  }
}

glm::dvec3 LimitParams::sample(double r1, double r2, double r3) const {
  switch (limit_.kind) {
    case JointLimit::Kind::none: {
      const double z = 2.0 * r1 - 1.0, phi = kTwoPi * r2;
      const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
      return (kPi * r3) * glm::dvec3(s * std::cos(phi), s * std::sin(phi), z);
    }
    case JointLimit::Kind::swing_twist: {
      const double radius = std::clamp(limit_.swing_max, 0.0, kPi) * std::sqrt(r1);
      return glm::dvec3(radius * std::cos(kTwoPi * r2), radius * std::sin(kTwoPi * r2),
                        limit_.twist_min + r3 * (limit_.twist_max - limit_.twist_min));
    }
    case JointLimit::Kind::euler: {
      const double r[3] = {r1, r2, r3};
      glm::dvec3 p;
      for (int a = 0; a < 3; ++a)
        p[a] = limit_.euler_min[a] + r[a] * (limit_.euler_max[a] - limit_.euler_min[a]);
      return p;
    }
  }
  return glm::dvec3(0.0);
}

int LimitParams::at_bound(const glm::dvec3& p, int index, double slack) const {
  double low, high;
  if (limit_.kind == JointLimit::Kind::euler) {
    low = limit_.euler_min[index];
    high = limit_.euler_max[index];
  } else if (limit_.kind == JointLimit::Kind::swing_twist && index == 2) {
    low = limit_.twist_min;
    high = limit_.twist_max;
  } else {
    return 0;
  }
  if (full_circle(low, high)) return 0;
  if (p[index] <= low + slack) return -1;
  if (p[index] >= high - slack) return 1;
  return 0;
}

bool LimitParams::swing_at_bound(const glm::dvec3& p, double slack) const {
  if (limit_.kind != JointLimit::Kind::swing_twist) return false;
  return std::sqrt(p.x * p.x + p.y * p.y) >= std::clamp(limit_.swing_max, 0.0, kPi) - slack;
}

}  // namespace live::ik
