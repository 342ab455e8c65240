// The bounding tree of a wavefront sheet: leaves from their rays, nodes from their children
// (wavefront_tree_bounds.h).
#include "wavefront_tree_bounds.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/format/cell_encoding.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {
namespace {

constexpr float kPi = 3.14159265f;

[[nodiscard]] glm::vec3 row(const float m[3][3], int k) { return {m[k][0], m[k][1], m[k][2]}; }

// The cone bound of the lines (format/wavefront_layout.h "Tree"): every line within `radius` of
// the cone. Axis: the lines' mean direction; half-angle: the widest line from it (with its pad);
// apex: the points' centroid, or moved back along the axis until every point is ahead of it,
// whichever leaves the narrower bound at the points' depth.
format::WaveNode coneOf(const std::vector<TreeBoundLine>& lines, float r_b, const glm::vec3& axis, bool has_axis,
                        const glm::vec3& centroid) {
  format::WaveNode node;
  float cos_theta = has_axis ? 1.0f : -1.0f, padded_theta = 0.0f, h_back = 0.0f;
  for (const TreeBoundLine& l : lines) {
    const float c = glm::dot(l.w, axis) / glm::length(l.w);
    if (l.pad_angle > 0.0f) padded_theta = std::max(padded_theta, std::acos(std::clamp(c, -1.0f, 1.0f)) + l.pad_angle);
    else cos_theta = std::min(cos_theta, c);
    h_back = std::max(h_back, glm::dot(centroid - l.x, axis));
  }
  // A margin for the rounding of the lookup's float arithmetic: 1e-4 rad, 1e-4 r_b.
  const float theta = std::min(kPi, std::max(std::acos(std::clamp(cos_theta, -1.0f, 1.0f)), padded_theta) + 1e-4f);
  const float c = std::cos(theta), s = std::sin(theta);
  float best = -1.0f, best_score = 0.0f;
  glm::vec3 best_apex = centroid;
  for (float h : {0.0f, h_back}) {
    const glm::vec3 apex = centroid - h * axis;
    float radius = 0.0f;
    for (const TreeBoundLine& l : lines) radius = std::max(radius, distanceToCone(l.x, apex, axis, c, s) + l.pad_r);
    const float score = radius + (theta < 1.4f ? h * std::tan(theta) : 0.0f);
    if (best < 0.0f || score < best_score) best = radius, best_score = score, best_apex = apex;
  }
  for (int k = 0; k < 3; ++k) node.centre[k] = best_apex[k], node.axis[k] = axis[k];
  node.radius = best + 1e-4f * r_b;
  node.cos_theta = c;
  node.sin_theta = s;
  return node;
}

// The frustum bound (format/wavefront_layout.h "WaveNode"), computed in the frame the reader will
// rebuild from the stored f16 axis, with the slopes it will read; false where a line is padded (a
// cone's), leaves at more than ~78 degrees from the axis (slopes past 5) or a bound leaves the
// f16 range: a cone then.
bool frustumOf(const std::vector<TreeBoundLine>& lines, float r_b, float position_scale, const glm::vec3& axis,
               const glm::vec3& centroid, format::WaveNode& node) {
  // 1. The frame of the axis as stored.
  node.frustum = true;
  node.radius = 0.0f;
  for (int k = 0; k < 3; ++k) node.axis[k] = format::halfToFloat(format::floatToHalf(axis[k]));
  if (!format::waveFrustumFrame(node.axis, node.frame)) return false;
  const glm::vec3 a = row(node.frame, 0), e1 = row(node.frame, 1), e2 = row(node.frame, 2);
  // 2. The origin on the axis behind every line's start (z >= 0 for all).
  float z_min = 0.0f;
  for (const TreeBoundLine& l : lines) {
    if (l.pad_angle > 0.0f || l.pad_r > 0.0f || glm::dot(l.w, a) < 0.2f * glm::length(l.w)) return false;
    z_min = std::min(z_min, glm::dot(l.x - centroid, a));
  }
  const glm::vec3 o = centroid + z_min * a;
  for (int k = 0; k < 3; ++k) node.centre[k] = o[k];
  // 3. The largest slope per lateral direction d = +e1, -e1, +e2, -e2 (as the reader will read
  //    it), then the offset that puts every start under the plane. Margins for the lookup's
  //    rounding: 1e-4, 1e-4 r_b.
  float slope[4] = {-1e30f, -1e30f, -1e30f, -1e30f};
  for (const TreeBoundLine& l : lines) {
    const float wa = glm::dot(l.w, a), s1 = glm::dot(l.w, e1) / wa, s2 = glm::dot(l.w, e2) / wa;
    slope[0] = std::max(slope[0], s1), slope[1] = std::max(slope[1], -s1);
    slope[2] = std::max(slope[2], s2), slope[3] = std::max(slope[3], -s2);
  }
  for (int j = 0; j < 4; ++j) node.slope[j] = format::halfToFloat(format::halfAtLeast(slope[j] + 1e-4f));
  float offset[4] = {-1e30f, -1e30f, -1e30f, -1e30f};
  for (const TreeBoundLine& l : lines) {
    const glm::vec3 v = l.x - o;
    const float z = std::max(0.0f, glm::dot(v, a)), y1 = glm::dot(v, e1), y2 = glm::dot(v, e2);
    offset[0] = std::max(offset[0], y1 - node.slope[0] * z), offset[1] = std::max(offset[1], -y1 - node.slope[1] * z);
    offset[2] = std::max(offset[2], y2 - node.slope[2] * z), offset[3] = std::max(offset[3], -y2 - node.slope[3] * z);
  }
  for (int j = 0; j < 4; ++j) {
    node.offset[j] = offset[j] + 1e-4f * r_b;
    if (!(std::fabs(node.slope[j]) < 1000.0f) || !(std::fabs(node.offset[j]) < 60000.0f * position_scale)) return false;
  }
  return true;
}

}  // namespace

