// One sheet of a wavefront light sample from its rays: records, ghosts, blocks, tree
// (wavefront_sheet_build.h). The runtime runs it on every compact sample's first use, so each
// step is one pass over the grid or its blocks with flat arrays (no sort of the whole sheet, no
// maps): docs/DESIGN.md "Compact wavefront samples".
#include "caustica/wavefront_sheet_build.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/format/cell_encoding.h"
#include "caustica/ray_grid_ghosts.h"
#include "caustica/ray_grid_walk.h"
#include "caustica/wavefront_lookup.h"
#include "wavefront_tree_bounds.h"

namespace caustica {
namespace {

constexpr std::uint32_t kEdge = format::kWavefrontBlockEdge;

// The grid neighbours a ray shares a triangle with (ray_grid_walk.h: the cells' diagonals run
// from (i, j) to (i + 1, j + 1)).
constexpr int kTriangleNeighbours[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}};

// A ray as the lookup will decode it: the bounds' input.
struct DecodedRay {
  glm::vec3 x{0.0f}, w{0.0f};
  float dx = 0.0f, dw = 0.0f;  // |Dx|_F, |Dw|_F
};

// Where a ray (grid index) keeps its ghosts: ghost_count[n] consecutive ones from ghost_first[n].
struct GhostIndex {
  std::vector<std::uint32_t> first;
  std::vector<std::uint8_t> count;
  std::vector<std::uint32_t> signature;  // per ghost
};

}  // namespace

bool extrapolateGhost(const WaveGrid& g, std::uint32_t i, std::uint32_t j, std::uint32_t signature, WaveGridRay& out) {
  GhostSource ghost;
  const bool made = extrapolateGhostRay(g.m, i, j, signature,
                                        [&](std::uint32_t a, std::uint32_t b) {
                                          const WaveGridRay& r = g.at(a, b);
                                          return GhostSource{r.x, r.w, r.T, r.signature};
                                        },
                                        ghost);
  if (made) out.x = ghost.x, out.w = ghost.w, out.T = ghost.T, out.signature = signature;
  return made;
}

