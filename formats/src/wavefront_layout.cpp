// The wavefront payload: validation, node and record access, serialisation (wavefront_layout.h).
#include "caustica/format/wavefront_layout.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstring>

#include "caustica/format/cell_encoding.h"

namespace caustica::format {
namespace {

Status corrupted(const std::string& what) { return Status{ErrorCode::Corrupted, "corrupted: wavefront payload " + what}; }

bool inBounds(std::uint64_t offset, std::uint64_t bytes, std::uint64_t size) {
  return offset <= size && bytes <= size - offset;
}

std::uint16_t loadU16(const std::uint8_t* p) noexcept { return std::uint16_t(p[0] | (p[1] << 8)); }

bool finite(const float* v, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(v[k])) return false;
  return true;
}

}  // namespace


bool waveFrustumFrame(const float axis[3], float frame[3][3]) noexcept {
  const float l = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (!(l > 0.0f) || !std::isfinite(l)) return false;
  float* a = frame[0];
  float* e1 = frame[1];
  float* e2 = frame[2];
  for (int k = 0; k < 3; ++k) a[k] = axis[k] / l;
  const float ref[3] = {std::fabs(a[0]) < 0.9f ? 1.0f : 0.0f, std::fabs(a[0]) < 0.9f ? 0.0f : 1.0f, 0.0f};
  e1[0] = a[1] * ref[2] - a[2] * ref[1];
  e1[1] = a[2] * ref[0] - a[0] * ref[2];
  e1[2] = a[0] * ref[1] - a[1] * ref[0];
  const float l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (int k = 0; k < 3; ++k) e1[k] /= l1;
  e2[0] = a[1] * e1[2] - a[2] * e1[1];
  e2[1] = a[2] * e1[0] - a[0] * e1[2];
  e2[2] = a[0] * e1[1] - a[1] * e1[0];
  return true;
}

std::uint16_t halfAtLeast(float v) noexcept {
  if (v > 65504.0f) return 0x7C00u;  // +inf
  std::uint16_t q = floatToHalf(v);
  if (halfToFloat(q) < v) q = (q & 0x8000u) != 0 ? (q == 0x8000u ? std::uint16_t(1) : std::uint16_t(q - 1)) : std::uint16_t(q + 1);
  return q;
}

WaveNode WavefrontPayload::node(std::uint32_t s, std::uint32_t index) const noexcept {
  const std::uint8_t* p = sheet[s].nodes + kWaveNodeBytes * std::size_t(index);
  WaveNode n;
  for (int k = 0; k < 3; ++k) n.centre[k] = loadF32(p + 4 * k);
  n.frustum = (p[44] & kWaveNodeFrustum) != 0;
  if (n.frustum) {
    n.radius = 0.0f;
    for (int k = 0; k < 3; ++k) n.axis[k] = halfToFloat(loadU16(p + 12 + 2 * k));
    if (!waveFrustumFrame(n.axis, n.frame)) n.radius = -1.0f;  // the reader refuses it
    for (int k = 0; k < 4; ++k) {
      n.slope[k] = halfToFloat(loadU16(p + 20 + 2 * k));
      n.offset[k] = halfToFloat(loadU16(p + 28 + 2 * k)) * position_scale;
    }
  } else {
    n.radius = loadF32(p + 12);
    for (int k = 0; k < 3; ++k) n.axis[k] = loadF32(p + 16 + 4 * k);
    n.cos_theta = loadF32(p + 28);
    n.sin_theta = loadF32(p + 32);
  }
  n.dx_max = halfToFloat(loadU16(p + 36));
  n.dw_max = halfToFloat(loadU16(p + 38));
  n.link = loadU32(p + 40);
  n.leaf = p[44] & std::uint8_t(~kWaveNodeFrustum);
  n.children = p[45];
  n.path = loadU16(p + 46);
  return n;
}

void encodeWaveNode(const WaveNode& n, float position_scale, std::uint8_t* p) noexcept {
  // In place, the layout decodeWaveNode() reads (SPEC.md "Node"): nothing allocates here.
  std::memset(p, 0, kWaveNodeBytes);
  for (int k = 0; k < 3; ++k) storeF32(p + 4 * k, n.centre[k]);
  if (n.frustum) {
    for (int k = 0; k < 3; ++k) storeU16(p + 12 + 2 * k, floatToHalf(n.axis[k]));  // the baker stores an axis halves hold exactly
    // Bounds round up: a half below the true one would let the tree cull a beam.
    for (int k = 0; k < 4; ++k) storeU16(p + 20 + 2 * k, halfAtLeast(n.slope[k]));
    for (int k = 0; k < 4; ++k) storeU16(p + 28 + 2 * k, halfAtLeast(n.offset[k] / position_scale));
  } else {
    storeF32(p + 12, n.radius);
    for (int k = 0; k < 3; ++k) storeF32(p + 16 + 4 * k, n.axis[k]);
    storeF32(p + 28, n.cos_theta);
    storeF32(p + 32, n.sin_theta);
  }
  // The lookup clamps every move to 1.5 times the rigid rotation's, so a cap at the largest half loses nothing.
  storeU16(p + 36, halfAtLeast(std::min(n.dx_max, 65504.0f)));
  storeU16(p + 38, halfAtLeast(std::min(n.dw_max, 65504.0f)));
  storeU32(p + 40, n.link);
  p[44] = std::uint8_t(n.leaf | (n.frustum ? kWaveNodeFrustum : 0u));
  p[45] = n.children;
  storeU16(p + 46, n.path);
}

