#pragma once
// The interval of a ray inside a sphere, shared by the in-scattering passes (inscatter.cpp,
// beam_inscatter.cpp): clipping view rays and beams to a volume's reach.
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace caustica {

// [t0, t1] of o + t v (v unit) inside the sphere (c, r); false where the line misses it. The
// discriminant from the closest approach, without the cancellation of b^2 - c for far rays.
[[nodiscard]] inline bool raySphereInterval(const glm::vec3& o, const glm::vec3& v, const glm::vec3& c, float r, float& t0,
                                            float& t1) noexcept {
  const glm::vec3 oc = o - c;
  const float b = glm::dot(oc, v);
  const glm::vec3 perp = oc - b * v;
  const float disc = r * r - glm::dot(perp, perp);
  if (!(disc >= 0.0f)) return false;
  const float h = std::sqrt(disc);
  t0 = -b - h, t1 = -b + h;
  return true;
}

}  // namespace caustica
