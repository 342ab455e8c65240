#pragma once
// A homogeneous single-scattering medium (fog, water) and what every in-scattering method shares
// (docs/DESIGN.md "Volume caustics"): where it is, its Henyey-Greenstein phase function and the
// attenuation exp(-c_e l) of paper 002 eq. 4 (c_e = scattering + absorption). Coefficients are per
// unit length of the space the rays are given in (per metre in scene files, whose unit is the
// metre). Standard library and GLM only.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/constants.h"

namespace caustica {

// Where the medium is: everywhere, inside an axis-aligned box, or below a plane (water: the side
// the normal points away from).
struct MediumRegion {
  enum class Type : unsigned { Everywhere = 0, Box = 1, Below = 2 };
  Type type = Type::Everywhere;
  glm::vec3 min{0.0f}, max{0.0f};          // Box
  glm::vec3 point{0.0f}, normal{0, 1, 0};  // Below: the surface through `point`, unit `normal` up

  // Clips the ray's interval [t0, t1] (o + t d) to the region (convex, so one interval); false
  // where nothing of it is inside.
  [[nodiscard]] bool clip(const glm::vec3& o, const glm::vec3& d, float& t0, float& t1) const noexcept {
    if (type == Type::Box) {
      for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0f) {
          if (o[a] < min[a] || o[a] > max[a]) return false;
          continue;
        }
        float ta = (min[a] - o[a]) / d[a], tb = (max[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      }
    } else if (type == Type::Below) {
      // Height above the surface h(t) = h0 + t dn; inside where h <= 0.
      const float h0 = glm::dot(o - point, normal), dn = glm::dot(d, normal);
      if (dn == 0.0f) {
        if (h0 > 0.0f) return false;
      } else if (dn > 0.0f) {
        t1 = std::min(t1, -h0 / dn);
      } else {
        t0 = std::max(t0, -h0 / dn);
      }
    }
    return t0 < t1;
  }
  [[nodiscard]] bool contains(const glm::vec3& p) const noexcept {
    if (type == Type::Box) return p.x >= min.x && p.y >= min.y && p.z >= min.z && p.x <= max.x && p.y <= max.y && p.z <= max.z;
    if (type == Type::Below) return glm::dot(p - point, normal) <= 0.0f;
    return true;
  }
  // The length of the segment [a, b] inside the region.
  [[nodiscard]] float lengthInside(const glm::vec3& a, const glm::vec3& b) const noexcept { return lengthInside(a, b, glm::length(b - a)); }
  // The same where the caller knows the segment's length `len`.
  [[nodiscard]] float lengthInside(const glm::vec3& a, const glm::vec3& b, float len) const noexcept {
    if (!(len > 0.0f)) return 0.0f;
    // (what the clip below gives, without its divisions, where the region holds both ends: it is convex)
    if (type == Type::Everywhere || (contains(a) && contains(b))) return len;
    float t0 = 0.0f, t1 = len;
    return clip(a, (b - a) / len, t0, t1) ? t1 - t0 : 0.0f;
  }
};

struct Medium {
  glm::vec3 scattering{0.0f};  // c_s per channel
  glm::vec3 absorption{0.0f};
  float g = 0.0f;              // Henyey-Greenstein asymmetry, (-1, 1); 0 isotropic
  MediumRegion region;
  [[nodiscard]] glm::vec3 extinction() const noexcept { return scattering + absorption; }  // c_e
  [[nodiscard]] bool empty() const noexcept { return !(scattering.x > 0.0f || scattering.y > 0.0f || scattering.z > 0.0f); }
};

// Henyey-Greenstein phase function per steradian, of the cosine between the light's propagation
// direction and the direction it is scattered into (towards the camera: -view ray). Integrates to
// 1 over the sphere; g > 0 scatters forwards.
[[nodiscard]] inline float henyeyGreenstein(float cos_theta, float g) noexcept {
  const float denom = 1.0f + g * g - 2.0f * g * cos_theta;
  return (1.0f - g * g) / (4.0f * float(kPi) * denom * std::sqrt(std::max(denom, 1e-12f)));
}

// exp(-c_e l) per channel.
[[nodiscard]] inline glm::vec3 attenuation(const Medium& m, float length) noexcept {
  const glm::vec3 ce = m.extinction();
  if (ce.x == ce.y && ce.y == ce.z) return glm::vec3(std::exp(-ce.x * length));  // grey: one exp, the same value
  return glm::vec3(std::exp(-ce.x * length), std::exp(-ce.y * length), std::exp(-ce.z * length));
}

}  // namespace caustica