format::WaveNode treeBoundOf(const std::vector<TreeBoundLine>& lines, float r_b, float position_scale) {
  if (lines.empty()) return format::WaveNode{};  // radius -1: empty
  glm::vec3 sum_w(0.0f), centroid(0.0f);
  for (const TreeBoundLine& l : lines) sum_w += l.w, centroid += l.x;
  centroid /= float(lines.size());
  const float lw = glm::length(sum_w);
  const bool has_axis = lw > 1e-3f * float(lines.size());
  const glm::vec3 axis = has_axis ? sum_w / lw : glm::vec3(0, 0, 1);
  format::WaveNode node;
  if (!has_axis || !frustumOf(lines, r_b, position_scale, axis, centroid, node)) node = coneOf(lines, r_b, axis, has_axis, centroid);
  return node;
}

void appendBoundLines(const format::WaveNode& n, std::vector<TreeBoundLine>& out) {
  const glm::vec3 centre(n.centre[0], n.centre[1], n.centre[2]);
  if (!n.frustum) {
    // (theta from its cosine: a cone of theta = pi stores a sine of -9e-8, the float pi being above pi)
    out.push_back(TreeBoundLine{centre, glm::vec3(n.axis[0], n.axis[1], n.axis[2]), std::acos(std::clamp(n.cos_theta, -1.0f, 1.0f)),
                                std::max(n.radius, 0.0f)});
    return;
  }
  // The cross-section at depth z is the rectangle y_d <= offset_d + slope_d z (never empty: the
  // shallowest start lies in it at z = 0, and opposite slopes sum to >= 0), so the region is the
  // hull of the half-lines along its four corners.
  const glm::vec3 a = row(n.frame, 0), e1 = row(n.frame, 1), e2 = row(n.frame, 2);
  for (int c = 0; c < 4; ++c) {
    const bool plus1 = (c & 1) == 0, plus2 = (c & 2) == 0;
    const float y1 = plus1 ? n.offset[0] : -n.offset[1], s1 = plus1 ? n.slope[0] : -n.slope[1];
    const float y2 = plus2 ? n.offset[2] : -n.offset[3], s2 = plus2 ? n.slope[2] : -n.slope[3];
    out.push_back(TreeBoundLine{centre + y1 * e1 + y2 * e2, glm::normalize(a + s1 * e1 + s2 * e2)});
  }
}

