// The exact light map of a wavefront frame on a UV-mapped mesh (wavefront_mesh_light_map.h).
#include "caustica/wavefront_mesh_light_map.h"

#include <algorithm>
#include <cmath>
#include <new>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

#include "caustica/coverage_accumulation.h"

namespace caustica {
namespace {

constexpr int kCells = 16;  // the triangle grid's cells a side, over the reach's cube

bool finite(const glm::vec3& v) noexcept { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

float area2(const glm::vec2& a, const glm::vec2& b, const glm::vec2& c) noexcept {
  return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
}

// A box holding every point within the reach (centre c, radius R) that a beam may hold: a point of
// the beam is sum b_i x_i + sum s_i w_i (b on the simplex, s_i >= 0); along the directions' mean
// axis a, where every w_i . a >= cos theta > 0, the reach bounds sum s_i by
// S = (R + c . a - min x_i . a) / cos theta. Beams spread wider: the reach's cube.
void beamBox(const WaveBeam& b, const glm::vec3& c, float R, glm::vec3& lo, glm::vec3& hi) noexcept {
  lo = c - R, hi = c + R;
  const glm::vec3 sum = b.w[0] + b.w[1] + b.w[2];
  const float len = glm::length(sum);
  if (!(len > 1e-3f)) return;
  const glm::vec3 a = sum / len;
  const float cos_theta = std::min({glm::dot(b.w[0], a), glm::dot(b.w[1], a), glm::dot(b.w[2], a)}) - 1e-5f;
  if (!(cos_theta > 0.05f)) return;
  const float S = (R + glm::dot(c, a) - std::min({glm::dot(b.x[0], a), glm::dot(b.x[1], a), glm::dot(b.x[2], a)})) / cos_theta;
  if (!(S >= 0.0f)) {  // every origin beyond the reach's far side along a
    lo = glm::vec3(1.0f), hi = glm::vec3(0.0f);
    return;
  }
  const float pad = 1e-5f * (R + S + glm::length(c));
  const glm::vec3 xlo = glm::min(glm::min(b.x[0], b.x[1]), b.x[2]), xhi = glm::max(glm::max(b.x[0], b.x[1]), b.x[2]);
  glm::vec3 wlo(0.0f), whi(0.0f);
  for (int i = 0; i < 3; ++i) wlo = glm::min(wlo, b.w[i]), whi = glm::max(whi, b.w[i]);
  lo = glm::max(lo, xlo + S * wlo - pad), hi = glm::min(hi, xhi + S * whi + pad);
}

// Clips convex polygon in[0..n) to the half-plane left of a -> b (the counter-clockwise interior).
int clipToEdge(const glm::vec2* in, int n, const glm::vec2& a, const glm::vec2& b, glm::vec2* out) noexcept {
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const glm::vec2& p = in[k];
    const glm::vec2& q = in[(k + 1) % n];
    const float sp = area2(a, b, p), sq = area2(a, b, q);
    if (sp >= 0.0f) out[m++] = p;
    if ((sp > 0.0f && sq < 0.0f) || (sp < 0.0f && sq > 0.0f)) out[m++] = p + (sp / (sp - sq)) * (q - p);
  }
  return m;
}

}  // namespace

WavefrontMeshLightMap::Begin WavefrontMeshLightMap::begin(const CausticAsset& asset, const CausticFrame& frame, const ReceiverMesh& mesh,
                                                          int res, int bands) noexcept {
  asset_ = nullptr;
  if (!asset.hasBeams() || !frame.valid || frame.asset != asset.id()) return Begin::NotAWavefrontFrame;
  if (res < 1 || res > 16384 || mesh.positions == nullptr || mesh.uvs == nullptr || (mesh.indices == nullptr && mesh.triangle_count > 0))
    return Begin::BadMesh;
  for (std::size_t i = 0; i < mesh.vertex_count; ++i)
    if (!finite(mesh.positions[i]) || !std::isfinite(mesh.uvs[i].x) || !std::isfinite(mesh.uvs[i].y)) return Begin::BadMesh;
  for (std::size_t i = 0; i < 3 * mesh.triangle_count; ++i)
    if (mesh.indices[i] >= mesh.vertex_count) return Begin::BadMesh;
  frame_ = frame;
  res_ = res;
  steps_ = frame.options.wave_blend == WaveBlend::PerRay ? 1 : frame.count;
  centre_ = frame.centre_world;
  reach_ = asset.frameReach(frame);
  try {
    // 1. The triangles that meet the reach's cube and have an area in the world and in the map;
    //    each its texel map q -> uv0 + (to_u, to_v) . (q - P0), by the dual basis of its edges.
    tris_.clear();
    const float R = reach_, fres = float(res);
    for (std::size_t t = 0; t < mesh.triangle_count; ++t) {
      const std::uint32_t* v = mesh.indices + 3 * t;
      Triangle tri;
      for (int c = 0; c < 3; ++c) tri.P[c] = mesh.positions[v[c]], tri.uv[c] = mesh.uvs[v[c]] * fres;
      tri.box_lo = glm::min(glm::min(tri.P[0], tri.P[1]), tri.P[2]), tri.box_hi = glm::max(glm::max(tri.P[0], tri.P[1]), tri.P[2]);
      if (glm::any(glm::greaterThan(tri.box_lo, centre_ + R)) || glm::any(glm::lessThan(tri.box_hi, centre_ - R))) continue;
      const glm::vec3 e1 = tri.P[1] - tri.P[0], e2 = tri.P[2] - tri.P[0], n = glm::cross(e1, e2);
      const float ln = glm::length(n);
      const float uv_area2 = area2(tri.uv[0], tri.uv[1], tri.uv[2]);
      if (!(ln > 0.0f) || !(std::fabs(uv_area2) > 0.0f)) continue;
      tri.normal = n / ln;
      const glm::vec3 g1 = glm::cross(e2, tri.normal) / glm::dot(e1, glm::cross(e2, tri.normal));
      const glm::vec3 g2 = glm::cross(tri.normal, e1) / glm::dot(e2, glm::cross(tri.normal, e1));
      const glm::vec2 f1 = tri.uv[1] - tri.uv[0], f2 = tri.uv[2] - tri.uv[0];
      tri.to_u = f1.x * g1 + f2.x * g2, tri.to_v = f1.y * g1 + f2.y * g2;
      if (uv_area2 < 0.0f) std::swap(tri.uv[1], tri.uv[2]), std::swap(tri.P[1], tri.P[2]);  // counter-clockwise in the map
      tri.lo = glm::min(glm::min(tri.uv[0], tri.uv[1]), tri.uv[2]), tri.hi = glm::max(glm::max(tri.uv[0], tri.uv[1]), tri.uv[2]);
      tris_.push_back(tri);
    }
    // 2. The triangle grid: each triangle listed in the cells its box meets.
    const float cell = 2.0f * R / float(kCells);
    auto cellOf = [&](float x, float c) { return std::clamp(int(std::floor((x - c + R) / cell)), 0, kCells - 1); };
    cell_first_.assign(std::size_t(kCells) * kCells * kCells + 1, 0);
    auto eachCell = [&](const glm::vec3& lo, const glm::vec3& hi, auto&& f) {
      const int x0 = cellOf(lo.x, centre_.x), x1 = cellOf(hi.x, centre_.x), y0 = cellOf(lo.y, centre_.y), y1 = cellOf(hi.y, centre_.y);
      const int z0 = cellOf(lo.z, centre_.z), z1 = cellOf(hi.z, centre_.z);
      for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) f((std::size_t(z) * kCells + std::size_t(y)) * kCells + std::size_t(x));
    };
    for (const Triangle& tri : tris_) eachCell(tri.box_lo, tri.box_hi, [&](std::size_t c) { ++cell_first_[c + 1]; });
    for (std::size_t c = 1; c < cell_first_.size(); ++c) cell_first_[c] += cell_first_[c - 1];
    cell_tris_.resize(cell_first_.back());
    std::vector<std::uint32_t> fill(cell_first_.begin(), cell_first_.end() - 1);
    for (std::size_t t = 0; t < tris_.size(); ++t)
      eachCell(tris_[t].box_lo, tris_[t].box_hi, [&](std::size_t c) { cell_tris_[fill[c]++] = std::uint32_t(t); });
    // 3. Each texel's world area of surface: the triangles' exact coverage of it, each weighted
    //    by its world area per texel area. Then zero where the texel's centre maps beyond the
    //    reach: the centre's point on the triangle that holds it, else on the one it lies
    //    nearest outside of (barycentric weights clamped), among those whose box holds it.
    std::vector<glm::dvec3> coverage(coverageBufferSize(res));
    std::vector<glm::vec3> covered(std::size_t(res) * std::size_t(res), glm::vec3(0.0f));
    std::vector<float> outside_by(std::size_t(res) * std::size_t(res), INFINITY);
    std::vector<unsigned char> beyond(std::size_t(res) * std::size_t(res), 0);
    for (const Triangle& tri : tris_) {
      const float texels_per_area = glm::length(glm::cross(tri.to_u, tri.to_v));  // the texel map's area scale
      accumulateTriangle(tri.uv, glm::vec3(1.0f / texels_per_area), res, 0, res, coverage.data());
      const float a = area2(tri.uv[0], tri.uv[1], tri.uv[2]);
      const int x0 = std::max(0, int(std::floor(tri.lo.x))), x1 = std::min(res - 1, int(std::floor(tri.hi.x)));
      const int y0 = std::max(0, int(std::floor(tri.lo.y))), y1 = std::min(res - 1, int(std::floor(tri.hi.y)));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const glm::vec2 q(float(x) + 0.5f, float(y) + 0.5f);
          float w[3], outside = 0.0f;
          for (int c = 0; c < 3; ++c) w[c] = area2(tri.uv[(c + 1) % 3], tri.uv[(c + 2) % 3], q) / a, outside = std::max(outside, -w[c]);
          const std::size_t i = std::size_t(y) * std::size_t(res) + std::size_t(x);
          if (!(outside < outside_by[i])) continue;
          for (float& wc : w) wc = std::max(wc, 0.0f);
          const glm::vec3 p = (w[0] * tri.P[0] + w[1] * tri.P[1] + w[2] * tri.P[2]) / (w[0] + w[1] + w[2]);
          outside_by[i] = outside;
          beyond[i] = glm::length(p - centre_) > R ? 1 : 0;
        }
    }
    resolveCoverage(coverage.data(), res, 0, res, covered.data());
    area_.resize(covered.size());
    for (std::size_t i = 0; i < covered.size(); ++i) area_[i] = beyond[i] ? 0.0f : covered[i].x;
    for (int k = 0; k < steps_; ++k) seen_[k].assign(tris_.size(), 0xffffffffu);
  } catch (const std::bad_alloc&) {
    return Begin::OutOfMemory;
  }
  if (!splat_.begin(res, bands, steps_)) return Begin::BadMesh;
  asset_ = &asset;
  return Begin::Ok;
}

