#include "playback_player.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <set>
#include <type_traits>

namespace live::playback {
namespace {

constexpr float kTinyAngle = 1e-4f;

// sin(x) for x in [0, pi/2] by its Taylor series to x^11: the error is below 6e-8 there, and the
// slerp weights only need their ratio.
inline float small_sine(float x) {
  const float x2 = x * x;
  return x * (1.0f + x2 * (-1.0f / 6.0f +
                           x2 * (1.0f / 120.0f +
                                 x2 * (-1.0f / 5040.0f +
                                       x2 * (1.0f / 362880.0f + x2 * (-1.0f / 39916800.0f))))));
}

inline glm::quat load_quat(const float* v) {
  return glm::quat(v[3], v[0], v[1], v[2]);
}
inline glm::vec3 load_vec3(const float* v) {
  return glm::vec3(v[0], v[1], v[2]);
}

inline glm::quat normalized(const glm::quat& q) {
  const float length_squared = glm::dot(q, q);
  if (!(length_squared > 1e-24f)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return q * (1.0f / std::sqrt(length_squared));
}

// The half angle between a and b once b is on a's side of the 4-sphere, accurate near 0 (the
// atan2 of the chord lengths, not the acos of the dot).
inline float half_angle(const glm::quat& a, const glm::quat& b_aligned) {
  const glm::quat d = b_aligned - a, s = b_aligned + a;
  return 2.0f * std::atan2(std::sqrt(glm::dot(d, d)), std::sqrt(glm::dot(s, s)));
}

inline glm::quat weighted(const glm::quat& a, const glm::quat& b, float angle, float t) {
  if (angle < kTinyAngle) return normalized(a * (1.0f - t) + b * t);
  return normalized(a * small_sine((1.0f - t) * angle) + b * small_sine(t * angle));
}

// The tuple holding key k's value: the middle one of three for CUBICSPLINE.
inline uint32_t value_tuple(const live_track_view& track, uint32_t k) {
  return track.interpolation == LIVE_INTERPOLATION_CUBIC_SPLINE ? 3 * k + 1 : k;
}

// The key interval [i, i + 1] holding `time`, for times[0] < time < times[n - 1] (n >= 2).
// Returns true when the cursor moved to another interval.
inline bool locate(const live_track_view& track, float time, TrackCursor& cursor) {
  const float* times = track.times;
  const uint32_t last_interval = track.key_count - 2;
  uint32_t i = cursor.interval;
  if (i <= last_interval && times[i] <= time) {
    // Forward playback moves a few keys per frame at most: walk from where we were.
    for (int steps = 0; steps < 4 && i < last_interval && times[i + 1] <= time; ++steps)
      ++i;
    if (times[i + 1] > time) {
      const bool moved = i != cursor.interval;
      cursor.interval = i;
      return moved;
    }
  }
  const float* upper = std::upper_bound(times, times + track.key_count, time);
  i = static_cast<uint32_t>(upper - times) - 1;
  i = std::min(i, last_interval);
  const bool moved = i != cursor.interval;
  cursor.interval = i;
  return moved;
}

// sin(x) / x for x in [0, pi/2], the series of small_sine() divided by x: the batch's slerp
// weight sin(s a) / sin(a) is s sine_ratio(s a) / sine_ratio(a), which at a = 0 is the lerp's s,
// so no branch is needed for tiny angles.
inline float sine_ratio(float x) {
  const float x2 = x * x;
  return 1.0f +
         x2 * (-1.0f / 6.0f +
               x2 * (1.0f / 120.0f + x2 * (-1.0f / 5040.0f +
                                           x2 * (1.0f / 362880.0f + x2 * (-1.0f / 39916800.0f)))));
}

// acos(c) for c in [0, 1]: sqrt(1 - c) times a polynomial (Abramowitz and Stegun 4.4.46),
// within 2e-8 rad. Near c = 1 the float 1 - c is coarse, but there the slerp weights hardly
// depend on the angle (their ratio is that of the lerp to within angle^2 / 6).
inline float unit_acos(float c) {
  const float p =
      1.5707963050f +
      c * (-0.2145988016f +
           c * (0.0889789874f +
                c * (-0.0501743046f +
                     c * (0.0308918810f +
                          c * (-0.0170881256f + c * (0.0066700901f + c * -0.0012624911f))))));
  return std::sqrt(1.0f - c) * p;
}

// A group's reloaded keys: each b turned onto its a's side of the 4-sphere (the shortest arc),
// and the angle between them. Straight-line code over arrays, so that it vectorises (the
// pointers are parameters because GCC only trusts __restrict there; the library is built with
// -fno-math-errno -fno-trapping-math so that the square root and the selects vectorise).
void align_lanes(const LaneKey* __restrict a, LaneKey* __restrict b, float* __restrict angle,
                 uint32_t count) {
  for (uint32_t i = 0; i < count; ++i) {
    const float d = a[i].x * b[i].x + a[i].y * b[i].y + a[i].z * b[i].z + a[i].w * b[i].w;
    const float sign = d < 0.0f ? -1.0f : 1.0f;
    b[i].x *= sign;
    b[i].y *= sign;
    b[i].z *= sign;
    b[i].w *= sign;
    const float norms = (a[i].x * a[i].x + a[i].y * a[i].y + a[i].z * a[i].z + a[i].w * a[i].w) *
                        (b[i].x * b[i].x + b[i].y * b[i].y + b[i].z * b[i].z + b[i].w * b[i].w);
    // Keys of zero length give no direction: take them as equal (the result is then the
    // identity, as normalized() makes it).
    const bool usable = norms > 1e-30f;
    const float cosine = d * sign / std::sqrt(usable ? norms : 1.0f);
    const float clamped = cosine < 1.0f ? cosine : 1.0f;
    angle[i] = unit_acos(usable ? clamped : 1.0f);
  }
}

// A group's reloaded keys, with their interval's angles read from the table: b turned onto a's
// side where the angle's sign says so.
void apply_angles(const float* __restrict row, LaneKey* __restrict b, float* __restrict angle,
                  uint32_t count) {
  for (uint32_t i = 0; i < count; ++i) {
    const float sign = std::copysign(1.0f, row[i]);
    b[i].x *= sign;
    b[i].y *= sign;
    b[i].z *= sign;
    b[i].w *= sign;
    angle[i] = std::fabs(row[i]);
  }
}

// A group's reloaded keys made unit (a key of zero length becomes the identity), for the
// groups whose tracks have keys that are not unit to float rounding.
void normalize_keys(LaneKey* __restrict a, LaneKey* __restrict b, uint32_t count) {
  for (uint32_t i = 0; i < 2 * count; ++i) {
    LaneKey& k = i < count ? a[i] : b[i - count];
    const float length_squared = k.x * k.x + k.y * k.y + k.z * k.z + k.w * k.w;
    const bool usable = length_squared > 1e-24f;
    const float inverse = 1.0f / std::sqrt(usable ? length_squared : 1.0f);
    const float x = k.x * inverse, y = k.y * inverse, z = k.z * inverse, w = k.w * inverse;
    k.x = usable ? x : 0.0f;
    k.y = usable ? y : 0.0f;
    k.z = usable ? z : 0.0f;
    k.w = usable ? w : 1.0f;
  }
}

// Each lane's 1 / sine_ratio(angle): with it the slerp weights below are the slerp's own, so that
// the result of unit keys is unit without a square root per frame.
void key_scales(const float* __restrict angle, float* __restrict scale, uint32_t count) {
  for (uint32_t i = 0; i < count; ++i)
    scale[i] = 1.0f / sine_ratio(angle[i]);
}

// Whether every key of a rotation track is unit to float rounding (|q|^2 within 1e-6 of 1).
bool unit_keys(const live_track_view& track) {
  for (uint32_t k = 0; k < track.key_count; ++k) {
    const float* q = track.values + 4 * k;
    const float length_squared = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (!(std::fabs(length_squared - 1.0f) <= 1e-6f)) return false;
  }
  return true;
}

// The slerps of a group's lanes at s, sin((1 - s) a) / sin(a) and sin(s a) / sin(a) times the
// unit keys: straight-line float code over arrays, which the compiler runs four lanes at a time.
// Out is glm::quat or live_quat (x, y, z, w either way): the pose view is written in place.
template <class Out>
void slerp_lanes(const LaneKey* __restrict a, const LaneKey* __restrict b,
                 const float* __restrict angle, const float* __restrict scale, float s,
                 Out* __restrict out, uint32_t count) {
  const float r = 1.0f - s;
  for (uint32_t i = 0; i < count; ++i) {
    const float ca = r * sine_ratio(r * angle[i]) * scale[i];
    const float cb = s * sine_ratio(s * angle[i]) * scale[i];
    out[i].x = ca * a[i].x + cb * b[i].x;
    out[i].y = ca * a[i].y + cb * b[i].y;
    out[i].z = ca * a[i].z + cb * b[i].z;
    out[i].w = ca * a[i].w + cb * b[i].w;
  }
}

// slerp_lanes() on keys stored by component (IntervalTable::keys): `keys` is a row, `lanes` the
// row's length of one component. The same arithmetic, so the same floats.
template <class Out>
inline __attribute__((always_inline)) void slerp_components_body(
    const float* __restrict keys, uint32_t lanes, const float* __restrict angle,
    const float* __restrict scale, float s, Out* __restrict out, uint32_t count) {
  const float* __restrict ax = keys;
  const float* __restrict ay = keys + lanes;
  const float* __restrict az = keys + 2 * lanes;
  const float* __restrict aw = keys + 3 * lanes;
  const float* __restrict bx = keys + 4 * lanes;
  const float* __restrict by = keys + 5 * lanes;
  const float* __restrict bz = keys + 6 * lanes;
  const float* __restrict bw = keys + 7 * lanes;
  const float r = 1.0f - s;
  for (uint32_t i = 0; i < count; ++i) {
    const float ca = r * sine_ratio(r * angle[i]) * scale[i];
    const float cb = s * sine_ratio(s * angle[i]) * scale[i];
    out[i].x = ca * ax[i] + cb * bx[i];
    out[i].y = ca * ay[i] + cb * by[i];
    out[i].z = ca * az[i] + cb * bz[i];
    out[i].w = ca * aw[i] + cb * bw[i];
  }
}

template <class Out>
void slerp_components_default(const float* __restrict keys, uint32_t lanes,
                              const float* __restrict angle, const float* __restrict scale, float s,
                              Out* __restrict out, uint32_t count) {
  slerp_components_body(keys, lanes, angle, scale, s, out, count);
}

// The same loop for processors with AVX2 (eight lanes per instruction; three-operand
// instructions): chosen at run time, so that the plugin still runs on any x86-64. Without FMA
// (not asked for), every operation rounds as in the SSE2 loop: the same floats.
#if defined(__x86_64__) && defined(__GNUC__)
template <class Out>
__attribute__((target("avx2"))) void slerp_components_avx2(const float* __restrict keys,
                                                           uint32_t lanes,
                                                           const float* __restrict angle,
                                                           const float* __restrict scale, float s,
                                                           Out* __restrict out, uint32_t count) {
  slerp_components_body(keys, lanes, angle, scale, s, out, count);
}
const bool kAvx2 = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") != 0;
}();
#endif

template <class Out>
void slerp_components(const float* __restrict keys, uint32_t lanes, const float* __restrict angle,
                      const float* __restrict scale, float s, Out* __restrict out, uint32_t count) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (kAvx2) return slerp_components_avx2(keys, lanes, angle, scale, s, out, count);
#endif
  slerp_components_default(keys, lanes, angle, scale, s, out, count);
}

inline void assign(glm::quat& out, const glm::quat& q) {
  out = q;
}
inline void assign(live_quat& out, const glm::quat& q) {
  out = live_quat{q.x, q.y, q.z, q.w};
}

template <int N>
struct Hermite {
  // glTF 2.0 appendix C: p(s) = (2s^3 - 3s^2 + 1) v0 + (s^3 - 2s^2 + s) dt b0 + (-2s^3 + 3s^2) v1
  // + (s^3 - s^2) dt a1, with b0 key i's out-tangent and a1 key i+1's in-tangent.
  static void run(const float* key0, const float* key1, float s, float dt, float* out) {
    const float s2 = s * s, s3 = s2 * s;
    const float h00 = 2 * s3 - 3 * s2 + 1, h10 = (s3 - 2 * s2 + s) * dt;
    const float h01 = -2 * s3 + 3 * s2, h11 = (s3 - s2) * dt;
    for (int c = 0; c < N; ++c) {
      out[c] = h00 * key0[N + c] + h10 * key0[2 * N + c] + h01 * key1[N + c] + h11 * key1[c];
    }
  }
};

}  // namespace

