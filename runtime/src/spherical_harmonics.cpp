// Real spherical harmonics (spherical_harmonics.h).
#include "caustica/spherical_harmonics.h"

#include <cmath>

#include <glm/vec3.hpp>

namespace caustica {
namespace {

// K_lm (times sqrt(2) for m > 0) at index l^2 + l + m, m >= 0, computed once.
struct Normalisation {
  double k[kMaxHarmonicOrder * kMaxHarmonicOrder] = {};
  Normalisation() noexcept {
    for (int l = 0; l < kMaxHarmonicOrder; ++l)
      for (int m = 0; m <= l; ++m) {
        double ratio = 1;  // (l - m)! / (l + m)!
        for (int j = l - m + 1; j <= l + m; ++j) ratio /= double(j);
        k[l * l + l + m] = std::sqrt(double(2 * l + 1) / (4.0 * 3.14159265358979323846) * ratio) * (m > 0 ? std::sqrt(2.0) : 1.0);
      }
  }
};
const Normalisation& normalisation() noexcept {
  static const Normalisation n;  // thread-safe initialisation
  return n;
}

template <class T>
void basis(int order, T x, T y, T z, T* out) noexcept {
  const double* K = normalisation().k;
  // For each m: C_m + i S_m = (x + i y)^m = sin^m(theta) e^{i m phi}, and Q_l^m(z) = P_l^m(z) /
  // sin^m(theta), the polynomial part: Q_m^m = (2m - 1)!!, Q_{m+1}^m = (2m + 1) z Q_m^m,
  // Q_l^m = ((2l - 1) z Q_{l-1}^m - (l + m - 1) Q_{l-2}^m) / (l - m).
  T c = 1, s = 0;    // (x + i y)^m
  T q_mm = 1;        // (2m - 1)!!
  for (int m = 0; m < order; ++m) {
    if (m > 0) {
      const T c1 = c * x - s * y, s1 = c * y + s * x;
      c = c1, s = s1;
      q_mm *= T(2 * m - 1);
    }
    T q_prev = 0, q = q_mm;
    for (int l = m; l < order; ++l) {
      if (l == m + 1) q_prev = q, q = T(2 * m + 1) * z * q_mm;
      else if (l > m + 1) {
        const T next = (T(2 * l - 1) * z * q - T(l + m - 1) * q_prev) / T(l - m);
        q_prev = q, q = next;
      }
      const int k = l * l + l;
      const T a = T(K[k + m]) * q;
      if (m == 0) out[k] = a;
      else out[k + m] = a * c, out[k - m] = a * s;
    }
  }
}

}  // namespace

void harmonicBasis(int order, const glm::vec3& dir, float* out) noexcept { basis<float>(order, dir.x, dir.y, dir.z, out); }
void harmonicBasis(int order, const glm::dvec3& dir, double* out) noexcept { basis<double>(order, dir.x, dir.y, dir.z, out); }

}  // namespace caustica
