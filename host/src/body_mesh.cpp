#include "live/host/body_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace live {

namespace {

// The field's value far from every part: outside, and far enough that a smooth minimum with any
// part's distance is that distance.
constexpr float kFar = 1.0f;
// A grid bigger than this is a mistake in the settings (a cell far too small for the figure).
constexpr uint64_t kMaxNodes = uint64_t{64} << 20;

// The polynomial smooth minimum: min(a, b) where they differ by more than k, rounded below it
// where they are close, by at most k / 4.
float smooth_min(float a, float b, float k) {
  if (k <= 0.0f) return std::min(a, b);
  const float h = std::max(k - std::fabs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}

struct Box {
  glm::vec3 low{1e30f}, high{-1e30f};
  void add(glm::vec3 point, float radius) {
    low = glm::min(low, point - glm::vec3(radius));
    high = glm::max(high, point + glm::vec3(radius));
  }
  bool contains(glm::vec3 p) const {
    return p.x >= low.x && p.y >= low.y && p.z >= low.z && p.x <= high.x && p.y <= high.y &&
           p.z <= high.z;
  }
};

// A part ready to be evaluated: its frame, its shape's constants and the box outside which it
// cannot change the field.
struct Part {
  uint32_t bone = 0;
  BodyPartSettings::Shape shape = BodyPartSettings::Shape::round_cone;
  // round cone, in its frame: `origin` at y = 0, the axis along y, `u` and `v` across.
  glm::vec3 origin{0.0f}, axis{0.0f, 1.0f, 0.0f}, u{1.0f, 0.0f, 0.0f}, v{0.0f, 0.0f, 1.0f};
  float length = 0.0f, r1 = 0.0f, r2 = 0.0f;
  float inverse_width = 1.0f, inverse_depth = 1.0f;
  float scale = 1.0f;       // the smallest of width, depth and 1: distances stay lower bounds
  float slope = 0.0f;       // (r1 - r2) / length: the cone side's normal is (sqrt(1-s²), s)
  float side_cos = 1.0f;    // sqrt(1 - slope²)
  bool one_sphere = false;  // one sphere holds the other: no cone between them
  // rounded box
  glm::vec3 center{0.0f}, inner_half{0.0f};
  float rounding = 0.0f;
  float blend = 0.0f;  // of the smooth minimum with the parts before it
  Box box;             // the part's extent grown by the reach of the smooth minimum

  float distance(glm::vec3 p) const {
    if (shape == BodyPartSettings::Shape::rounded_box) {
      const glm::vec3 q = glm::abs(p - center) - inner_half;
      const float outside = glm::length(glm::max(q, glm::vec3(0.0f)));
      const float inside = std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f);
      return outside + inside - rounding;
    }
    const glm::vec3 d = p - origin;
    const float y = glm::dot(d, axis);
    const float x = glm::dot(d, u) * inverse_width;
    const float z = glm::dot(d, v) * inverse_depth;
    const float q = std::sqrt(x * x + z * z);
    float distance = 0.0f;
    if (one_sphere) {
      distance = std::min(std::sqrt(q * q + y * y) - r1,
                          std::sqrt(q * q + (y - length) * (y - length)) - r2);
    } else {
      // Along the cone's side, from where it touches the first sphere (0) to the second.
      const float along = -slope * q + side_cos * y;
      if (along < 0.0f) {
        distance = std::sqrt(q * q + y * y) - r1;
      } else if (along > length * side_cos) {
        distance = std::sqrt(q * q + (y - length) * (y - length)) - r2;
      } else {
        distance = q * side_cos + y * slope - r1;
      }
    }
    return distance * scale;
  }
};

Error fail(const std::string& where, const std::string& what) {
  return Error{where + ": " + what, where};
}

bool finite(glm::vec3 v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Result<Part> prepare(const BodyPartSettings& settings, const std::string& where,
                     const Skeleton& skeleton, float blend, float cell) {
  Part part;
  if (!(settings.blend <= 1.0f)) return fail(where + ".blend", "expected at most 1 m");
  part.blend = settings.blend < 0.0f ? blend : settings.blend;
  // Beyond the part's surface the field still changes for its blend, and the grid needs a cell
  // of margin on each side for the surface to close.
  const float reach = part.blend + 2.0f * cell;
  const auto bone = skeleton.find_bone(settings.bone);
  if (!bone)
    return fail(where + ".bone",
                "expected a bone of the skeleton, found \"" + settings.bone + "\"");
  part.bone = *bone;
  part.shape = settings.shape;
  if (settings.shape == BodyPartSettings::Shape::rounded_box) {
    if (!finite(settings.center)) return fail(where + ".center", "expected a finite point");
    const glm::vec3 half = settings.half_size;
    if (!finite(half) || !(std::min(half.x, std::min(half.y, half.z)) > 0.0f))
      return fail(where + ".half_size", "expected three sizes above 0");
    const float smallest = std::min(half.x, std::min(half.y, half.z));
    if (!(settings.rounding >= 0.0f && settings.rounding <= smallest))
      return fail(where + ".rounding", "expected from 0 to the smallest half size");
    part.center = settings.center;
    part.rounding = settings.rounding;
    part.inner_half = half - glm::vec3(settings.rounding);
    part.box.add(settings.center - half, reach);
    part.box.add(settings.center + half, reach);
    return part;
  }
  if (!finite(settings.from)) return fail(where + ".from", "expected a finite point");
  if (!finite(settings.to)) return fail(where + ".to", "expected a finite point");
  if (!(settings.radius_from > 0.0f && settings.radius_from < 10.0f))
    return fail(where + ".radius_from", "expected a radius above 0 m");
  if (!(settings.radius_to > 0.0f && settings.radius_to < 10.0f))
    return fail(where + ".radius_to", "expected a radius above 0 m");
  if (!(settings.width > 0.0f && settings.width < 100.0f))
    return fail(where + ".width", "expected a factor above 0");
  if (!(settings.depth > 0.0f && settings.depth < 100.0f))
    return fail(where + ".depth", "expected a factor above 0");
  part.origin = settings.from;
  part.r1 = settings.radius_from;
  part.r2 = settings.radius_to;
  const glm::vec3 axis = settings.to - settings.from;
  part.length = glm::length(axis);
  part.axis = part.length > 1e-6f ? axis / part.length : glm::vec3(0.0f, 1.0f, 0.0f);
  glm::vec3 side = settings.side - glm::dot(settings.side, part.axis) * part.axis;
  if (!finite(side) || glm::length(side) < 1e-4f) {
    // Any direction across the axis will do for a round section; an elliptic one needs a side.
    if (settings.width != settings.depth)
      return fail(where + ".side", "expected a direction across the part's axis");
    side = std::fabs(part.axis.x) < 0.9f ? glm::cross(part.axis, glm::vec3(1, 0, 0))
                                         : glm::cross(part.axis, glm::vec3(0, 1, 0));
  }
  part.u = glm::normalize(side);
  part.v = glm::cross(part.axis, part.u);
  part.inverse_width = 1.0f / settings.width;
  part.inverse_depth = 1.0f / settings.depth;
  part.scale = std::min(1.0f, std::min(settings.width, settings.depth));
  part.one_sphere = part.length <= std::fabs(part.r1 - part.r2) + 1e-6f;
  if (!part.one_sphere) {
    part.slope = (part.r1 - part.r2) / part.length;
    part.side_cos = std::sqrt(std::max(0.0f, 1.0f - part.slope * part.slope));
  }
  // The section's widest reach, and the reach grown where the distance is a loose lower bound
  // (an elliptic section), so that the box never cuts what the smooth minimum still sees.
  const float widest = std::max(1.0f, std::max(settings.width, settings.depth));
  const float grown = reach * widest / part.scale;
  part.box.add(settings.from, part.r1 * widest + grown);
  part.box.add(settings.to, part.r2 * widest + grown);
  return part;
}

// The distance field of all parts, merged. Parts are taken in order, each only inside its box:
// the grid is filled the same way, so that the field between nodes agrees with it.
struct Field {
  std::vector<Part> parts;

  float operator()(glm::vec3 p) const {
    float value = kFar;
    for (const Part& part : parts)
      if (part.box.contains(p)) value = smooth_min(value, part.distance(p), part.blend);
    return value;
  }

  // The parts whose boxes reach within `margin` of p: the field anywhere that near p is the
  // field of these alone, in the same order, so it is the same number computed with fewer
  // box tests.
  std::vector<const Part*> near(glm::vec3 p, float margin) const {
    std::vector<const Part*> found;
    for (const Part& part : parts) {
      Box grown = part.box;
      grown.low -= glm::vec3(margin);
      grown.high += glm::vec3(margin);
      if (grown.contains(p)) found.push_back(&part);
    }
    return found;
  }

  float at(glm::vec3 p, const std::vector<const Part*>& near) const {
    float value = kFar;
    for (const Part* part : near)
      if (part->box.contains(p)) value = smooth_min(value, part->distance(p), part->blend);
    return value;
  }

  glm::vec3 gradient(glm::vec3 p, float step, const std::vector<const Part*>& near) const {
    const glm::vec3 dx(step, 0.0f, 0.0f), dy(0.0f, step, 0.0f), dz(0.0f, 0.0f, step);
    return glm::vec3(at(p + dx, near) - at(p - dx, near), at(p + dy, near) - at(p - dy, near),
                     at(p + dz, near) - at(p - dz, near)) /
           (2.0f * step);
  }
};

// The grid the surface is found on, walked one layer of cells at a time: two slabs of node
// values and two layers of cell vertices are all it holds, a few hundred kilobytes for a
// figure two metres wide, where the whole grid would be megabytes to clear and fill.
class SurfaceNets {
 public:
  SurfaceNets(const Field& field, glm::vec3 origin, float cell, int nx, int ny, int nz)
      : field_(field),
        origin_(origin),
        cell_(cell),
        far_cell_(2.0f * cell),
        nx_(nx),
        ny_(ny),
        nz_(nz) {
    const size_t nodes = static_cast<size_t>(nx) * ny;
    for (auto& slab : slabs_)
      slab.resize(nodes);
    for (auto& layer : layers_)
      layer.resize(static_cast<size_t>(nx - 1) * (ny - 1));
  }

  void run(Mesh& mesh) {
    fill_slab(0, slabs_[0]);
    for (int k = 0; k + 1 < nz_; ++k) {
      fill_slab(k + 1, slabs_[(k + 1) % 2]);
      place_vertices(k, mesh);
      join_cells(k, mesh);
    }
  }

 private:
  glm::vec3 position(int i, int j, int k) const {
    return origin_ +
           cell_ * glm::vec3(static_cast<float>(i), static_cast<float>(j), static_cast<float>(k));
  }
  float value(int i, int j, int k) const {
    return slabs_[k % 2][static_cast<size_t>(j) * nx_ + static_cast<size_t>(i)];
  }
  int32_t& vertex(int i, int j, int k) {
    return layers_[k % 2][static_cast<size_t>(j) * (nx_ - 1) + static_cast<size_t>(i)];
  }

  // The field at the nodes of slab k: each part in order, only at the nodes inside its box, as
  // Field evaluates it anywhere.
  void fill_slab(int k, std::vector<float>& slab) const {
    std::fill(slab.begin(), slab.end(), kFar);
    const float z = position(0, 0, k).z;
    for (const Part& part : field_.parts) {
      if (z < part.box.low.z || z > part.box.high.z) continue;
      const glm::vec3 low = (part.box.low - origin_) / cell_;
      const glm::vec3 high = (part.box.high - origin_) / cell_;
      const int i0 = std::max(0, static_cast<int>(std::floor(low.x)));
      const int j0 = std::max(0, static_cast<int>(std::floor(low.y)));
      const int i1 = std::min(nx_ - 1, static_cast<int>(std::ceil(high.x)));
      const int j1 = std::min(ny_ - 1, static_cast<int>(std::ceil(high.y)));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const glm::vec3 p = position(i, j, k);
          if (!part.box.contains(p)) continue;
          float& value = slab[static_cast<size_t>(j) * nx_ + static_cast<size_t>(i)];
          value = smooth_min(value, part.distance(p), part.blend);
        }
    }
  }

  // A vertex in every cell of layer k whose corners are not all on one side, at the mean of the
  // points where the surface crosses its edges.
  void place_vertices(int k, Mesh& mesh) {
    static constexpr std::array<std::pair<int, int>, 12> kEdges = {{{0, 1},
                                                                    {2, 3},
                                                                    {4, 5},
                                                                    {6, 7},
                                                                    {0, 2},
                                                                    {1, 3},
                                                                    {4, 6},
                                                                    {5, 7},
                                                                    {0, 4},
                                                                    {1, 5},
                                                                    {2, 6},
                                                                    {3, 7}}};
    std::array<float, 8> corner{};
    for (int j = 0; j + 1 < ny_; ++j)
      for (int i = 0; i + 1 < nx_; ++i) {
        int32_t& index = vertex(i, j, k);
        index = -1;
        // The field changes by at most the distance moved (its parts' distances do, and so
        // does their smooth minimum): a corner this far out has the whole cell outside.
        if (value(i, j, k) > far_cell_) continue;
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          corner[c] = value(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          inside += corner[c] < 0.0f ? 1 : 0;
        }
        if (inside == 0 || inside == 8) continue;
        glm::vec3 sum(0.0f);
        int crossings = 0;
        for (const auto& [a, b] : kEdges) {
          if ((corner[a] < 0.0f) == (corner[b] < 0.0f)) continue;
          const float t = corner[a] / (corner[a] - corner[b]);
          const glm::vec3 pa(a & 1, (a >> 1) & 1, (a >> 2) & 1);
          const glm::vec3 pb(b & 1, (b >> 1) & 1, (b >> 2) & 1);
          sum += pa + t * (pb - pa);
          ++crossings;
        }
        index = static_cast<int32_t>(mesh.positions.size());
        mesh.positions.push_back(position(i, j, k) + cell_ * (sum / static_cast<float>(crossings)));
      }
  }

  // One quad per grid edge the surface crosses, joining the four cells around the edge, wound
  // counter-clockwise seen from outside (where the field is positive): the +x and +y edges of
  // slab k's nodes (cells of layers k - 1 and k) and the +z edges to slab k + 1 (layer k).
  void join_cells(int k, Mesh& mesh) {
    auto quad = [&](int32_t a, int32_t b, int32_t c, int32_t d, bool outward) {
      if (a < 0 || b < 0 || c < 0 || d < 0) return;
      if (!outward) std::swap(b, d);
      const auto ua = static_cast<uint32_t>(a), ub = static_cast<uint32_t>(b),
                 uc = static_cast<uint32_t>(c), ud = static_cast<uint32_t>(d);
      // Split along the shorter diagonal: fewer thin triangles.
      const float ac = glm::length(mesh.positions[ua] - mesh.positions[uc]);
      const float bd = glm::length(mesh.positions[ub] - mesh.positions[ud]);
      if (ac <= bd)
        mesh.indices.insert(mesh.indices.end(), {ua, ub, uc, ua, uc, ud});
      else
        mesh.indices.insert(mesh.indices.end(), {ua, ub, ud, ub, uc, ud});
    };
    for (int j = 1; j + 1 < ny_; ++j)
      for (int i = 1; i + 1 < nx_; ++i) {
        // As above: nothing within a cell of a node this far out is inside.
        if (value(i, j, k) > far_cell_) continue;
        const bool here = value(i, j, k) < 0.0f;
        // Seen from the edge's positive end, the cells around it go counter-clockwise in the
        // order below (x = y × z, y = z × x, z = x × y); the surface faces that end when this
        // node is inside.
        if (k >= 1 && here != (value(i + 1, j, k) < 0.0f))
          quad(vertex(i, j - 1, k - 1), vertex(i, j, k - 1), vertex(i, j, k), vertex(i, j - 1, k),
               here);
        if (k >= 1 && here != (value(i, j + 1, k) < 0.0f))
          quad(vertex(i - 1, j, k - 1), vertex(i - 1, j, k), vertex(i, j, k), vertex(i, j, k - 1),
               here);
        if (here != (value(i, j, k + 1) < 0.0f))
          quad(vertex(i - 1, j - 1, k), vertex(i, j - 1, k), vertex(i, j, k), vertex(i - 1, j, k),
               here);
      }
  }

  const Field& field_;
  glm::vec3 origin_;
  float cell_;
  float far_cell_;  // a node's value above this: every node a cell's diagonal away is outside
  int nx_, ny_, nz_;
  std::array<std::vector<float>, 2> slabs_;
  std::array<std::vector<int32_t>, 2> layers_;
};

// Each vertex pulled onto the surface (a Newton step along the gradient, at most a cell), and
// the gradient there as its normal.
void settle_vertices(const Field& field, float cell, Mesh& mesh) {
  const float step = 0.25f * cell;
  mesh.normals.resize(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    glm::vec3 p = mesh.positions[v];
    // Every point sampled below is within a cell and a step of where the vertex starts.
    const std::vector<const Part*> near = field.near(p, cell + 2.0f * step);
    // One step: the mean of the crossings is within a fraction of a cell of the surface.
    const glm::vec3 g0 = field.gradient(p, step, near);
    const float g2 = glm::dot(g0, g0);
    if (g2 > 1e-12f) {
      glm::vec3 move = -field.at(p, near) * g0 / g2;
      const float length = glm::length(move);
      if (length > cell) move *= cell / length;
      p += move;
    }
    mesh.positions[v] = p;
    const glm::vec3 g = field.gradient(p, step, near);
    mesh.normals[v] = glm::length(g) > 1e-9f ? glm::normalize(g) : glm::vec3(0.0f, 1.0f, 0.0f);
  }
}

// Per vertex, the nearest part's bone, with its parent and children where their parts are
// nearly as near; at most four bones, weights summing to 1.
void skin_vertices(const Field& field, const Skeleton& skeleton, float reach, Mesh& mesh) {
  const auto parents = skeleton.parents();
  const size_t parts = field.parts.size();
  std::vector<float> distance(parts);
  std::vector<float> bone_weight(skeleton.bone_count(), 0.0f);
  std::vector<uint32_t> touched;
  mesh.joints.resize(mesh.positions.size());
  mesh.weights.resize(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 p = mesh.positions[v];
    size_t nearest = 0;
    for (size_t i = 0; i < parts; ++i) {
      // Outside its box a part is far: its distance only needs to lose to the others.
      distance[i] = field.parts[i].box.contains(p) ? field.parts[i].distance(p) : kFar;
      if (distance[i] < distance[nearest]) nearest = i;
    }
    if (distance[nearest] >= kFar) {
      for (size_t i = 0; i < parts; ++i) {
        distance[i] = field.parts[i].distance(p);
        if (distance[i] < distance[nearest]) nearest = i;
      }
    }
    const uint32_t bone = field.parts[nearest].bone;
    touched.clear();
    for (size_t i = 0; i < parts; ++i) {
      const uint32_t other = field.parts[i].bone;
      const bool neighbour = other == bone || parents[bone] == static_cast<int32_t>(other) ||
                             parents[other] == static_cast<int32_t>(bone);
      if (!neighbour) continue;
      const float gap = (distance[i] - distance[nearest]) / reach;
      const float w = std::exp(-gap * gap);
      if (w < 1e-3f) continue;
      if (bone_weight[other] == 0.0f) touched.push_back(other);
      bone_weight[other] += w;
    }
    // The four heaviest, in a fixed order (heaviest first, then by bone) so that the mesh is the
    // same on every run.
    std::sort(touched.begin(), touched.end(), [&](uint32_t a, uint32_t b) {
      return bone_weight[a] != bone_weight[b] ? bone_weight[a] > bone_weight[b] : a < b;
    });
    const size_t kept = std::min<size_t>(4, touched.size());
    float sum = 0.0f;
    for (size_t n = 0; n < kept; ++n)
      sum += bone_weight[touched[n]];
    glm::u16vec4 joints(0);
    glm::vec4 weights(0.0f);
    for (size_t n = 0; n < kept; ++n) {
      joints[static_cast<int>(n)] = static_cast<uint16_t>(touched[n]);
      weights[static_cast<int>(n)] = bone_weight[touched[n]] / sum;
    }
    mesh.joints[v] = joints;
    mesh.weights[v] = weights;
    for (uint32_t other : touched)
      bone_weight[other] = 0.0f;
  }
}

}  // namespace