Status parseWavefrontPayload(const std::uint8_t* data, std::uint64_t size, const AssetHeader& h, WavefrontPayload& out,
                             std::uint32_t version, bool deep) {
  out = WavefrontPayload{};
  if (size < kWavefrontHeaderBytes) return corrupted("shorter than its header");
  out.rays = loadU32(data);
  out.sheets = loadU32(data + 4);
  const std::uint32_t flags = loadU32(data + 8);
  out.position_scale = loadF32(data + 12);
  out.derivatives = (flags & kWavefrontDerivatives) != 0;
  out.encoding = h.encoding;
  if (h.encoding != Encoding::Float32RgbOct16 && h.encoding != Encoding::HalfRgbOct16) return corrupted("encoding");
  out.ray_bytes = waveRayBytes(h.encoding, out.derivatives);
  out.ghost_bytes = waveRayBytes(h.encoding, false) + kGhostSuffixBytes;
  if (out.rays < 2 || out.rays > kMaxWavefrontRays || out.sheets < 1 || out.sheets > kMaxSheets ||
      (flags & ~kWavefrontDerivatives) != 0 || !(std::isfinite(out.position_scale) && out.position_scale > 0.0f))
    return corrupted("header");
  for (std::uint64_t k = 16; k < kWavefrontHeaderBytes; ++k)
    if (data[k] != 0) return corrupted("reserved bytes are not zero");
  if (size < kWavefrontHeaderBytes + kSheetRecordBytes * out.sheets) return corrupted("sheet table truncated");
  const std::uint32_t B = waveBlocksPerSide(out.rays);
  const std::uint64_t blocks_bytes = std::uint64_t(B) * B * kBlockEntryBytes;
  for (std::uint32_t s = 0; s < out.sheets; ++s) {
    const std::uint8_t* r = data + kWavefrontHeaderBytes + kSheetRecordBytes * s;
    WaveSheet& sh = out.sheet[s];
    sh.signature_count = loadU32(r);
    sh.ray_count = loadU32(r + 4);
    sh.node_count = loadU32(r + 8);
    sh.ghost_count = loadU32(r + 12);
    std::uint64_t off[6];
    for (int k = 0; k < 6; ++k) off[k] = loadU64(r + 16 + 8 * k);
    const std::uint64_t grid_rays = std::uint64_t(out.rays) * out.rays;
    if (sh.signature_count > 0xFFFFu || sh.ray_count > grid_rays || sh.node_count == 0 || sh.ghost_count > 8 * grid_rays)
      return corrupted("sheet counts");
    const std::uint64_t ghost_bytes = out.ghost_bytes, suffix = ghost_bytes - kGhostSuffixBytes;
    const std::uint64_t bytes[6] = {4ull * sh.signature_count, blocks_bytes, std::uint64_t(sh.ray_count) * out.ray_bytes,
                                    std::uint64_t(sh.node_count) * kWaveNodeBytes, blocks_bytes, sh.ghost_count * ghost_bytes};
    for (int k = 0; k < 6; ++k)
      if (off[k] % 16 != 0 || !inBounds(off[k], bytes[k], size)) return corrupted("section outside the payload");
    sh.signatures = data + off[0];
    sh.blocks = data + off[1];
    sh.rays = data + off[2];
    sh.nodes = data + off[3];
    sh.ghost_blocks = data + off[4];
    sh.ghosts = data + off[5];
    if (!deep) continue;
    // Signatures: non-zero (zero means no ray).
    for (std::uint32_t k = 0; k < sh.signature_count; ++k)
      if (loadU32(sh.signatures + 4ull * k) == 0) return corrupted("signature table");
    // Blocks: their rays in order, each inside the ray array.
    std::uint64_t next = 0;
    for (std::uint64_t b = 0; b < std::uint64_t(B) * B; ++b) {
      const std::uint8_t* e = sh.blocks + kBlockEntryBytes * b;
      const std::uint32_t first = loadU32(e);
      const std::uint32_t mask = loadU16(e + 4);
      if (loadU16(e + 6) != 0) return corrupted("block entry");
      if (first == kNoRays) {
        if (mask != 0) return corrupted("block entry");
        continue;
      }
      // Rays of a block lie inside the grid.
      const std::uint32_t bx = std::uint32_t(b % B), by = std::uint32_t(b / B);
      for (std::uint32_t bit = 0; bit < 16; ++bit)
        if (((mask >> bit) & 1u) && (bx * kWavefrontBlockEdge + bit % 4 >= out.rays || by * kWavefrontBlockEdge + bit / 4 >= out.rays))
          return corrupted("block mask outside the grid");
      const std::uint32_t count = std::uint32_t(std::bitset<16>(mask).count());
      if (mask == 0 || first != next || std::uint64_t(first) + count > sh.ray_count) return corrupted("block entry");
      next = std::uint64_t(first) + count;
    }
    if (next != sh.ray_count) return corrupted("rays not covered by the blocks");
    // Rays and ghosts: signature indices in range, float fields finite.
    auto goodRecord = [&](const std::uint8_t* rec) {
      const std::uint32_t sig = waveRecordSignature(h.encoding, rec);
      if (sig == 0 || sig > sh.signature_count) return false;
      if (h.encoding == Encoding::Float32RgbOct16) {
        float v[6];
        for (int c = 0; c < 6; ++c) v[c] = loadF32(rec + 4 * c);
        if (!finite(v, 6)) return false;
      }
      return true;
    };
    for (std::uint64_t k = 0; k < sh.ray_count; ++k)
      if (!goodRecord(sh.rays + out.ray_bytes * k)) return corrupted("ray record");
    // Ghost blocks: their ghosts in order, each a vertex of its block inside the grid.
    std::uint64_t next_ghost = 0;
    for (std::uint64_t b = 0; b < std::uint64_t(B) * B; ++b) {
      const std::uint8_t* e = sh.ghost_blocks + kBlockEntryBytes * b;
      const std::uint32_t first = loadU32(e), count = loadU16(e + 4);
      if (loadU16(e + 6) != 0) return corrupted("ghost block entry");
      if (first == kNoRays) {
        if (count != 0) return corrupted("ghost block entry");
        continue;
      }
      if (count == 0 || first != next_ghost || std::uint64_t(first) + count > sh.ghost_count) return corrupted("ghost block entry");
      const std::uint32_t bx = std::uint32_t(b % B), by = std::uint32_t(b / B);
      std::uint32_t previous = 0;  // (bit, signature index) strictly increasing: ghost() searches them
      for (std::uint32_t k = 0; k < count; ++k) {
        const std::uint8_t* g = sh.ghosts + ghost_bytes * (std::uint64_t(first) + k);
        const std::uint32_t bit = g[suffix];
        const std::uint32_t key = (bit << 16) | waveRecordSignature(h.encoding, g);
        if (k > 0 && key <= previous) return corrupted("ghost order");
        previous = key;
        if (bit >= 16 || g[suffix + 1] != 0 || g[suffix + 2] != 0 || g[suffix + 3] != 0 ||
            bx * kWavefrontBlockEdge + bit % 4 >= out.rays || by * kWavefrontBlockEdge + bit / 4 >= out.rays || !goodRecord(g))
          return corrupted("ghost record");
      }
      next_ghost = std::uint64_t(first) + count;
    }
    if (next_ghost != sh.ghost_count) return corrupted("ghosts not covered by their blocks");
    // Nodes: finite bounds; a tree in breadth-first order (each internal node's children follow
    // the previous node's, so every node but the root has one parent), at most kMaxWaveDepth deep
    // and walked depth-first within kWaveStackSize (a lookup's stack is bounded: children are
    // pushed in order and popped last first, so child c of node k waits under c siblings on top
    // of what waited under k); leaves inside the grid.
    std::vector<std::uint8_t> depth(sh.node_count, 0);
    std::vector<std::uint32_t> waiting(sh.node_count, 0);
    std::uint64_t next_child = 1;
    for (std::uint32_t k = 0; k < sh.node_count; ++k) {
      const WaveNode n = out.node(s, k);
      const float f[17] = {n.centre[0], n.centre[1], n.centre[2], n.radius, n.axis[0], n.axis[1], n.axis[2], n.cos_theta, n.sin_theta,
                           n.slope[0], n.slope[1], n.slope[2], n.slope[3], n.offset[0], n.offset[1], n.offset[2], n.offset[3]};
      if (!finite(f, 17) || !std::isfinite(n.dx_max) || !std::isfinite(n.dw_max) || n.dx_max < 0.0f || n.dw_max < 0.0f)
        return corrupted("node is not finite");
      if (n.leaf > 1) return corrupted("node kind");
      if (n.frustum) {
        const std::uint8_t* raw = sh.nodes + kWaveNodeBytes * std::size_t(k);
        if (version < 4 || n.radius < 0.0f || loadU16(raw + 18) != 0) return corrupted("frustum node");
      }
      if (n.leaf == 1) {
        if (n.link >= std::uint64_t(B) * B || n.children != 0 || n.path > sh.signature_count) return corrupted("leaf link");
      } else if (n.radius < 0.0f || n.children == 0) {
        if (n.children != 0 || k != 0) return corrupted("empty node");  // only an empty sheet's root
      } else {
        if (n.children > kMaxWaveChildren || n.path != 0 || n.link != next_child || next_child + n.children > sh.node_count || depth[k] >= kMaxWaveDepth)
          return corrupted("node link");
        if (waiting[k] + n.children > kWaveStackSize) return corrupted("tree deeper than a lookup's stack");
        for (std::uint32_t c = 0; c < n.children; ++c) depth[n.link + c] = std::uint8_t(depth[k] + 1), waiting[n.link + c] = waiting[k] + c;
        next_child += n.children;
      }
    }
    if (next_child != sh.node_count) return corrupted("nodes outside the tree");
  }
  return Status::success();
}

