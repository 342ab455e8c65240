#pragma once
// Ghost beams of a ray grid (ray_grid_walk.h, format/wavefront_layout.h "Ghosts"): where a
// triangle's rays leave on several paths, or some never leave (a silhouette, a fold between
// faces, the edge of a clipped patch), each path among its rays carries (its vertices) / 3 of the
// triangle's flux as a beam of its own rays and, at the other vertices, ghosts: the path's exit
// map extrapolated along the grid from its rays beyond. The wavefront sampler stores such ghosts
// (wavefront_sheet_build.h); the live mode makes them each frame (NonBeams::Ghosts), so that a
// split triangle's light spreads over the part of the triangle its path covers instead of going
// down as three photons, which draw lines at the ray spacing along every silhouette (the pool's
// dotted line along its patch's edge, the fog's streaks from the ball's rim: README "Volume
// caustics"). Standard library and GLM only.
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/ray_grid.h"
#include "caustica/ray_grid_walk.h"

namespace caustica {

// What extrapolation reads of a ray: exit point, direction, transmittance, path.
struct GhostSource {
  glm::vec3 x{0.0f}, w{0.0f}, T{0.0f};
  std::uint32_t signature = 0;
};

// The ghost of path `signature` at ray (i, j) of an m x m grid (`at(i, j)` gives a GhostSource):
// 2 r(q + d) - r(q + 2d) averaged over the eight grid directions d where both rays exist on the
// path (the direction normalised, the transmittance the nearer rays' mean). False where no
// direction has two rays of the path.
template <class At>
[[nodiscard]] bool extrapolateGhostRay(std::uint32_t m, std::uint32_t i, std::uint32_t j, std::uint32_t signature, At&& at,
                                       GhostSource& out) {
  static constexpr int kDirections[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  const std::int64_t M = m;
  glm::vec3 x(0.0f), w(0.0f), T(0.0f);
  int n = 0;
  for (const auto& d : kDirections) {
    const std::int64_t i1 = std::int64_t(i) + d[0], j1 = std::int64_t(j) + d[1], i2 = std::int64_t(i) + 2 * d[0], j2 = std::int64_t(j) + 2 * d[1];
    if (i2 < 0 || j2 < 0 || i2 >= M || j2 >= M || i1 < 0 || j1 < 0 || i1 >= M || j1 >= M) continue;
    const GhostSource r1 = at(std::uint32_t(i1), std::uint32_t(j1)), r2 = at(std::uint32_t(i2), std::uint32_t(j2));
    if (r1.signature != signature || r2.signature != signature) continue;
    x += 2.0f * r1.x - r2.x;
    w += 2.0f * r1.w - r2.w;
    T += r1.T;
    ++n;
  }
  if (n == 0 || !(glm::length(w) > 0.0f)) return false;
  out.x = x / float(n);
  out.w = glm::normalize(w);
  out.T = T / float(n);
  out.signature = signature;
  return true;
}

// The ghost of path `signature` at ray (i, j) of a live ray grid.
[[nodiscard]] inline bool ghostRay(const RayGrid& grid, std::uint32_t i, std::uint32_t j, std::uint32_t signature, ExitRay& out) {
  GhostSource g;
  const bool made = extrapolateGhostRay(std::uint32_t(grid.m), i, j, signature,
                                        [&](std::uint32_t a, std::uint32_t b) {
                                          const ExitRay& r = grid.at(int(a), int(b));
                                          return GhostSource{r.origin, r.direction, r.transmittance, r.signature};
                                        },
                                        g);
  if (made) out = ExitRay{g.x, g.w, g.T, g.signature};
  return made;
}

// For each path among the rays of triangle `tri` of `grid` that is no beam, taken once:
// visit(a, members, share) with the path's first vertex a, its three members (the path's own
// rays, and ghosts at the other vertices) and its share of the triangle's flux (its vertices / 3);
// or, where a vertex has no ghost of the path, lost(a, share): that share has no beam.
template <class Visit, class Lost>
void forEachGhostBeam(const RayGrid& grid, const GridTriangle& tri, Visit&& visit, Lost&& lost) {
  std::uint32_t sig[3];
  const ExitRay* r[3];
  for (int c = 0; c < 3; ++c) r[c] = &grid.at(int(tri.i[c]), int(tri.j[c])), sig[c] = r[c]->signature;
  forEachPathOnce(sig, [&](int a) {
    ExitRay ghosts[3];
    const ExitRay* members[3] = {r[0], r[1], r[2]};
    int real = 0;
    bool whole = true;
    for (int c = 0; c < 3; ++c) {
      if (sig[c] == sig[a]) {
        members[c] = r[c], ++real;
      } else if (ghostRay(grid, tri.i[c], tri.j[c], sig[a], ghosts[c])) {
        members[c] = &ghosts[c];
      } else {
        whole = false;
      }
    }
    if (whole) visit(a, members, float(real) / 3.0f);
    else lost(a, float(real) / 3.0f);
  });
}

}  // namespace caustica
