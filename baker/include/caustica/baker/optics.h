#pragma once
// Specular optics shared by the baker, the reference and the live mode: reflection, Snell
// refraction, total internal reflection and the unpolarised Fresnel equations.
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace caustica {

// Mirror reflection of direction d about the unit normal n (either side).
[[nodiscard]] inline glm::vec3 reflect(const glm::vec3& d, const glm::vec3& n) noexcept {
  return d - 2.0f * glm::dot(d, n) * n;
}

// Snell refraction of unit direction d through a surface with unit normal n facing the incoming
// side (dot(d, n) < 0), eta = n_incident / n_transmitted. False on total internal reflection.
[[nodiscard]] inline bool refract(const glm::vec3& d, const glm::vec3& n, float eta, glm::vec3& t) noexcept {
  const float cos_i = -glm::dot(d, n);
  const float sin2_t = eta * eta * std::fmax(0.0f, 1.0f - cos_i * cos_i);
  if (sin2_t >= 1.0f) return false;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  t = eta * d + (eta * cos_i - cos_t) * n;
  return true;
}

// Unpolarised Fresnel reflectance of a dielectric interface (Born & Wolf): cos_i > 0 is the
// cosine of incidence, eta = n_incident / n_transmitted. 1 beyond the critical angle.
[[nodiscard]] inline float fresnelDielectric(float cos_i, float eta) noexcept {
  cos_i = std::fmin(1.0f, std::fmax(0.0f, cos_i));
  const float sin2_t = eta * eta * (1.0f - cos_i * cos_i);
  if (sin2_t >= 1.0f) return 1.0f;
  const float cos_t = std::sqrt(1.0f - sin2_t);
  const float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

}  // namespace caustica
