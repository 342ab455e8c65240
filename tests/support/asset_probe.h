#pragma once
// Test-side reading of baked payloads: trilinear grid fetch and shell values along a ray,
// independent of the runtime library so that the baker is checked on its own.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/asset_reader.h"

namespace caustica::testing {

// Trilinear interpolation of channel c of sample s at object-space point p (cell-centred).
[[nodiscard]] inline double gridTrilinear(const format::AssetView& v, std::size_t s, const glm::dvec3& p, int c = 0) {
  const format::AssetHeader& h = v.header();
  const int n = int(h.grid_resolution);
  const double cell = 2.0 * h.volume_radius / n;
  const glm::dvec3 lo = glm::dvec3(h.centre[0], h.centre[1], h.centre[2]) - double(h.volume_radius);
  const glm::dvec3 g = (p - lo) / cell - 0.5;
  const format::Cell* cells = v.payload(s);
  auto at = [&](int x, int y, int z) {
    x = std::clamp(x, 0, n - 1), y = std::clamp(y, 0, n - 1), z = std::clamp(z, 0, n - 1);
    return double(cells[(std::size_t(z) * n + y) * n + x].rgb[c]);
  };
  const int x0 = int(std::floor(g.x)), y0 = int(std::floor(g.y)), z0 = int(std::floor(g.z));
  const double fx = g.x - x0, fy = g.y - y0, fz = g.z - z0;
  double r = 0.0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    r += (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * (dz ? fz : 1 - fz) * at(x0 + dx, y0 + dy, z0 + dz);
  }
  return r;
}

// The value of the cell that contains p.
[[nodiscard]] inline double gridCell(const format::AssetView& v, std::size_t s, const glm::dvec3& p, int c = 0) {
  const format::AssetHeader& h = v.header();
  const int n = int(h.grid_resolution);
  const double cell = 2.0 * h.volume_radius / n;
  const glm::dvec3 lo = glm::dvec3(h.centre[0], h.centre[1], h.centre[2]) - double(h.volume_radius);
  const glm::ivec3 i = glm::clamp(glm::ivec3(glm::floor((p - lo) / cell)), 0, n - 1);
  return v.payload(s)[(std::size_t(i.z) * n + i.y) * n + i.x].rgb[c];
}

}  // namespace caustica::testing
