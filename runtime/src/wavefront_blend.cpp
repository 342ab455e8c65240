// The per-ray blend of a frame's wavefront samples (wavefront_blend.h).
#include "caustica/wavefront_blend.h"

#include "caustica/ray_grid_walk.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/wavefront_rays.h"

namespace caustica {
namespace {

// A ray of a sample's grid, moved and posed: world space.
struct GridRay {
  glm::vec3 x{0.0f}, w{0.0f}, t{0.0f};
  std::uint32_t signature = 0;  // the path signature itself (comparable across samples); 0: none
};

// Sheet `sheet` of a sample as a dense M x M grid of world-space rays.
void decodeGrid(const BlendSample& s, std::uint32_t sheet, std::vector<GridRay>& grid) {
  const format::WavefrontPayload& w = *s.payload;
  const std::uint32_t M = w.rays;
  const bool predict = w.derivatives && (s.angle.x != 0.0f || s.angle.y != 0.0f);
  grid.assign(std::size_t(M) * M, GridRay{});
  for (std::uint32_t j = 0; j < M; ++j)
    for (std::uint32_t i = 0; i < M; ++i) {
      const std::uint8_t* rec = w.record(sheet, i, j);
      if (rec == nullptr) continue;
      const WaveRay r = moveWaveRay(w, rec, rec, s.angle, predict);
      GridRay& g = grid[std::size_t(j) * M + i];
      g.x = s.world * (r.x - s.offset);
      g.w = glm::normalize(s.world * r.w);
      g.t = decodeWaveTransmittance(w, rec);
      g.signature = w.signature(sheet, r.signature);
    }
}

// The grid's ray at continuous coordinates f (ray (i, j) at (i, j)): bilinear over those of the
// four rays around it that are on path `signature`, their weights renormalised; false unless the
// nearest of the four is on it.
bool sampleGrid(const std::vector<GridRay>& grid, std::uint32_t M, const glm::vec2& f, std::uint32_t signature, GridRay& out) {
  const float fx = std::floor(f.x), fy = std::floor(f.y);
  if (!(fx >= 0.0f && fy >= 0.0f && fx < float(M) && fy < float(M))) return false;
  const std::uint32_t i0 = std::uint32_t(fx), j0 = std::uint32_t(fy);
  const float tx = f.x - fx, ty = f.y - fy;
  const std::uint32_t ni = i0 + (tx >= 0.5f ? 1u : 0u), nj = j0 + (ty >= 0.5f ? 1u : 0u);
  if (ni >= M || nj >= M || grid[std::size_t(nj) * M + ni].signature != signature) return false;
  out = GridRay{};
  glm::vec3 w(0.0f);
  float total = 0.0f;
  for (int c = 0; c < 4; ++c) {
    const std::uint32_t di = std::uint32_t(c & 1), dj = std::uint32_t(c >> 1);
    const float weight = (di ? tx : 1.0f - tx) * (dj ? ty : 1.0f - ty);
    if (weight <= 0.0f || i0 + di >= M || j0 + dj >= M) continue;
    const GridRay& g = grid[std::size_t(j0 + dj) * M + (i0 + di)];
    if (g.signature != signature) continue;
    out.x += weight * g.x, w += weight * g.w, out.t += weight * g.t;
    total += weight;
  }
  out.x /= total, out.t /= total;
  out.w = glm::normalize(w);
  out.signature = signature;
  return true;
}

// Continuous grid coordinates <-> the offset of the entry point in the light plane, in units of
// r_b along the sample's disk frame as posed (world space).
glm::vec3 entryOffset(const glm::vec2& f, std::uint32_t M, const glm::vec3& U, const glm::vec3& V) {
  const float step = 2.0f / float(M);
  return (-1.0f + (f.x + 0.5f) * step) * U + (-1.0f + (f.y + 0.5f) * step) * V;
}
glm::vec2 gridCoordinates(const glm::vec3& d, std::uint32_t M, const glm::vec3& U, const glm::vec3& V) {
  const float half = 0.5f * float(M);
  return glm::vec2((glm::dot(d, U) + 1.0f) * half - 0.5f, (glm::dot(d, V) + 1.0f) * half - 0.5f);
}

}  // namespace

void blendWavefronts(const BlendSample* samples, int count, float spacing, float scale, std::vector<WaveBeam>& out,
                     BlendStats& stats) {
  // 1. The samples that count, the base (the heaviest: its grid is the blend's), and each one's
  //    posed disk frame.
  std::vector<int> used;
  for (int k = 0; k < count; ++k)
    if (samples[k].weight > 0.0f && samples[k].payload != nullptr) used.push_back(k);
  if (used.empty()) return;
  const int base = *std::max_element(used.begin(), used.end(), [&](int a, int b) { return samples[a].weight < samples[b].weight; });
  const std::uint32_t M = samples[base].payload->rays;
  std::uint32_t sheets = samples[base].payload->sheets;
  for (int k : used) sheets = std::min(sheets, samples[k].payload->sheets);
  glm::vec3 U[3], V[3];
  float total = 0.0f;
  for (int k : used) {
    U[k] = glm::normalize(samples[k].world * samples[k].u);
    V[k] = glm::normalize(samples[k].world * samples[k].v);
    total += samples[k].weight;
  }
  const float tri_flux = 0.5f * spacing * spacing * scale * scale;

  std::vector<GridRay> grid[3], blended;
  std::vector<WaveBeam> own;
  for (std::uint32_t sheet = 0; sheet < sheets; ++sheet) {
    for (int k : used) decodeGrid(samples[k], sheet, grid[k]);
    // 2. Per ray of the base grid: each sample resampled at the same entry point; where all are
    //    on the base ray's path, their weighted mean (directions renormalised).
    blended.assign(std::size_t(M) * M, GridRay{});
    for (std::uint32_t j = 0; j < M; ++j)
      for (std::uint32_t i = 0; i < M; ++i) {
        const GridRay& b = grid[base][std::size_t(j) * M + i];
        if (b.signature == 0) continue;
        const glm::vec3 d = entryOffset(glm::vec2(float(i), float(j)), M, U[base], V[base]);
        GridRay sum;
        glm::vec3 w(0.0f);
        bool agree = true;
        for (int k : used) {
          GridRay r;
          if (k == base) {
            r = b;
          } else if (!sampleGrid(grid[k], M, gridCoordinates(d, M, U[k], V[k]), b.signature, r)) {
            agree = false;
            break;
          }
          const float wk = samples[k].weight / total;
          sum.x += wk * r.x, w += wk * r.w, sum.t += wk * r.t;
        }
        if (!agree) continue;
        sum.w = glm::normalize(w);
        sum.signature = b.signature;
        blended[std::size_t(j) * M + i] = sum;
      }
    // 3. The blended beams: base-grid triangles whose three rays agreed, on one path (ray_grid_walk.h).
    auto agreed = [&](const GridTriangle& g, const GridRay* r[3]) {
      for (int c = 0; c < 3; ++c) r[c] = &blended[std::size_t(g.j[c]) * M + g.i[c]];
      return isBeam(r[0]->signature, r[1]->signature, r[2]->signature);
    };
    forEachGridTriangle(0, M - 1, 0, M - 1, [&](const GridTriangle& g) {
      const GridRay* r[3];
      if (!agreed(g, r)) return;
      WaveBeam beam;
      for (int c = 0; c < 3; ++c) beam.x[c] = r[c]->x, beam.w[c] = r[c]->w;
      beam.flux = tri_flux * (r[0]->t + r[1]->t + r[2]->t) / 3.0f;
      beam.grid[0] = g.centroid[0];
      beam.grid[1] = g.centroid[1];
      stats.blended_flux += double(beam.flux.x + beam.flux.y + beam.flux.z) / 3.0;
      out.push_back(beam);
    });
    // 4. Elsewhere each sample's own beams (ghost beams included), weighted: those whose
    //    triangle's centroid, carried to the base grid, falls in no blended triangle.
    for (int k : used) {
      const BlendSample& s = samples[k];
      own.clear();
      wavefrontBeams(*s.payload, sheet, spacing, s.angle, own);
      for (WaveBeam& beam : own) {
        const glm::vec2 g =
            k == base ? glm::vec2(beam.grid[0], beam.grid[1])
                      : gridCoordinates(entryOffset(glm::vec2(beam.grid[0], beam.grid[1]), M, U[k], V[k]), M, U[base], V[base]);
        const float gx = std::floor(g.x), gy = std::floor(g.y);
        if (gx >= 0.0f && gy >= 0.0f && gx + 1.0f < float(M) && gy + 1.0f < float(M)) {
          const GridRay* r[3];
          if (agreed(gridTriangle(std::uint32_t(gx), std::uint32_t(gy), g.x - gx >= g.y - gy ? 0 : 1), r)) continue;
        }
        poseWaveBeam(beam, s.world, s.offset, (s.weight / total) * scale * scale);
        stats.fallback_flux += double(beam.flux.x + beam.flux.y + beam.flux.z) / 3.0;
        out.push_back(beam);
      }
    }
  }
}

}  // namespace caustica
