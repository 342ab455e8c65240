// The compact wavefront payload: prediction, varints and zstd streams (wavefront_compact.h).
#include "caustica/format/wavefront_compact.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <string>

#include <zstd.h>

#include "caustica/format/byte_io.h"

namespace caustica::format {
namespace {

Status corrupted(const std::string& what) { return Status{ErrorCode::Corrupted, "corrupted: compact wavefront " + what}; }

// --- Varints: LEB128 of the zigzag of a signed value --------------------------------------------

void putVarint(std::vector<std::uint8_t>& out, std::uint64_t v) {
  while (v >= 0x80u) out.push_back(std::uint8_t(v | 0x80u)), v >>= 7;
  out.push_back(std::uint8_t(v));
}
void putSigned(std::vector<std::uint8_t>& out, std::int64_t v) {
  putVarint(out, (std::uint64_t(v) << 1) ^ std::uint64_t(v >> 63));
}

// Reads varints from one decompressed stream; `ok` turns false (and stays) past its end or on a
// varint longer than ten bytes.
struct VarintReader {
  const std::uint8_t* p;
  const std::uint8_t* end;
  bool ok = true;
  std::uint64_t next() {
    if (p != end && *p < 0x80u) return *p++;  // the most: one byte
    std::uint64_t v = 0;
    for (int shift = 0; shift < 70; shift += 7) {
      if (p == end) break;
      const std::uint8_t b = *p++;
      v |= std::uint64_t(b & 0x7Fu) << shift;
      if (!(b & 0x80u)) return v;
    }
    ok = false;
    return 0;
  }
  // next() where at least ten bytes remain: no check of the end a byte.
  std::uint64_t nextUnchecked() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 70; shift += 7) {
      const std::uint8_t b = *p++;
      v |= std::uint64_t(b & 0x7Fu) << shift;
      if (!(b & 0x80u)) return v;
    }
    ok = false;
    return 0;
  }
  std::int64_t nextSigned() {
    const std::uint64_t z = next();
    return std::int64_t(z >> 1) ^ -std::int64_t(z & 1u);
  }
};

// Reads `rays` x `per_ray` signed varints that fill [p, end) exactly into fields[r stride + first
// + k] (a stream's residuals, laid out as the rays' fields): -1 where the stream holds more or
// fewer or a varint is longer than ten bytes, 1 where a residual does not fit a Field (int32:
// only for derivatives that use their whole 32-bit range; read them as int64 then), else 0.
template <class Field>
int readResiduals(const std::uint8_t* p, const std::uint8_t* end, Field* fields, std::size_t rays, std::uint32_t stride,
                  std::uint32_t first, std::uint32_t per_ray) {
  bool fits = true;
  auto store = [&fits](std::uint64_t z, Field& out) {
    const std::int64_t v = std::int64_t(z >> 1) ^ -std::int64_t(z & 1u);
    out = Field(v);
    fits &= v == out;
  };
  VarintReader in{p, end};
  for (std::size_t r = 0; r < rays; ++r) {
    Field* f = fields + r * stride + first;
    const bool unchecked = in.end - in.p >= 10 * std::ptrdiff_t(per_ray);  // (no varint of this ray can run past the end)
    for (std::uint32_t k = 0; k < per_ray; ++k) store(unchecked ? in.nextUnchecked() : in.next(), f[k]);
    if (!in.ok) return -1;
  }
  return in.p != end ? -1 : fits ? 0 : 1;
}

// --- Prediction: each stored ray from decoded neighbours on its own path ------------------------

// How a ray's fields are predicted, from stored rays (indices into the sheet's fields) of its
// path that precede it in grid order (j M + i): the parallelogram A + B - C of its left, lower and
// lower-left neighbours; else the line through two rays along a row or a column; else a copy of
// one neighbour; else the path's previous ray in grid order; else zero.
struct Prediction {
  enum Kind : std::uint8_t { Parallelogram, Line, Copy, Zero } kind = Zero;
  std::int32_t a = -1, b = -1, c = -1;
};

