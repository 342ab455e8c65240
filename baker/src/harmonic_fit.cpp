// The least-squares fit of spherical harmonics to light samples (harmonic_fit.h).
#include "caustica/baker/harmonic_fit.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "caustica/baker/error.h"
#include "caustica/spherical_harmonics.h"

namespace caustica {

HarmonicFit::HarmonicFit(int order, const std::vector<glm::dvec3>& directions) : order_(order), n_(directions.size()) {
  const int K = order * order;
  if (order < 1 || order > kMaxHarmonicOrder) throw Error("sh_order must be in [1, " + std::to_string(kMaxHarmonicOrder) + "]");
  if (n_ < std::size_t(K))
    throw Error("sh_order " + std::to_string(order) + " fits " + std::to_string(K) + " coefficients, more than the " +
                std::to_string(n_) + " light samples: raise bake.lights.level (level 1: 42, 2: 162, 3: 642 samples)");
  // 1. Y (N x K) and the normal matrix A = Y^T Y.
  std::vector<double> Y(n_ * std::size_t(K)), A(std::size_t(K) * std::size_t(K), 0.0);
  for (std::size_t s = 0; s < n_; ++s) harmonicBasis(order, glm::normalize(directions[s]), &Y[s * std::size_t(K)]);
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j) {
      double a = 0.0;
      for (std::size_t s = 0; s < n_; ++s) a += Y[s * std::size_t(K) + std::size_t(i)] * Y[s * std::size_t(K) + std::size_t(j)];
      A[std::size_t(i) * std::size_t(K) + std::size_t(j)] = a;
    }
  double trace = 0.0;
  for (int i = 0; i < K; ++i) trace += A[std::size_t(i) * std::size_t(K) + std::size_t(i)];
  ridge_ = 1e-9 * trace / K;
  for (int i = 0; i < K; ++i) A[std::size_t(i) * std::size_t(K) + std::size_t(i)] += ridge_;
  // 2. Cholesky A = L L^T; a pivot below 1e-8 of the mean diagonal means the samples do not tell
  //    some band's functions apart (aliasing): refuse rather than fit noise.
  for (int j = 0; j < K; ++j) {
    double d = A[std::size_t(j) * std::size_t(K) + std::size_t(j)];
    for (int k = 0; k < j; ++k) d -= A[std::size_t(j) * std::size_t(K) + std::size_t(k)] * A[std::size_t(j) * std::size_t(K) + std::size_t(k)];
    if (!(d > 1e-8 * trace / K))
      throw Error("sh_order " + std::to_string(order) + ": the " + std::to_string(n_) +
                  " light samples do not determine its coefficients; raise bake.lights.level or lower sh_order");
    const double l = std::sqrt(d);
    A[std::size_t(j) * std::size_t(K) + std::size_t(j)] = l;
    for (int i = j + 1; i < K; ++i) {
      double v = A[std::size_t(i) * std::size_t(K) + std::size_t(j)];
      for (int k = 0; k < j; ++k) v -= A[std::size_t(i) * std::size_t(K) + std::size_t(k)] * A[std::size_t(j) * std::size_t(K) + std::size_t(k)];
      A[std::size_t(i) * std::size_t(K) + std::size_t(j)] = v / l;
    }
  }
  // 3. P = A^-1 Y^T, column by column (sample s): solve L L^T p = Y_s.
  p_.assign(std::size_t(K) * n_, 0.0);
  std::vector<double> x(static_cast<std::size_t>(K));
  for (std::size_t s = 0; s < n_; ++s) {
    for (int i = 0; i < K; ++i) {
      double v = Y[s * std::size_t(K) + std::size_t(i)];
      for (int k = 0; k < i; ++k) v -= A[std::size_t(i) * std::size_t(K) + std::size_t(k)] * x[std::size_t(k)];
      x[std::size_t(i)] = v / A[std::size_t(i) * std::size_t(K) + std::size_t(i)];
    }
    for (int i = K - 1; i >= 0; --i) {
      double v = x[std::size_t(i)];
      for (int k = i + 1; k < K; ++k) v -= A[std::size_t(k) * std::size_t(K) + std::size_t(i)] * x[std::size_t(k)];
      x[std::size_t(i)] = v / A[std::size_t(i) * std::size_t(K) + std::size_t(i)];
    }
    for (int k = 0; k < K; ++k) p_[std::size_t(k) * n_ + s] = x[std::size_t(k)];
  }
}

}  // namespace caustica
