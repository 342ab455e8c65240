// Point lookups of a wavefront frame over its moved beams (wavefront_point_index.h).
#include "caustica/wavefront_point_index.h"

#include <algorithm>
#include <cmath>
#include <new>

#include <glm/geometric.hpp>

#include "caustic_asset_access.h"
#include "caustica/wavefront_splat.h"

namespace caustica {
namespace {

using Bound = WavefrontPointIndex::Bound;

// A cone bound of half-lines from their origins and directions: the apex at the origins' centroid,
// the radius the farthest origin, the axis their mean direction and the angle the widest (every
// line then stays within `radius` of the cone: x + t w - (apex + t w) = x - apex). Padded for the
// float rounding of the fit and of the test.
// The box: a point of a beam within the reach R is sum b_i x_i + sum s_i w_i (b on the simplex,
// s_i >= 0, the directions within the cone); its projection on the axis bounds sum s_i by
// S = (R + max |x|) / cos(theta), so the point lies in box(x) + box({0} and S w_i), clipped to
// [-R, R]^3. Without a cone (theta >= 90 degrees) the box is the reach's.
template <class Rays>
Bound fitRays(std::size_t count, float reach, Rays&& ray) {
  glm::dvec3 centre(0.0), dirs(0.0);
  for (std::size_t i = 0; i < count; ++i) {
    glm::vec3 x, w;
    ray(i, x, w);
    centre += glm::dvec3(x), dirs += glm::dvec3(w);
  }
  Bound b;
  b.apex = glm::vec3(centre / double(count));
  b.lo = glm::vec3(-reach), b.hi = glm::vec3(reach);
  const double len = glm::length(dirs);
  if (!(len > 1e-3 * double(count))) return b;  // directions spread over the sphere: no cone
  b.axis = glm::vec3(dirs / len);
  float cos_min = 1.0f, radius = 0.0f;
  for (std::size_t i = 0; i < count; ++i) {
    glm::vec3 x, w;
    ray(i, x, w);
    cos_min = std::min(cos_min, glm::dot(w, b.axis) / std::max(glm::length(w), 1e-30f));
    radius = std::max(radius, glm::length(x - b.apex));
  }
  b.cos_theta = cos_min - 1e-5f;
  b.sin_theta = std::sqrt(std::max(0.0f, 1.0f - b.cos_theta * b.cos_theta));
  b.radius = radius * (1.0f + 1e-5f) + 1e-6f * (glm::length(b.apex) + radius);
  if (b.cos_theta > 0.05f) {
    float x_max = 0.0f;
    glm::vec3 xlo(INFINITY), xhi(-INFINITY), wlo(0.0f), whi(0.0f);
    for (std::size_t i = 0; i < count; ++i) {
      glm::vec3 x, w;
      ray(i, x, w);
      xlo = glm::min(xlo, x), xhi = glm::max(xhi, x), wlo = glm::min(wlo, w), whi = glm::max(whi, w);
      x_max = std::max(x_max, glm::length(x));
    }
    const float S = (reach + x_max) / b.cos_theta;
    const float pad = 1e-5f * (reach + x_max + S);
    b.lo = glm::max(xlo + S * wlo - pad, glm::vec3(-reach));
    b.hi = glm::min(xhi + S * whi + pad, glm::vec3(reach));
  }
  return b;
}

// The bound of several bounds: their cones turned onto the mean axis and widened by the turn,
// the apex at the mean apex, the radius grown by each apex's distance.
Bound merge(const WavefrontPointIndex::Node* const* nodes, std::size_t count) {
  Bound b;
  b.lo = glm::vec3(INFINITY), b.hi = glm::vec3(-INFINITY);
  for (std::size_t i = 0; i < count; ++i) b.lo = glm::min(b.lo, nodes[i]->bound.lo), b.hi = glm::max(b.hi, nodes[i]->bound.hi);
  glm::vec3 axes(0.0f), apexes(0.0f);
  for (std::size_t i = 0; i < count; ++i) {
    if (!(nodes[i]->bound.cos_theta > 0.0f)) return b;  // a child has no cone, nor has its parent (the box stays)
    axes += nodes[i]->bound.axis, apexes += nodes[i]->bound.apex;
  }
  const float len = glm::length(axes);
  if (!(len > 1e-3f)) return b;
  b.axis = axes / len;
  b.apex = apexes / float(count);
  float angle = 0.0f, radius = 0.0f;
  for (std::size_t i = 0; i < count; ++i) {
    const Bound& c = nodes[i]->bound;
    angle = std::max(angle, std::acos(std::clamp(glm::dot(b.axis, c.axis), -1.0f, 1.0f)) + std::acos(std::clamp(c.cos_theta, -1.0f, 1.0f)));
    radius = std::max(radius, glm::length(c.apex - b.apex) + c.radius);
  }
  if (!(angle < 1.5607963f)) return Bound{b.apex, b.axis, 0.0f, 0.0f, 1.0f, b.lo, b.hi};  // within 0.01 of pi/2: no cone
  b.cos_theta = std::cos(angle) - 1e-5f;
  b.sin_theta = std::sin(angle);
  b.radius = radius * (1.0f + 1e-5f) + 1e-6f * (glm::length(b.apex) + radius);
  return b;
}

// True when the point of receiver `at` may lie in a beam whose rays the bound holds.
bool mayHold(const Bound& b, const PointReceiver& at) noexcept {
  if (!(at.p.x >= b.lo.x && at.p.y >= b.lo.y && at.p.z >= b.lo.z && at.p.x <= b.hi.x && at.p.y <= b.hi.y && at.p.z <= b.hi.z)) return false;
  if (!(b.cos_theta > 0.0f)) return true;
  // Lit from the front only (PointReceiver::crossing): no direction of the cone has w . n < 0.
  if (glm::dot(b.axis, at.normal) >= b.sin_theta + 1e-5f) return false;
  return distanceToCone(at.p, b.apex, b.axis, b.cos_theta, b.sin_theta) <= b.radius;
}

}  // namespace

bool WavefrontPointIndex::build(Sheet& t, std::uint32_t s, const glm::vec2& a, const format::WavefrontPayload& w, float spacing,
                                float reach) noexcept {
  try {
    t.beams.clear(), t.nodes.clear(), t.children.clear(), t.root = -1, t.built = false;
    const std::uint32_t B = format::waveBlocksPerSide(w.rays);
    std::vector<int> level, next;  // the node of each cell of a level of the quadtree, -1 for none
    // The node over nodes kids[0..n) (n >= 1; a lone child stands for its parent).
    auto parentOf = [&](const int* kids, int n) {
      if (n == 1) return kids[0];
      const Node* c[4];
      for (int k = 0; k < n; ++k) c[k] = &t.nodes[std::size_t(kids[k])];
      Node inner;
      inner.bound = merge(c, std::size_t(n));
      inner.first = std::uint32_t(t.children.size()), inner.count = std::uint32_t(n);
      for (int k = 0; k < n; ++k) t.children.push_back(std::uint32_t(kids[k]));
      t.nodes.push_back(inner);
      return int(t.nodes.size() - 1);
    };
    if (s < std::min(w.sheets, format::kMaxSheets)) {
      // 1. Leaves: each block's beams, split by the quadrant of the block their triangle lies in
      //    (2 x 2 cells, up to 8 beams and their ghosts), each bounded by its own moved rays;
      //    the block a node over its quadrants.
      level.assign(std::size_t(B) * B, -1);
      std::vector<WaveBeam> block;
      for (std::uint32_t by = 0; by < B; ++by)
        for (std::uint32_t bx = 0; bx < B; ++bx) {
          block.clear();
          wavefrontBlockBeams(w, s, bx, by, spacing, a, block);
          if (block.empty()) continue;
          const float half = 0.5f * float(format::kWavefrontBlockEdge);
          auto quadrant = [&](const WaveBeam& b) {
            return (b.grid[0] - float(bx * format::kWavefrontBlockEdge) >= half ? 1 : 0) +
                   (b.grid[1] - float(by * format::kWavefrontBlockEdge) >= half ? 2 : 0);
          };
          int kids[4], n = 0;
          for (int q = 0; q < 4; ++q) {
            const std::size_t first = t.beams.size();
            for (const WaveBeam& b : block)
              if (quadrant(b) == q) t.beams.push_back(b);
            const std::size_t count = t.beams.size() - first;
            if (count == 0) continue;
            Node leaf;
            leaf.leaf = true;
            leaf.first = std::uint32_t(first), leaf.count = std::uint32_t(count);
            leaf.bound = fitRays(3 * count, reach, [&](std::size_t i, glm::vec3& x, glm::vec3& d) {
              const WaveBeam& beam = t.beams[first + i / 3];
              x = beam.x[i % 3], d = beam.w[i % 3];
            });
            kids[n++] = int(t.nodes.size());
            t.nodes.push_back(leaf);
          }
          level[std::size_t(by) * B + bx] = parentOf(kids, n);
        }
      // 2. Up the quadtree, 2 x 2 cells a parent (a lone child stands for its parent).
      for (std::uint32_t side = B; side > 1;) {
        const std::uint32_t half = (side + 1) / 2;
        next.assign(std::size_t(half) * half, -1);
        for (std::uint32_t y = 0; y < half; ++y)
          for (std::uint32_t x = 0; x < half; ++x) {
            int kids[4], n = 0;
            for (std::uint32_t d = 0; d < 4; ++d) {
              const std::uint32_t cx = 2 * x + (d & 1), cy = 2 * y + (d >> 1);
              if (cx < side && cy < side && level[std::size_t(cy) * side + cx] >= 0) kids[n++] = level[std::size_t(cy) * side + cx];
            }
            if (n > 0) next[std::size_t(y) * half + x] = parentOf(kids, n);
          }
        level.swap(next);
        side = half;
      }
      if (!level.empty()) t.root = level[0];
    }
    t.built = true;
    return true;
  } catch (const std::bad_alloc&) {
    t.built = false;
    return false;
  }
}

int WavefrontPointIndex::begin(const CausticAsset& asset, const CausticFrame& frame) noexcept {
  const CausticAsset* before = asset_ != nullptr ? asset_ : pending_asset_;
  asset_ = nullptr, pending_asset_ = nullptr, rebuilt_ = 0, steps_ = 0, trees_built_ = 0;
  if (!asset.hasBeams() || !frame.valid || frame.asset != asset.id()) return -1;
  const std::uint32_t sheets = std::clamp<std::uint32_t>(asset.header().shell_count, 1, format::kMaxSheets);
  if (before != &asset || frame_.asset != frame.asset)
    for (Tree& t : trees_) t.built = false;  // another asset: nothing to keep
  // Each slot's sample at its angle: a tree already built for it, else one to build.
  bool taken[CausticFrame::kMaxSamples] = {};
  bool found[CausticFrame::kMaxSamples] = {};
  for (int k = 0; k < frame.count; ++k)
    for (int j = 0; j < CausticFrame::kMaxSamples && !found[k]; ++j) {
      const Tree& t = trees_[j];
      if (!taken[j] && t.built && t.sample == frame.sample[k] && t.angle[0] == frame.angle[k][0] && t.angle[1] == frame.angle[k][1])
        tree_of_[k] = j, taken[j] = found[k] = true;
    }
  for (int k = 0; k < frame.count; ++k) {
    if (found[k]) continue;
    int j = 0;
    while (taken[j]) ++j;
    Tree& t = trees_[j];
    taken[j] = true, tree_of_[k] = j;
    t.built = false;
    t.sample = frame.sample[k], t.angle[0] = frame.angle[k][0], t.angle[1] = frame.angle[k][1];
    for (std::uint32_t sheet = 0; sheet < sheets; ++sheet) step_tree_[steps_] = j, step_sheet_[steps_++] = int(sheet);
    for (std::uint32_t sheet = sheets; sheet < format::kMaxSheets; ++sheet) t.sheets[sheet] = Sheet{};  // another asset's
    ++trees_built_;
  }
  frame_ = frame;
  pending_asset_ = &asset;
  return steps_;
}

bool WavefrontPointIndex::buildStep(int i) noexcept {
  if (pending_asset_ == nullptr || i < 0 || i >= steps_) return false;
  Tree& t = trees_[step_tree_[i]];
  const format::WavefrontPayload* w = CausticAssetAccess::wavefront(*pending_asset_, t.sample);
  if (w == nullptr) return false;
  const format::AssetHeader& h = CausticAssetAccess::view(*pending_asset_).header();
  const float spacing = 2.0f * h.bounding_radius / float(h.grid_resolution);  // the volume's delta = 2 r_b / M
  return build(t.sheets[step_sheet_[i]], std::uint32_t(step_sheet_[i]), glm::vec2(t.angle[0], t.angle[1]), *w, spacing, h.volume_radius);
}

bool WavefrontPointIndex::finish() noexcept {
  if (pending_asset_ == nullptr) return false;
  for (int i = 0; i < steps_; ++i)
    if (!trees_[step_tree_[i]].sheets[step_sheet_[i]].built) return false;
  for (int i = 0; i < steps_; ++i) trees_[step_tree_[i]].built = true;
  rebuilt_ = trees_built_;
  reach_ = pending_asset_->header().volume_radius;
  asset_ = pending_asset_;
  return true;
}

bool WavefrontPointIndex::prepare(const CausticAsset& asset, const CausticFrame& frame) noexcept {
  const int steps = begin(asset, frame);
  if (steps < 0) return false;
  for (int i = 0; i < steps; ++i)
    if (!buildStep(i)) return false;
  return finish();
}

glm::vec3 WavefrontPointIndex::treeValue(const Tree& tree, const glm::vec3& rel, const glm::vec3& n) noexcept {
  PointReceiver at;
  if (!PointReceiver::make(rel, n, at)) return glm::vec3(0.0f);
  glm::vec3 sum(0.0f);
  std::uint32_t stack[128];
  for (const Sheet& t : tree.sheets) {
    if (t.root < 0) continue;
    int top = 0;
    stack[top++] = std::uint32_t(t.root);
    while (top > 0) {
      const Node& node = t.nodes[stack[--top]];
      if (!mayHold(node.bound, at)) continue;
      if (!node.leaf) {
        for (std::uint32_t c = 0; c < node.count && top < 128; ++c) stack[top++] = t.children[node.first + c];
        continue;
      }
      // The leaf's beams, as leafValue() (wavefront_lookup.cpp) tests them.
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const WaveBeam& b = t.beams[i];
        glm::vec2 q[3];
        if (!at.crossing(b.x[0], b.w[0], q[0]) || !at.crossing(b.x[1], b.w[1], q[1]) || !at.crossing(b.x[2], b.w[2], q[2])) continue;
        float bary[3], area2;
        if (!footprintHoldsOrigin(q, bary, area2)) continue;
        sum += b.flux / (0.5f * std::fabs(area2));
      }
    }
  }
  return sum;
}

