#pragma once
// Real spherical harmonics over directions: the basis in which a spherical-harmonic asset stores
// each cell's light as a function of the light direction ([003] §4: "compress the volumes over
// light directions with spherical harmonics"; docs/DESIGN.md "Spherical-harmonic volumes").
//
// Order L holds the bands l = 0 .. L-1, L^2 functions, index k = l^2 + l + m (-l <= m <= l):
//   Y_l0 = K_l0 P_l(z),  Y_lm = sqrt(2) K_lm P_l^m(z) cos(m phi),  Y_l-m = sqrt(2) K_lm P_l^m(z) sin(m phi),
//   K_lm = sqrt((2l + 1) / (4 pi) (l - m)! / (l + m)!), P_l^m without the Condon-Shortley phase,
// orthonormal over the sphere. Evaluated from x, y, z with the usual recurrences (no trigonometry).
#include <cstdint>

#include <glm/vec3.hpp>

namespace caustica {

inline constexpr int kMaxHarmonicOrder = 8;  // bands 0..7, 64 functions
[[nodiscard]] constexpr int harmonicCount(int order) noexcept { return order * order; }

// Y_k(dir) for k < order^2 into out (dir unit; order 1..kMaxHarmonicOrder).
void harmonicBasis(int order, const glm::vec3& dir, float* out) noexcept;
// The same in double (the baker's fit).
void harmonicBasis(int order, const glm::dvec3& dir, double* out) noexcept;

}  // namespace caustica
