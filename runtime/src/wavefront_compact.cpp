// Compact wavefront samples: quantisation and the decode to the lookups' form (wavefront_compact.h).
#include "caustica/wavefront_compact.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <glm/geometric.hpp>

namespace caustica {
namespace {

[[nodiscard]] std::int32_t roundToInt32(double v) noexcept {
  if (!std::isfinite(v)) return 0;
  return std::int32_t(std::clamp(std::round(v), -2147483647.0, 2147483647.0));
}

// A u16 code with its low `shift` bits dropped, rounded, and back.
[[nodiscard]] std::int32_t dropBits(std::uint16_t code, int shift) noexcept {
  return shift == 0 ? std::int32_t(code) : std::int32_t((std::uint32_t(code) + (1u << (shift - 1))) >> shift);
}
[[nodiscard]] std::uint16_t restoreBits(std::int32_t q, int shift) noexcept {
  return std::uint16_t(std::min<std::int64_t>(std::int64_t(std::max(q, 0)) << shift, 65535));
}

}  // namespace

format::CompactPrecision defaultCompactPrecision() noexcept {
  format::CompactPrecision q;
  q.position_shift = 2;
  q.direction_shift = 2;
  q.transmittance_step = 1.0f / 256.0f;
  q.dx_step = 1.0f / 256.0f;
  q.dw_step = 1.0f / 256.0f;
  return q;
}

void quantizeCompactRay(const WaveGridRay& r, const WaveRayDerivatives* d, float s, const format::CompactPrecision& q,
                        std::int32_t* fields) noexcept {
  for (int k = 0; k < 3; ++k) fields[k] = dropBits(wave_detail::floatToFixed(r.x[k], s), q.position_shift);
  const glm::u16vec2 e = encodeOctahedral(r.w);
  fields[3] = dropBits(e.x, q.direction_shift), fields[4] = dropBits(e.y, q.direction_shift);
  for (int c = 0; c < 3; ++c)
    fields[5 + c] = r.T[c] > 0.0f && std::isfinite(r.T[c]) ? std::max(roundToInt32(std::log2(double(r.T[c])) / double(q.transmittance_step)),
                                                                       format::kCompactZeroLog + 1)
                                                           : format::kCompactZeroLog;
  if (d == nullptr) return;
  // Companded (format/wavefront_compact.h): asinh is linear near zero, logarithmic far from it.
  const double rel = double(q.derivative_relative_step), cx = double(s) * double(q.dx_step) / rel, cw = double(q.dw_step) / rel;
  for (int a = 0; a < 2; ++a)
    for (int c = 0; c < 3; ++c) {
      fields[8 + 3 * a + c] = roundToInt32(std::asinh(double(d->dx[a][c]) / cx) / rel);
      fields[14 + 3 * a + c] = roundToInt32(std::asinh(double(d->dw[a][c]) / cw) / rel);
    }
}

namespace {

// The exit point and direction a ray's fields stand for.
void dequantizeGeometry(const std::int32_t* fields, float s, const format::CompactPrecision& q, WaveGridRay& r) noexcept {
  for (int k = 0; k < 3; ++k) r.x[k] = wave_detail::fixedToFloat(restoreBits(fields[k], q.position_shift), s);
  r.w = glm::normalize(decodeOctahedral(restoreBits(fields[3], q.direction_shift), restoreBits(fields[4], q.direction_shift)));
}

// The values a field stands for: T = 2^(k t), and a derivative c sinh(q r) (odd: computed at |q|).
[[nodiscard]] float transmittanceOf(std::int32_t k, const format::CompactPrecision& q) noexcept {
  return k == format::kCompactZeroLog ? 0.0f : float(std::exp2(double(k) * double(q.transmittance_step)));
}
[[nodiscard]] double sinhOfStep(std::int32_t k, double rel) noexcept {
  const double s = std::sinh(std::fabs(double(k)) * rel);
  return k < 0 ? -s : s;
}

// dequantizeCompactRay over a whole sheet: the same values, the exp2 and sinh of the fields most
// rays hold read from tables (a sample's first use computes 15 of them a ray otherwise).
class Dequantizer {
 public:
  Dequantizer(float s, const format::CompactPrecision& q) : s_(s), q_(q) {
    rel_ = double(q.derivative_relative_step);
    cx_ = double(s) * double(q.dx_step) / rel_, cw_ = double(q.dw_step) / rel_;
    for (std::int32_t k = -kLogBelow; k <= kLogAbove; ++k) log_table_[std::size_t(k + kLogBelow)] = transmittanceOf(k, q);
    for (std::int32_t k = 0; k <= kSinhTable; ++k) sinh_table_[std::size_t(k)] = sinhOfStep(k, rel_);
  }
  void ray(const std::int32_t* fields, WaveGridRay& r, WaveRayDerivatives* d) const noexcept {
    dequantizeGeometry(fields, s_, q_, r);
    for (int c = 0; c < 3; ++c) {
      const std::int32_t k = fields[5 + c];
      r.T[c] = k >= -kLogBelow && k <= kLogAbove ? log_table_[std::size_t(k + kLogBelow)] : transmittanceOf(k, q_);
    }
    if (d == nullptr) return;
    auto sinhOf = [&](std::int32_t k) {
      if (k >= -kSinhTable && k <= kSinhTable) return k < 0 ? -sinh_table_[std::size_t(-k)] : sinh_table_[std::size_t(k)];
      return sinhOfStep(k, rel_);
    };
    for (int a = 0; a < 2; ++a)
      for (int c = 0; c < 3; ++c) {
        d->dx[a][c] = float(cx_ * sinhOf(fields[8 + 3 * a + c]));
        d->dw[a][c] = float(cw_ * sinhOf(fields[14 + 3 * a + c]));
      }
  }