glm::quat slerp(const glm::quat& a, const glm::quat& b, float t) {
  const glm::quat aligned = glm::dot(a, b) < 0.0f ? -b : b;
  return weighted(a, aligned, half_angle(a, aligned), t);
}

float angle_between(const glm::quat& a, const glm::quat& b) {
  const glm::quat aligned = glm::dot(a, b) < 0.0f ? -b : b;
  return 2.0f * half_angle(a, aligned);
}

glm::quat first_rotation(const live_track_view& track) {
  if (track.key_count == 0) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return normalized(load_quat(track.values + 4 * value_tuple(track, 0)));
}
glm::quat last_rotation(const live_track_view& track) {
  if (track.key_count == 0) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return normalized(load_quat(track.values + 4 * value_tuple(track, track.key_count - 1)));
}
glm::vec3 first_translation(const live_track_view& track) {
  if (track.key_count == 0) return glm::vec3(0.0f);
  return load_vec3(track.values + 3 * value_tuple(track, 0));
}
glm::vec3 last_translation(const live_track_view& track) {
  if (track.key_count == 0) return glm::vec3(0.0f);
  return load_vec3(track.values + 3 * value_tuple(track, track.key_count - 1));
}

glm::quat sample_rotation(const live_track_view& track, float time, TrackCursor& cursor) {
  const uint32_t n = track.key_count;
  if (n == 0) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  if (n == 1 || !(time > track.times[0])) return first_rotation(track);
  if (time >= track.times[n - 1]) return last_rotation(track);
  const bool moved = locate(track, time, cursor);
  const uint32_t i = cursor.interval;
  const float t0 = track.times[i], dt = track.times[i + 1] - t0;
  const float s = (time - t0) / dt;
  switch (track.interpolation) {
    case LIVE_INTERPOLATION_STEP:
      return normalized(load_quat(track.values + 4 * i));
    case LIVE_INTERPOLATION_CUBIC_SPLINE: {
      float q[4];
      Hermite<4>::run(track.values + 12 * i, track.values + 12 * (i + 1), s, dt, q);
      return normalized(load_quat(q));
    }
    default: {
      const glm::quat a = load_quat(track.values + 4 * i);
      if (moved) {
        const glm::quat b = load_quat(track.values + 4 * (i + 1));
        cursor.end_aligned = glm::dot(a, b) < 0.0f ? -b : b;
        cursor.angle = half_angle(a, cursor.end_aligned);
      }
      return weighted(a, cursor.end_aligned, cursor.angle, s);
    }
  }
}

