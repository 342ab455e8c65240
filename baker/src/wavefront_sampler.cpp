// A wavefront light sample: ray grids, derivatives, beam tree, payload (wavefront_sampler.h).
#include "caustica/baker/wavefront_sampler.h"

#include "caustica/ray_grid_walk.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/exit_rays.h"
#include "caustica/baker/light_plane.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/format/wavefront_layout.h"
#include "caustica/rotation.h"
#include "caustica/wavefront_lookup.h"
#include "caustica/wavefront_rays.h"

namespace caustica {
namespace {

constexpr std::uint32_t kEdge = format::kWavefrontBlockEdge;

// A stored ray as the lookup will decode it.
struct DecodedRay {
  bool stored = false;
  glm::vec3 x{0.0f}, w{0.0f};
  float dx = 0.0f, dw = 0.0f;  // |Dx|_F, |Dw|_F
};

// The cone bound of a set of decoded rays (format/wavefront_layout.h "Tree"): every line x + t w,
// t >= 0, within `radius` of the cone. Axis: the mean direction; half-angle: the widest ray from
// it; apex: the exit points' centroid, or moved back along the axis until every exit point is
// ahead of it, whichever leaves the narrower bound at the exit points' depth.
format::WaveNode coneOf(const std::vector<std::uint32_t>& rays, const std::vector<DecodedRay>& dec, float r_b,
                        const glm::vec3& axis, bool has_axis, const glm::vec3& centroid) {
  format::WaveNode node;
  float cos_theta = has_axis ? 1.0f : -1.0f;
  float h_back = 0.0f;
  for (std::uint32_t k : rays) {
    cos_theta = std::min(cos_theta, glm::dot(dec[k].w, axis) / glm::length(dec[k].w));
    h_back = std::max(h_back, glm::dot(centroid - dec[k].x, axis));
  }
  // A margin for the rounding of the lookup's float arithmetic: 1e-4 rad, 1e-4 r_b.
  const float theta = std::min(3.14159265f, std::acos(std::clamp(cos_theta, -1.0f, 1.0f)) + 1e-4f);
  const float c = std::cos(theta), s = std::sin(theta);
  float best = -1.0f, best_score = 0.0f;
  glm::vec3 best_apex = centroid;
  for (float h : {0.0f, h_back}) {
    const glm::vec3 apex = centroid - h * axis;
    float radius = 0.0f;
    for (std::uint32_t k : rays) radius = std::max(radius, distanceToCone(dec[k].x, apex, axis, c, s));
    const float score = radius + (theta < 1.4f ? h * std::tan(theta) : 0.0f);
    if (best < 0.0f || score < best_score) best = radius, best_score = score, best_apex = apex;
  }
  for (int k = 0; k < 3; ++k) node.centre[k] = best_apex[k], node.axis[k] = axis[k];
  node.radius = best + 1e-4f * r_b;
  node.cos_theta = c;
  node.sin_theta = s;
  return node;
}

// The frustum bound (format/wavefront_layout.h "WaveNode"), computed in the frame the reader will
// rebuild from the stored f16 axis, with the slopes it will read; false where a ray leaves at more
// than ~78 degrees from the axis (slopes past 5) or a bound leaves the f16 range: a cone then.
bool frustumOf(const std::vector<std::uint32_t>& rays, const std::vector<DecodedRay>& dec, float r_b, float position_scale,
               const glm::vec3& axis, const glm::vec3& centroid, format::WaveNode& node) {
  // 1. The frame of the axis as stored.
  node.frustum = true;
  node.radius = 0.0f;
  for (int k = 0; k < 3; ++k) node.axis[k] = format::halfToFloat(format::floatToHalf(axis[k]));
  if (!format::waveFrustumFrame(node.axis, node.frame)) return false;
  const glm::vec3 a(node.frame[0][0], node.frame[0][1], node.frame[0][2]);
  const glm::vec3 e1(node.frame[1][0], node.frame[1][1], node.frame[1][2]), e2(node.frame[2][0], node.frame[2][1], node.frame[2][2]);
  const glm::vec3 d[4] = {e1, -e1, e2, -e2};
  // 2. The origin on the axis behind every exit point (z >= 0 for all).
  float z_min = 0.0f;
  for (std::uint32_t k : rays) {
    if (glm::dot(dec[k].w, a) < 0.2f * glm::length(dec[k].w)) return false;
    z_min = std::min(z_min, glm::dot(dec[k].x - centroid, a));
  }
  const glm::vec3 o = centroid + z_min * a;
  for (int k = 0; k < 3; ++k) node.centre[k] = o[k];
  // 3. Per direction: the largest slope (as the reader will read it), then the offset that puts
  //    every exit point under the plane. Margins for the lookup's rounding: 1e-4, 1e-4 r_b.
  for (int j = 0; j < 4; ++j) {
    float slope = -1e30f;
    for (std::uint32_t k : rays) slope = std::max(slope, glm::dot(dec[k].w, d[j]) / glm::dot(dec[k].w, a));
    const std::uint16_t q = format::halfAtLeast(slope + 1e-4f);
    node.slope[j] = format::halfToFloat(q);
    float offset = -1e30f;
    for (std::uint32_t k : rays) {
      const glm::vec3 v = dec[k].x - o;
      offset = std::max(offset, glm::dot(v, d[j]) - node.slope[j] * std::max(0.0f, glm::dot(v, a)));
    }
    node.offset[j] = offset + 1e-4f * r_b;
    if (!(std::fabs(node.slope[j]) < 1000.0f) || !(std::fabs(node.offset[j]) < 60000.0f * position_scale)) return false;
  }
  return true;
}

// The bound of a set of decoded rays: a frustum where the rays allow one, else a cone; with the
// largest derivatives of its rays.
format::WaveNode boundOf(const std::vector<std::uint32_t>& rays, const std::vector<DecodedRay>& dec, float r_b, float position_scale) {
  if (rays.empty()) return format::WaveNode{};  // radius -1: empty
  glm::vec3 sum_w(0.0f), centroid(0.0f);
  for (std::uint32_t k : rays) sum_w += dec[k].w, centroid += dec[k].x;
  centroid /= float(rays.size());
  const float lw = glm::length(sum_w);
  const bool has_axis = lw > 1e-3f * float(rays.size());
  const glm::vec3 axis = has_axis ? sum_w / lw : glm::vec3(0, 0, 1);
  format::WaveNode node;
  if (!has_axis || !frustumOf(rays, dec, r_b, position_scale, axis, centroid, node)) node = coneOf(rays, dec, r_b, axis, has_axis, centroid);
  for (std::uint32_t k : rays) node.dx_max = std::max(node.dx_max, dec[k].dx), node.dw_max = std::max(node.dw_max, dec[k].dw);
  return node;
}

// A ghost of path `sig` at ray (i, j): that path's exit map extrapolated linearly from its rays
// beyond, 2 r(q + d) - r(q + 2d) averaged over the grid directions d where both exist (ghosts,
// format/wavefront_layout.h). False where no direction has two rays of the path.
bool extrapolateGhost(const RayGrid& g, const std::vector<WaveRayDerivatives>* deriv, int i, int j, std::uint32_t sig,
                      ExitRay& out, WaveRayDerivatives& dout) {
  static const int dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  ExitRay sum;
  WaveRayDerivatives dsum;
  int n = 0;
  for (const auto& d : dirs) {
    const int i1 = i + d[0], j1 = j + d[1], i2 = i + 2 * d[0], j2 = j + 2 * d[1];
    if (i2 < 0 || j2 < 0 || i2 >= g.m || j2 >= g.m || i1 < 0 || j1 < 0 || i1 >= g.m || j1 >= g.m) continue;
    const ExitRay &r1 = g.at(i1, j1), &r2 = g.at(i2, j2);
    if (r1.signature != sig || r2.signature != sig) continue;
    sum.origin += 2.0f * r1.origin - r2.origin;
    sum.direction += 2.0f * r1.direction - r2.direction;
    sum.transmittance += r1.transmittance;
    if (deriv != nullptr) {
      const WaveRayDerivatives &d1 = (*deriv)[std::size_t(j1) * std::size_t(g.m) + std::size_t(i1)],
                               &d2 = (*deriv)[std::size_t(j2) * std::size_t(g.m) + std::size_t(i2)];
      for (int k = 0; k < 2; ++k) dsum.dx[k] += 2.0f * d1.dx[k] - d2.dx[k], dsum.dw[k] += 2.0f * d1.dw[k] - d2.dw[k];
    }
    ++n;
  }
  if (n == 0 || !(glm::length(sum.direction) > 0.0f)) return false;
  out.origin = sum.origin / float(n);
  out.direction = glm::normalize(sum.direction);
  out.transmittance = sum.transmittance / float(n);
  out.signature = sig;
  for (int k = 0; k < 2; ++k) dout.dx[k] = dsum.dx[k] / float(n), dout.dw[k] = dsum.dw[k] / float(n);
  return true;
}

// Where no direction has two rays of the path (a sliver one ray wide), its map's gradient traced:
// from each neighbour a on the path, the ray entering a quarter (then a sixteenth) of the way
// towards (i, j); where it keeps the path, r(a) + (r_t - r(a)) / t extrapolates it to (i, j).
struct GhostTracer {
  const Caster& caster;
  const LightPlane& plane;
  ExitRaySettings settings;
  bool trace(const RayGrid& g, const std::vector<WaveRayDerivatives>* deriv, int i, int j, std::uint32_t sig, ExitRay& out,
             WaveRayDerivatives& dout) const {
    const float step = 2.0f / float(g.m);
    auto entry = [&](float fi, float fj) { return plane.at(-1.0f + (fi + 0.5f) * step, -1.0f + (fj + 0.5f) * step); };
    ExitRay sum;
    int n = 0;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const int ai = i + di, aj = j + dj;
        if ((di == 0 && dj == 0) || ai < 0 || aj < 0 || ai >= g.m || aj >= g.m || g.at(ai, aj).signature != sig) continue;
        const ExitRay& a = g.at(ai, aj);
        for (float t : {0.25f, 0.0625f}) {
          const ExitRay r = traceExitRay(caster, settings, entry(float(ai) - t * float(di), float(aj) - t * float(dj)),
                                         plane.direction, 3);
          if (r.signature != sig) continue;
          sum.origin += a.origin + (r.origin - a.origin) / t;
          sum.direction += a.direction + (r.direction - a.direction) / t;
          sum.transmittance += a.transmittance;
          if (n == 0 && deriv != nullptr) dout = (*deriv)[std::size_t(aj) * std::size_t(g.m) + std::size_t(ai)];
          ++n;
          break;
        }
      }
    if (n == 0 || !(glm::length(sum.direction) > 0.0f)) return false;
    out.origin = sum.origin / float(n);
    out.direction = glm::normalize(sum.direction);
    out.transmittance = sum.transmittance / float(n);
    out.signature = sig;
    return true;
  }
};

// One sheet of a sample: its rays, ghosts, blocks and tree.
format::WaveSheetBytes encodeSheet(const RayGrid& g, const std::vector<WaveRayDerivatives>* deriv, const glm::vec3& O,
                                   float r_b, const WavefrontSettings& s, float position_scale, const GhostTracer& tracer,
                                   WavefrontStats& stats) {
  const std::uint32_t M = std::uint32_t(g.m), B = format::waveBlocksPerSide(M);
  const std::size_t N = std::size_t(M) * M;
  auto idx = [M](std::uint32_t i, std::uint32_t j) { return std::size_t(j) * M + i; };
  auto blockOf = [B](std::uint32_t i, std::uint32_t j) { return std::size_t(j / kEdge) * B + i / kEdge; };
  auto bitOf = [](std::uint32_t i, std::uint32_t j) { return (j % kEdge) * kEdge + i % kEdge; };

  // 1. Signatures, 1-based, in order of first use; past 65535 a sheet cannot index them (dropped).
  format::WaveSheetBytes out;
  std::unordered_map<std::uint32_t, std::uint32_t> sig_index;
  std::vector<std::uint32_t> ray_sig(N, 0);  // 0: no ray stored
  for (std::size_t k = 0; k < N; ++k) {
    if (g.rays[k].signature == 0) continue;
    auto [it, fresh] = sig_index.try_emplace(g.rays[k].signature, std::uint32_t(out.signatures.size() + 1));
    if (fresh && out.signatures.size() == 0xFFFFu) {
      sig_index.erase(it);
      ++stats.signatures_dropped;
      continue;
    }
    if (fresh) out.signatures.push_back(g.rays[k].signature);
    ray_sig[k] = it->second;
  }

  // 2. Triangles: beams, and the ghosts the others need: per path among a triangle's rays, one at
  //    each vertex that is not on it.
  struct GhostKey {
    std::uint32_t i, j, sig;
  };
  std::vector<GhostKey> wanted;
  forEachGridTriangle(0, M - 1, 0, M - 1, [&](const GridTriangle& tri) {
    std::uint32_t sig[3];
    glm::vec3 T(0.0f);
    for (int c = 0; c < 3; ++c) {
      sig[c] = ray_sig[idx(tri.i[c], tri.j[c])];
      T += g.rays[idx(tri.i[c], tri.j[c])].transmittance / 3.0f;
    }
    const double flux = (T.x + T.y + T.z) / 3.0;
    if (isBeam(sig[0], sig[1], sig[2])) {
      ++stats.beams;
      stats.beam_flux += flux;
      return;
    }
    if (sig[0] != 0 && sig[1] != 0 && sig[2] != 0) stats.split_flux += flux;
    forEachPathOnce(sig, [&](int a) {
      for (int c = 0; c < 3; ++c)
        if (sig[c] != sig[a]) wanted.push_back({tri.i[c], tri.j[c], sig[a]});
    });
  });
  std::sort(wanted.begin(), wanted.end(), [&](const GhostKey& a, const GhostKey& b) {
    const std::size_t ba = blockOf(a.i, a.j), bb = blockOf(b.i, b.j);
    if (ba != bb) return ba < bb;
    return std::make_tuple(bitOf(a.i, a.j), a.sig) < std::make_tuple(bitOf(b.i, b.j), b.sig);
  });
  wanted.erase(std::unique(wanted.begin(), wanted.end(),
                           [](const GhostKey& a, const GhostKey& b) { return a.i == b.i && a.j == b.j && a.sig == b.sig; }),
               wanted.end());

  // 3. Records in block order and the block tables; each decoded as the lookup will. `dec` holds
  //    the rays (indices < N) and then the ghosts.
  format::WavefrontPayload view;  // what decodeWaveRay() needs
  view.encoding = s.encoding;
  view.position_scale = position_scale;
  view.derivatives = deriv != nullptr;
  view.ray_bytes = format::waveRayBytes(s.encoding, deriv != nullptr);
  const std::size_t bytes = view.ray_bytes;
  std::vector<DecodedRay> dec(N);
  auto decodeInto = [&](const std::uint8_t* rec, DecodedRay& dr) {
    const WaveRay back = decodeWaveRay(view, rec);
    dr.stored = true;
    dr.x = back.x;
    dr.w = back.w;
    if (deriv != nullptr) {
      const WaveRayDerivatives db = decodeWaveDerivatives(view, rec);
      dr.dx = std::sqrt(glm::dot(db.dx[0], db.dx[0]) + glm::dot(db.dx[1], db.dx[1]));
      dr.dw = std::sqrt(glm::dot(db.dw[0], db.dw[0]) + glm::dot(db.dw[1], db.dw[1]));
    }
  };
  out.blocks.assign(std::size_t(B) * B * format::kBlockEntryBytes, 0);
  std::uint32_t count = 0;
  for (std::uint32_t by = 0; by < B; ++by)
    for (std::uint32_t bx = 0; bx < B; ++bx) {
      std::uint32_t mask = 0;
      const std::uint32_t first = count;
      for (std::uint32_t bit = 0; bit < kEdge * kEdge; ++bit) {
        const std::uint32_t i = bx * kEdge + bit % kEdge, j = by * kEdge + bit / kEdge;
        if (i >= M || j >= M || ray_sig[idx(i, j)] == 0) continue;
        const ExitRay& r = g.rays[idx(i, j)];
        const std::size_t at = out.rays.size();
        out.rays.resize(at + bytes);
        packWaveRay(s.encoding, position_scale, r.origin - O, r.direction, r.transmittance, ray_sig[idx(i, j)],
                    deriv != nullptr ? &(*deriv)[idx(i, j)] : nullptr, &out.rays[at]);
        decodeInto(&out.rays[at], dec[idx(i, j)]);
        mask |= 1u << bit;
        ++count;
      }
      std::uint8_t* e = &out.blocks[(std::size_t(by) * B + bx) * format::kBlockEntryBytes];
      format::storeU32(e, mask != 0 ? first : format::kNoRays);
      e[4] = std::uint8_t(mask & 0xFFu);
      e[5] = std::uint8_t(mask >> 8);
    }
  stats.rays_stored += count;
  // Ghosts, where the path's map extrapolates.
  const std::size_t ghost_base = format::waveRayBytes(s.encoding, false), ghost_bytes = ghost_base + format::kGhostSuffixBytes;
  out.ghost_blocks.assign(std::size_t(B) * B * format::kBlockEntryBytes, 0);
  for (std::size_t b = 0; b < std::size_t(B) * B; ++b) format::storeU32(&out.ghost_blocks[b * format::kBlockEntryBytes], format::kNoRays);
  std::unordered_map<std::uint64_t, std::uint32_t> ghost_at;  // (ray index, sig) -> index into dec
  std::uint32_t ghosts = 0;
  for (const GhostKey& k : wanted) {
    ExitRay r;
    WaveRayDerivatives d;
    if (ghosts == 0xFFFFFFFEu) break;
    const std::uint32_t sig = out.signatures[k.sig - 1];
    if (!extrapolateGhost(g, deriv, int(k.i), int(k.j), sig, r, d) && !tracer.trace(g, deriv, int(k.i), int(k.j), sig, r, d)) continue;
    // Outside the fixed-point span the ghost would wrap: not stored.
    const glm::vec3 rel = r.origin - O;
    if (std::max({std::fabs(rel.x), std::fabs(rel.y), std::fabs(rel.z)}) > position_scale) continue;
    const std::size_t b = blockOf(k.i, k.j);
    std::uint8_t* e = &out.ghost_blocks[b * format::kBlockEntryBytes];
    if (format::loadU32(e) == format::kNoRays) format::storeU32(e, ghosts), e[4] = e[5] = 0;
    const std::uint32_t in_block = std::uint32_t(e[4] | (e[5] << 8)) + 1;
    if (in_block > 0xFFFFu) continue;
    e[4] = std::uint8_t(in_block & 0xFFu), e[5] = std::uint8_t(in_block >> 8);
    const std::size_t at = out.ghosts.size();
    out.ghosts.resize(at + ghost_bytes, 0);
    packWaveRay(s.encoding, position_scale, rel, r.direction, r.transmittance, k.sig, nullptr, &out.ghosts[at]);
    out.ghosts[at + ghost_base] = std::uint8_t(bitOf(k.i, k.j));
    // Decoded without derivatives: a ghost moves with a ray of its beam, whose own bound covers it.
    dec.emplace_back();
    const WaveRay back = decodeWaveRay(view, &out.ghosts[at]);
    dec.back().stored = true, dec.back().x = back.x, dec.back().w = back.w;
    ghost_at[(std::uint64_t(idx(k.i, k.j)) << 16) | k.sig] = std::uint32_t(dec.size() - 1);
    ++ghosts;
  }
  stats.ghosts += ghosts;

  // 4. Leaves: per block, per path, the rays and ghosts of the beams of its 4 x 4 cells (one ray
  //    wider than the block); the ghost beams' flux recovered.
  std::vector<std::map<std::uint32_t, std::vector<std::uint32_t>>> leaf_rays(std::size_t(B) * B);  // sig -> rays
  forEachGridTriangle(0, M - 1, 0, M - 1, [&](const GridTriangle& tri) {
    std::size_t v[3];
    std::uint32_t sig[3];
    glm::vec3 T(0.0f);
    for (int c = 0; c < 3; ++c) {
      v[c] = idx(tri.i[c], tri.j[c]);
      sig[c] = ray_sig[v[c]];
      T += g.rays[v[c]].transmittance / 3.0f;
    }
    auto& paths = leaf_rays[std::size_t(tri.j[0] / kEdge) * B + tri.i[0] / kEdge];  // the cell's block
    // A beam is its path's once; a split triangle's each path, with ghosts at the other vertices.
    forEachPathOnce(sig, [&](int a) {
      std::uint32_t members[3];
      int real = 0;
      bool whole = true;
      for (int c = 0; c < 3 && whole; ++c) {
        if (sig[c] == sig[a]) {
          members[c] = std::uint32_t(v[c]), ++real;
          continue;
        }
        const auto it = ghost_at.find((std::uint64_t(v[c]) << 16) | sig[a]);
        whole = it != ghost_at.end();
        if (whole) members[c] = it->second;
      }
      if (!whole) {
        stats.lost_flux += (T.x + T.y + T.z) / 3.0 * real / 3.0;
        return;
      }
      auto& list = paths[sig[a]];
      list.insert(list.end(), members, members + 3);
      if (real < 3) stats.ghost_flux += (T.x + T.y + T.z) / 3.0 * real / 3.0;
    });
  });
  for (auto& paths : leaf_rays)
    for (auto& [sig, list] : paths) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }

