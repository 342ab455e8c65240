#pragma once
// The payload of a wavefront light sample (volume type 4; SPEC.md "Wavefront payload"): the exit
// rays of an M x M ray grid over the light plane, per sheet (the transmitted path, and with
// Fresnel the paths that reflect once), with optional first-order light-direction derivatives,
// and a bounding tree (frusta and cones) over the ray grid's cells so that a lookup tests tens of beams, not M^2.
// Pointer-free and read in place; standard library only.
//
// Ray grid. Ray (i, j), 0 <= i, j < M, starts at the light plane's point (-1 + (i + 1/2) 2/M,
// -1 + (j + 1/2) 2/M) r_b (baker light_plane.h). Cell (i, j), 0 <= i, j < M - 1, holds two
// triangles, (i,j)(i+1,j)(i+1,j+1) and (i,j)(i+1,j+1)(i,j+1); a triangle whose three rays share a
// path signature is a beam. Rays are stored in blocks of 4 x 4: block (bx, by) holds the rays
// i in [4 bx, 4 bx + 4), j in [4 by, 4 by + 4) that exist, in row order.
//
// Ghosts. Where a triangle's rays leave on different paths (or some miss the caster), each path
// k of its vertices forms a beam with ghost rays at the other vertices: path k's exit map
// extrapolated there from its own rays, carrying (vertices of path k) / 3 of the triangle's flux
// (the share the live mode's photons give it). A ghost is a ray record plus a 4-byte suffix
// (u8 vertex bit in its block, 3 zero bytes), listed per block like the rays.
//
// Tree. Leaf (bx, by) covers the cells i in [4 bx, 4 bx + 4), j likewise (clipped at M - 1), and
// of their beams those of one path (`path`, a signature index + 1) or of every path (`path` 0); an
// internal node covers the union of its children. A block whose cells hold beams of several paths
// is an internal node with one leaf per path: the paths of a block leave in different directions
// (a fold, a silhouette), and one cone around them all would hold most of the volume. Every node bounds the lines of every ray its
// cells use (x + t w, t >= 0): all lie within `radius` of the cone with apex `centre`, unit
// `axis` and half-angle theta. With derivatives, a prediction moved by an angle |a| stays within
// radius + |a| dx_max of the cone widened by |a| dw_max.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/byte_io.h"

