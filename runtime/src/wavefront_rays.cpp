// Wavefront ray records and the disk frame (wavefront_rays.h).
#include "caustica/wavefront_rays.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace caustica {
namespace {

void storeHalf3(std::uint8_t* p, const glm::vec3& v) {
  for (int k = 0; k < 3; ++k) wave_detail::store16(p + 2 * k, format::floatToHalf(v[k]));
}

void storeF32(std::uint8_t* p, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  format::storeU32(p, u);
}

}  // namespace

void packWaveRay(format::Encoding encoding, float position_scale, const glm::vec3& x, const glm::vec3& w,
                 const glm::vec3& transmittance, std::uint32_t signature_index, const WaveRayDerivatives* derivatives,
                 std::uint8_t* out) noexcept {
  const std::uint16_t sig = std::uint16_t(signature_index);
  if (encoding == format::Encoding::Float32RgbOct16) {
    for (int k = 0; k < 3; ++k) storeF32(out + 4 * k, x[k]), storeF32(out + 12 + 4 * k, w[k]);
    storeHalf3(out + 24, transmittance);
    wave_detail::store16(out + 30, sig);
  } else {
    for (int k = 0; k < 3; ++k) wave_detail::store16(out + 2 * k, wave_detail::floatToFixed(x[k], position_scale));
    const glm::u16vec2 e = encodeOctahedral(w);
    wave_detail::store16(out + 6, e.x);
    wave_detail::store16(out + 8, e.y);
    format::storeU32(out + 10, format::packRgb9e5(transmittance.x, transmittance.y, transmittance.z));
    wave_detail::store16(out + 14, sig);
  }
  if (derivatives != nullptr) {
    // Two groups (Dx in units of the position scale, Dw), each int8 mantissas under the smallest
    // power of two at or above its largest component.
    std::uint8_t* d = out + format::waveRayBytes(encoding, false);
    for (int group = 0; group < 2; ++group) {
      float v[6];
      for (int k = 0; k < 2; ++k)
        for (int c = 0; c < 3; ++c)
          v[3 * k + c] = group == 0 ? derivatives->dx[k][c] / position_scale : derivatives->dw[k][c];
      float big = 0.0f;
      for (float c : v) big = std::isfinite(c) ? std::max(big, std::fabs(c)) : big;
      int e = 0;
      if (big >= std::numeric_limits<float>::min()) {  // big = f 2^e, f in [0.5, 1): big <= 2^e, from its bits
        std::uint32_t bits;
        std::memcpy(&bits, &big, 4);
        e = int((bits >> 23) & 0xFFu) - 126;
      } else if (big > 0.0f) {
        (void)std::frexp(big, &e);
      }
      e = std::clamp(e, -127, 127);
      d[group] = std::uint8_t(e + 128);
      // v / 2^e * 127 as one product where 127 / 2^e is a normal float (the same rounding: the
      // division by a power of two is exact, or underflows far below a mantissa step).
      const float per_step = e >= -120 ? std::ldexp(127.0f, -e) : 0.0f;
      for (int k = 0; k < 6; ++k) {
        const float m = !std::isfinite(v[k]) ? 0.0f : e >= -120 ? std::round(v[k] * per_step) : std::round(v[k] / std::ldexp(1.0f, e) * 127.0f);
        d[2 + 6 * group + k] = std::uint8_t(std::int8_t(std::clamp(m, -127.0f, 127.0f)));
      }
    }
  }
}

void wavefrontDiskFrame(const glm::vec3& L, glm::vec3& u, glm::vec3& v) noexcept {
  // P = the centroid direction of the icosahedron face (-1, phi, 0), (-phi, 0, 1), (0, 1, phi)
  // (geodesic_sphere.cpp), e a unit vector perpendicular to it.
  const glm::vec3 P = glm::vec3(-1.0f, 1.0f, 1.0f) * 0.57735026918962576f;
  const glm::vec3 e = glm::vec3(1.0f, 1.0f, 0.0f) * 0.70710678118654752f;
  // The smallest rotation taking P to L, applied to e (P . e = 0):
  //   R e = e - ((L + P) . e) / (1 + P . L) (L + P) + 2 (P . e) L.
  const float c = 1.0f + glm::dot(P, L);
  if (c > 1e-6f) {
    u = glm::normalize(e - (glm::dot(L, e) / c) * (L + P));
  } else {  // at -P itself: any frame
    u = e;
  }
  u = glm::normalize(u - glm::dot(u, L) * L);
  v = glm::cross(L, u);
}

}  // namespace caustica
