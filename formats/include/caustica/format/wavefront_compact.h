#pragma once
// The compact wavefront payload (encoding 4, SPEC.md "Compact wavefront payload"): a light
// sample's exit rays as integers, each predicted from its decoded neighbours on the same path in
// the ray grid and entropy-coded with zstd, one stream per quantity. What can be rebuilt is not
// stored: the block tables, the bounding tree, and every ghost that extrapolates from the rays
// (format/wavefront_layout.h); only the ghosts the baker had to trace are. The runtime decodes a
// sample on its first use into the half-encoded payload the lookups read
// (runtime/include/caustica/wavefront_compact.h), so no evaluation code forks by encoding.
//
// This layer is lossless over integers and knows no geometry: the quantised fields of a ray are
//   position  x[3]: the half record's u16 fixed-point codes >> position_shift (rounded)
//   direction e[2]: its u16 octahedral codes >> direction_shift (rounded)
//   log T     t[3]: round(log2(T_c) / transmittance_step), T_c <= 0 as kCompactZeroLog
//   with derivatives, Dx[6] = round(asinh(Dx / (s c_x)) / r), c_x = dx_step / r, and
//   Dw[6] = round(asinh(Dw / c_w) / r), c_w = dw_step / r (u then v, r = derivative_relative_step):
//   a step of dx_step near zero and a relative step r for large values,
// and the runtime turns them into floats (quantizeCompactRay, dequantizeCompactRay).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/wavefront_layout.h"

namespace caustica::format {

inline constexpr std::uint32_t kCompactRayFields = 8;     // x[3], e[2], t[3]
inline constexpr std::uint32_t kCompactDerivFields = 12;  // Dx_u, Dx_v, Dw_u, Dw_v
inline constexpr std::uint32_t kCompactStreams = 8;       // per sheet, in this order:
enum CompactStream : std::uint32_t {
  kStreamSignatures = 0,  // u32 path signatures
  kStreamRaySignatures,   // per ray of the grid, a varint symbol (SPEC.md)
  kStreamPositions,       // zigzag varint residuals, three per stored ray
  kStreamDirections,      // two per stored ray
  kStreamTransmittances,  // three per stored ray
  kStreamPositionDerivs,  // six per stored ray (derivatives only)
  kStreamDirectionDerivs, // six per stored ray (derivatives only)
  kStreamGhosts,          // the traced ghosts: key deltas and fields
};
inline constexpr std::int32_t kCompactZeroLog = -(1 << 24);  // log T of a channel that is 0
inline constexpr std::size_t kCompactHeaderBytes = 48;
inline constexpr std::size_t kCompactSheetBytes = 16 + 8 * kCompactStreams;

// How finely each quantity is kept (stored in every compact payload).
struct CompactPrecision {
  std::uint8_t position_shift = 0;   // low bits of the half record's u16 position codes dropped, 0..15
  std::uint8_t direction_shift = 0;  // of its u16 octahedral codes, 0..15
  std::uint8_t ghost_position_shift = 0, ghost_direction_shift = 0;  // the same for traced ghosts
  float transmittance_step = 0.0f;   // log2 units, > 0
  float dx_step = 0.0f;              // near zero, units of position_scale per radian, > 0
  float dw_step = 0.0f;              // near zero, per radian, > 0
  float derivative_relative_step = 0.0f;  // of large derivatives, > 0
  // The precision of a traced ghost's fields: its own shifts.
  [[nodiscard]] CompactPrecision forGhosts() const noexcept {
    CompactPrecision g = *this;
    g.position_shift = ghost_position_shift, g.direction_shift = ghost_direction_shift;
    return g;
  }
};

// The scene presets (README "Compact wavefront samples", each step measured by the error it adds
// between light samples). "exact", the default, for casters whose caustic the blend between
// samples gets right: positions and directions at the half record's own precision, which the
// glass ball's closed form needs (one bit fewer moves its error at 2.0 behind from 0.047 % to
// 0.082 %); derivatives nearly logarithmic (a 3 % relative step, linear only below 2^-14), as the
// ball's residuals of 1.8e-4 s per radian need (a step of 2^-10 near zero rounds them 35 % off:
// +0.02 points at 1.3 behind) and the prism's flat sheets (0.4 % from the half encoding's image
// between samples at level 0). "coarse", for casters whose error between samples is large: 128
// position and direction codes to a step and coarse derivatives, which the bunny's floor at
// level 3 does not see (within 0.3 points at both lights measured) but the ball does (4 %).
inline constexpr CompactPrecision kDefaultCompactPrecision{0, 0, 2, 2, 1.0f / 256.0f, 1.0f / 16384.0f, 1.0f / 16384.0f, 1.0f / 32.0f};
inline constexpr CompactPrecision kCoarseCompactPrecision{7, 7, 9, 9, 1.0f / 16.0f, 1.0f / 64.0f, 1.0f / 4.0f, 1.0f / 4.0f};

// The derivative steps above (and a scene's) are those of light level 3. A derivative's quantum d
// moves a ray by d |a|, and |a|, the angle from a light to its samples, halves with each level:
// the steps of light level `level` are level 3's times 2^(level - 3), the same move at every level.
[[nodiscard]] inline CompactPrecision compactPrecisionAtLevel(CompactPrecision q, std::uint32_t level) noexcept {
  const float scale = level >= 3 ? float(1u << (level - 3 > 8 ? 8 : level - 3)) : 1.0f / float(1u << (3 - level));
  q.dx_step *= scale, q.dw_step *= scale, q.derivative_relative_step *= scale;
  return q;
}

// A ghost that does not extrapolate from the rays (wavefront_sheet_build.h): at each one the
// sheet builder asks for, in its order, whether the baker's trace found one (`present`) and then
// its kCompactRayFields fields (at the ghost shifts). Where it stands (the ray grid index j M + i,
// its path's 1-based signature index) is not stored: the decoder's builder asks in the same order.
struct CompactGhost {
  std::uint32_t ray = 0;
  std::uint32_t signature = 0;
  bool present = false;
  std::int32_t field[kCompactRayFields] = {};
};

struct CompactWaveSheet {
  std::vector<std::uint32_t> signatures;     // non-zero, <= 65535 of them
  std::vector<std::uint16_t> ray_signature;  // M^2, index j M + i: 1-based signature index, 0 none
  std::vector<std::int32_t> fields;          // per stored ray in grid order: kCompactRayFields (+ kCompactDerivFields)
  std::vector<CompactGhost> ghosts;          // encoder: every ghost asked for, in the builder's order
  std::uint32_t ghost_count = 0;             // decoder: how many the stream holds ...
  std::vector<std::uint8_t> ghost_stream;    //   ... and the stream, read by CompactGhostReader
};

struct CompactWavefront {
  std::uint32_t rays = 0;  // M
  bool derivatives = false;
  float position_scale = 1.0f;  // the half record's s
  CompactPrecision precision;
  std::vector<CompactWaveSheet> sheets;  // 1..kMaxSheets
  [[nodiscard]] std::uint32_t fieldsPerRay() const noexcept {
    return kCompactRayFields + (derivatives ? kCompactDerivFields : 0u);
  }
};

// A payload's stored bytes by what they hold, and its counts, over all sheets (caustica info).
struct CompactSummary {
  std::uint64_t ray_bytes = 0;         // headers, signatures, ray signatures, positions, directions, transmittances
  std::uint64_t derivative_bytes = 0;  // the two derivative streams
  std::uint64_t ghost_bytes = 0;       // the traced ghosts
  std::uint64_t rays = 0, ghost_traces = 0;  // stored rays; ghosts the builder asks the stream for
};

// The range of each field (SPEC.md): x and e in [0, (65535 >> shift) + 1], t in
// [-ceil(200 / t), floor(16 / t)] or exactly kCompactZeroLog, derivatives any 32-bit value.
class CompactFieldRanges {
 public:
  explicit CompactFieldRanges(const CompactPrecision& q) noexcept;
  [[nodiscard]] bool holds(std::int64_t v, std::uint32_t f) const noexcept {
    return ((v >= lo_[f]) & (v <= hi_[f])) | ((f - 5u < 3u) & (v == kCompactZeroLog));
  }

