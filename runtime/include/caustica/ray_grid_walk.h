#pragma once
// The triangles of a ray grid and which of them are beams (format/wavefront_layout.h "Ray grid",
// "Ghosts"): the one walk that the live splat and point evaluation, the beams' in-scattering, the
// wavefront lookup, the per-ray blend and the wavefront bake all take. Its shader twin is
// runtime/shaders/caustica_ray_grid.inc (the wavefront lookup's and the live splat's).
//  - Cell (i, j), 0 <= i, j < M - 1, holds two triangles: t = 0, rays (i,j)(i+1,j)(i+1,j+1), and
//    t = 1, rays (i,j)(i+1,j+1)(i,j+1), walked row by row, cell by cell, t = 0 first.
//  - A triangle whose three rays leave on one path (one non-zero signature) is a beam carrying the
//    triangle's flux. Any other is split (a silhouette, a fold between faces, rays that miss):
//    each path among its rays, taken once, is a ghost beam carrying (its vertices) / 3 of the
//    flux, with ghosts of its exit map at the other vertices; a method without ghosts sends the
//    rays down as photons, a third of the flux each.
//  - A point on an edge that two footprints share belongs to exactly one of them: the top-left rule.
// Standard library and GLM only.
#include <cstdint>

#include <glm/vec2.hpp>

namespace caustica {

// Triangle t of a cell: its corners' offsets from the cell's ray (i, j).
inline constexpr std::uint32_t kCellTriangle[2][3][2] = {{{0, 0}, {1, 0}, {1, 1}}, {{0, 0}, {1, 1}, {0, 1}}};

struct GridTriangle {
  std::uint32_t i[3], j[3];  // its rays
  float centroid[2];         // in continuous ray-grid coordinates (ray (i, j) at (i, j))
};

[[nodiscard]] inline GridTriangle gridTriangle(std::uint32_t i, std::uint32_t j, int t) noexcept {
  GridTriangle g;
  for (int c = 0; c < 3; ++c) g.i[c] = i + kCellTriangle[t][c][0], g.j[c] = j + kCellTriangle[t][c][1];
  g.centroid[0] = float(i) + (t == 0 ? 2.0f / 3.0f : 1.0f / 3.0f);
  g.centroid[1] = float(j) + (t == 0 ? 1.0f / 3.0f : 2.0f / 3.0f);
  return g;
}

// visit(const GridTriangle&) for every triangle of the cells i in [i0, i1), j in [j0, j1), in the
// walk's order.
template <class Visit>
inline void forEachGridTriangle(std::uint32_t i0, std::uint32_t i1, std::uint32_t j0, std::uint32_t j1, Visit&& visit) {
  for (std::uint32_t j = j0; j < j1; ++j)
    for (std::uint32_t i = i0; i < i1; ++i)
      for (int t = 0; t < 2; ++t) visit(gridTriangle(i, j, t));
}

// Whether rays of these path signatures (0: no ray) make one beam.
[[nodiscard]] inline bool isBeam(std::uint32_t a, std::uint32_t b, std::uint32_t c) noexcept { return a != 0 && a == b && a == c; }

// visit(a) for each path among a triangle's rays, once: a is its first vertex of that signature.
template <class Visit>
inline void forEachPathOnce(const std::uint32_t sig[3], Visit&& visit) {
  for (int a = 0; a < 3; ++a)
    if (sig[a] != 0 && !(a > 0 && sig[a] == sig[0]) && !(a > 1 && sig[a] == sig[1])) visit(a);
}

// The top-left rule: a point exactly on the edge a -> b of a triangle taken counter-clockwise (its
// edge function zero) belongs to the triangle when the edge runs up, or along the top rightwards.
[[nodiscard]] inline bool ownsEdge(const glm::vec2& a, const glm::vec2& b) noexcept {
  return (b.y - a.y) > 0.0f || ((b.y - a.y) == 0.0f && (b.x - a.x) > 0.0f);
}

}  // namespace caustica