  // 5. The quadtree over the B x B blocks, breadth first (children after every node before them);
  //    a block of several paths gets one leaf per path below it.
  std::uint32_t S = 1, levels = 0;
  while (S < B) S *= 2, ++levels;
  auto occupied = [&](std::uint32_t level, std::uint32_t x, std::uint32_t y) {
    const std::uint32_t size = 1u << level;
    for (std::uint32_t ly = y * size; ly < std::min(B, (y + 1) * size); ++ly)
      for (std::uint32_t lx = x * size; lx < std::min(B, (x + 1) * size); ++lx)
        if (!leaf_rays[std::size_t(ly) * B + lx].empty()) return true;
    return false;
  };
  struct Pending {
    std::uint32_t level, x, y;
    std::uint32_t path = 0;  // a block's path leaf: its signature index + 1
  };
  auto raysUnder = [&](const Pending& p) {
    std::vector<std::uint32_t> all;
    const std::uint32_t size = 1u << p.level;
    for (std::uint32_t ly = p.y * size; ly < std::min(B, (p.y + 1) * size); ++ly)
      for (std::uint32_t lx = p.x * size; lx < std::min(B, (p.x + 1) * size); ++lx)
        for (const auto& [sig, list] : leaf_rays[std::size_t(ly) * B + lx])
          if (p.path == 0 || sig == p.path) all.insert(all.end(), list.begin(), list.end());
    return all;
  };
  std::vector<Pending> order{{levels, 0, 0}};
  out.nodes.push_back(boundOf(raysUnder(order[0]), dec, r_b, position_scale));
  if (out.nodes[0].radius < 0.0f) return out;  // no beam: an empty root
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Pending p = order[k];
    const auto& paths = leaf_rays[std::size_t(p.y) * B + p.x];
    if (p.level == 0 && (p.path != 0 || paths.size() == 1)) {
      out.nodes[k].leaf = 1;
      out.nodes[k].link = p.y * B + p.x;
      out.nodes[k].path = std::uint16_t(p.path);
      continue;
    }
    out.nodes[k].link = std::uint32_t(out.nodes.size());
    std::uint8_t children = 0;
    if (p.level == 0) {
      for (const auto& [sig, list] : paths) order.push_back(Pending{0, p.x, p.y, sig}), ++children;
    } else {
      for (std::uint32_t q = 0; q < 4; ++q) {
        const Pending c{p.level - 1, 2 * p.x + q % 2, 2 * p.y + q / 2};
        if (!occupied(c.level, c.x, c.y)) continue;
        order.push_back(c);
        ++children;
      }
    }
    out.nodes[k].children = children;
    for (std::size_t c = out.nodes.size(); c < order.size(); ++c) out.nodes.push_back(boundOf(raysUnder(order[c]), dec, r_b, position_scale));
  }
  return out;
}

}  // namespace