bool WavefrontMeshLightMap::addSample(int k) noexcept {
  if (asset_ == nullptr || k < 0 || k >= steps_) return false;
  std::vector<WaveBeam>& beams = beams_[k];
  std::vector<FootprintBands::Footprint>& pieces = splat_.list(k);
  std::vector<std::uint32_t>& seen = seen_[k];
  beams.clear(), pieces.clear();
  const bool made = frame_.options.wave_blend == WaveBlend::PerRay ? asset_->frameBlendedBeams(frame_, beams) : asset_->frameBeams(frame_, k, beams);
  if (!made) return false;
  const float R = reach_, cell = 2.0f * R / float(kCells), fres = float(res_);
  auto cellOf = [&](float x, float c) { return std::clamp(int(std::floor((x - c + R) / cell)), 0, kCells - 1); };
  std::fill(seen.begin(), seen.end(), 0xffffffffu);
  try {
    for (std::size_t bi = 0; bi < beams.size(); ++bi) {
      const WaveBeam& b = beams[bi];
      glm::vec3 lo, hi;
      beamBox(b, centre_, R, lo, hi);
      if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) continue;
      const int x0 = cellOf(lo.x, centre_.x), x1 = cellOf(hi.x, centre_.x), y0 = cellOf(lo.y, centre_.y), y1 = cellOf(hi.y, centre_.y);
      const int z0 = cellOf(lo.z, centre_.z), z1 = cellOf(hi.z, centre_.z);
      // A box over more cells than there are triangles: every triangle, once (no cells).
      const bool all = std::size_t(x1 - x0 + 1) * std::size_t(y1 - y0 + 1) * std::size_t(z1 - z0 + 1) >= tris_.size();
      for (int z = z0; z <= (all ? z0 : z1); ++z)
        for (int y = y0; y <= (all ? y0 : y1); ++y)
          for (int x = x0; x <= (all ? x0 : x1); ++x) {
            const std::size_t c = (std::size_t(z) * kCells + std::size_t(y)) * kCells + std::size_t(x);
            const std::uint32_t e0 = all ? 0u : cell_first_[c], e1 = all ? std::uint32_t(tris_.size()) : cell_first_[c + 1];
            for (std::uint32_t e = e0; e < e1; ++e) {
              const std::uint32_t t = all ? e : cell_tris_[e];
              if (seen[t] == std::uint32_t(bi)) continue;  // met in another cell already
              seen[t] = std::uint32_t(bi);
              const Triangle& tri = tris_[t];
              if (glm::any(glm::greaterThan(tri.box_lo, hi)) || glm::any(glm::lessThan(tri.box_hi, lo))) continue;
              // The footprint: each ray's crossing of the triangle's plane from its front, in
              // texel coordinates; none grazing the plane beyond a map's width outside the map
              // (as the plane's map drops what crosses beyond the plane's width: waveBeamFootprint).
              glm::vec2 fp[3];
              bool ok = true;
              for (int r = 0; r < 3 && ok; ++r) {
                const float den = glm::dot(b.w[r], tri.normal);
                const float lambda = glm::dot(tri.P[0] - b.x[r], tri.normal) / den;
                ok = den < 0.0f && lambda > 0.0f;
                if (!ok) break;
                const glm::vec3 d = b.x[r] + lambda * b.w[r] - tri.P[0];
                fp[r] = tri.uv[0] + glm::vec2(glm::dot(tri.to_u, d), glm::dot(tri.to_v, d));
                ok = fp[r].x > -fres && fp[r].x < 2.0f * fres && fp[r].y > -fres && fp[r].y < 2.0f * fres;
              }
              if (!ok) continue;
              // Its part on the triangle, each piece a share of the flux by its area (all of it
              // when the footprint lies wholly inside, or has collapsed onto a point inside).
              const glm::vec2 box_lo = glm::min(glm::min(fp[0], fp[1]), fp[2]), box_hi = glm::max(glm::max(fp[0], fp[1]), fp[2]);
              if (box_hi.x < tri.lo.x || box_hi.y < tri.lo.y || box_lo.x > tri.hi.x || box_lo.y > tri.hi.y) continue;
              // Clipped in coordinates relative to the footprint's first corner: near a caustic
              // footprints shrink to 1e-5 texels, and areas in absolute coordinates would lose
              // their shares to rounding (as clippedArea in wavefront_splat.cpp).
              const glm::vec2 origin = fp[0];
              const glm::vec2 rel[3] = {glm::vec2(0.0f), fp[1] - origin, fp[2] - origin};
              const glm::vec2 edge[3] = {tri.uv[0] - origin, tri.uv[1] - origin, tri.uv[2] - origin};
              glm::vec2 poly[2][9];
              int n = 3;
              const float a_fp = area2(rel[0], rel[1], rel[2]);
              for (int r = 0; r < 3; ++r) poly[0][r] = rel[a_fp < 0.0f ? (3 - r) % 3 : r];
              int cur = 0;
              bool inside = true;
              for (int side = 0; side < 3 && n > 0; ++side) {
                const glm::vec2 &ea = edge[side], &eb = edge[(side + 1) % 3];
                for (int r = 0; r < 3; ++r) inside = inside && area2(ea, eb, rel[r]) >= 0.0f;
                n = clipToEdge(poly[cur], n, ea, eb, poly[1 - cur]);
                cur = 1 - cur;
              }
              const float whole = 0.5f * std::fabs(a_fp);
              if (inside || !(whole > 1e-6f)) {
                if (!inside) {  // collapsed: where its centroid lies
                  const glm::vec2 m = (rel[0] + rel[1] + rel[2]) / 3.0f;
                  bool in = true;
                  for (int side = 0; side < 3; ++side) in = in && area2(edge[side], edge[(side + 1) % 3], m) >= 0.0f;
                  if (!in) continue;
                }
                pieces.push_back(FootprintBands::Footprint{{fp[0], fp[1], fp[2]}, b.flux});
                continue;
              }
              for (int r = 1; r + 1 < n; ++r) {
                const glm::vec2 &p0 = poly[cur][0], &p1 = poly[cur][r], &p2 = poly[cur][r + 1];
                const float part = 0.5f * std::fabs(area2(p0, p1, p2));
                if (part > 0.0f) pieces.push_back(FootprintBands::Footprint{{origin + p0, origin + p1, origin + p2}, b.flux * (part / whole)});
              }
            }
          }
    }
  } catch (const std::bad_alloc&) {
    return false;
  }
  return true;
}