class RayPredictor {
 public:
  RayPredictor(std::uint32_t M, const std::vector<std::uint16_t>& sig, std::size_t signature_count)
      : M_(M), sig_(sig), index_(std::size_t(M) * M, -1), last_(signature_count + 1, -1) {}

  // The prediction of the ray at grid index n (which holds a stored ray), then records it as ray
  // `stored` (its fields are about to be known).
  Prediction next(std::uint32_t n, std::int32_t stored) {
    const std::int64_t i = n % M_, j = n / M_;
    const std::uint32_t s = sig_[n];
    auto on = [&](std::int64_t a, std::int64_t b) -> std::int32_t {
      if (a < 0 || b < 0 || a >= std::int64_t(M_) || b >= std::int64_t(M_)) return -1;
      const std::size_t k = std::size_t(b) * M_ + std::size_t(a);
      return sig_[k] == s ? index_[k] : -1;
    };
    Prediction p;
    const std::int32_t A = on(i - 1, j), B = on(i, j - 1), C = on(i - 1, j - 1);
    std::int32_t A2 = -1, B2 = -1;
    if (A >= 0 && B >= 0 && C >= 0) p = {Prediction::Parallelogram, A, B, C};
    else if (A >= 0 && (A2 = on(i - 2, j)) >= 0) p = {Prediction::Line, A, A2, -1};
    else if (B >= 0 && (B2 = on(i, j - 2)) >= 0) p = {Prediction::Line, B, B2, -1};
    else if (A >= 0) p = {Prediction::Copy, A, -1, -1};
    else if (B >= 0) p = {Prediction::Copy, B, -1, -1};
    else if (C >= 0) p = {Prediction::Copy, C, -1, -1};
    else if (const std::int32_t D = on(i + 1, j - 1); D >= 0) p = {Prediction::Copy, D, -1, -1};
    else if (last_[s] >= 0) p = {Prediction::Copy, last_[s], -1, -1};
    index_[n] = stored;
    last_[s] = stored;
    return p;
  }

 private:
  std::uint32_t M_;
  const std::vector<std::uint16_t>& sig_;
  std::vector<std::int32_t> index_;  // grid index -> stored ray, -1 none
  std::vector<std::int32_t> last_;   // signature index -> its last stored ray
};

// The predictions of every field of a ray. Positions and directions: the plane through the three
// (or the line, the copy); transmittances and derivatives, which jump at folds: the median edge
// detector of LOCO-I (Weinberger et al. 2000), which takes the neighbour across an edge rather
// than extrapolating over it (measured: 5 % fewer bytes).
inline void predictAll(const Prediction& p, const std::int32_t* fields, std::uint32_t stride, std::int64_t* out) {
  const std::int32_t* a = p.a >= 0 ? fields + std::size_t(p.a) * stride : nullptr;
  const std::int32_t* b = p.b >= 0 ? fields + std::size_t(p.b) * stride : nullptr;
  const std::int32_t* c = p.c >= 0 ? fields + std::size_t(p.c) * stride : nullptr;
  switch (p.kind) {
    case Prediction::Parallelogram:
      for (std::uint32_t f = 0; f < 5; ++f) out[f] = std::int64_t(a[f]) + b[f] - c[f];
      for (std::uint32_t f = 5; f < stride; ++f) {
        // MED is the median of a, b and a + b - c: the plane clamped between the two (branchless,
        // the three cases are as likely as the fields are noisy).
        const std::int64_t x = a[f], y = b[f], plane = x + y - c[f];
        const std::int64_t lo = x < y ? x : y, hi = x < y ? y : x;
        out[f] = plane < lo ? lo : plane > hi ? hi : plane;
      }
      return;
    case Prediction::Line:
      for (std::uint32_t f = 0; f < stride; ++f) out[f] = 2 * std::int64_t(a[f]) - b[f];
      return;
    case Prediction::Copy:
      for (std::uint32_t f = 0; f < stride; ++f) out[f] = a[f];
      return;
    case Prediction::Zero: break;
  }
  for (std::uint32_t f = 0; f < stride; ++f) out[f] = 0;
}

