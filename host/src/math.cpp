#include "live/host/math.hpp"

#include <cmath>

namespace live {

namespace {

// Eberly's series sin(t*theta)/sin(theta) = t * (1 + b1 (1 + b2 (1 + ...))), with
// b_i = (t^2 - i^2) / (i (2i + 1)) * (cos(theta) - 1), truncated after kTerms terms and the last
// coefficient scaled by kMu to absorb the tail. With 16 terms the error stays under 1e-7 over the
// whole range of a sign-aligned pair (theta in [0, pi/2]).
constexpr int kTerms = 16;
constexpr double kMu = 1.917;

struct SeriesCoefficients {
  float u[kTerms];
  float v[kTerms];
};

constexpr SeriesCoefficients make_coefficients() {
  SeriesCoefficients c{};
  for (int i = 1; i <= kTerms; ++i) {
    const double scale = i == kTerms ? kMu : 1.0;
    c.u[i - 1] = static_cast<float>(scale / (i * (2.0 * i + 1.0)));
    c.v[i - 1] = static_cast<float>(scale * i / (2.0 * i + 1.0));
  }
  return c;
}

constexpr SeriesCoefficients kCoefficients = make_coefficients();

// sin(t * theta) / sin(theta), where cos_minus_one = cos(theta) - 1.
inline float slerp_coefficient(float t, float cos_minus_one) {
  const float t2 = t * t;
  float r = 1.0f;
  for (int i = kTerms - 1; i >= 0; --i) {
    r = 1.0f + (kCoefficients.u[i] * t2 - kCoefficients.v[i]) * cos_minus_one * r;
  }
  return t * r;
}

}  // namespace

live_quat slerp(const live_quat& a, const live_quat& b, float t) {
  float cosine = dot(a, b);
  // q and -q are the same rotation: take the shorter arc.
  const float sign = cosine < 0.0f ? -1.0f : 1.0f;
  cosine = std::fmin(cosine * sign, 1.0f);
  const float cos_minus_one = cosine - 1.0f;
  const float ca = slerp_coefficient(1.0f - t, cos_minus_one);
  const float cb = slerp_coefficient(t, cos_minus_one) * sign;
  return live_quat{ca * a.x + cb * b.x, ca * a.y + cb * b.y, ca * a.z + cb * b.z,
                   ca * a.w + cb * b.w};
}

live_quat normalize(const live_quat& q) {
  const float length_squared = dot(q, q);
  if (!(length_squared > 1e-24f)) return kIdentityQuat;
  const float inverse = 1.0f / std::sqrt(length_squared);
  return live_quat{q.x * inverse, q.y * inverse, q.z * inverse, q.w * inverse};
}

}  // namespace live