glm::vec3 WavefrontPointIndex::lookup(const glm::vec3& p, const glm::vec3& n) const noexcept {
  if (asset_ == nullptr) return glm::vec3(0.0f);
  // As CausticAsset::lookup: each sample at its volume coordinates, weighted, times the falloff.
  glm::vec3 sum(0.0f);
  for (int k = 0; k < frame_.count; ++k) {
    const glm::vec3 rel = frame_.point[k] * p + frame_.offset[k];
    if (!(glm::dot(rel, rel) <= reach_ * reach_)) continue;
    sum += frame_.weight[k] * treeValue(trees_[tree_of_[k]], rel, frame_.normal[k] * n);
  }
  return frame_.falloff * sum;
}

std::size_t WavefrontPointIndex::beamCount() const noexcept {
  std::size_t n = 0;
  for (const Tree& t : trees_)
    for (const Sheet& sheet : t.sheets) n += t.built ? sheet.beams.size() : 0;
  return n;
}

std::size_t WavefrontPointIndex::bytes() const noexcept {
  std::size_t n = 0;
  for (const Tree& t : trees_)
    for (const Sheet& s : t.sheets) n += s.beams.capacity() * sizeof(WaveBeam) + s.nodes.capacity() * sizeof(Node) + s.children.capacity() * 4;
  return n;
}

}  // namespace caustica