WavefrontStats& WavefrontStats::operator+=(const WavefrontStats& o) {
  rays_traced += o.rays_traced, rays_stored += o.rays_stored, beams += o.beams;
  derivative_rays += o.derivative_rays, one_sided += o.one_sided, underived += o.underived;
  signatures_dropped += o.signatures_dropped, payload_bytes += o.payload_bytes;
  beam_flux += o.beam_flux, split_flux += o.split_flux, ghost_flux += o.ghost_flux, lost_flux += o.lost_flux, ghosts += o.ghosts;
  return *this;
}

WavefrontSettings wavefrontSettings(const VolumeDesc& volume, const BakeDesc& bake) {
  WavefrontSettings w;
  w.rays = volume.rays;
  w.sheets = volume.sheets != 0 ? volume.sheets : (bake.fresnel ? 3u : 1u);
  if (!bake.fresnel) w.sheets = 1;  // without Fresnel nothing reflects off a dielectric
  w.derivatives = volume.derivatives;
  w.derivative_step = volume.derivative_step_deg * 0.017453292519943295f;
  w.encoding = volume.encoding;
  w.max_bounces = bake.max_bounces;
  w.fresnel = bake.fresnel;
  return w;
}

void bakeWavefrontSample(const Caster& caster, const glm::vec3& O, float r_b, const glm::vec3& L, const WavefrontSettings& s,
                         int threads, std::vector<std::uint8_t>& payload, WavefrontStats& stats) {
  if (caster.material().dispersive())
    throw Error("a wavefront volume traces one ray grid for all channels, and the material's IOR is dispersive; bake a grid, "
                "shells or vdb volume");
  // 1. The light plane in the sample's disk frame, so that neighbouring samples' grids correspond.
  glm::vec3 u, v;
  wavefrontDiskFrame(L, u, v);
  const LightPlane plane(L, O, r_b, u, v);
  const int M = int(s.rays);
  const std::size_t N = std::size_t(M) * std::size_t(M);

  // 2. Per sheet: the grid, and with derivatives the grids of the light plane turned by +-eps
  //    about u and v (about O: the rigid rotation the lookup applies).
  std::vector<RayGrid> grids;
  std::vector<std::vector<WaveRayDerivatives>> derivs;
  float position_scale = 0.0f;
  for (std::uint32_t sheet = 0; sheet < s.sheets; ++sheet) {
    const ExitRaySettings es{M, s.max_bounces, s.fresnel, sheet};
    grids.push_back(traceRayGrid(caster, plane, es, 3, threads));
    stats.rays_traced += N;
    const RayGrid& g = grids.back();
    for (const ExitRay& r : g.rays)
      if (r.signature != 0)
        for (int k = 0; k < 3; ++k) position_scale = std::max(position_scale, std::fabs(r.origin[k] - O[k]));
    if (!s.derivatives) continue;
    std::vector<WaveRayDerivatives> d(N);
    const glm::vec3 axes[2] = {u, v};
    for (int k = 0; k < 2; ++k) {
      RayGrid turned[2];
      for (int side = 0; side < 2; ++side) {
        const float angle = side == 0 ? s.derivative_step : -s.derivative_step;
        const glm::mat3 R = rodrigues(axes[k], std::sin(angle), std::cos(angle));
        turned[side] = traceRayGrid(caster, LightPlane(R * L, O, r_b, R * u, R * v), es, 3, threads);
        stats.rays_traced += N;
      }
      for (std::size_t n = 0; n < N; ++n) {
        const ExitRay& r0 = g.rays[n];
        if (r0.signature == 0) continue;
        const ExitRay& rp = turned[0].rays[n];
        const ExitRay& rm = turned[1].rays[n];
        const bool plus = rp.signature == r0.signature, minus = rm.signature == r0.signature;
        // Central where the path is the same on both sides, one-sided where on one, else none.
        glm::vec3 dx(0.0f), dw(0.0f);
        if (plus && minus) {
          dx = (rp.origin - rm.origin) / (2.0f * s.derivative_step), dw = (rp.direction - rm.direction) / (2.0f * s.derivative_step);
        } else if (plus || minus) {
          const ExitRay& r = plus ? rp : rm;
          const float step = plus ? s.derivative_step : -s.derivative_step;
          dx = (r.origin - r0.origin) / step, dw = (r.direction - r0.direction) / step;
        }
        if (plus || minus) {
          // The residual after the rigid rotation about O (docs/DESIGN.md).
          d[n].dx[k] = dx - glm::cross(axes[k], r0.origin - O);
          d[n].dw[k] = dw - glm::cross(axes[k], r0.direction);
        }
        if (k == 1) continue;  // counted once per ray, from the first axis
        stats.derivative_rays += plus && minus;
        stats.one_sided += plus != minus;
        stats.underived += !plus && !minus;
      }
    }
    derivs.push_back(std::move(d));
  }
  // 3. Fixed point spans the exit points (on the caster: within r_b of O); a little over, so that
  //    the extreme ray rounds inside.
  position_scale = position_scale > 0.0f ? position_scale * 1.0001f : r_b;

  // 4. Sheets, then the payload.
  std::vector<format::WaveSheetBytes> sheets;
  for (std::uint32_t sheet = 0; sheet < s.sheets; ++sheet) {
    const GhostTracer tracer{caster, plane, ExitRaySettings{M, s.max_bounces, s.fresnel, sheet}};
    sheets.push_back(encodeSheet(grids[sheet], s.derivatives ? &derivs[sheet] : nullptr, O, r_b, s, position_scale, tracer, stats));
  }
  format::encodeWavefrontPayload(s.rays, s.derivatives, position_scale, sheets, format::waveRayBytes(s.encoding, s.derivatives),
                                 payload);
  stats.payload_bytes += payload.size();
}

}  // namespace caustica
