#pragma once
// The ray records of a wavefront light sample (formats/SPEC.md "Wavefront payload",
// format/wavefront_layout.h): packed by the baker, decoded by the lookup. And the disk frame in
// which a sample's ray grid is laid out.
//
//   float (32 bytes): f32 x[3] (exit point - O), f32 w[3] (unit direction), f16 T[3], u16 signature
//   half  (16 bytes): u16 x[3] fixed point (x = s (q / 32767.5 - 1), s = position_scale),
//                     oct16 w (octahedral.h), rgb9e5 T, u16 signature
//   + derivatives (14 bytes): u8 exponents e_x, e_w, then int8 Dx_u[3], Dx_v[3], Dw_u[3], Dw_v[3],
//     a value m / 127 * 2^(e - 128) (Dx in units of s, per radian; Dw per radian): the residual of
//     d/da_k after the rigid rotation (docs/DESIGN.md "Wavefront samples"), k = the disk frame's
//     axes u, v; 0.4 % of each ray's largest component.
#include <cmath>
#include <cstring>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/cell_encoding.h"
#include "caustica/format/wavefront_layout.h"
#include "caustica/octahedral.h"

namespace caustica {

// One exit ray of a sample, decoded: object units, relative to the caster's centre O.
struct WaveRay {
  glm::vec3 x{0.0f};  // exit point - O
  glm::vec3 w{0.0f};  // direction (unit to within the encoding)
  std::uint32_t signature = 0;  // 1-based index into its sheet's signature table
};

// The residual light-direction derivatives of a ray (object units per radian for dx).
struct WaveRayDerivatives {
  glm::vec3 dx[2]{glm::vec3(0.0f), glm::vec3(0.0f)};
  glm::vec3 dw[2]{glm::vec3(0.0f), glm::vec3(0.0f)};
};

namespace wave_detail {
[[nodiscard]] inline std::uint16_t load16(const std::uint8_t* p) noexcept { return std::uint16_t(p[0] | (p[1] << 8)); }
inline void store16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = std::uint8_t(v & 0xFFu);
  p[1] = std::uint8_t(v >> 8);
}
[[nodiscard]] inline glm::vec3 loadHalf3(const std::uint8_t* p) noexcept {
  return {format::halfToFloat(load16(p)), format::halfToFloat(load16(p + 2)), format::halfToFloat(load16(p + 4))};
}
[[nodiscard]] inline glm::vec3 loadF32x3(const std::uint8_t* p) noexcept {
  return {format::loadF32(p), format::loadF32(p + 4), format::loadF32(p + 8)};
}
[[nodiscard]] inline float fixedToFloat(std::uint16_t q, float scale) noexcept {
  return scale * (float(q) * (1.0f / 32767.5f) - 1.0f);
}
// The half record's u16 code of a position coordinate v within [-scale, scale] (clamped).
[[nodiscard]] inline std::uint16_t floatToFixed(float v, float scale) noexcept {
  const float q = std::round((v / scale + 1.0f) * 32767.5f);
  return std::uint16_t(q > 0.0f ? (q < 65535.0f ? q : 65535.0f) : 0.0f);
}
}  // namespace wave_detail

[[nodiscard]] inline WaveRay decodeWaveRay(const format::WavefrontPayload& p, const std::uint8_t* rec) noexcept {
  using namespace wave_detail;
  WaveRay r;
  if (p.encoding == format::Encoding::Float32RgbOct16) {
    r.x = loadF32x3(rec);
    r.w = loadF32x3(rec + 12);
    r.signature = load16(rec + 30);
  } else {
    const float s = p.position_scale;
    r.x = glm::vec3(fixedToFloat(load16(rec), s), fixedToFloat(load16(rec + 2), s), fixedToFloat(load16(rec + 4), s));
    r.w = glm::normalize(decodeOctahedral(load16(rec + 6), load16(rec + 8)));
    r.signature = load16(rec + 14);
  }
  return r;
}

[[nodiscard]] inline glm::vec3 decodeWaveTransmittance(const format::WavefrontPayload& p, const std::uint8_t* rec) noexcept {
  if (p.encoding == format::Encoding::Float32RgbOct16) return wave_detail::loadHalf3(rec + 24);
  float t[3];
  format::unpackRgb9e5(format::loadU32(rec + 10), t);
  return {t[0], t[1], t[2]};
}

[[nodiscard]] inline WaveRayDerivatives decodeWaveDerivatives(const format::WavefrontPayload& p,
                                                              const std::uint8_t* rec) noexcept {
  const std::uint8_t* d = rec + format::waveRayBytes(p.encoding, false);
  // 2^e built from its bits where it is a normal float (ldexp's library call costs more than the rest).
  auto pow2 = [](int e) {
    if (e < -126 || e > 127) return std::ldexp(1.0f, e);
    const std::uint32_t bits = std::uint32_t(e + 127) << 23;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  };
  const float sx = (p.position_scale / 127.0f) * pow2(int(d[0]) - 128), sw = (1.0f / 127.0f) * pow2(int(d[1]) - 128);
  auto m = [d](int k) { return float(std::int8_t(d[2 + k])); };
  WaveRayDerivatives out;
  for (int k = 0; k < 2; ++k) {
    out.dx[k] = sx * glm::vec3(m(3 * k), m(3 * k + 1), m(3 * k + 2));
    out.dw[k] = sw * glm::vec3(m(6 + 3 * k), m(7 + 3 * k), m(8 + 3 * k));
  }
  return out;
}

// Writes one record (format::waveRayBytes(encoding, derivatives != nullptr) bytes) at `out`.
// `x` relative to O must lie within position_scale on every axis (half encoding).
void packWaveRay(format::Encoding encoding, float position_scale, const glm::vec3& x, const glm::vec3& w,
                 const glm::vec3& transmittance, std::uint32_t signature_index, const WaveRayDerivatives* derivatives,
                 std::uint8_t* out) noexcept;

// The frame (u, v, L) of a wavefront sample's light plane: the smallest rotation taking a fixed
// pole P onto L applied to a fixed frame at P. Continuous over the sphere but at -P (P and -P are
// centroids of icosahedron faces, never a light sample of any level), so that the ray grids of
// neighbouring samples, rotated onto one another, nearly correspond ray for ray.
void wavefrontDiskFrame(const glm::vec3& L, glm::vec3& u, glm::vec3& v) noexcept;

}  // namespace caustica