// The stream a field's residual goes to.
std::uint32_t streamOf(std::uint32_t f) {
  return f < 3 ? kStreamPositions : f < 5 ? kStreamDirections : f < 8 ? kStreamTransmittances : f < 14 ? kStreamPositionDerivs : kStreamDirectionDerivs;
}

// The signature symbol of grid index n (SPEC.md): 0 the left neighbour's index (at i = 0, the
// row below's first), 1 the lower neighbour's, else the index + 2.
std::uint64_t signatureSymbol(const std::vector<std::uint16_t>& sig, std::uint32_t M, std::uint32_t n) {
  const std::uint32_t i = n % M, j = n / M;
  const std::uint16_t left = i > 0 ? sig[n - 1] : (j > 0 ? sig[n - M] : 0), below = j > 0 ? sig[n - M] : 0;
  return sig[n] == left ? 0u : sig[n] == below ? 1u : std::uint64_t(sig[n]) + 2u;
}

// The stored neighbour of a ghost that predicts it: the first of its eight neighbours on its path.
std::int32_t ghostNeighbour(const std::vector<std::uint16_t>& sig, const std::vector<std::int32_t>& index, std::uint32_t M,
                            std::uint32_t n, std::uint32_t s) {
  static const int d[8][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
  const std::int64_t i = n % M, j = n / M;
  for (const auto& o : d) {
    const std::int64_t a = i + o[0], b = j + o[1];
    if (a < 0 || b < 0 || a >= std::int64_t(M) || b >= std::int64_t(M)) continue;
    const std::size_t k = std::size_t(b) * M + std::size_t(a);
    if (sig[k] == s) return index[k];
  }
  return -1;
}

// A ghost's prediction of field f from its stored neighbour's value v: positions and directions
// moved from the rays' shift to the ghosts'.
std::int64_t ghostPrediction(std::int64_t v, std::uint32_t f, const CompactPrecision& q) {
  const int from = f < 3 ? q.position_shift : f < 5 ? q.direction_shift : 0;
  const int to = f < 3 ? q.ghost_position_shift : f < 5 ? q.ghost_direction_shift : 0;
  return to >= from ? v >> (to - from) : v * (std::int64_t(1) << (from - to));
}

}  // namespace