Result<Mesh> BodyMeshSettings::create(const Skeleton& skeleton) const {
  if (!(cell >= 0.001f && cell <= 0.5f))
    return fail("cell", "expected a spacing from 0.001 to 0.5 m");
  if (!(blend >= 0.0f && blend <= 1.0f)) return fail("blend", "expected from 0 to 1 m");
  if (!(weight_reach > 0.0f && weight_reach <= 1.0f))
    return fail("weight_reach", "expected above 0 and at most 1 m");
  if (parts.empty()) return fail("parts", "expected at least one part");
  if (skeleton.bone_count() > 65535)
    return fail("skeleton", "has more bones than a mesh's joints can index (65535)");
  Field field;
  Box extent;
  for (size_t p = 0; p < parts.size(); ++p) {
    auto part = prepare(parts[p], "parts[" + std::to_string(p) + "]", skeleton, blend, cell);
    if (!part) return part.error();
    extent.add(part.value().box.low, 0.0f);
    extent.add(part.value().box.high, 0.0f);
    field.parts.push_back(part.value());
  }
  const glm::vec3 origin = extent.low - glm::vec3(cell);
  const glm::vec3 span = (extent.high - extent.low) / cell + glm::vec3(3.0f);
  const uint64_t nodes =
      static_cast<uint64_t>(span.x) * static_cast<uint64_t>(span.y) * static_cast<uint64_t>(span.z);
  if (nodes > kMaxNodes)
    return fail("cell", "makes a grid of " + std::to_string(nodes) + " nodes, more than " +
                            std::to_string(kMaxNodes) + "; expected a larger cell");
  Mesh mesh;
  mesh.name = name;
  mesh.base_color = color;
  mesh.rigid_bone = -1;
  SurfaceNets(field, origin, cell, static_cast<int>(span.x), static_cast<int>(span.y),
              static_cast<int>(span.z))
      .run(mesh);
  if (mesh.indices.empty())
    return fail("parts", "enclose no cell of the grid; expected a larger part or a smaller cell");
  settle_vertices(field, cell, mesh);
  skin_vertices(field, skeleton, weight_reach, mesh);
  return mesh;
}

}  // namespace live