glm::vec3 sample_translation(const live_track_view& track, float time, TrackCursor& cursor) {
  const uint32_t n = track.key_count;
  if (n == 0) return glm::vec3(0.0f);
  if (n == 1 || !(time > track.times[0])) return first_translation(track);
  if (time >= track.times[n - 1]) return last_translation(track);
  locate(track, time, cursor);
  const uint32_t i = cursor.interval;
  const float t0 = track.times[i], dt = track.times[i + 1] - t0;
  const float s = (time - t0) / dt;
  switch (track.interpolation) {
    case LIVE_INTERPOLATION_STEP:
      return load_vec3(track.values + 3 * i);
    case LIVE_INTERPOLATION_CUBIC_SPLINE: {
      float v[3];
      Hermite<3>::run(track.values + 9 * i, track.values + 9 * (i + 1), s, dt, v);
      return load_vec3(v);
    }
    default: {
      const glm::vec3 a = load_vec3(track.values + 3 * i), b = load_vec3(track.values + 3 * i + 3);
      return a + (b - a) * s;
    }
  }
}

float heading_yaw(const glm::vec3& travel, float heading) {
  const float length = std::sqrt(travel.x * travel.x + travel.z * travel.z);
  const float travel_angle = length > 1e-6f ? std::atan2(travel.x, travel.z) : 0.0f;
  return heading - travel_angle;
}

