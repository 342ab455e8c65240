// Signed-area accumulation of triangle coverage (coverage_accumulation.h).
#include "caustica/coverage_accumulation.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

namespace caustica {
namespace {

// One edge's piece within row y, from x = xs to x = xe (both in [0, res]), covering height d
// (signed: its direction): font-rs's exact per-pixel areas.
void rowPiece(double xs, double xe, double d, glm::dvec3* row, const glm::dvec3& weight) {
  const double x0 = std::min(xs, xe), x1 = std::max(xs, xe);
  const int x0i = int(std::floor(x0));
  const int x1i = int(std::ceil(x1));
  auto add = [&](int x, double v) { row[x] += v * weight; };
  if (x1i <= x0i + 1) {  // within one pixel: its share by the mean x, the rest to the next
    const double xmf = 0.5 * (xs + xe) - double(x0i);
    add(x0i, d * (1.0 - xmf));
    add(x0i + 1, d * xmf);
    return;
  }
  const double s = 1.0 / (x1 - x0), x0f = x0 - double(x0i), x1f = x1 - double(x1i) + 1.0;
  const double a0 = 0.5 * s * (1.0 - x0f) * (1.0 - x0f), am = 0.5 * s * x1f * x1f;
  add(x0i, d * a0);
  if (x1i == x0i + 2) {
    add(x0i + 1, d * (1.0 - a0 - am));
  } else {
    const double a1 = s * (1.5 - x0f);
    add(x0i + 1, d * (a1 - a0));
    for (int x = x0i + 2; x < x1i - 1; ++x) add(x, d * s);
    const double a2 = a1 + double(x1i - x0i - 3) * s;
    add(x1i - 1, d * (1.0 - a2 - am));
  }
  add(x1i, d * am);
}

// The piece of row y between heights ya < yb of the line through (xa at ya) with slope dxdy,
// split at x = 0 and x = res: left of the image it covers all of the row (clamped to x = 0),
// right of it none of it (clamped to x = res).
void rowSegment(double xa, double xb, double d, int res, glm::dvec3* row, const glm::dvec3& weight) {
  const double w = double(res);
  if (xa == xb || (xa >= 0.0 && xb >= 0.0 && xa <= w && xb <= w)) {
    rowPiece(std::clamp(xa, 0.0, w), std::clamp(xb, 0.0, w), d, row, weight);
    return;
  }
  // Split where the piece crosses x = 0 and x = w, each part's height in proportion.
  double cuts[4] = {xa, 0.0, w, xb};
  int n = 1;
  const double lo = std::min(xa, xb), hi = std::max(xa, xb);
  const bool up = xb > xa;
  auto push = [&](double c) {
    if (c > lo && c < hi) cuts[n++] = c;
  };
  if (up) push(0.0), push(w);
  else push(w), push(0.0);
  cuts[n++] = xb;
  for (int k = 0; k + 1 < n; ++k) {
    const double u = cuts[k], v = cuts[k + 1];
    rowPiece(std::clamp(u, 0.0, w), std::clamp(v, 0.0, w), d * (v - u) / (xb - xa), row, weight);
  }
}

}  // namespace

void accumulateTriangle(const glm::vec2 p[3], const glm::vec3& weight_f, int res, int row_begin, int row_end, glm::dvec3* buffer) noexcept {
  const glm::dvec3 weight(weight_f);
  row_begin = std::max(row_begin, 0), row_end = std::min(row_end, res);
  const std::size_t stride = std::size_t(res + 2);
  // Either orientation: the interior must accumulate +1, as it does for edges going down on the left.
  const double area2 = double(p[1].x - p[0].x) * double(p[2].y - p[0].y) - double(p[2].x - p[0].x) * double(p[1].y - p[0].y);
  const double sign = area2 < 0.0 ? 1.0 : -1.0;
  for (int k = 0; k < 3; ++k) {
    glm::dvec2 a(p[k]), b(p[(k + 1) % 3]);
    if (a.y == b.y) continue;
    double dir = sign;
    if (a.y > b.y) std::swap(a, b), dir = -dir;
    const double dxdy = (b.x - a.x) / (b.y - a.y);
    const int y0 = std::max(row_begin, int(std::floor(a.y))), y1 = std::min(row_end - 1, int(std::ceil(b.y)) - 1);
    for (int y = y0; y <= y1; ++y) {
      const double ya = std::max(double(y), a.y), yb = std::min(double(y + 1), b.y);
      if (!(yb > ya)) continue;
      rowSegment(a.x + (ya - a.y) * dxdy, a.x + (yb - a.y) * dxdy, dir * (yb - ya), res, buffer + std::size_t(y) * stride, weight);
    }
  }
}

void resolveCoverage(const glm::dvec3* buffer, int res, int row_begin, int row_end, glm::vec3* image) noexcept {
  row_begin = std::max(row_begin, 0), row_end = std::min(row_end, res);
  const std::size_t stride = std::size_t(res + 2);
  for (int y = row_begin; y < row_end; ++y) {
    const glm::dvec3* row = buffer + std::size_t(y) * stride;
    glm::dvec3 sum(0.0);
    for (int x = 0; x < res; ++x) {
      sum += row[x];
      image[std::size_t(y) * std::size_t(res) + std::size_t(x)] += glm::vec3(glm::max(sum, glm::dvec3(0.0)));
    }
  }
}

}  // namespace caustica