void encodeCompactWavefront(const CompactWavefront& w, int level, std::vector<std::uint8_t>& out) {
  out.assign(kCompactHeaderBytes + kCompactSheetBytes * w.sheets.size(), 0);
  storeU32(&out[0], w.rays);
  storeU32(&out[4], std::uint32_t(w.sheets.size()));
  storeU32(&out[8], w.derivatives ? kWavefrontDerivatives : 0u);
  storeF32(&out[12], w.position_scale);
  out[16] = w.precision.position_shift;
  out[17] = w.precision.direction_shift;
  out[18] = w.precision.ghost_position_shift;
  out[19] = w.precision.ghost_direction_shift;
  storeF32(&out[20], w.precision.transmittance_step);
  storeF32(&out[24], w.precision.dx_step);
  storeF32(&out[28], w.precision.dw_step);
  storeF32(&out[32], w.precision.derivative_relative_step);
  const std::uint32_t M = w.rays, F = w.fieldsPerRay();
  // One compression context for every stream, freed however this returns.
  const std::unique_ptr<ZSTD_CCtx, std::size_t (*)(ZSTD_CCtx*)> context(ZSTD_createCCtx(), ZSTD_freeCCtx);
  if (!context) throw std::bad_alloc();
  ZSTD_CCtx* cctx = context.get();
  std::vector<std::uint8_t> stream[kCompactStreams], packed;
  for (std::size_t s = 0; s < w.sheets.size(); ++s) {
    const CompactWaveSheet& sh = w.sheets[s];
    for (auto& st : stream) st.clear();
    // 1. Signatures and the grid's signature symbols.
    for (std::uint32_t v : sh.signatures) putU32(stream[kStreamSignatures], v);
    for (std::uint32_t n = 0; n < M * M; ++n) putVarint(stream[kStreamRaySignatures], signatureSymbol(sh.ray_signature, M, n));
    // 2. Each stored ray's fields as residuals of their prediction.
    RayPredictor predictor(M, sh.ray_signature, sh.signatures.size());
    std::vector<std::int32_t> index(std::size_t(M) * M, -1);
    std::int32_t stored = 0;
    std::int64_t predicted[kCompactRayFields + kCompactDerivFields];
    for (std::uint32_t n = 0; n < M * M; ++n) {
      if (sh.ray_signature[n] == 0) continue;
      const Prediction p = predictor.next(n, stored);
      predictAll(p, sh.fields.data(), F, predicted);
      for (std::uint32_t f = 0; f < F; ++f) putSigned(stream[streamOf(f)], std::int64_t(sh.fields[std::size_t(stored) * F + f]) - predicted[f]);
      index[n] = stored++;
    }
    // 3. Ghosts, in the builder's order: whether one was traced, then its fields against a stored
    //    neighbour on its path.
    for (const CompactGhost& g : sh.ghosts) {
      putVarint(stream[kStreamGhosts], g.present ? 1u : 0u);
      if (!g.present) continue;
      const std::int32_t near = ghostNeighbour(sh.ray_signature, index, M, g.ray, g.signature);
      for (std::uint32_t f = 0; f < kCompactRayFields; ++f)
        putSigned(stream[kStreamGhosts], std::int64_t(g.field[f]) - (near >= 0 ? ghostPrediction(sh.fields[std::size_t(near) * F + f], f, w.precision) : 0));
    }
    // 4. The sheet record and each stream, zstd-compressed with its content checksum.
    std::uint8_t* r = &out[kCompactHeaderBytes + kCompactSheetBytes * s];
    storeU32(r, std::uint32_t(sh.signatures.size()));
    storeU32(r + 4, std::uint32_t(sh.fields.size() / F));
    storeU32(r + 8, std::uint32_t(sh.ghosts.size()));
    for (std::uint32_t k = 0; k < kCompactStreams; ++k) {
      std::size_t packed_size = 0;
      if (!stream[k].empty()) {
        packed.resize(ZSTD_compressBound(stream[k].size()));
        ZSTD_CCtx_reset(cctx, ZSTD_reset_session_and_parameters);
        ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, level);
        ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 1);
        packed_size = ZSTD_compress2(cctx, packed.data(), packed.size(), stream[k].data(), stream[k].size());
        if (ZSTD_isError(packed_size)) packed_size = 0;  // only for a broken zstd: an unreadable payload, never a crash
      }
      r = &out[kCompactHeaderBytes + kCompactSheetBytes * s];
      storeU32(r + 16 + 8 * k, std::uint32_t(stream[k].size()));
      storeU32(r + 20 + 8 * k, std::uint32_t(packed_size));
      out.insert(out.end(), packed.begin(), packed.begin() + std::ptrdiff_t(packed_size));
    }
  }
}

namespace {
Status parseCompact(const std::uint8_t* data, std::uint64_t size, const AssetHeader& h, CompactWavefront* out, CompactSummary* summary);
}  // namespace

// The parse, with an allocation that fails (a stream may claim up to ~100 bytes a ray of the
// header's M^2) reported rather than thrown.
Status parseCompactWavefront(const std::uint8_t* data, std::uint64_t size, const AssetHeader& h, CompactWavefront* out,
                             CompactSummary* summary) {
  try {
    return parseCompact(data, size, h, out, summary);
  } catch (const std::bad_alloc&) {
    return Status{ErrorCode::IoError, "out of memory decoding a compact wavefront payload"};
  }
}

