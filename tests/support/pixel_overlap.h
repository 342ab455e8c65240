#pragma once
// The exact share of a pixel in a triangle, the reference of the flux splats' tests
// (FluxSplat.SharesAreTheExactOverlaps, GpuLookup.FluxSplatSharesAreTheExactOverlaps): the
// triangle clipped to the unit square at (x0, y0) by Sutherland-Hodgman, then the shoelace
// area, in double.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace caustica::testing {

[[nodiscard]] inline double pixelOverlap(const glm::dvec2 tri[3], double x0, double y0) {
  std::vector<glm::dvec2> poly(tri, tri + 3);
  for (int side = 0; side < 4; ++side) {
    const int axis = side / 2;
    const double b = side % 2 == 0 ? (axis == 0 ? x0 : y0) : (axis == 0 ? x0 + 1 : y0 + 1);
    std::vector<glm::dvec2> next;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const glm::dvec2 p = poly[k], q = poly[(k + 1) % poly.size()];
      const bool pin = side % 2 == 0 ? p[axis] >= b : p[axis] <= b, qin = side % 2 == 0 ? q[axis] >= b : q[axis] <= b;
      if (pin) next.push_back(p);
      if (pin != qin) next.push_back(p + (b - p[axis]) / (q[axis] - p[axis]) * (q - p));
    }
    poly = next;
  }
  double a = 0.0;
  for (std::size_t k = 0; k < poly.size(); ++k) a += poly[k].x * poly[(k + 1) % poly.size()].y - poly[(k + 1) % poly.size()].x * poly[k].y;
  return 0.5 * std::fabs(a);
}

// A unit flux splatted into a res x res image (E/E0 per pixel of area `pixel_area`) against
// the exact shares of triangle `tri` (of area `area`): the worst pixel's error as a fraction of
// the flux, and the flux that landed in all.
struct SplatShares {
  double worst = 0.0, landed = 0.0;
};
[[nodiscard]] inline SplatShares splatShares(const std::vector<glm::vec3>& image, int res, float pixel_area, const glm::dvec2 tri[3],
                                             double area) {
  SplatShares s;
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) {
      const double got = double(image[std::size_t(y) * std::size_t(res) + std::size_t(x)].x) * double(pixel_area);
      s.landed += got;
      s.worst = std::max(s.worst, std::fabs(got - pixelOverlap(tri, x, y) / area));
    }
  return s;
}

}  // namespace caustica::testing
