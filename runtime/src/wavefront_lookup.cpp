// One wavefront light sample evaluated at a point (wavefront_lookup.h).
#include "caustica/wavefront_lookup.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "caustica/ray_grid_walk.h"
#include "caustica/wavefront_rays.h"
#include "caustica/wavefront_splat.h"

namespace caustica {
namespace {

constexpr std::uint32_t kEdge = format::kWavefrontBlockEdge;
constexpr float kMaxResidual = 1.5f;

// A ray of a leaf's patch as a visitor sees it: its record, path, and whatever `Map` made of it.
template <class Mapped>
struct PatchRay {
  const std::uint8_t* record = nullptr;  // null: no ray stored
  std::uint32_t signature = 0;           // 0: no ray
  Mapped value{};
};

}  // namespace

WaveRay moveWaveRay(const format::WavefrontPayload& w, const std::uint8_t* rec, const std::uint8_t* moves_with, const glm::vec2& a,
                    bool predict) noexcept {
  WaveRay r = decodeWaveRay(w, rec);
  if (predict) {
    // The residual's first-order move, limited to kMaxResidual times the rigid rotation's scale
    // (|a| s for a point, |a| for a direction): where a path's map folds, its derivative is large
    // and the linear step throws rays off the receiver (unlimited, the bunny loses energy; a limit
    // of 1 to 2 gives the least error: README "Wavefront light samples" has the figures).
    const WaveRayDerivatives d = decodeWaveDerivatives(w, moves_with);
    glm::vec3 dx = a.x * d.dx[0] + a.y * d.dx[1], dw = a.x * d.dw[0] + a.y * d.dw[1];
    const float a_len = glm::length(a);
    const float lx = glm::length(dx), lw = glm::length(dw), cx = kMaxResidual * a_len * w.position_scale, cw = kMaxResidual * a_len;
    if (lx > cx) dx *= cx / lx;
    if (lw > cw) dw *= cw / lw;
    r.x += dx;
    r.w = glm::normalize(r.w + dw);
  }
  return r;
}

namespace {

// Every beam of leaf (bx, by) of sheet `sheet` (of path `only`, a signature; 0: of every path):
// the triangles of one path, and where a triangle's rays leave on several, each path's ghost beam
// (format/wavefront_layout.h "Ghosts").
// `map(rec, moves_with)` turns a record into a value, moved with the derivatives of `moves_with`
// (itself, or for a ghost the beam's first ray of its path); visit(m[3], share) gets the three
// members, the beam's share of the triangle's flux (1, or the path's vertices / 3) and its
// triangle's centroid in continuous ray-grid coordinates (ray (i, j) at (i, j)).
template <class Mapped, class Map, class Visit>
void forEachLeafBeam(const format::WavefrontPayload& w, std::uint32_t sheet, std::uint32_t bx, std::uint32_t by,
                     std::uint32_t only, Map&& map, Visit&& visit) {
  const std::uint32_t M = w.rays;
  const std::uint32_t i0 = bx * kEdge, j0 = by * kEdge;
  const std::uint32_t ni = std::min(kEdge + 1, M - i0), nj = std::min(kEdge + 1, M - j0);  // rays of the patch
  PatchRay<Mapped> patch[kEdge + 1][kEdge + 1];
  for (std::uint32_t dj = 0; dj < nj; ++dj)
    for (std::uint32_t di = 0; di < ni; ++di)
      if (const std::uint8_t* rec = w.record(sheet, i0 + di, j0 + dj)) {
        PatchRay<Mapped>& p = patch[dj][di];
        p.record = rec;
        p.signature = format::waveRecordSignature(w.encoding, rec);
        if (only == 0 || p.signature == only) p.value = map(rec, rec);
      }
  // The patch's cells' triangles (ray_grid_walk.h): beams, and each path of a split one once.
  forEachGridTriangle(i0, i0 + ni - 1, j0, j0 + nj - 1, [&](const GridTriangle& tri) {
    const PatchRay<Mapped>* r[3];
    std::uint32_t sig[3];
    for (int c = 0; c < 3; ++c) r[c] = &patch[tri.j[c] - j0][tri.i[c] - i0], sig[c] = r[c]->signature;
    if (isBeam(sig[0], sig[1], sig[2])) {
      if (only == 0 || sig[0] == only) visit(r, 1.0f, tri.centroid[0], tri.centroid[1]);
      return;
    }
    forEachPathOnce(sig, [&](int a) {
      if (only != 0 && sig[a] != only) return;
      // The path's rays, and its ghosts where a vertex is on another.
      PatchRay<Mapped> ghost[3];
      const PatchRay<Mapped>* member[3];
      int real = 0;
      for (int c = 0; c < 3; ++c) {
        if (sig[c] == sig[a]) {
          member[c] = r[c], ++real;
        } else if (const std::uint8_t* g = w.ghost(sheet, tri.i[c], tri.j[c], sig[a])) {
          ghost[c].record = g, ghost[c].signature = sig[a], ghost[c].value = map(g, r[a]->record);
          member[c] = &ghost[c];
        } else {
          return;  // no ghost there: the path's share is lost
        }
      }
      visit(member, float(real) / 3.0f, tri.centroid[0], tri.centroid[1]);
    });
  });
}

// The mean transmittance of three records.
glm::vec3 meanTransmittance(const format::WavefrontPayload& w, const std::uint8_t* a, const std::uint8_t* b, const std::uint8_t* c) {
  return (decodeWaveTransmittance(w, a) + decodeWaveTransmittance(w, b) + decodeWaveTransmittance(w, c)) / 3.0f;
}

// A ray crossed with a point's plane.
struct Crossing {
  bool crosses = false;
  glm::vec2 q{0.0f};
};

// A frustum node's bound (format/wavefront_layout.h "WaveNode"), grown for predicted rays: each
// moved exit point is within D = |a| min(dx_max, 1.5 s) of its ray's, each moved direction within
// the angle phi = pi/2 |a| min(dw_max, 1.5) (asin(x) <= pi/2 x). A direction w with w . a = c
// and slope s_d = (w . d) / c turned by at most phi has a slope within phi (1 + |s_d|) / (c - phi)
// of s_d, and c >= c_min = 1 / sqrt(1 + A_1^2 + A_2^2), A_k the largest |slope| on lateral axis k.
// A moved exit point (z0 >= 0 before the move) then stays under the plane raised by
// D (1 + |slope'|), and no moved point lies deeper behind the origin than D.
bool frustumMayHold(const format::WaveNode& node, const WavefrontQuery& q, float a_len, float position_scale) {
  const glm::vec3 v = q.p - glm::vec3(node.centre[0], node.centre[1], node.centre[2]);
  const glm::vec3 a(node.frame[0][0], node.frame[0][1], node.frame[0][2]);
  const glm::vec3 e1(node.frame[1][0], node.frame[1][1], node.frame[1][2]), e2(node.frame[2][0], node.frame[2][1], node.frame[2][2]);
  const float eps = 1e-4f * position_scale;
  const float z = glm::dot(v, a), y1 = glm::dot(v, e1), y2 = glm::dot(v, e2);
  const float y[4] = {y1, -y1, y2, -y2};
  float slope[4], offset[4];
  float D = 0.0f;
  for (int k = 0; k < 4; ++k) slope[k] = node.slope[k], offset[k] = node.offset[k];
  if (a_len > 0.0f) {
    D = a_len * std::min(node.dx_max, kMaxResidual * position_scale);
    const float phi = 1.5707963f * a_len * std::min(node.dw_max, kMaxResidual);
    const float A1 = std::max(std::fabs(slope[0]), std::fabs(slope[1])), A2 = std::max(std::fabs(slope[2]), std::fabs(slope[3]));
    const float c_min = 1.0f / std::sqrt(1.0f + A1 * A1 + A2 * A2);
    if (phi >= 0.9f * c_min) return true;  // the moved rays may leave the frustum's half-space
    for (int k = 0; k < 4; ++k) {
      slope[k] += phi * (1.0f + (k < 2 ? A1 : A2)) / (c_min - phi);
      offset[k] += D * (1.0f + std::fabs(slope[k]));
    }
  }
  if (z < -D - eps) return false;
  for (int k = 0; k < 4; ++k)
    if (y[k] > offset[k] + slope[k] * z + eps) return false;
  // A receiver lit from its front only (PointReceiver::crossing: w . n < 0): every direction
  // w ~ a + s_1 e1 + s_2 e2 with slopes inside the box has w . n >= 0 when the box's least
  // a . n + s_1 e1 . n + s_2 e2 . n is.
  const float m1 = glm::dot(e1, q.n), m2 = glm::dot(e2, q.n);
  const float least = glm::dot(a, q.n) + (m1 >= 0.0f ? -slope[1] * m1 : slope[0] * m1) + (m2 >= 0.0f ? -slope[3] * m2 : slope[2] * m2);
  return least < 1e-5f;
}

// The node's bound, grown for predicted rays: true when p may lie in one of its beams.
// moveWaveRay() limits the moves, so the growth is at most kMaxResidual |a| (s, 1) however large the
// node's derivatives.
bool nodeMayHold(const format::WaveNode& node, const WavefrontQuery& q, float a_len, float position_scale) {
  if (node.radius < 0.0f) return false;  // empty
  if (node.frustum) return frustumMayHold(node, q, a_len, position_scale);
  const glm::vec3 apex(node.centre[0], node.centre[1], node.centre[2]);
  const glm::vec3 axis(node.axis[0], node.axis[1], node.axis[2]);
  float c = node.cos_theta, s = node.sin_theta, radius = node.radius;
  if (a_len > 0.0f) {
    radius += a_len * std::min(node.dx_max, kMaxResidual * position_scale);
    // Widen the cone by at least the largest turn of a direction, asin(|a| dw_max) <= pi/2 |a| dw_max:
    // rotating (c, s) by the vector (1 - t^2 / 2, t) turns it by atan(t / (1 - t^2 / 2)) >= t.
    const float t = 1.5707963f * a_len * std::min(node.dw_max, kMaxResidual);
    if (t >= 1.2f) return true;
    const float ct = 1.0f - 0.5f * t * t;
    const float c2 = c * ct - s * t, s2 = s * ct + c * t;
    const float l = std::sqrt(c2 * c2 + s2 * s2);
    c = c2 / l, s = s2 / l;
  }
  // A cone of half-angle theta >= pi/2 bounds nothing: its complement (the back cone) is not
  // convex, and a line from a point near the cone along a direction inside it can cross the back
  // cone (the bunny's leaves spread that wide at its folds: tests/test_wavefront_tree.cpp).
  if (!(c > 0.0f)) return true;
  // A receiver lit from its front only (PointReceiver::crossing: w . n < 0): a cone narrower than
  // pi/2 whose every direction has w . n >= 0, i.e. axis . n >= sin(theta), lights nothing.
  if (glm::dot(axis, q.n) >= s + 1e-5f) return false;
  // Every line from a point within `radius` of the (convex) cone along one of its directions
  // stays within `radius` of it: the cone holds its own recession directions.
  return distanceToCone(q.p, apex, axis, c, s) <= radius;
}

// The flux density at the query point of the beams of leaf (bx, by).
glm::vec3 leafValue(const format::WavefrontPayload& w, std::uint32_t sheet, std::uint32_t bx, std::uint32_t by,
                    std::uint32_t path, const WavefrontQuery& q, const PointReceiver& at, bool predict) {
  const float tri_flux = 0.5f * q.spacing * q.spacing;
  glm::vec3 sum(0.0f);
  auto cross = [&](const std::uint8_t* rec, const std::uint8_t* moves_with) {
    const WaveRay r = moveWaveRay(w, rec, moves_with, q.a, predict);
    Crossing c;
    c.crosses = at.crossing(r.x, r.w, c.q);
    return c;
  };
  forEachLeafBeam<Crossing>(w, sheet, bx, by, path, cross, [&](const PatchRay<Crossing>* const m[3], float share, float, float) {
    if (!m[0]->value.crosses || !m[1]->value.crosses || !m[2]->value.crosses) return;
    const glm::vec2 qq[3] = {m[0]->value.q, m[1]->value.q, m[2]->value.q};
    float bary[3], area2;
    if (!footprintHoldsOrigin(qq, bary, area2)) return;
    sum += (share * tri_flux) * meanTransmittance(w, m[0]->record, m[1]->record, m[2]->record) / (0.5f * std::fabs(area2));
  });
  return sum;
}

}  // namespace

float distanceToCone(const glm::vec3& p, const glm::vec3& apex, const glm::vec3& axis, float cos_theta,
                     float sin_theta) noexcept {
  // In the half-plane of the axis and p: z along the axis, r away from it.
  const glm::vec3 v = p - apex;
  const float z = glm::dot(v, axis);
  const float r = std::sqrt(std::max(0.0f, glm::dot(v, v) - z * z));
  const float outside = r * cos_theta - z * sin_theta;  // |v| sin(angle - theta)
  if (!(outside > 0.0f)) return 0.0f;                   // inside the cone
  if (z * cos_theta + r * sin_theta > 0.0f) return outside;  // nearest point on the cone's side
  return glm::length(v);                                 // nearest point is the apex
}

glm::vec3 wavefrontValue(const format::WavefrontPayload& w, const WavefrontQuery& q) noexcept {
  PointReceiver at;
  if (!PointReceiver::make(q.p, q.n, at)) return glm::vec3(0.0f);
  const bool predict = w.derivatives && (q.a.x != 0.0f || q.a.y != 0.0f);
  const float a_len = predict ? glm::length(q.a) : 0.0f;
  const std::uint32_t B = format::waveBlocksPerSide(w.rays);
  glm::vec3 sum(0.0f);
  for (std::uint32_t s = 0; s < std::min(w.sheets, q.max_sheets); ++s) {
    // Depth-first over the tree; the reader refuses trees whose walk needs more than kWaveStackSize.
    std::uint32_t stack[format::kWaveStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const std::uint32_t k = stack[--top];
      const format::WaveNode node = w.node(s, k);
      if (!nodeMayHold(node, q, a_len, w.position_scale)) continue;
      if (node.leaf) {
        sum += leafValue(w, s, node.link % B, node.link / B, node.path, q, at, predict);
        continue;
      }
      for (std::uint32_t c = 0; c < node.children && top < int(format::kWaveStackSize); ++c) stack[top++] = node.link + c;
    }
  }
  return sum;
}

void wavefrontBlockBeams(const format::WavefrontPayload& w, std::uint32_t sheet, std::uint32_t bx, std::uint32_t by, float spacing,
                         const glm::vec2& a, std::vector<WaveBeam>& out, const WaveBeamPose* pose) {
  const bool predict = w.derivatives && (a.x != 0.0f || a.y != 0.0f);
  const float tri_flux = 0.5f * spacing * spacing;
  // Each record decoded once a patch: its moved ray and its transmittance (a ray is a vertex of up
  // to six beams).
  struct Moved {
    WaveRay r;
    glm::vec3 t{0.0f};
  };
  auto moved = [&](const std::uint8_t* rec, const std::uint8_t* moves_with) {
    Moved m{moveWaveRay(w, rec, moves_with, a, predict), decodeWaveTransmittance(w, rec)};
    if (pose != nullptr) poseWaveRay(m.r.x, m.r.w, pose->world, pose->offset);
    return m;
  };
  forEachLeafBeam<Moved>(w, sheet, bx, by, 0, moved, [&](const PatchRay<Moved>* const m[3], float share, float gx, float gy) {
    WaveBeam b;
    b.grid[0] = gx, b.grid[1] = gy;
    for (int c = 0; c < 3; ++c) b.x[c] = m[c]->value.r.x, b.w[c] = m[c]->value.r.w;
    // The mean transmittance of the three, summed in the order meanTransmittance() sums them.
    b.flux = (share * tri_flux) * ((m[0]->value.t + m[1]->value.t + m[2]->value.t) / 3.0f);
    if (pose != nullptr) b.flux *= pose->flux_scale;
    out.push_back(b);
  });
}

void wavefrontBeams(const format::WavefrontPayload& w, std::uint32_t sheet, float spacing, const glm::vec2& a,
                    std::vector<WaveBeam>& out, const WaveBeamPose* pose) {
  const std::uint32_t B = format::waveBlocksPerSide(w.rays);
  // About two beams a stored ray, and the ghosts' (format/wavefront_layout.h).
  out.reserve(out.size() + 2 * std::size_t(w.sheet[sheet].ray_count + w.sheet[sheet].ghost_count));
  for (std::uint32_t by = 0; by < B; ++by)
    for (std::uint32_t bx = 0; bx < B; ++bx) wavefrontBlockBeams(w, sheet, bx, by, spacing, a, out, pose);
}

}  // namespace caustica