format::WaveSheetBytes buildWaveSheet(const WaveGrid& g, format::Encoding encoding, float position_scale, float r_b,
                                      const GhostFallback& fallback, WaveSheetStats* stats) {
  const std::uint32_t M = g.m, B = format::waveBlocksPerSide(M);
  const std::size_t N = std::size_t(M) * M;
  const bool derivatives = !g.derivatives.empty();
  auto idx = [M](std::uint32_t i, std::uint32_t j) { return std::size_t(j) * M + i; };
  // The rays' signatures packed (every step reads them for neighbours; the rays are 40 bytes each).
  std::vector<std::uint32_t> sig_of(N);
  for (std::size_t n = 0; n < N; ++n) sig_of[n] = g.rays[n].signature;
  auto sigAt = [&](std::size_t n) { return sig_of[n]; };
  format::WaveSheetBytes out;
  out.signatures = g.signatures;
  // Each step visits the blocks in order and a block's rays in bit order (j % 4) 4 + i % 4.
  auto forEachBlockRay = [&](std::uint32_t bx, std::uint32_t by, auto&& visit) {
    for (std::uint32_t bit = 0; bit < kEdge * kEdge; ++bit) {
      const std::uint32_t i = bx * kEdge + bit % kEdge, j = by * kEdge + bit / kEdge;
      if (i < M && j < M) visit(i, j, bit);
    }
  };

  // The triangles of cells [i0, i1) x [j0, j1) with a ray, in the walk's order.
  auto forEachOccupiedTriangle = [&](std::uint32_t i0, std::uint32_t i1, std::uint32_t j0, std::uint32_t j1, auto&& visit) {
    for (std::uint32_t j = j0; j < j1; ++j)
      for (std::uint32_t i = i0; i < i1; ++i) {
        const std::size_t n = idx(i, j);
        if ((sig_of[n] | sig_of[n + 1] | sig_of[n + M] | sig_of[n + M + 1]) == 0) continue;
        visit(gridTriangle(i, j, 0)), visit(gridTriangle(i, j, 1));
      }
  };

  // 0. What the sheet holds (the bake summary; the runtime's decode asks for none): beams and the
  //    flux of the split triangles.
  if (stats != nullptr)
    forEachOccupiedTriangle(0, M - 1, 0, M - 1, [&](const GridTriangle& tri) {
      std::uint32_t sig[3];
      glm::vec3 T(0.0f);
      for (int c = 0; c < 3; ++c) {
        sig[c] = sigAt(idx(tri.i[c], tri.j[c]));
        T += g.rays[idx(tri.i[c], tri.j[c])].T / 3.0f;
      }
      const double flux = double(T.x + T.y + T.z) / 3.0;
      if (isBeam(sig[0], sig[1], sig[2])) ++stats->beams, stats->beam_flux += flux;
      else if (sig[0] != 0 && sig[1] != 0 && sig[2] != 0) stats->split_flux += flux;
    });

  // 1. Records in block order, the block tables, and each record decoded as the lookup will.
  //    `dec` holds the records (by record index) and then the ghosts.
  format::WavefrontPayload view;  // what decodeWaveRay() needs
  view.encoding = encoding;
  view.position_scale = position_scale;
  view.derivatives = derivatives;
  view.ray_bytes = format::waveRayBytes(encoding, derivatives);
  const std::size_t bytes = view.ray_bytes;
  std::size_t stored = 0;
  for (std::size_t n = 0; n < N; ++n) stored += sigAt(n) != 0;
  out.rays.resize(stored * bytes);
  std::vector<DecodedRay> dec(stored);
  std::vector<std::uint32_t> record_of(N, format::kNoRays);  // grid index -> record index
  out.blocks.assign(std::size_t(B) * B * format::kBlockEntryBytes, 0);
  std::uint32_t count = 0;
  for (std::uint32_t by = 0; by < B; ++by)
    for (std::uint32_t bx = 0; bx < B; ++bx) {
      std::uint32_t mask = 0;
      const std::uint32_t first = count;
      forEachBlockRay(bx, by, [&](std::uint32_t i, std::uint32_t j, std::uint32_t bit) {
        const std::size_t n = idx(i, j);
        if (sig_of[n] == 0) return;
        const WaveGridRay& r = g.rays[n];
        std::uint8_t* rec = &out.rays[std::size_t(count) * bytes];
        packWaveRay(encoding, position_scale, r.x, r.w, r.T, r.signature, derivatives ? &g.derivatives[n] : nullptr, rec);
        const WaveRay back = decodeWaveRay(view, rec);
        DecodedRay& d = dec[count];
        d.x = back.x, d.w = back.w;
        if (derivatives) {
          const WaveRayDerivatives db = decodeWaveDerivatives(view, rec);
          d.dx = std::sqrt(glm::dot(db.dx[0], db.dx[0]) + glm::dot(db.dx[1], db.dx[1]));
          d.dw = std::sqrt(glm::dot(db.dw[0], db.dw[0]) + glm::dot(db.dw[1], db.dw[1]));
        }
        record_of[n] = count++;
        mask |= 1u << bit;
      });
      std::uint8_t* e = &out.blocks[(std::size_t(by) * B + bx) * format::kBlockEntryBytes];
      format::storeU32(e, mask != 0 ? first : format::kNoRays);
      e[4] = std::uint8_t(mask & 0xFFu);
      e[5] = std::uint8_t(mask >> 8);
    }
  if (stats != nullptr) stats->rays_stored += count;

  // 2. Ghosts. A triangle that is no beam needs, per path among its rays, a ghost of that path at
  //    each of its other rays: so a ray needs one of every other path among the rays it shares a
  //    triangle with. Asked for in block, bit, signature order (the order a compact payload keeps
  //    its traced ghosts in), each extrapolated from its path's rays, else from `fallback`.
  const std::size_t ghost_base = format::waveRayBytes(encoding, false), ghost_bytes = ghost_base + format::kGhostSuffixBytes;
  out.ghost_blocks.assign(std::size_t(B) * B * format::kBlockEntryBytes, 0);
  for (std::size_t b = 0; b < std::size_t(B) * B; ++b) format::storeU32(&out.ghost_blocks[b * format::kBlockEntryBytes], format::kNoRays);
  GhostIndex gi;
  gi.first.assign(N, 0);
  gi.count.assign(N, 0);
  std::uint32_t ghosts = 0;
  bool full = false;
  for (std::uint32_t by = 0; by < B && !full; ++by)
    for (std::uint32_t bx = 0; bx < B && !full; ++bx) {
      std::uint8_t* e = &out.ghost_blocks[(std::size_t(by) * B + bx) * format::kBlockEntryBytes];
      std::uint32_t in_block = 0;
      // No ray of a block whose rays and their neighbours all share one path needs a ghost (the most).
      const std::uint32_t i0 = bx * kEdge, j0 = by * kEdge;
      const std::uint32_t wi0 = i0 > 0 ? i0 - 1 : 0, wj0 = j0 > 0 ? j0 - 1 : 0;
      const std::uint32_t wi1 = std::min(i0 + kEdge, M - 1), wj1 = std::min(j0 + kEdge, M - 1);
      const std::uint32_t s0 = sigAt(idx(wi0, wj0));
      bool uniform = true;
      for (std::uint32_t j = wj0; j <= wj1 && uniform; ++j)
        for (std::uint32_t i = wi0; i <= wi1; ++i) uniform &= sigAt(idx(i, j)) == s0;
      if (uniform) continue;
      forEachBlockRay(bx, by, [&](std::uint32_t i, std::uint32_t j, std::uint32_t bit) {
        const std::size_t n = idx(i, j);
        const std::uint32_t own = sigAt(n);
        // The other paths among its triangle neighbours, ascending, once each.
        std::uint32_t want[6];
        int k = 0;
        for (const auto& d : kTriangleNeighbours) {
          const std::int64_t a = std::int64_t(i) + d[0], b = std::int64_t(j) + d[1];
          if (a < 0 || b < 0 || a >= std::int64_t(M) || b >= std::int64_t(M)) continue;
          const std::uint32_t s = sigAt(idx(std::uint32_t(a), std::uint32_t(b)));
          if (s == 0 || s == own) continue;
          int at = k;
          while (at > 0 && want[at - 1] > s) --at;
          if (at > 0 && want[at - 1] == s) continue;
          for (int m = k; m > at; --m) want[m] = want[m - 1];
          want[at] = s, ++k;
        }
        gi.first[n] = std::uint32_t(gi.signature.size());
        for (int w = 0; w < k && !full; ++w) {
          if (ghosts == 0xFFFFFFFEu) {
            full = true;
            break;
          }
          WaveGridRay r;
          if (!extrapolateGhost(g, i, j, want[w], r) && !(fallback && fallback(i, j, want[w], r))) continue;
          // Outside the fixed-point span the ghost would wrap: not stored.
          if (std::max({std::fabs(r.x.x), std::fabs(r.x.y), std::fabs(r.x.z)}) > position_scale) continue;
          if (in_block == 0xFFFFu) continue;
          if (in_block++ == 0) format::storeU32(e, ghosts);
          const std::size_t at = out.ghosts.size();
          out.ghosts.resize(at + ghost_bytes, 0);
          packWaveRay(encoding, position_scale, r.x, r.w, r.T, want[w], nullptr, &out.ghosts[at]);
          out.ghosts[at + ghost_base] = std::uint8_t(bit);
          // Decoded without derivatives: a ghost moves with a ray of its beam, whose own bound covers it.
          const WaveRay back = decodeWaveRay(view, &out.ghosts[at]);
          dec.push_back(DecodedRay{back.x, back.w, 0.0f, 0.0f});
          gi.signature.push_back(want[w]);
          ++gi.count[n];
          ++ghosts;
        }
      });
      e[4] = std::uint8_t(in_block & 0xFFu), e[5] = std::uint8_t(in_block >> 8);
    }
  if (stats != nullptr) stats->ghosts += ghosts;
  auto ghostOf = [&](std::size_t n, std::uint32_t sig) -> std::int64_t {
    for (std::uint32_t k = gi.first[n]; k < gi.first[n] + gi.count[n]; ++k)
      if (gi.signature[k] == sig) return std::int64_t(stored) + k;
    return -1;
  };

  // 3. Leaves: per block, per path, the bound of the rays and ghosts of the beams of its 4 x 4
  //    cells (one ray wider than the block); the ghost beams' flux recovered.
  std::vector<BlockLeaves> blocks(std::size_t(B) * B);
  std::vector<WaveLeafBound> leaves;
  std::vector<std::uint32_t> member_sig, member;  // a block's beams' rays and ghosts: path, index into dec
  std::vector<std::uint32_t> seen(dec.size(), 0);   // the last leaf that took each entry of dec
  std::vector<TreeBoundLine> lines;
  std::uint32_t leaf_stamp = 0;
  auto addLeaf = [&](std::uint32_t sig, BlockLeaves& bl) {
    float dx = 0.0f, dw = 0.0f;
    lines.clear();
    ++leaf_stamp;
    for (std::size_t a = 0; a < member.size(); ++a) {
      const std::uint32_t k = member[a];
      if (member_sig[a] != sig || seen[k] == leaf_stamp) continue;
      seen[k] = leaf_stamp;
      TreeBoundLine& l = lines.emplace_back();  // (built in place: a copy of a temporary stalls on its store)
      l.x = dec[k].x, l.w = dec[k].w;
      dx = std::max(dx, dec[k].dx), dw = std::max(dw, dec[k].dw);
    }
    WaveLeafBound leaf;
    leaf.path = sig;
    leaf.node = treeBoundOf(lines, r_b, position_scale);
    leaf.node.dx_max = dx, leaf.node.dw_max = dw;
    leaves.push_back(leaf);
    ++bl.count;
  };
  for (std::uint32_t by = 0; by < B; ++by)
    for (std::uint32_t bx = 0; bx < B; ++bx) {
      BlockLeaves& bl = blocks[std::size_t(by) * B + bx];
      bl.first = std::uint32_t(leaves.size());
      const std::uint32_t i0 = bx * kEdge, i1 = std::min((bx + 1) * kEdge, M - 1), j0 = by * kEdge, j1 = std::min((by + 1) * kEdge, M - 1);
      if (i0 >= i1 || j0 >= j1) continue;
      member_sig.clear(), member.clear();
      // A block whose rays, one wider, all leave on one path (the most) is beams only: its leaf
      // holds every one of them.
      const std::uint32_t s0 = sigAt(idx(i0, j0));
      bool uniform = true;
      for (std::uint32_t j = j0; j <= j1 && uniform; ++j)
        for (std::uint32_t i = i0; i <= i1; ++i) uniform &= sigAt(idx(i, j)) == s0;
      if (uniform) {
        if (s0 == 0) continue;
        for (std::uint32_t j = j0; j <= j1; ++j)
          for (std::uint32_t i = i0; i <= i1; ++i) member.push_back(record_of[idx(i, j)]), member_sig.push_back(s0);
        addLeaf(s0, bl);
        continue;
      }
      std::uint32_t paths[8 * kEdge * kEdge];  // the block's paths, ascending, once each
      std::uint32_t path_count = 0;
      forEachOccupiedTriangle(i0, i1, j0, j1, [&](const GridTriangle& tri) {
        std::size_t v[3];
        std::uint32_t sig[3];
        for (int c = 0; c < 3; ++c) v[c] = idx(tri.i[c], tri.j[c]), sig[c] = sigAt(v[c]);
        // A beam is its path's once; a split triangle's each path, with ghosts at the other vertices.
        forEachPathOnce(sig, [&](int a) {
          std::uint32_t m[3];
          int real = 0;
          for (int c = 0; c < 3; ++c) {
            if (sig[c] == sig[a]) {
              m[c] = record_of[v[c]], ++real;
              continue;
            }
            const std::int64_t ghost = ghostOf(v[c], sig[a]);
            if (ghost < 0) {
              if (stats != nullptr) {
                const glm::vec3 T = (g.rays[v[0]].T + g.rays[v[1]].T + g.rays[v[2]].T) / 3.0f;
                int on = 0;
                for (int q = 0; q < 3; ++q) on += sig[q] == sig[a];
                stats->lost_flux += double(T.x + T.y + T.z) / 3.0 * on / 3.0;
              }
              return;
            }
            m[c] = std::uint32_t(ghost);
          }
          if (stats != nullptr && real < 3) {
            glm::vec3 T(0.0f);
            for (int c = 0; c < 3; ++c) T += g.rays[v[c]].T / 3.0f;
            stats->ghost_flux += double(T.x + T.y + T.z) / 3.0 * real / 3.0;
          }
          std::uint32_t at = path_count;
          while (at > 0 && paths[at - 1] > sig[a]) --at;
          if (at == 0 || paths[at - 1] != sig[a]) {
            for (std::uint32_t q = path_count; q > at; --q) paths[q] = paths[q - 1];
            paths[at] = sig[a], ++path_count;
          }
          for (std::uint32_t k : m) member.push_back(k), member_sig.push_back(sig[a]);
        });
      });
      for (std::uint32_t p = 0; p < path_count; ++p) addLeaf(paths[p], bl);
    }

  // 4. The quadtree over the blocks, its bounds from the leaves up and its nodes breadth first.
  out.nodes = layOutWaveTree(B, blocks, leaves, r_b, position_scale);
  return out;
}

}  // namespace caustica