void encodeWavefrontPayload(std::uint32_t rays, bool derivatives, float position_scale, const std::vector<WaveSheetBytes>& sheets,
                            std::size_t ray_bytes, std::vector<std::uint8_t>& out) {
  out.clear();
  // Its size up front (each part and its alignment): one allocation, each page touched once.
  std::size_t total = kWavefrontHeaderBytes + kSheetRecordBytes * sheets.size() + 16;
  for (const WaveSheetBytes& sh : sheets)
    total += 4 * sh.signatures.size() + sh.blocks.size() + sh.rays.size() + kWaveNodeBytes * sh.nodes.size() +
             std::max(sh.ghost_blocks.size(), 2 * sh.blocks.size()) + sh.ghosts.size() + 6 * 16;
  out.reserve(total);
  putU32(out, rays);
  putU32(out, std::uint32_t(sheets.size()));
  putU32(out, derivatives ? kWavefrontDerivatives : 0u);
  putF32(out, position_scale);
  out.resize(kWavefrontHeaderBytes, 0);
  out.resize(kWavefrontHeaderBytes + kSheetRecordBytes * sheets.size(), 0);
  auto align = [&] { out.resize((out.size() + 15) / 16 * 16, 0); };
  for (std::size_t s = 0; s < sheets.size(); ++s) {
    const WaveSheetBytes& sh = sheets[s];
    std::uint64_t off[6];
    align();
    off[0] = out.size();
    for (std::uint32_t v : sh.signatures) putU32(out, v);
    align();
    off[1] = out.size();
    out.insert(out.end(), sh.blocks.begin(), sh.blocks.end());
    align();
    off[2] = out.size();
    out.insert(out.end(), sh.rays.begin(), sh.rays.end());
    align();
    off[3] = out.size();
    const std::size_t at = out.size();
    out.resize(at + kWaveNodeBytes * sh.nodes.size(), 0);
    for (std::size_t k = 0; k < sh.nodes.size(); ++k) encodeWaveNode(sh.nodes[k], position_scale, &out[at + kWaveNodeBytes * k]);
    align();
    off[4] = out.size();
    if (sh.ghost_blocks.empty()) {  // no ghosts: every entry "none"
      for (std::size_t b = 0; b < sh.blocks.size() / kBlockEntryBytes; ++b) putU32(out, kNoRays), putU32(out, 0);
    } else {
      out.insert(out.end(), sh.ghost_blocks.begin(), sh.ghost_blocks.end());
    }
    align();
    off[5] = out.size();
    out.insert(out.end(), sh.ghosts.begin(), sh.ghosts.end());
    std::uint8_t* r = &out[kWavefrontHeaderBytes + kSheetRecordBytes * s];
    storeU32(r, std::uint32_t(sh.signatures.size()));
    storeU32(r + 4, std::uint32_t(sh.rays.size() / ray_bytes));
    storeU32(r + 8, std::uint32_t(sh.nodes.size()));
    const std::size_t ghost_stride = ray_bytes - (derivatives ? kDerivativeBytes : 0) + kGhostSuffixBytes;
    storeU32(r + 12, std::uint32_t(sh.ghosts.size() / ghost_stride));
    for (int k = 0; k < 6; ++k) {
      storeU32(r + 16 + 8 * k, std::uint32_t(off[k]));
      storeU32(r + 20 + 8 * k, std::uint32_t(off[k] >> 32));
    }
  }
}

}  // namespace caustica::format
