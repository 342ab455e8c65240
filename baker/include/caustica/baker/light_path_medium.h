#pragma once
// The attenuation of caustic light along its path through the scene's medium since it left the
// caster (paper 002 eq. 4's exp(-c_e l1)), as the baker's fluence channel stores it: exact per
// photon, so that a runtime marching the fluence applies the view path's attenuation alone
// (format/asset.h AssetHeader::light_extinction). One photon's state; every deposited segment,
// outside the caster or in an open interior, adds its length inside the medium.
#include <algorithm>
#include <cmath>

#include <glm/vec3.hpp>

#include "caustica/medium.h"

namespace caustica {

// The transmittance along one segment o + s d, s in [0, length): exp(-c_e m(s)) with the medium
// length m(s) = before + clamp(s, r0, r1) - r0 ([r0, r1] the segment's part in the medium).
struct SegmentMedium {
  glm::vec3 extinction{0.0f};
  float before = 0.0f;  // medium length of the path so far
  float r0 = 0.0f, r1 = 0.0f;

  [[nodiscard]] glm::vec3 at(float s) const noexcept {
    const float m = before + std::clamp(s, r0, r1) - r0;
    return glm::vec3(std::exp(-extinction.x * m), std::exp(-extinction.y * m), std::exp(-extinction.z * m));
  }
  // The mean transmittance over [a, b] (a < b): exact piecewise (constant outside [r0, r1],
  // exponential inside it).
  [[nodiscard]] glm::vec3 mean(float a, float b) const noexcept {
    glm::vec3 sum(0.0f);
    const float p = std::clamp(a, r0, r1), q = std::clamp(b, r0, r1);
    sum += at(a) * (std::min(b, r0) - std::min(a, r0));  // before the medium (constant)
    if (b > r1) sum += at(b) * (b - std::max(a, r1));  // after it (constant)
    if (q > p) {
      const glm::vec3 start = at(p);
      for (int c = 0; c < 3; ++c) {
        const float k = extinction[c], len = q - p;
        sum[c] += k * len > 1e-6f ? start[c] * (1.0f - std::exp(-k * len)) / k : start[c] * len;
      }
    }
    return sum / (b - a);
  }
};

class LightPathMedium {
 public:
  LightPathMedium() = default;
  explicit LightPathMedium(const Medium& m) : medium_(m), on_(!(m.extinction().x == 0.0f && m.extinction().y == 0.0f && m.extinction().z == 0.0f)) {}
  [[nodiscard]] bool on() const noexcept { return on_; }
  void beginPath() noexcept { length_ = 0.0f; }
  // The segment's transmittance function, then the path's medium length moved past it.
  [[nodiscard]] SegmentMedium segment(const glm::vec3& o, const glm::vec3& d, float length) noexcept {
    SegmentMedium s;
    s.extinction = medium_.extinction();
    s.before = length_;
    float r0 = 0.0f, r1 = length;
    if (medium_.region.clip(o, d, r0, r1)) s.r0 = r0, s.r1 = r1;
    if (std::isfinite(s.r1)) length_ += s.r1 - s.r0;
    return s;
  }

 private:
  Medium medium_;
  bool on_ = false;
  float length_ = 0.0f;
};

}  // namespace caustica