namespace caustica::format {

inline constexpr std::uint32_t kWavefrontBlockEdge = 4;   // rays per block side = cells per leaf side
inline constexpr std::uint32_t kMaxWavefrontRays = 4096;  // M
inline constexpr std::uint32_t kMaxSheets = 4;
inline constexpr std::uint32_t kMaxWaveDepth = 16;  // tree levels below the root (M = 4096: 11)
inline constexpr std::uint32_t kMaxWaveChildren = 32;  // a block's paths (<= 25 rays) or a quad's 4
// The stack of a depth-first walk of a tree (the CPU lookup's and the shaders' CW_STACK in
// runtime/shaders/caustica_wavefront.inc, which WavefrontPayload.ShadersWalkTheTreesTheReaderAccepts
// holds equal): the reader refuses a tree whose walk would need more (waveTreeStackNeed), so no
// walk drops a subtree. The baker's quadtrees need 3 per quad level and at most 32 at a block
// (M = 4096: 10 levels, 62).
inline constexpr std::uint32_t kWaveStackSize = 64;
inline constexpr std::uint32_t kWavefrontDerivatives = 1u;  // flags bit 0
inline constexpr std::uint32_t kNoRays = 0xFFFFFFFFu;       // block: none stored
inline constexpr std::size_t kWavefrontHeaderBytes = 32;
inline constexpr std::size_t kSheetRecordBytes = 64;
inline constexpr std::size_t kGhostSuffixBytes = 4;
inline constexpr std::size_t kBlockEntryBytes = 8;
inline constexpr std::size_t kWaveNodeBytes = 48;
inline constexpr std::size_t kDerivativeBytes = 14;  // u8 exponents of Dx and Dw, 12 x int8: Dx_u, Dx_v, Dw_u, Dw_v

// Ray records: encoding 1 (float) 32 bytes, encoding 2 (half) 16 bytes; + kDerivativeBytes. Ghost
// records never carry derivatives (a ghost beam's ghosts move with a ray of its own path).
[[nodiscard]] constexpr std::size_t waveRayBytes(Encoding e, bool derivatives) noexcept {
  return (e == Encoding::Float32RgbOct16 ? 32u : 16u) + (derivatives ? kDerivativeBytes : 0u);
}
[[nodiscard]] constexpr std::uint32_t waveBlocksPerSide(std::uint32_t rays) noexcept {
  return (rays + kWavefrontBlockEdge - 1) / kWavefrontBlockEdge;
}

// Payload header: u32 M, u32 sheets, u32 flags, f32 position_scale, 16 reserved bytes; then one
// record per sheet (kSheetRecordBytes): u32 signature_count, ray_count, node_count, ghost_count,
// and u64 offsets (from the payload's start, 16-aligned) of its signatures, block table, rays,
// nodes, ghost block table, ghosts.
struct WaveSheet {
  std::uint32_t signature_count = 0, ray_count = 0, node_count = 0, ghost_count = 0;
  const std::uint8_t* signatures = nullptr;    // u32 each, non-zero
  const std::uint8_t* blocks = nullptr;        // B^2 entries: u32 first ray (kNoRays: none), u16 mask, u16 0
  const std::uint8_t* rays = nullptr;          // ray_count records
  const std::uint8_t* nodes = nullptr;         // node_count records, root first
  const std::uint8_t* ghost_blocks = nullptr;  // B^2 entries: u32 first ghost (kNoRays: none), u16 count, u16 0
  const std::uint8_t* ghosts = nullptr;        // ghost_count records (ray record + suffix)
};

// A node of the tree, decoded. Two kinds bound the lines x + t w (t >= 0) of every ray and ghost
// of its beams (SPEC.md "Node"):
//  - cone (v3, and v4 nodes whose rays spread too wide for a frustum): each line lies within
//    `radius` of the cone (apex `centre`, unit `axis`, half-angle theta);
//  - frustum (v4): in the frame (a, e1, e2) at origin `centre`, a point at depth z = (p - o) . a
//    and lateral offset y_d = (p - o) . d lies on such a line only if z >= 0 and, for each of the
//    four lateral directions d = +e1, -e1, +e2, -e2, y_d <= offset[d] + slope[d] z. Each bound is
//    a half-space containing every half-line (slope[d] >= the lines' (w . d) / (w . a), offset >=
//    y_d - slope z at each exit point, all exit points at z >= 0), so their intersection is convex
//    and holds every point of a beam's footprint, whose corners lie on the lines: an anisotropic
//    bound that follows a block's sheared, focusing footprint where a cone must take its widest
//    spread in every direction (the bunny's leaves: 8 times fewer pass a random point).
// kWaveNodeBytes: f32 centre[3], then
//   cone:    f32 radius, f32 axis[3], f32 cos, f32 sin,
//   frustum: f16 axis[3] (not unit: waveFrustumFrame() makes the frame), u16 0, f16 slope[4],
//            f16 offset[4] (units of position_scale),
// then f16 dx_max, dw_max, u32 link, u8 kind (bit 0 leaf, bit 1 frustum), u8 children, u16 path.
inline constexpr std::uint8_t kWaveNodeLeaf = 1u, kWaveNodeFrustum = 2u;
struct WaveNode {
  float centre[3] = {0, 0, 0};  // cone: apex; frustum: origin o
  float radius = -1.0f;         // cone: < 0 an empty node (no ray); frustum: 0
  float axis[3] = {0, 0, 1};    // cone: unit axis; frustum: the stored f16 axis, not unit
  float cos_theta = 1.0f, sin_theta = 0.0f;
  bool frustum = false;
  float frame[3][3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};  // frustum: a, e1, e2 (waveFrustumFrame)
  float slope[4] = {0, 0, 0, 0}, offset[4] = {0, 0, 0, 0};  // frustum: d = +e1, -e1, +e2, -e2; offsets in object units
  float dx_max = 0.0f, dw_max = 0.0f;
  std::uint32_t link = 0;       // internal: first child's index; leaf: by * B + bx
  std::uint8_t leaf = 0;        // 1: a leaf
  std::uint8_t children = 0;    // internal: how many (consecutive from `link`), 1..kMaxWaveChildren
  std::uint16_t path = 0;       // leaf: the beams of signature index path - 1 only; 0: every path
};

// The frustum frame of a (non-zero, finite) stored axis: a = axis / |axis|, e1 = a x (x or y
// axis, whichever is further from a) normalised, e2 = a x e1. The baker and the reader both call
// this, so that a frustum is read in the frame it was computed in. False for a zero axis.
[[nodiscard]] bool waveFrustumFrame(const float axis[3], float frame[3][3]) noexcept;

// The least half-precision value >= v (finite v within the half range), for bounds that must not
// shrink when stored: +inf past the largest half.
[[nodiscard]] std::uint16_t halfAtLeast(float v) noexcept;

// A validated view of one wavefront payload. Ray records are decoded by the runtime
// (runtime/include/caustica/wavefront_rays.h), which owns the octahedral and half codecs.
struct WavefrontPayload {
  std::uint32_t rays = 0;  // M
  std::uint32_t sheets = 0;
  bool derivatives = false;
  float position_scale = 1.0f;  // half encoding: a position is scale * (u16 / 32767.5 - 1)
  Encoding encoding = Encoding::HalfRgbOct16;
  std::size_t ray_bytes = 0;
  std::size_t ghost_bytes = 0;  // waveRayBytes(encoding, false) + kGhostSuffixBytes
  WaveSheet sheet[kMaxSheets];

