#pragma once
// Octahedral encoding of unit vectors in 2 x 16 bits (Cigolle et al., "A Survey of Efficient
// Representations for Independent Unit Vectors", JCGT 2014). Worst-case angular error ~4e-5 rad.
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace caustica {

[[nodiscard]] inline std::uint16_t quantizeSnorm16(float v) noexcept {
  v = std::fmin(1.0f, std::fmax(-1.0f, v));
  return std::uint16_t(std::lround((v * 0.5f + 0.5f) * 65535.0f));
}

// Encodes a direction (need not be unit; zero maps to +z).
[[nodiscard]] inline glm::u16vec2 encodeOctahedral(glm::vec3 d) noexcept {
  const float l1 = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  if (!(l1 > 0.0f)) return {quantizeSnorm16(0.0f), quantizeSnorm16(0.0f)};
  d /= l1;
  glm::vec2 e(d.x, d.y);
  if (d.z < 0.0f) {
    e = glm::vec2((1.0f - std::fabs(d.y)) * (d.x >= 0.0f ? 1.0f : -1.0f),
                  (1.0f - std::fabs(d.x)) * (d.y >= 0.0f ? 1.0f : -1.0f));
  }
  return {quantizeSnorm16(e.x), quantizeSnorm16(e.y)};
}

// The one decoder: the direction before normalisation (length in [1/sqrt(3), 1]), branchless
// (the lower hemisphere folded back by sign tricks, Cigolle et al. 2014). The lookup blends these
// and normalises the sum once: where the blended directions agree (inside a caustic) the sum
// points the same way whatever the lengths, and where they differ by an angle a the result moves
// by O(a * 0.1 a), far below what the receiver's cosine can see. Normalise it for a unit vector.
// runtime/shaders/caustica_bricks.glsl (cb_octahedral) mirrors it.
[[nodiscard]] inline glm::vec3 decodeOctahedral(std::uint16_t ex, std::uint16_t ey) noexcept {
  const float x = float(ex) * (2.0f / 65535.0f) - 1.0f;
  const float y = float(ey) * (2.0f / 65535.0f) - 1.0f;
  const float z = 1.0f - std::fabs(x) - std::fabs(y);
  const float t = -z > 0.0f ? -z : 0.0f;  // (not std::fmax: a library call where NaNs are honoured)
  return glm::vec3(x - std::copysign(t, x), y - std::copysign(t, y), z);
}

}  // namespace caustica
