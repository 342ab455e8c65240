#pragma once
// The bounding tree of one wavefront sheet (format/wavefront_layout.h "Tree", SPEC.md "Node"):
// each leaf bounds its own rays exactly (the tightest frustum or cone of them); every node above
// bounds its children's bounds, not their rays again, so the tree costs one pass over the rays
// however deep it is. A frustum is the convex hull of its four corner half-lines and a cone the
// half-lines from within its radius of its apex in its directions, so a bound of those lines
// holds every ray below it (docs/DESIGN.md "Compact wavefront samples": what that costs a lookup).
// Standard library and GLM only; used by the sheet builder (wavefront_sheet_build.h).
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/format/wavefront_layout.h"

namespace caustica {

// What a bound must hold: the half-line x + t w (t >= 0); with pads, every half-line from within
// pad_r of x in a direction within pad_angle (radians) of w (a cone's).
struct TreeBoundLine {
  glm::vec3 x{0.0f}, w{0.0f};
  float pad_angle = 0.0f, pad_r = 0.0f;
};

// The frustum of `lines` where they allow one (no pads, every direction within ~78 degrees of
// their mean, the bounds within f16), else their cone; an empty node (radius -1) for none. The
// derivative maxima are left 0. `r_b` sets the rounding margins, `position_scale` the f16 offsets'.
[[nodiscard]] format::WaveNode treeBoundOf(const std::vector<TreeBoundLine>& lines, float r_b, float position_scale);

// Appends lines whose every bound holds whatever node `n` holds: a frustum's four corner
// half-lines, or a cone's apex and axis padded by its radius and half-angle.
void appendBoundLines(const format::WaveNode& n, std::vector<TreeBoundLine>& out);

// A block's leaves: one per path among its beams, paths ascending.
struct WaveLeafBound {
  format::WaveNode node;   // with its derivative maxima
  std::uint32_t path = 0;  // 1-based signature index
};
struct BlockLeaves {
  std::uint32_t first = 0, count = 0;  // into the leaves
};

// The tree over B x B blocks (`blocks` by * B + bx), breadth first: the quadtree above them and a
// block of several paths a node over one leaf a path. One empty node where no block has a leaf.
[[nodiscard]] std::vector<format::WaveNode> layOutWaveTree(std::uint32_t B, const std::vector<BlockLeaves>& blocks,
                                                           const std::vector<WaveLeafBound>& leaves, float r_b, float position_scale);

}  // namespace caustica