  // The record of ray (i, j) of sheet s, or null where none is stored.
  [[nodiscard]] const std::uint8_t* record(std::uint32_t s, std::uint32_t i, std::uint32_t j) const noexcept;
  // The ghost of signature index `signature` at ray (i, j) of sheet s, or null: a binary search
  // of its block's ghosts, which the reader checked are in increasing (vertex bit, signature).
  [[nodiscard]] const std::uint8_t* ghost(std::uint32_t s, std::uint32_t i, std::uint32_t j, std::uint32_t signature) const noexcept;
  [[nodiscard]] WaveNode node(std::uint32_t s, std::uint32_t index) const noexcept;
  // Path signature of 1-based index k (k = 0: no ray).
  [[nodiscard]] std::uint32_t signature(std::uint32_t s, std::uint32_t k) const noexcept {
    return k == 0 ? 0u : loadU32(sheet[s].signatures + 4ull * (k - 1));
  }
};

// The 1-based signature index held by a ray record (both encodings keep it in its last u16 before
// the derivatives: byte 30 for float records, 14 for half ones).
[[nodiscard]] inline std::uint32_t waveRecordSignature(Encoding e, const std::uint8_t* record) noexcept {
  const std::uint8_t* p = record + (e == Encoding::Float32RgbOct16 ? 30 : 14);
  return std::uint32_t(p[0] | (p[1] << 8));
}

// Inline: a lookup calls these for every ray of every leaf it opens.
inline const std::uint8_t* WavefrontPayload::record(std::uint32_t s, std::uint32_t i, std::uint32_t j) const noexcept {
  const std::uint32_t B = waveBlocksPerSide(rays);
  const std::uint8_t* entry = sheet[s].blocks + kBlockEntryBytes * (std::size_t(j / kWavefrontBlockEdge) * B + i / kWavefrontBlockEdge);
  const std::uint32_t first = loadU32(entry);
  const std::uint32_t mask = std::uint32_t(entry[4] | (entry[5] << 8));
  const std::uint32_t bit = (j % kWavefrontBlockEdge) * kWavefrontBlockEdge + (i % kWavefrontBlockEdge);
  if (first == kNoRays || !((mask >> bit) & 1u)) return nullptr;
  std::uint32_t before = mask & ((1u << bit) - 1u);  // the rays stored before it: a 16-bit popcount
  before = before - ((before >> 1) & 0x5555u);
  before = (before & 0x3333u) + ((before >> 2) & 0x3333u);
  before = (before + (before >> 4)) & 0x0F0Fu;
  before = (before + (before >> 8)) & 0x1Fu;
  return sheet[s].rays + ray_bytes * (std::size_t(first) + before);
}

inline const std::uint8_t* WavefrontPayload::ghost(std::uint32_t s, std::uint32_t i, std::uint32_t j,
                                                   std::uint32_t signature) const noexcept {
  const std::uint32_t B = waveBlocksPerSide(rays);
  const std::uint8_t* entry = sheet[s].ghost_blocks + kBlockEntryBytes * (std::size_t(j / kWavefrontBlockEdge) * B + i / kWavefrontBlockEdge);
  const std::uint32_t first = loadU32(entry);
  if (first == kNoRays) return nullptr;
  const std::uint32_t count = std::uint32_t(entry[4] | (entry[5] << 8));
  const std::uint32_t key = (((j % kWavefrontBlockEdge) * kWavefrontBlockEdge + (i % kWavefrontBlockEdge)) << 16) | signature;
  const std::size_t suffix = ghost_bytes - kGhostSuffixBytes;
  const std::uint8_t* base = sheet[s].ghosts + ghost_bytes * std::size_t(first);
  std::uint32_t lo = 0, hi = count;  // the first ghost whose key is >= key
  while (lo < hi) {
    const std::uint32_t mid = (lo + hi) / 2;
    const std::uint8_t* g = base + ghost_bytes * mid;
    if (((std::uint32_t(g[suffix]) << 16) | waveRecordSignature(encoding, g)) < key) lo = mid + 1;
    else hi = mid;
  }
  if (lo == count) return nullptr;
  const std::uint8_t* g = base + ghost_bytes * lo;
  return ((std::uint32_t(g[suffix]) << 16) | waveRecordSignature(encoding, g)) == key ? g : nullptr;
}

// Checks a payload of `size` bytes against the header (its encoding) and fills `out`; never reads
// outside [data, data + size). Every block entry, ray signature index, float field and node link
// is validated, so a reader can follow them without further checks.
// `version`: the file's format version (frustum nodes from version 4 on). With `deep` false only
// the layout is checked (header, sheet counts, every section inside the payload), for a deferred
// open: the records, blocks and tree wait for a second, deep call (AssetView::verifySample).
[[nodiscard]] Status parseWavefrontPayload(const std::uint8_t* data, std::uint64_t size, const AssetHeader& header,
                                           WavefrontPayload& out, std::uint32_t version = kFormatVersion, bool deep = true);

// The encoder's input for one sheet: the signatures, block tables, ray and ghost records already packed
// (runtime/wavefront_rays.h packs them), and the nodes.
struct WaveSheetBytes {
  std::vector<std::uint32_t> signatures;
  std::vector<std::uint8_t> blocks;        // B^2 * kBlockEntryBytes
  std::vector<std::uint8_t> rays;          // ray_count * ray record bytes
  std::vector<WaveNode> nodes;
  std::vector<std::uint8_t> ghost_blocks;  // B^2 * kBlockEntryBytes
  std::vector<std::uint8_t> ghosts;        // ghost_count * (waveRayBytes(encoding, false) + kGhostSuffixBytes)
};
// `position_scale`: the unit of a frustum's stored offsets (WavefrontPayload::position_scale).
void encodeWaveNode(const WaveNode& n, float position_scale, std::uint8_t* out) noexcept;
void encodeWavefrontPayload(std::uint32_t rays, bool derivatives, float position_scale,
                            const std::vector<WaveSheetBytes>& sheets, std::size_t ray_bytes, std::vector<std::uint8_t>& out);

}  // namespace caustica::format
