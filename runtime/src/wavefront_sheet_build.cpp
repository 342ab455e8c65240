// One sheet of a wavefront light sample from its rays: records, ghosts, blocks, tree
// (wavefront_sheet_build.h).
#include "caustica/wavefront_sheet_build.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "caustica/format/cell_encoding.h"
#include "caustica/ray_grid_walk.h"
#include "caustica/wavefront_lookup.h"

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

}  // namespace

bool extrapolateGhost(const WaveGrid& g, std::uint32_t i, std::uint32_t j, std::uint32_t signature, WaveGridRay& out) {
  static const int dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
  const std::int64_t M = g.m;
  glm::vec3 x(0.0f), w(0.0f), T(0.0f);
  int n = 0;
  for (const auto& d : dirs) {
    const std::int64_t i1 = std::int64_t(i) + d[0], j1 = std::int64_t(j) + d[1], i2 = std::int64_t(i) + 2 * d[0], j2 = std::int64_t(j) + 2 * d[1];
    if (i2 < 0 || j2 < 0 || i2 >= M || j2 >= M || i1 < 0 || j1 < 0 || i1 >= M || j1 >= M) continue;
    const WaveGridRay &r1 = g.at(std::uint32_t(i1), std::uint32_t(j1)), &r2 = g.at(std::uint32_t(i2), std::uint32_t(j2));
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

format::WaveSheetBytes buildWaveSheet(const WaveGrid& g, format::Encoding encoding, float position_scale, float r_b,
                                      const GhostFallback& fallback, WaveSheetStats& stats) {
  const std::uint32_t M = g.m, B = format::waveBlocksPerSide(M);
  const std::size_t N = std::size_t(M) * M;
  const bool derivatives = !g.derivatives.empty();
  auto idx = [M](std::uint32_t i, std::uint32_t j) { return std::size_t(j) * M + i; };
  auto blockOf = [B](std::uint32_t i, std::uint32_t j) { return std::size_t(j / kEdge) * B + i / kEdge; };
  auto bitOf = [](std::uint32_t i, std::uint32_t j) { return (j % kEdge) * kEdge + i % kEdge; };
  format::WaveSheetBytes out;
  out.signatures = g.signatures;
  auto sigAt = [&](std::size_t k) { return g.rays[k].signature; };

  // 1. Triangles: beams, and the ghosts the others need: per path among a triangle's rays, one at
  //    each vertex that is not on it.
  struct GhostKey {
    std::uint32_t i, j, sig;
  };
  std::vector<GhostKey> wanted;
  forEachGridTriangle(0, M - 1, 0, M - 1, [&](const GridTriangle& tri) {
    std::uint32_t sig[3];
    glm::vec3 T(0.0f);
    for (int c = 0; c < 3; ++c) {
      sig[c] = sigAt(idx(tri.i[c], tri.j[c]));
      T += g.rays[idx(tri.i[c], tri.j[c])].T / 3.0f;
    }
    const double flux = double(T.x + T.y + T.z) / 3.0;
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

  // 2. Records in block order and the block tables; each decoded as the lookup will. `dec` holds
  //    the rays (indices < N) and then the ghosts.
  format::WavefrontPayload view;  // what decodeWaveRay() needs
  view.encoding = encoding;
  view.position_scale = position_scale;
  view.derivatives = derivatives;
  view.ray_bytes = format::waveRayBytes(encoding, derivatives);
  const std::size_t bytes = view.ray_bytes;
  std::vector<DecodedRay> dec(N);
  auto decodeInto = [&](const std::uint8_t* rec, DecodedRay& dr) {
    const WaveRay back = decodeWaveRay(view, rec);
    dr.stored = true;
    dr.x = back.x;
    dr.w = back.w;
    if (derivatives) {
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
        if (i >= M || j >= M || sigAt(idx(i, j)) == 0) continue;
        const WaveGridRay& r = g.rays[idx(i, j)];
        const std::size_t at = out.rays.size();
        out.rays.resize(at + bytes);
        packWaveRay(encoding, position_scale, r.x, r.w, r.T, r.signature, derivatives ? &g.derivatives[idx(i, j)] : nullptr, &out.rays[at]);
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
  // Ghosts, where the path's map extrapolates, else where the fallback gives one.
  const std::size_t ghost_base = format::waveRayBytes(encoding, false), ghost_bytes = ghost_base + format::kGhostSuffixBytes;
  out.ghost_blocks.assign(std::size_t(B) * B * format::kBlockEntryBytes, 0);
  for (std::size_t b = 0; b < std::size_t(B) * B; ++b) format::storeU32(&out.ghost_blocks[b * format::kBlockEntryBytes], format::kNoRays);
  std::unordered_map<std::uint64_t, std::uint32_t> ghost_at;  // (ray index, sig) -> index into dec
  std::uint32_t ghosts = 0;
  for (const GhostKey& k : wanted) {
    WaveGridRay r;
    if (ghosts == 0xFFFFFFFEu) break;
    if (!extrapolateGhost(g, k.i, k.j, k.sig, r) && !(fallback && fallback(k.i, k.j, k.sig, r))) continue;
    // Outside the fixed-point span the ghost would wrap: not stored.
    if (std::max({std::fabs(r.x.x), std::fabs(r.x.y), std::fabs(r.x.z)}) > position_scale) continue;
    const std::size_t b = blockOf(k.i, k.j);
    std::uint8_t* e = &out.ghost_blocks[b * format::kBlockEntryBytes];
    if (format::loadU32(e) == format::kNoRays) format::storeU32(e, ghosts), e[4] = e[5] = 0;
    const std::uint32_t in_block = std::uint32_t(e[4] | (e[5] << 8)) + 1;
    if (in_block > 0xFFFFu) continue;
    e[4] = std::uint8_t(in_block & 0xFFu), e[5] = std::uint8_t(in_block >> 8);
    const std::size_t at = out.ghosts.size();
    out.ghosts.resize(at + ghost_bytes, 0);
    packWaveRay(encoding, position_scale, r.x, r.w, r.T, k.sig, nullptr, &out.ghosts[at]);
    out.ghosts[at + ghost_base] = std::uint8_t(bitOf(k.i, k.j));
    // Decoded without derivatives: a ghost moves with a ray of its beam, whose own bound covers it.
    dec.emplace_back();
    const WaveRay back = decodeWaveRay(view, &out.ghosts[at]);
    dec.back().stored = true, dec.back().x = back.x, dec.back().w = back.w;
    ghost_at[(std::uint64_t(idx(k.i, k.j)) << 16) | k.sig] = std::uint32_t(dec.size() - 1);
    ++ghosts;
  }
  stats.ghosts += ghosts;
  // 3. Leaves: per block, per path, the rays and ghosts of the beams of its 4 x 4 cells (one ray
  //    wider than the block); the ghost beams' flux recovered.
  std::vector<std::map<std::uint32_t, std::vector<std::uint32_t>>> leaf_rays(std::size_t(B) * B);  // sig -> rays
  forEachGridTriangle(0, M - 1, 0, M - 1, [&](const GridTriangle& tri) {
    std::size_t v[3];
    std::uint32_t sig[3];
    glm::vec3 T(0.0f);
    for (int c = 0; c < 3; ++c) {
      v[c] = idx(tri.i[c], tri.j[c]);
      sig[c] = sigAt(v[c]);
      T += g.rays[v[c]].T / 3.0f;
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
        stats.lost_flux += double(T.x + T.y + T.z) / 3.0 * real / 3.0;
        return;
      }
      auto& list = paths[sig[a]];
      list.insert(list.end(), members, members + 3);
      if (real < 3) stats.ghost_flux += double(T.x + T.y + T.z) / 3.0 * real / 3.0;
    });
  });
  for (auto& paths : leaf_rays)
    for (auto& [sig, list] : paths) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }

  // 4. The quadtree over the B x B blocks, breadth first (children after every node before them);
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

}  // namespace caustica
