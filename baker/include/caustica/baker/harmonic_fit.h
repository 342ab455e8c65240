#pragma once
// The least-squares fit over light directions that makes a spherical-harmonic asset ([003] §4;
// docs/DESIGN.md "Spherical-harmonic volumes"): each cell's values f_s at the N baked light
// directions L_s become K = order^2 coefficients c = P f minimising sum_s (sum_k c_k Y_k(L_s) -
// f_s)^2, P = (Y^T Y + lambda I)^-1 Y^T with Y_sk = Y_k(L_s) (spherical_harmonics.h). The matrix is
// the same for every cell: computed once, then each sample adds P[:, s] f_s(x) to every cell as it
// is baked, so the N samples never need to be in memory together.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace caustica {

class HarmonicFit {
 public:
  // Throws Error when the directions cannot determine `order` (fewer than order^2 of them, or a
  // normal matrix too ill-conditioned to solve).
  HarmonicFit(int order, const std::vector<glm::dvec3>& directions);

  [[nodiscard]] int order() const noexcept { return order_; }
  [[nodiscard]] int coefficients() const noexcept { return order_ * order_; }
  // P[k][s]: how much sample s's value adds to coefficient k.
  [[nodiscard]] double weight(int k, std::size_t s) const noexcept { return p_[std::size_t(k) * n_ + s]; }
  // The ridge added to the normal matrix's diagonal (relative 1e-9 of its mean: it only guards).
  [[nodiscard]] double ridge() const noexcept { return ridge_; }

 private:
  int order_;
  std::size_t n_;
  double ridge_ = 0.0;
  std::vector<double> p_;  // K x N
};

}  // namespace caustica
