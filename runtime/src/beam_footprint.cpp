// The screen footprint of a caustic beam (beam_footprint.h states the bound).
#include "caustica/beam_footprint.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace caustica {
namespace {

float cross2(const glm::vec2& o, const glm::vec2& a, const glm::vec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain on at most kMaxCorners points: the hull's corners in `out`, returns their count.
int convexHull(glm::vec2* p, int n, glm::vec2* out) {
  std::sort(p, p + n, [](const glm::vec2& a, const glm::vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  glm::vec2 chain[2 * BeamFootprint::kMaxCorners];
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower chain
    while (k >= 2 && cross2(chain[k - 2], chain[k - 1], p[i]) <= 0.0f) --k;
    chain[k++] = p[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper chain
    while (k >= lower && cross2(chain[k - 2], chain[k - 1], p[i]) <= 0.0f) --k;
    chain[k++] = p[i];
  }
  const int count = std::max(1, k - 1);  // the last point repeats the first
  std::copy(chain, chain + count, out);
  return count;
}

}  // namespace

BeamFootprint beamFootprint(const WaveBeam& beam, const PinholeCamera& camera, const glm::vec3& centre, float reach) noexcept {
  BeamFootprint f;
  // 1. The extent of the gathered beam along ray 0: lambda in [lambda_min, lambda_max].
  const glm::vec3 S = beam.x[0], d = glm::normalize(beam.w[0]);
  float cos_k[3], lambda_min = 0.0f;
  for (int k = 0; k < 3; ++k) {
    cos_k[k] = glm::dot(beam.w[k], d);
    if (!(cos_k[k] > 0.09f)) return f;  // beamInscatter() takes none past 0.1 (in double; a margin for float)
    lambda_min = std::max(lambda_min, glm::dot(beam.x[k] - S, d));
  }
  if (!(reach < 1e15f)) {
    f.everywhere = true;
    return f;
  }
  const float lambda_max = glm::dot(centre - S, d) + reach;
  if (!(lambda_max > lambda_min)) return f;
  // 2. The six corners, relative to the eye, and their depths.
  glm::vec3 q[6];
  float z[6];
  bool behind = false;
  for (int e = 0; e < 2; ++e)
    for (int k = 0; k < 3; ++k) {
      const float lambda = e == 0 ? lambda_min : lambda_max;
      q[3 * e + k] = beam.x[k] + (lambda - glm::dot(beam.x[k] - S, d)) / cos_k[k] * beam.w[k] - camera.eye;
      z[3 * e + k] = glm::dot(q[3 * e + k], camera.forward);
      behind = behind || !(z[3 * e + k] > 1e-6f);
    }
  // 3. The points to project: the corners, or (some behind the eye) the hull clipped to the least
  //    depth z_near at which the camera can see it (beam_footprint.h): the corners in front of
  //    it, and where each segment from one of those to one short of it crosses it.
  glm::vec3 keep[BeamFootprint::kMaxCorners];
  int kept = 0;
  if (!behind) {
    std::copy(q, q + 6, keep), kept = 6;
  } else {
    // The hull's distance from the eye, bounded below along the directions towards the corners'
    // centroid and towards ray 0's line: each the least projection of a corner on it.
    glm::vec3 centroid(0.0f);
    for (const glm::vec3& c : q) centroid += c / 6.0f;
    const glm::vec3 to_line = (S - camera.eye) - glm::dot(S - camera.eye, d) * d;
    float D = 0.0f;
    for (const glm::vec3& dir : {centroid, to_line}) {
      const float len = glm::length(dir);
      if (!(len > 0.0f)) continue;
      float m = INFINITY;
      for (const glm::vec3& c : q) m = std::min(m, glm::dot(c, dir) / len);
      D = std::max(D, m);
    }
    const float z_near = 0.999f * D / std::sqrt(1.0f + 2.0f * camera.tan_half * camera.tan_half);
    if (!(z_near > 1e-6f)) {
      f.everywhere = true;
      return f;
    }
    for (int i = 0; i < 6; ++i) {
      if (!(z[i] >= z_near)) continue;
      keep[kept++] = q[i];
      for (int j = 0; j < 6; ++j)
        if (z[j] < z_near) keep[kept++] = q[i] + (z_near - z[i]) / (z[j] - z[i]) * (q[j] - q[i]);
    }
    if (kept == 0) return f;  // all of it nearer than the camera sees: nowhere
  }
  glm::vec2 p[BeamFootprint::kMaxCorners];
  for (int i = 0; i < kept; ++i) {
    const float depth = std::max(glm::dot(keep[i], camera.forward), 1e-6f);
    p[i] = glm::vec2((glm::dot(keep[i], camera.right) / (depth * camera.tan_half) + 1.0f) * 0.5f * float(camera.res),
                     (1.0f - glm::dot(keep[i], camera.up) / (depth * camera.tan_half)) * 0.5f * float(camera.res));
    if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y)) {
      f.everywhere = true;
      return f;
    }
  }
  // 4. Their convex hull and its rows.
  f.count = convexHull(p, kept, f.corner);
  f.y_min = f.corner[0].y, f.y_max = f.corner[0].y;
  for (int c = 1; c < f.count; ++c) f.y_min = std::min(f.y_min, f.corner[c].y), f.y_max = std::max(f.y_max, f.corner[c].y);
  return f;
}

void footprintRow(const BeamFootprint& f, int j, int res, int& i0, int& i1) noexcept {
  i0 = 0, i1 = -1;
  if (f.everywhere) {
    i1 = res - 1;
    return;
  }
  constexpr float kMargin = 1.0f / 64.0f;
  const float y = float(j) + 0.5f;
  if (f.count == 0 || y < f.y_min - kMargin || y > f.y_max + kMargin) return;
  // The row's span: where it crosses the polygon's edges (a corner within the margin counts).
  float x0 = INFINITY, x1 = -INFINITY;
  for (int c = 0, next = 1; c < f.count; ++c, next = next + 1 == f.count ? 0 : next + 1) {
    const glm::vec2 a = f.corner[c], b = f.corner[next];
    if (std::fabs(a.y - y) <= kMargin) x0 = std::min(x0, a.x), x1 = std::max(x1, a.x);
    if ((a.y - y) * (b.y - y) < 0.0f) {
      const float x = a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x);
      x0 = std::min(x0, x), x1 = std::max(x1, x);
    }
  }
  if (!(x0 <= x1)) return;
  // Pixel centres i + 1/2 in [x0, x1], widened by the margin; the ends held to [-1, res] first,
  // so that they convert to int (ceil and floor by truncation: no library call on x86-64's baseline).
  const float lo = std::min(std::max(x0 - 0.5f - kMargin, -1.0f), float(res));
  const float hi = std::max(std::min(x1 - 0.5f + kMargin, float(res)), -1.0f);
  const int lo_t = int(lo), hi_t = int(hi);
  i0 = std::max(0, lo_t + int(float(lo_t) < lo));
  i1 = std::min(res - 1, hi_t - int(float(hi_t) > hi));
}

}  // namespace caustica