namespace {
Status parseCompact(const std::uint8_t* data, std::uint64_t size, const AssetHeader& h, CompactWavefront* out,
                    CompactSummary* summary) {
  // 1. Header: the asset header's rays and sheets, a known flag, finite positive steps.
  if (size < kCompactHeaderBytes) return corrupted("payload shorter than its header");
  CompactWavefront w;
  w.rays = loadU32(data);
  const std::uint32_t sheets = loadU32(data + 4), flags = loadU32(data + 8);
  w.derivatives = (flags & kWavefrontDerivatives) != 0;
  w.position_scale = loadF32(data + 12);
  w.precision.position_shift = data[16];
  w.precision.direction_shift = data[17];
  w.precision.ghost_position_shift = data[18];
  w.precision.ghost_direction_shift = data[19];
  w.precision.transmittance_step = loadF32(data + 20);
  w.precision.dx_step = loadF32(data + 24);
  w.precision.dw_step = loadF32(data + 28);
  w.precision.derivative_relative_step = loadF32(data + 32);
  const CompactPrecision& q = w.precision;
  if (w.rays != h.grid_resolution || sheets != h.shell_count) return corrupted("payload disagrees with the header");
  bool zero = true;
  for (std::size_t k = 36; k < kCompactHeaderBytes; ++k) zero &= data[k] == 0;
  if ((flags & ~kWavefrontDerivatives) != 0 || !zero) return corrupted("flags");
  auto positive = [](float v) { return std::isfinite(v) && v > 0.0f; };
  if (!positive(w.position_scale) || q.position_shift > 15 || q.direction_shift > 15 || q.ghost_position_shift > 15 ||
      q.ghost_direction_shift > 15 || !positive(q.transmittance_step) || !positive(q.dx_step) || !positive(q.dw_step) ||
      !positive(q.derivative_relative_step))
    return corrupted("precision");
  const std::uint64_t M = w.rays, N = M * M, F = w.fieldsPerRay();
  if (size < kCompactHeaderBytes + kCompactSheetBytes * std::uint64_t(sheets)) return corrupted("sheet records past the payload");

  // 2. Sheet records: counts in range, every stream's raw size within what its counts can need
  //    (a varint of a 64-bit value is at most 10 bytes), the streams exactly filling the payload.
  std::uint64_t at = kCompactHeaderBytes + kCompactSheetBytes * std::uint64_t(sheets);
  struct Span {
    std::uint64_t offset, stored, raw;
  };
  std::vector<std::array<Span, kCompactStreams>> spans(sheets);
  CompactSummary sum;
  sum.ray_bytes = kCompactHeaderBytes + kCompactSheetBytes * std::uint64_t(sheets);
  for (std::uint32_t s = 0; s < sheets; ++s) {
    const std::uint8_t* r = data + kCompactHeaderBytes + kCompactSheetBytes * s;
    const std::uint64_t signatures = loadU32(r), rays = loadU32(r + 4), ghosts = loadU32(r + 8);
    if (signatures > 0xFFFFu || rays > N || ghosts > 8 * N || loadU32(r + 12) != 0) return corrupted("sheet counts");
    // (and at least a byte a varint: nothing is allocated for counts the streams cannot hold)
    const std::uint64_t most[kCompactStreams] = {4 * signatures, 10 * N, 30 * rays, 20 * rays, 30 * rays,
                                                 w.derivatives ? 60 * rays : 0, w.derivatives ? 60 * rays : 0, 100 * ghosts};
    const std::uint64_t least[kCompactStreams] = {4 * signatures, N, 3 * rays, 2 * rays, 3 * rays,
                                                  w.derivatives ? 6 * rays : 0, w.derivatives ? 6 * rays : 0, ghosts};
    for (std::uint32_t k = 0; k < kCompactStreams; ++k) {
      const std::uint64_t raw = loadU32(r + 16 + 8 * k), stored = loadU32(r + 20 + 8 * k);
      if (raw > most[k] || raw < least[k] || (raw == 0) != (stored == 0)) return corrupted("stream sizes");
      if (stored > size - at) return corrupted("stream past the payload");
      spans[s][k] = {at, stored, raw};
      at += stored;
      (k == kStreamGhosts ? sum.ghost_bytes : (k == kStreamPositionDerivs || k == kStreamDirectionDerivs) ? sum.derivative_bytes : sum.ray_bytes) += stored;
    }
    sum.rays += rays, sum.ghost_traces += ghosts;
  }
  if (at != size) return corrupted("bytes after the last stream");
  if (summary != nullptr) *summary = sum;
  if (out == nullptr) return Status::success();

  // 3. Every stream decompressed (its zstd frame whole, its content size and checksum matching).
  w.sheets.resize(sheets);
  std::vector<std::uint8_t> raw[kCompactStreams];
  // One decompression context for every stream (ZSTD_decompress would make one a stream).
  const std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> context(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!context) throw std::bad_alloc();
  for (std::uint32_t s = 0; s < sheets; ++s) {
    const std::uint8_t* r = data + kCompactHeaderBytes + kCompactSheetBytes * s;
    const std::uint32_t signature_count = loadU32(r), ray_count = loadU32(r + 4), ghost_count = loadU32(r + 8);
    for (std::uint32_t k = 0; k < kCompactStreams; ++k) {
      const Span& sp = spans[s][k];
      raw[k].assign(sp.raw, 0);
      if (sp.raw == 0) continue;
      if (ZSTD_getFrameContentSize(data + sp.offset, sp.stored) != sp.raw) return corrupted("stream frame size");
      const std::size_t got = ZSTD_decompressDCtx(context.get(), raw[k].data(), raw[k].size(), data + sp.offset, sp.stored);
      if (ZSTD_isError(got) || got != sp.raw) return corrupted("stream does not decompress");
    }
    CompactWaveSheet& sh = w.sheets[s];
    // 4. Signatures, non-zero.
    sh.signatures.resize(signature_count);
    for (std::uint32_t k = 0; k < signature_count; ++k)
      if ((sh.signatures[k] = loadU32(raw[kStreamSignatures].data() + 4 * k)) == 0) return corrupted("zero signature");
    // 5. The grid's signature indices from their symbols; exactly ray_count rays.
    sh.ray_signature.assign(N, 0);
    VarintReader sym{raw[kStreamRaySignatures].data(), raw[kStreamRaySignatures].data() + raw[kStreamRaySignatures].size()};
    std::uint64_t count = 0;
    for (std::uint32_t n = 0; n < N; ++n) {
      const std::uint64_t v = sym.next();
      const std::uint32_t i = n % w.rays, j = n / w.rays;
      const std::uint16_t left = i > 0 ? sh.ray_signature[n - 1] : (j > 0 ? sh.ray_signature[n - w.rays] : 0);
      const std::uint16_t below = j > 0 ? sh.ray_signature[n - w.rays] : 0;
      if (v >= std::uint64_t(signature_count) + 3) return corrupted("ray signature");
      sh.ray_signature[n] = v == 0 ? left : v == 1 ? below : std::uint16_t(v - 2);
      count += sh.ray_signature[n] != 0;
    }
    if (!sym.ok || sym.p != sym.end || count != ray_count) return corrupted("ray signatures");
    // 6. Fields: each residual added to its prediction, in range.
    sh.fields.assign(std::size_t(ray_count) * F, 0);
    // (Each stream's residuals decoded whole into the rays' fields first, one tight loop a
    // stream; then each ray's prediction added, in grid order.)
    std::vector<std::int64_t> wide;  // where a residual needs 64 bits: all of them, exactly
    for (int pass = 0; pass < 2; ++pass) {
      bool needs_wide = false;
      for (std::uint32_t k = kStreamPositions; k <= kStreamDirectionDerivs; ++k) {
        if (k >= kStreamPositionDerivs && !w.derivatives) continue;
        const std::uint32_t first = k == kStreamPositions ? 0 : k == kStreamDirections ? 3 : k == kStreamTransmittances ? 5 : k == kStreamPositionDerivs ? 8 : 14;
        const std::uint32_t per_ray = k == kStreamPositions || k == kStreamTransmittances ? 3u : k == kStreamDirections ? 2u : 6u;
        const std::uint8_t *from = raw[k].data(), *to = from + raw[k].size();
        const int got = pass == 0 ? readResiduals(from, to, sh.fields.data(), ray_count, std::uint32_t(F), first, per_ray)
                                  : readResiduals(from, to, wide.data(), ray_count, std::uint32_t(F), first, per_ray);
        if (got < 0) return corrupted("ray fields");
        needs_wide |= got > 0;
      }
      if (!needs_wide) break;
      wide.assign(std::size_t(ray_count) * F, 0);
    }
    RayPredictor predictor(w.rays, sh.ray_signature, signature_count);
    const CompactFieldRanges ranges(q);
    std::int32_t stored = 0;
    std::int64_t predicted[kCompactRayFields + kCompactDerivFields];
    bool in_range = true;
    for (std::uint32_t n = 0; n < N; ++n) {
      if (sh.ray_signature[n] == 0) continue;
      const Prediction p = predictor.next(n, stored);
      predictAll(p, sh.fields.data(), std::uint32_t(F), predicted);
      std::int32_t* out_fields = &sh.fields[std::size_t(stored) * F];
      const std::int64_t* wide_residual = wide.empty() ? nullptr : &wide[std::size_t(stored) * F];
      for (std::uint32_t f = 0; f < F; ++f) {
        const std::int64_t v = predicted[f] + (wide_residual != nullptr ? wide_residual[f] : std::int64_t(out_fields[f]));
        in_range &= ranges.holds(v, f);
        out_fields[f] = std::int32_t(v);
      }
      ++stored;
    }
    if (!in_range) return corrupted("ray field out of range");
    // 7. Ghosts: read as the builder asks for them (CompactGhostReader).
    sh.ghost_count = ghost_count;
    sh.ghost_stream = std::move(raw[kStreamGhosts]);
  }
  *out = std::move(w);
  return Status::success();
}
}  // namespace