bool WavefrontMeshLightMap::bin() noexcept { return asset_ != nullptr && splat_.bin(); }

void WavefrontMeshLightMap::splatBand(int b, glm::vec3* image) noexcept {
  if (asset_ == nullptr || b < 0 || b >= splat_.bands()) return;
  // The flux in each texel (a unit pixel area: texel coordinates), then over its surface's area.
  ReceiverPlane texels;
  texels.res = res_, texels.extent = 0.5f * float(res_);  // pixelArea() = 1
  splat_.splatBand(b, texels, image);
  int r0, r1;
  splat_.bandRows(b, r0, r1);
  for (std::size_t i = std::size_t(r0) * std::size_t(res_); i < std::size_t(r1) * std::size_t(res_); ++i)
    image[i] = area_[i] > 0.0f ? image[i] / area_[i] : glm::vec3(0.0f);
}

std::size_t WavefrontMeshLightMap::bytes() const noexcept {
  std::size_t n = splat_.bytes() + tris_.capacity() * sizeof(Triangle) + (cell_first_.capacity() + cell_tris_.capacity()) * 4 +
                  area_.capacity() * sizeof(float);
  for (int k = 0; k < CausticFrame::kMaxSamples; ++k) n += beams_[k].capacity() * sizeof(WaveBeam) + seen_[k].capacity() * 4;
  return n;
}

}  // namespace caustica