 private:
  std::int64_t lo_[kCompactRayFields + kCompactDerivFields], hi_[kCompactRayFields + kCompactDerivFields];
};

// Reads a decoded sheet's ghosts one by one, in the order the sheet builder asks for them; each
// is predicted from the sheet's rays, so the reader needs to be told where it stands.
class CompactGhostReader {
 public:
  CompactGhostReader(const CompactWavefront& w, std::size_t sheet);
  // The ghost of signature index `signature` at grid index `ray`: false past the last or where the
  // stream is malformed or a field out of range (then it stays false).
  [[nodiscard]] bool next(std::uint32_t ray, std::uint32_t signature, CompactGhost& out) noexcept;
  // Whether every ghost was read and the stream ends there.
  [[nodiscard]] bool finished() const noexcept { return ok_ && read_ == sheet_.ghost_count && p_ == end_; }

 private:
  const CompactWavefront& w_;
  const CompactWaveSheet& sheet_;
  CompactFieldRanges ranges_;        // of a ghost's fields
  std::vector<std::int32_t> index_;  // grid index -> stored ray, -1 none
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  std::uint32_t read_ = 0;
  bool ok_ = true;
};

// The payload of `w` (zstd at `level`, 1..22); deterministic. Throws std::bad_alloc only, as the
// other encoders.
void encodeCompactWavefront(const CompactWavefront& w, int level, std::vector<std::uint8_t>& out);

// Checks a compact payload against the header and, with `out` non-null, decodes every stream
// into it; never reads outside [data, data + size) and never allocates more than the header's M
// allows. Without `out` only the layout is checked (header, sheet records, streams inside the
// payload): the open-time check of a deferred open. `summary` (may be null): its bytes by part.
[[nodiscard]] Status parseCompactWavefront(const std::uint8_t* data, std::uint64_t size, const AssetHeader& header,
                                           CompactWavefront* out, CompactSummary* summary = nullptr);

}  // namespace caustica::format