struct IntervalTable {
  uint32_t lanes = 0, rows = 0;
  // The keys by component, [row][component][lane] with the components a.x, a.y, a.z, a.w, b.x,
  // b.y, b.z, b.w: the sampling loop reads four lanes of a component with one load, instead of
  // four quaternions it would have to shuffle apart (a fifth of the sampling).
  std::vector<float> keys;
  std::vector<float> angle, scale;
  // What it was made from, so that a table is shared only by groups of the very same keys (a
  // hash alone could collide): the key times, then each lane's values.
  uint64_t hash = 0;
  std::vector<float> times, values;
};

namespace {

// FNV-1a over the floats' bits: only the cache's first test, the contents decide.
uint64_t hash_floats(uint64_t h, const float* v, size_t count) {
  for (size_t i = 0; i < count; ++i) {
    uint32_t bits;
    std::memcpy(&bits, v + i, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

// The process-wide cache of the shared tables. It holds them weakly: a table lives as long as a
// player uses it, and a clip that is unloaded leaves nothing behind once its tasks are gone.
struct TableCache {
  std::mutex mutex;
  std::vector<std::weak_ptr<const IntervalTable>> tables;
};

TableCache& table_cache() {
  static TableCache cache;
  return cache;
}

// The rows by the arithmetic of ClipPlayer::refresh_group()'s reload (load, align, normalise when
// a key is not unit, scale), so that the shared table and the reload give the same floats.
std::shared_ptr<IntervalTable> make_table(const float* times, uint32_t key_count,
                                          const float* const* values, uint32_t lanes, bool unit) {
  auto table = std::make_shared<IntervalTable>();
  table->lanes = lanes;
  table->rows = key_count + 1;
  const size_t size = static_cast<size_t>(table->rows) * lanes;
  table->keys.resize(8 * size);
  table->angle.resize(size);
  table->scale.resize(size);
  std::vector<LaneKey> a(lanes), b(lanes);
  for (uint32_t r = 0; r < table->rows; ++r) {
    const uint32_t k0 = r == 0 ? 0 : (r == key_count ? key_count - 1 : r - 1);
    const uint32_t k1 = r == 0 ? 0 : (r == key_count ? key_count - 1 : r);
    float* angle = table->angle.data() + static_cast<size_t>(r) * lanes;
    for (uint32_t j = 0; j < lanes; ++j) {
      std::memcpy(&a[j], values[j] + 4 * k0, sizeof(LaneKey));
      std::memcpy(&b[j], values[j] + 4 * k1, sizeof(LaneKey));
    }
    align_lanes(a.data(), b.data(), angle, lanes);
    if (!unit) normalize_keys(a.data(), b.data(), lanes);
    key_scales(angle, table->scale.data() + static_cast<size_t>(r) * lanes, lanes);
    float* keys = table->keys.data() + 8 * static_cast<size_t>(r) * lanes;
    for (uint32_t j = 0; j < lanes; ++j) {
      const float row[8] = {a[j].x, a[j].y, a[j].z, a[j].w, b[j].x, b[j].y, b[j].z, b[j].w};
      for (int c = 0; c < 8; ++c)
        keys[c * lanes + j] = row[c];
    }
  }
  table->times.assign(times, times + key_count);
  table->values.reserve(static_cast<size_t>(lanes) * 4 * key_count);
  for (uint32_t j = 0; j < lanes; ++j)
    table->values.insert(table->values.end(), values[j], values[j] + 4 * key_count);
  return table;
}

bool made_from(const IntervalTable& table, const float* times, uint32_t key_count,
               const float* const* values, uint32_t lanes) {
  if (table.lanes != lanes || table.times.size() != key_count) return false;
  if (std::memcmp(table.times.data(), times, sizeof(float) * key_count) != 0) return false;
  for (uint32_t j = 0; j < lanes; ++j) {
    const float* stored = table.values.data() + static_cast<size_t>(j) * 4 * key_count;
    if (std::memcmp(stored, values[j], sizeof(float) * 4 * key_count) != 0) return false;
  }
  return true;
}

// The table of these keys: one already made for the same keys, else a new one.
std::shared_ptr<const IntervalTable> shared_table(const float* times, uint32_t key_count,
                                                  const float* const* values, uint32_t lanes,
                                                  bool unit) {
  uint64_t hash = hash_floats(14695981039346656037ull, times, key_count);
  for (uint32_t j = 0; j < lanes; ++j)
    hash = hash_floats(hash, values[j], 4 * static_cast<size_t>(key_count));
  TableCache& cache = table_cache();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  std::erase_if(cache.tables, [](const auto& weak) { return weak.expired(); });
  for (const auto& weak : cache.tables) {
    std::shared_ptr<const IntervalTable> table = weak.lock();
    if (table != nullptr && table->hash == hash &&
        made_from(*table, times, key_count, values, lanes))
      return table;
  }
  std::shared_ptr<IntervalTable> table = make_table(times, key_count, values, lanes, unit);
  table->hash = hash;
  cache.tables.push_back(table);
  return table;
}

}  // namespace

size_t ClipPlayer::shared_table_count() {
  TableCache& cache = table_cache();
  const std::lock_guard<std::mutex> lock(cache.mutex);
  std::erase_if(cache.tables, [](const auto& weak) { return weak.expired(); });
  return cache.tables.size();
}

uint32_t ClipPlayer::shared_group_count() const {
  uint32_t count = 0;
  for (const Group& group : lanes_.groups)
    count += group.table != nullptr;
  return count;
}

ClipPlayer::ClipPlayer(const PlayerSettings& settings)
    : bone_count_(settings.bone_count),
      cyclic_(settings.cyclic),
      speed_(settings.speed),
      base_(settings.offset) {
  const live_clip_view& clip = *settings.clip;
  const live_skeleton& skeleton = *settings.skeleton;
  start_ = clip.start_time;
  end_ = clip.end_time;

  std::vector<const live_track_view*> rotation_of(skeleton.bone_count, nullptr);
  std::set<std::string> reported;
  uint32_t most_keys = 0;
  const live_track_view* densest = nullptr;
  for (uint32_t t = 0; t < clip.track_count; ++t) {
    const live_track_view& track = clip.tracks[t];
    if (track.bone == LIVE_NO_BONE || track.bone >= skeleton.bone_count) {
      const std::string name = track.bone_name != nullptr ? track.bone_name : "(unnamed)";
      if (reported.insert(name).second) unmatched_.push_back(name);
      continue;
    }
    if (track.key_count > most_keys) {
      most_keys = track.key_count;
      densest = &track;
    }
    // A second track on the same bone and target is ignored: the first one wins.
    if (track.target == LIVE_TRACK_ROTATION && rotation_of[track.bone] == nullptr)
      rotation_of[track.bone] = &track;
    if (track.target == LIVE_TRACK_TRANSLATION && track.bone == 0 && root_track_ == nullptr)
      root_track_ = &track;
  }

  bindings_.resize(bone_count_);
  drives_root_ = bone_count_ > 0 && settings.bones[0] == 0;
  for (uint32_t i = 0; i < bone_count_; ++i) {
    const uint32_t bone = settings.bones[i];
    Binding& binding = bindings_[i];
    if (bone < skeleton.bone_count) {
      const live_quat& rest = skeleton.rest_rotations[bone];
      binding.rest = normalized(glm::quat(rest.w, rest.x, rest.y, rest.z));
      binding.track = rotation_of[bone];
    }
    if (binding.track != nullptr) {
      binding.first = first_rotation(*binding.track);
      binding.last = last_rotation(*binding.track);
    }
  }
  scratch_.resize(bone_count_);

  // The batch: every LINEAR rotation track of two keys or more (fewer is a constant), grouped
  // by key times, each group's lanes together.
  std::vector<std::vector<uint32_t>> grouped;  // bindings, per group
  std::vector<const live_track_view*> group_tracks;
  size_t batched = 0;
  for (uint32_t i = 0; i < bone_count_; ++i) {
    Binding& binding = bindings_[i];
    const live_track_view* track = binding.track;
    binding.batched = track != nullptr && track->interpolation == LIVE_INTERPOLATION_LINEAR &&
                      track->key_count >= 2;
    if (!binding.batched) {
      unbatched_.push_back(i);
      continue;
    }
    ++batched;
    size_t g = 0;
    for (; g < group_tracks.size(); ++g) {
      const live_track_view& other = *group_tracks[g];
      if (other.key_count == track->key_count &&
          std::equal(track->times, track->times + track->key_count, other.times))
        break;
    }
    if (g == group_tracks.size()) {
      group_tracks.push_back(track);
      grouped.emplace_back();
    }
    grouped[g].push_back(i);
  }
  lanes_.resize(batched);
  scattered_.resize(batched);
  uint32_t lane = 0;
  for (size_t g = 0; g < grouped.size(); ++g) {
    Group group;
    group.begin = lane;
    group.track = group_tracks[g];
    group.unit_keys = true;
    for (uint32_t i : grouped[g]) {
      group.unit_keys = group.unit_keys && unit_keys(*bindings_[i].track);
      lanes_.binding[lane] = i;
      lanes_.values[lane] = bindings_[i].track->values;
      ++lane;
    }
    group.end = lane;
    const uint32_t count = group.end - group.begin;
    const uint32_t key_count = group.track->key_count;
    if (settings.share_tables && static_cast<size_t>(key_count + 1) * count <= kSharedTableLimit) {
      group.table = shared_table(group.track->times, key_count, lanes_.values.data() + group.begin,
                                 count, group.unit_keys);
    }
    const size_t table = static_cast<size_t>(key_count - 1) * count;
    if (group.table == nullptr && lanes_.angles.size() + table <= kAngleTableLimit) {
      group.angles = static_cast<uint32_t>(lanes_.angles.size());
      lanes_.angles.resize(lanes_.angles.size() + table);
    }
    const uint32_t first = lanes_.binding[group.begin];
    if (lanes_.binding[group.end - 1] - first == group.end - 1 - group.begin)
      group.first_binding = first;  // bindings ascend, so they are consecutive
    lanes_.groups.push_back(group);
  }

  // The groups' interval angles, by the same arithmetic as refresh_group() would use, the
  // sign telling whether the end key is negated.
  for (const Group& group : lanes_.groups) {
    if (group.angles == UINT32_MAX) continue;
    const uint32_t count = group.end - group.begin;
    for (uint32_t k = 0; k + 1 < group.track->key_count; ++k) {
      load_keys(group, k, k + 1);
      float* row = lanes_.angles.data() + group.angles + k * count;
      align_lanes(lanes_.a.data() + group.begin, lanes_.b.data() + group.begin, row, count);
      for (uint32_t j = 0; j < count; ++j) {
        const Key& b = lanes_.b[group.begin + j];
        const float* raw = lanes_.values[group.begin + j] + 4 * (k + 1);
        // b differs from the stored key exactly when align_lanes() negated it (a zero key
        // aside, which is the same negated or not).
        const bool negated = b.x != raw[0] || b.y != raw[1] || b.z != raw[2] || b.w != raw[3];
        row[j] = negated ? -row[j] : row[j];
      }
    }
  }

  // One frame interval: the clip's rate, else the spacing of its densest track.
  if (clip.frame_rate > 0.0f) {
    h_ = 1.0f / clip.frame_rate;
  } else if (densest != nullptr && most_keys >= 2) {
    h_ = (densest->times[most_keys - 1] - densest->times[0]) / static_cast<float>(most_keys - 1);
  }
  const float span = end_ - start_;
  if (!(span > 0.0f) || !(h_ > 0.0f)) cyclic_ = false;  // nothing to loop over

  // Whether the last pose repeats the first (see the header): over every bound rotation track.
  float gap = 0.0f, last_step = 0.0f;
  for (const live_track_view* track : rotation_of) {
    if (track == nullptr || track->key_count < 2) continue;
    gap = std::max(gap, angle_between(first_rotation(*track), last_rotation(*track)));
    const glm::quat before_last =
        normalized(load_quat(track->values + 4 * value_tuple(*track, track->key_count - 2)));
    last_step = std::max(last_step, angle_between(before_last, last_rotation(*track)));
  }
  closed_ = gap <= kTinyAngle || gap <= 0.5f * last_step;
  period_ = closed_ ? span : static_cast<double>(span) + h_;

  if (root_track_ != nullptr) {
    root_first_ = first_translation(*root_track_);
    root_last_ = last_translation(*root_track_);
    displacement_ = root_last_ - root_first_;
    displacement_.y = 0.0f;
    // An open cycle also travels during its closing interval, at the clip's mean speed.
    if (cyclic_ && !closed_) displacement_ *= static_cast<float>(period_ / span);
  }

  if (h_ > 0.0f && span > 0.0f) {
    const uint32_t steps = static_cast<uint32_t>(std::lround(span / h_));
    frame_count_ = cyclic_ && closed_ ? std::max(steps, 1u) : steps + 1;
  }
}

Phase ClipPlayer::phase(double clip_time) const {
  Phase p;
  if (!cyclic_) {
    // Clamped so that the cast to float stays meaningful for any task length.
    p.time = static_cast<float>(
        std::clamp(clip_time, static_cast<double>(start_) - 1.0, static_cast<double>(end_) + 1.0));
    return p;
  }
  const double from_start = clip_time - start_;
  double cycle = std::floor(from_start / period_);
  double within = from_start - cycle * period_;
  if (within >= period_) {  // rounding at a cycle boundary
    within -= period_;
    cycle += 1.0;
  } else if (within < 0.0) {
    within = 0.0;
  }
  p.cycle = cycle;
  const double span = static_cast<double>(end_) - start_;
  if (within <= span) {
    p.time = static_cast<float>(start_ + within);
  } else {
    p.time = end_;
    p.closing = static_cast<float>((within - span) / h_);
  }
  return p;
}

void ClipPlayer::Lanes::resize(size_t count) {
  binding.resize(count);
  values.resize(count);
  a.assign(count, Key{0.0f, 0.0f, 0.0f, 1.0f});
  b.assign(count, Key{0.0f, 0.0f, 0.0f, 1.0f});
  angle.assign(count, 0.0f);
  scale.assign(count, 1.0f);
}

void ClipPlayer::place_group(Group& group, float time, uint32_t& k0, uint32_t& k1) {
  const live_track_view& track = *group.track;
  const float* times = track.times;
  const uint32_t n = track.key_count;
  constexpr float kInfinity = HUGE_VALF;
  // The same cases as sample_rotation(): the first key up to and at its time, the last from its
  // time on, else the interval holding the time.
  if (!(time > times[0])) {
    k0 = k1 = 0;
    group.lo = -kInfinity;
    group.hi = std::nextafter(times[0], kInfinity);
    group.t0 = group.inverse_dt = 0.0f;
  } else if (time >= times[n - 1]) {
    k0 = k1 = n - 1;
    group.lo = times[n - 1];
    group.hi = kInfinity;
    group.t0 = group.inverse_dt = 0.0f;
  } else {
    locate(track, time, group.cursor);
    k0 = group.cursor.interval;
    k1 = k0 + 1;
    group.t0 = times[k0];
    group.inverse_dt = 1.0f / (times[k1] - times[k0]);
    group.lo = k0 == 0 ? std::nextafter(times[0], kInfinity) : times[k0];
    group.hi = times[k1];
  }
}

void ClipPlayer::refresh_group(Group& group, float time) {
  uint32_t k0 = 0, k1 = 0;
  place_group(group, time, k0, k1);
  if (group.table != nullptr) {
    // The table's rows: the first key, the intervals, the last key (see IntervalTable).
    group.row = k1 == k0 + 1 ? k1 : (k0 == 0 ? 0 : group.track->key_count);
    return;
  }
  load_keys(group, k0, k1);
  const uint32_t begin = group.begin, count = group.end - group.begin;
  if (group.angles != UINT32_MAX && k1 == k0 + 1) {
    apply_angles(lanes_.angles.data() + group.angles + k0 * count, lanes_.b.data() + begin,
                 lanes_.angle.data() + begin, count);
  } else {
    align_lanes(lanes_.a.data() + begin, lanes_.b.data() + begin, lanes_.angle.data() + begin,
                count);
  }
  if (!group.unit_keys) normalize_keys(lanes_.a.data() + begin, lanes_.b.data() + begin, count);
  key_scales(lanes_.angle.data() + begin, lanes_.scale.data() + begin, count);
}

void ClipPlayer::load_keys(const Group& group, uint32_t k0, uint32_t k1) {
  Key* a = lanes_.a.data();
  Key* b = lanes_.b.data();
  const float* const* values = lanes_.values.data();
  for (uint32_t j = group.begin; j < group.end; ++j) {
    std::memcpy(&a[j], values[j] + 4 * k0, sizeof(Key));
    std::memcpy(&b[j], values[j] + 4 * k1, sizeof(Key));
  }
}

template <class Quat>
void ClipPlayer::sample_lanes(float time, Quat* rotations) {
  for (Group& group : lanes_.groups) {
    // Written so that a NaN time reloads (and clamps to the first key) like sample_rotation().
    if (!(group.lo <= time && time < group.hi)) refresh_group(group, time);
    const uint32_t begin = group.begin, count = group.end - group.begin;
    const float s = (time - group.t0) * group.inverse_dt;
    if (group.table != nullptr) {
      const size_t row = static_cast<size_t>(group.row) * count;
      const float* keys = group.table->keys.data() + 8 * row;
      const float* angle = group.table->angle.data() + row;
      const float* scale = group.table->scale.data() + row;
      if (group.first_binding != UINT32_MAX) {
        slerp_components(keys, count, angle, scale, s, rotations + group.first_binding, count);
        continue;
      }
      slerp_components(keys, count, angle, scale, s, scattered_.data(), count);
    } else {
      const Key* a = lanes_.a.data() + begin;
      const Key* b = lanes_.b.data() + begin;
      const float* angle = lanes_.angle.data() + begin;
      const float* scale = lanes_.scale.data() + begin;
      if (group.first_binding != UINT32_MAX) {
        slerp_lanes(a, b, angle, scale, s, rotations + group.first_binding, count);
        continue;
      }
      slerp_lanes(a, b, angle, scale, s, scattered_.data(), count);
    }
    for (uint32_t j = begin; j < group.end; ++j)
      assign(rotations[lanes_.binding[j]], scattered_[j - begin]);
  }
}

template <class Quat>
void ClipPlayer::sample_into(double clip_time, Quat* rotations) {
  const Phase p = phase(clip_time);
  if (p.closing >= 0.0f) {
    if constexpr (std::is_same_v<Quat, glm::quat>) {
      sample_per_bone(clip_time, rotations);
    } else {
      sample_per_bone(clip_time, scratch_.data());
      for (uint32_t i = 0; i < bone_count_; ++i)
        assign(rotations[i], scratch_[i]);
    }
    return;
  }
  for (uint32_t i : unbatched_) {
    Binding& binding = bindings_[i];
    assign(rotations[i], binding.track == nullptr
                             ? binding.rest
                             : sample_rotation(*binding.track, p.time, binding.cursor));
  }
  sample_lanes(p.time, rotations);
}

void ClipPlayer::sample(double clip_time, glm::quat* rotations) {
  sample_into(clip_time, rotations);
}

void ClipPlayer::sample(double clip_time, live_quat* rotations) {
  sample_into(clip_time, rotations);
}

void ClipPlayer::sample_per_bone(double clip_time, glm::quat* rotations) {
  const Phase p = phase(clip_time);
  for (uint32_t i = 0; i < bone_count_; ++i) {
    Binding& binding = bindings_[i];
    if (binding.track == nullptr) {
      rotations[i] = binding.rest;
    } else if (p.closing >= 0.0f) {
      rotations[i] = slerp(binding.last, binding.first, p.closing);
    } else {
      rotations[i] = sample_rotation(*binding.track, p.time, binding.cursor);
    }
  }
}

glm::vec3 ClipPlayer::root_position(double clip_time) {
  if (root_track_ == nullptr) return glm::vec3(0.0f);
  const Phase p = phase(clip_time);
  if (!cyclic_) return sample_translation(*root_track_, p.time, root_cursor_);
  const glm::vec3 within = p.closing >= 0.0f
                               ? root_last_ + (root_first_ + displacement_ - root_last_) * p.closing
                               : sample_translation(*root_track_, p.time, root_cursor_);
  return within + static_cast<float>(p.cycle) * displacement_;
}

glm::vec3 ClipPlayer::periodic_root_position(double clip_time) {
  if (root_track_ == nullptr || !cyclic_) return root_position(clip_time);
  const Phase p = phase(clip_time);
  const glm::vec3 within = p.closing >= 0.0f
                               ? root_last_ + (root_first_ + displacement_ - root_last_) * p.closing
                               : sample_translation(*root_track_, p.time, root_cursor_);
  const double into_cycle = p.closing >= 0.0f
                                ? static_cast<double>(end_) - start_ + double(p.closing) * h_
                                : static_cast<double>(p.time) - start_;
  return within - static_cast<float>(into_cycle / period_) * displacement_;
}

uint32_t ClipPlayer::closest_frame(const glm::quat* pose, const glm::quat& root_yaw, double* time,
                                   bool keep_pose_heading) {
  uint32_t best = 0;
  double best_distance = HUGE_VAL;
  const float pose_heading = drives_root_ ? yaw_of(pose[0]) : 0.0f;
  for (uint32_t f = 0; f < frame_count_; ++f) {
    sample(frame_time(f), scratch_.data());
    double distance = 0.0;
    for (uint32_t i = 0; i < bone_count_; ++i) {
      // Bone 0 comes first when the task drives it (bones ascend).
      glm::quat q = scratch_[i];
      if (i == 0 && drives_root_)
        q = keep_pose_heading ? with_yaw(scratch_[0], pose_heading) : root_yaw * scratch_[0];
      const double angle = angle_between(pose[i], q);
      distance += angle * angle;
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = f;
    }
  }
  if (time != nullptr) *time = frame_time(best);
  return best;
}

}  // namespace live::playback
