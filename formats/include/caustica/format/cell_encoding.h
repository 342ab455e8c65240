#pragma once
// Payload encodings (SPEC.md): how one stored value, RGB g = E_spec/E0 and the octahedral mean
// direction, becomes bytes.
//   Float32RgbOct16  16 bytes: 3 x f32, 2 x u16
//   HalfRgbOct16     10 bytes: 3 x IEEE binary16, 2 x u16 (relative precision 2^-11, max 65504)
//   Rgb9e5Oct16       8 bytes: shared-exponent RGB (9-bit mantissas, 5-bit exponent, as
//                              GL_EXT_texture_shared_exponent; max 65408), 2 x u16
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "caustica/format/asset.h"

namespace caustica::format {

[[nodiscard]] constexpr std::size_t cellBytes(Encoding e) noexcept {
  return e == Encoding::HalfRgbOct16 ? 10 : e == Encoding::Rgb9e5Oct16 ? 8 : 16;
}
// The bytes of one cell of an asset's dense payload: its encoding's, or a harmonic cell's.
[[nodiscard]] constexpr std::uint64_t payloadCellBytes(const AssetHeader& h) noexcept {
  return h.encoding == Encoding::HarmonicHalf ? harmonicCellBytes(h.lod_levels) : cellBytes(h.encoding);
}

// IEEE 754 binary16, round to nearest even; overflow to the largest finite value (payloads are
// finite and non-negative).
[[nodiscard]] inline std::uint16_t floatToHalf(float f) noexcept {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000u;
  x &= 0x7FFFFFFFu;
  if (x >= 0x477FF000u) return std::uint16_t(sign | 0x7BFFu);  // >= 65520 rounds past the max
  if (x < 0x38800000u) {                                       // subnormal half (or zero)
    if (x < 0x33000000u) return std::uint16_t(sign);
    // Subnormal half: round(f * 2^24) = round(m * 2^(e - 126)) with the 24-bit mantissa m.
    const std::uint32_t e = x >> 23, m = (x & 0x7FFFFFu) | 0x800000u;
    const std::uint32_t shift = 126 - e;  // 14..24
    std::uint32_t out = m >> shift;
    const std::uint32_t rem = m & ((1u << shift) - 1u), half = 1u << (shift - 1);
    if (rem > half || (rem == half && (out & 1u))) ++out;
    return std::uint16_t(sign | out);
  }
  std::uint32_t out = ((x - 0x38000000u) >> 13);
  const std::uint32_t rem = x & 0x1FFFu;
  if (rem > 0x1000u || (rem == 0x1000u && (out & 1u))) ++out;
  return std::uint16_t(sign | out);
}

// Branch-free (a lookup's cells mix zeros and values at random): the half's exponent and mantissa
// moved into a float's and rescaled by 2^112, exact for normal and subnormal halves alike; the
// all-ones exponent (infinity, NaN) selected apart.
[[nodiscard]] inline float halfToFloat(std::uint16_t h) noexcept {
  const std::uint32_t sign = std::uint32_t(h & 0x8000u) << 16;
  const std::uint32_t bits = std::uint32_t(h & 0x7FFFu) << 13;
  float magnitude;
  std::memcpy(&magnitude, &bits, 4);
  magnitude *= 0x1p112f;
  std::uint32_t x;
  std::memcpy(&x, &magnitude, 4);
  const std::uint32_t special = 0x7F800000u | (std::uint32_t(h & 0x3FFu) << 13);
  x = (h & 0x7C00u) == 0x7C00u ? special : x;
  x |= sign;
  float f;
  std::memcpy(&f, &x, 4);
  return f;
}

[[nodiscard]] inline std::uint32_t packRgb9e5(float r, float g, float b) noexcept {
  constexpr int kN = 9, kB = 15;
  constexpr float kMax = float((1 << kN) - 1) / float(1 << kN) * 65536.0f;  // 65408
  auto clampc = [](float v) { return v > 0.0f ? (v < kMax ? v : kMax) : 0.0f; };
  r = clampc(r), g = clampc(g), b = clampc(b);
  const float m = std::fmax(r, std::fmax(g, b));
  // floor(log2 m) from the exponent bits (m is 0 or a normal float here; below 2^-16 the clamp
  // decides). Where it is one below floor(log2) of a rounded logarithm, m lies just under a power
  // of two and the check below raises it, so the code is the same.
  std::uint32_t bits;
  std::memcpy(&bits, &m, 4);
  const int floor_log2 = m >= 1e-30f ? int((bits >> 23) & 0xFFu) - 127 : -100;
  int e = std::max(-kB - 1, floor_log2) + 1 + kB;
  // Powers of two in [2^-24, 2^8]: dividing by one is multiplying by its (exact) reciprocal.
  const std::uint32_t denom_bits = std::uint32_t(e - kB - kN + 127) << 23;
  float denom;
  std::memcpy(&denom, &denom_bits, 4);
  if (int(std::floor(m / denom + 0.5f)) == (1 << kN)) denom *= 2.0f, ++e;
  const float inv = 1.0f / denom;
  const auto q = [&](float v) { return std::uint32_t(std::floor(v * inv + 0.5f)); };
  return q(r) | (q(g) << 9) | (q(b) << 18) | (std::uint32_t(e) << 27);
}

inline void unpackRgb9e5(std::uint32_t v, float rgb[3]) noexcept {
  const float scale = std::ldexp(1.0f, int(v >> 27) - 15 - 9);
  rgb[0] = float(v & 0x1FFu) * scale;
  rgb[1] = float((v >> 9) & 0x1FFu) * scale;
  rgb[2] = float((v >> 18) & 0x1FFu) * scale;
}

// One value of an encoded payload.
[[nodiscard]] inline Cell decodeCell(Encoding e, const std::uint8_t* payload, std::size_t index) noexcept {
  Cell c;
  const std::uint8_t* p = payload + index * cellBytes(e);
  switch (e) {
    case Encoding::HalfRgbOct16: {
      std::uint16_t h[5];
      std::memcpy(h, p, 10);
      for (int k = 0; k < 3; ++k) c.rgb[k] = halfToFloat(h[k]);
      c.dir[0] = h[3], c.dir[1] = h[4];
      break;
    }
    case Encoding::Rgb9e5Oct16: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      unpackRgb9e5(v, c.rgb);
      std::memcpy(c.dir, p + 4, 4);
      break;
    }
    default:
      std::memcpy(&c, p, sizeof c);
  }
  return c;
}

inline void encodeCells(Encoding e, const Cell* cells, std::size_t count, std::vector<std::uint8_t>& out) {
  out.resize(count * cellBytes(e));
  std::uint8_t* p = out.data();
  for (std::size_t i = 0; i < count; ++i, p += cellBytes(e)) {
    const Cell& c = cells[i];
    switch (e) {
      case Encoding::HalfRgbOct16: {
        const std::uint16_t h[5] = {floatToHalf(c.rgb[0]), floatToHalf(c.rgb[1]), floatToHalf(c.rgb[2]), c.dir[0], c.dir[1]};
        std::memcpy(p, h, 10);
        break;
      }
      case Encoding::Rgb9e5Oct16: {
        const std::uint32_t v = packRgb9e5(c.rgb[0], c.rgb[1], c.rgb[2]);
        std::memcpy(p, &v, 4);
        std::memcpy(p + 4, c.dir, 4);
        break;
      }
      default:
        std::memcpy(p, &c, sizeof c);
    }
  }
}

}  // namespace caustica::format