std::vector<format::WaveNode> layOutWaveTree(std::uint32_t B, const std::vector<BlockLeaves>& blocks,
                                             const std::vector<WaveLeafBound>& leaves, float r_b, float position_scale) {
  std::uint32_t S = 1, levels = 0;
  while (S < B) S *= 2, ++levels;
  // 1. Bounds from the leaves up: per level a (S >> level)^2 grid of quadtree nodes.
  struct Quad {
    format::WaveNode bound;
    bool occupied = false;
  };
  std::vector<std::vector<Quad>> level(levels + 1);
  std::vector<TreeBoundLine> lines;
  auto merge = [&](const format::WaveNode* const* parts, std::size_t n) {
    if (n == 1) return *parts[0];  // the child's own region
    lines.clear();
    float dx = 0.0f, dw = 0.0f;
    for (std::size_t k = 0; k < n; ++k) {
      appendBoundLines(*parts[k], lines);
      dx = std::max(dx, parts[k]->dx_max), dw = std::max(dw, parts[k]->dw_max);
    }
    format::WaveNode node = treeBoundOf(lines, r_b, position_scale);
    node.dx_max = dx, node.dw_max = dw;
    return node;
  };
  std::vector<const format::WaveNode*> parts;
  level[0].resize(std::size_t(S) * S);
  for (std::uint32_t y = 0; y < B; ++y)
    for (std::uint32_t x = 0; x < B; ++x) {
      const BlockLeaves& bl = blocks[std::size_t(y) * B + x];
      if (bl.count == 0) continue;
      parts.clear();
      for (std::uint32_t k = 0; k < bl.count; ++k) parts.push_back(&leaves[bl.first + k].node);
      level[0][std::size_t(y) * S + x] = Quad{merge(parts.data(), parts.size()), true};
    }
  for (std::uint32_t l = 1; l <= levels; ++l) {
    const std::uint32_t side = S >> l;
    level[l].resize(std::size_t(side) * side);
    for (std::uint32_t y = 0; y < side; ++y)
      for (std::uint32_t x = 0; x < side; ++x) {
        parts.clear();
        for (std::uint32_t q = 0; q < 4; ++q) {
          const Quad& c = level[l - 1][std::size_t(2 * y + q / 2) * (2 * side) + 2 * x + q % 2];
          if (c.occupied) parts.push_back(&c.bound);
        }
        if (!parts.empty()) level[l][std::size_t(y) * side + x] = Quad{merge(parts.data(), parts.size()), true};
      }
  }
  if (!level[levels][0].occupied) return {format::WaveNode{}};  // no beam: an empty root

  // 2. Breadth first (children after every node before them); a block of several paths gets one
  //    leaf per path below it.
  struct Pending {
    std::uint32_t level, x, y;
    std::int64_t leaf = -1;  // a block's path leaf: its index into the leaves
  };
  std::vector<Pending> order{{levels, 0, 0}};
  std::vector<format::WaveNode> nodes{level[levels][0].bound};
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Pending p = order[k];
    if (p.level == 0) {
      const BlockLeaves& bl = blocks[std::size_t(p.y) * B + p.x];
      if (p.leaf >= 0 || bl.count == 1) {
        nodes[k].leaf = 1;
        nodes[k].link = p.y * B + p.x;
        nodes[k].path = std::uint16_t(p.leaf >= 0 ? leaves[std::size_t(p.leaf)].path : 0u);
        continue;
      }
      nodes[k].link = std::uint32_t(nodes.size());
      nodes[k].children = std::uint8_t(bl.count);
      for (std::uint32_t c = 0; c < bl.count; ++c) {
        order.push_back(Pending{0, p.x, p.y, std::int64_t(bl.first + c)});
        nodes.push_back(leaves[bl.first + c].node);
      }
      continue;
    }
    nodes[k].link = std::uint32_t(nodes.size());
    const std::uint32_t side = S >> (p.level - 1);
    std::uint8_t children = 0;
    for (std::uint32_t q = 0; q < 4; ++q) {
      const std::uint32_t cx = 2 * p.x + q % 2, cy = 2 * p.y + q / 2;
      const Quad& c = level[p.level - 1][std::size_t(cy) * side + cx];
      if (!c.occupied) continue;
      order.push_back(Pending{p.level - 1, cx, cy});
      nodes.push_back(c.bound);
      ++children;
    }
    nodes[k].children = children;
  }
  return nodes;
}

}  // namespace caustica