 private:
  static constexpr std::int32_t kLogBelow = 2048, kLogAbove = 256, kSinhTable = 1024;
  float s_;
  format::CompactPrecision q_;
  double rel_, cx_, cw_;
  float log_table_[kLogBelow + kLogAbove + 1];
  double sinh_table_[kSinhTable + 1];
};

}  // namespace

void dequantizeCompactRay(const std::int32_t* fields, float s, const format::CompactPrecision& q, WaveGridRay& r,
                          WaveRayDerivatives* d) noexcept {
  dequantizeGeometry(fields, s, q, r);
  for (int c = 0; c < 3; ++c) r.T[c] = transmittanceOf(fields[5 + c], q);
  if (d == nullptr) return;
  const double rel = double(q.derivative_relative_step), cx = double(s) * double(q.dx_step) / rel, cw = double(q.dw_step) / rel;
  for (int a = 0; a < 2; ++a)
    for (int c = 0; c < 3; ++c) {
      d->dx[a][c] = float(cx * sinhOfStep(fields[8 + 3 * a + c], rel));
      d->dw[a][c] = float(cw * sinhOfStep(fields[14 + 3 * a + c], rel));
    }
}

WaveGrid compactSheetGrid(const format::CompactWavefront& w, std::size_t sheet) {
  const format::CompactWaveSheet& sh = w.sheets[sheet];
  const std::uint32_t F = w.fieldsPerRay();
  const auto dequantize = std::make_unique<Dequantizer>(w.position_scale, w.precision);
  WaveGrid g;
  g.m = w.rays;
  g.signatures = sh.signatures;
  g.rays.assign(std::size_t(w.rays) * w.rays, WaveGridRay{});
  if (w.derivatives) g.derivatives.assign(g.rays.size(), WaveRayDerivatives{});
  std::size_t stored = 0;
  for (std::size_t n = 0; n < g.rays.size(); ++n) {
    if (sh.ray_signature[n] == 0) continue;
    dequantize->ray(&sh.fields[stored * F], g.rays[n], w.derivatives ? &g.derivatives[n] : nullptr);
    g.rays[n].signature = sh.ray_signature[n];
    ++stored;
  }
  return g;
}

bool buildDecodedWavefront(const format::CompactWavefront& w, float r_b, std::vector<std::uint8_t>& out, WaveSheetStats* stats) {
  std::vector<format::WaveSheetBytes> sheets;
  for (std::size_t s = 0; s < w.sheets.size(); ++s) {
    const WaveGrid g = compactSheetGrid(w, s);
    // The ghosts the baker traced, in the order the builder asks for them.
    format::CompactGhostReader reader(w, s);
    const auto dequantize = std::make_unique<Dequantizer>(w.position_scale, w.precision.forGhosts());
    const GhostFallback fallback = [&](std::uint32_t i, std::uint32_t j, std::uint32_t sig, WaveGridRay& ghost) {
      format::CompactGhost gh;
      if (!reader.next(j * w.rays + i, sig, gh) || !gh.present) return false;
      dequantize->ray(gh.field, ghost, nullptr);
      ghost.signature = sig;
      return true;
    };
    sheets.push_back(buildWaveSheet(g, format::Encoding::HalfRgbOct16, w.position_scale, r_b, fallback, stats));
    if (!reader.finished()) return false;
  }
  format::encodeWavefrontPayload(w.rays, w.derivatives, w.position_scale, sheets,
                                 format::waveRayBytes(format::Encoding::HalfRgbOct16, w.derivatives), out);
  return true;
}

format::Status decodeCompactWavefront(const std::uint8_t* data, std::uint64_t size, const format::AssetHeader& h,
                                      std::vector<std::uint8_t>& out) {
  format::CompactWavefront w;
  if (format::Status s = format::parseCompactWavefront(data, size, h, &w); !s.ok()) return s;
  if (!buildDecodedWavefront(w, h.bounding_radius, out, nullptr))
    return format::Status{format::ErrorCode::Corrupted, "corrupted: compact wavefront ghosts"};
  return format::Status::success();
}

}  // namespace caustica