CompactFieldRanges::CompactFieldRanges(const CompactPrecision& q) noexcept {
  for (std::uint32_t f = 0; f < kCompactRayFields + kCompactDerivFields; ++f) {
    lo_[f] = f < 5 ? 0 : f < 8 ? -std::int64_t(std::ceil(200.0 / double(q.transmittance_step))) : INT32_MIN;
    hi_[f] = f < 3 ? (65535 >> q.position_shift) + 1 : f < 5 ? (65535 >> q.direction_shift) + 1
           : f < 8 ? std::int64_t(std::floor(16.0 / double(q.transmittance_step))) : INT32_MAX;
  }
}

CompactGhostReader::CompactGhostReader(const CompactWavefront& w, std::size_t sheet)
    : w_(w), sheet_(w.sheets[sheet]), ranges_(w.precision.forGhosts()), index_(sheet_.ray_signature.size(), -1),
      p_(sheet_.ghost_stream.data()), end_(sheet_.ghost_stream.data() + sheet_.ghost_stream.size()) {
  std::int32_t stored = 0;
  for (std::size_t n = 0; n < index_.size(); ++n)
    if (sheet_.ray_signature[n] != 0) index_[n] = stored++;
}

bool CompactGhostReader::next(std::uint32_t ray, std::uint32_t signature, CompactGhost& out) noexcept {
  if (!ok_ || read_ == sheet_.ghost_count || ray >= index_.size()) return ok_ = false;
  VarintReader in{p_, end_};
  out = CompactGhost{};
  out.ray = ray, out.signature = signature;
  const std::uint64_t present = in.next();
  if (!in.ok || present > 1) return ok_ = false;
  out.present = present == 1;
  if (out.present) {
    const std::uint32_t F = w_.fieldsPerRay();
    const std::int32_t near = ghostNeighbour(sheet_.ray_signature, index_, w_.rays, ray, signature);
    for (std::uint32_t f = 0; f < kCompactRayFields; ++f) {
      const std::int64_t v = (near >= 0 ? ghostPrediction(sheet_.fields[std::size_t(near) * F + f], f, w_.precision) : 0) + in.nextSigned();
      if (!in.ok || !ranges_.holds(v, f)) return ok_ = false;
      out.field[f] = std::int32_t(v);
    }
  }
  p_ = in.p;
  ++read_;
  return true;
}

}  // namespace caustica::format
