#pragma once
// The ray characteristic equation (Yu, Li & Yu, paper 000 §3-5; DESIGN.md "The ray
// characteristic equation"). For a ray r = (S, d) and two neighbours, in r's own two-plane frame
// (z along d, origin S) each neighbour meets z = 0 at (u, v) with direction (sigma, tau) at z = 1;
//   A = s1 t2 - s2 t1,  B = s1 v2 - s2 v1 - t1 u2 + t2 u1,  C = u1 v2 - u2 v1,
// and a(lambda) = A lambda^2 + B lambda + C is twice the signed area of the triangle the three
// rays cut from the plane z = lambda. Its roots are the depths of the two caustic surfaces on r.
// Header-only and templated on the scalar, so that float results can be checked against double.
#include <cmath>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace caustica::live {

template <class T>
struct TwoPlaneRay {
  T u = 0, v = 0, sigma = 0, tau = 0;
  bool valid = false;  // false when the neighbour does not travel forwards (q_z <= 0)
};

template <class T>
struct Characteristic {
  T A = 0, B = 0, C = 0;
  bool valid = false;
  [[nodiscard]] T area2(T lambda) const { return (A * lambda + B) * lambda + C; }  // a(lambda)
};

// An orthonormal frame (x, y, z = d) around unit d (Duff et al. 2017, branchless).
template <class T>
void rayFrame(const glm::vec<3, T>& d, glm::vec<3, T>& x, glm::vec<3, T>& y) {
  const T sign = std::copysign(T(1), d.z);
  const T a = T(-1) / (sign + d.z);
  const T b = d.x * d.y * a;
  x = glm::vec<3, T>(T(1) + sign * d.x * d.x * a, sign * b, -sign * d.x);
  y = glm::vec<3, T>(b, sign + d.y * d.y * a, -d.y);
}

// Neighbour (S', d') in the frame of r = (S, d): p = R^T (S' - S), q = R^T d'.
template <class T>
TwoPlaneRay<T> toTwoPlane(const glm::vec<3, T>& S, const glm::vec<3, T>& x, const glm::vec<3, T>& y,
                          const glm::vec<3, T>& d, const glm::vec<3, T>& S1, const glm::vec<3, T>& d1) {
  const glm::vec<3, T> dp = S1 - S;
  const T px = glm::dot(dp, x), py = glm::dot(dp, y), pz = glm::dot(dp, d);
  const T qx = glm::dot(d1, x), qy = glm::dot(d1, y), qz = glm::dot(d1, d);
  TwoPlaneRay<T> r;
  if (!(qz > T(0))) return r;
  r.sigma = qx / qz;
  r.tau = qy / qz;
  r.u = px - pz * r.sigma;
  r.v = py - pz * r.tau;
  r.valid = true;
  return r;
}

template <class T>
Characteristic<T> characteristic(const TwoPlaneRay<T>& r1, const TwoPlaneRay<T>& r2) {
  Characteristic<T> c;
  c.valid = r1.valid && r2.valid;
  c.A = r1.sigma * r2.tau - r2.sigma * r1.tau;
  c.B = r1.sigma * r2.v - r2.sigma * r1.v - r1.tau * r2.u + r2.tau * r1.u;
  c.C = r1.u * r2.v - r2.u * r1.v;
  return c;
}

// The characteristic coefficients of the triplet (r, r1, r2) of rays (S, unit d).
template <class T>
Characteristic<T> tripletCharacteristic(const glm::vec<3, T>& S, const glm::vec<3, T>& d, const glm::vec<3, T>& S1,
                                        const glm::vec<3, T>& d1, const glm::vec<3, T>& S2, const glm::vec<3, T>& d2) {
  glm::vec<3, T> x, y;
  rayFrame(d, x, y);
  return characteristic(toTwoPlane(S, x, y, d, S1, d1), toTwoPlane(S, x, y, d, S2, d2));
}

template <class T>
struct QuadraticRoots {
  int count = 0;  // 0, 1 or 2 real roots (2 may coincide: an umbilic / a focus)
  T r0 = 0, r1 = 0;
};

// Real roots of A l^2 + B l + C = 0 without cancellation: q = -(B + sign(B) sqrt(B^2 - 4AC)) / 2,
// roots q/A and C/q. `rel_eps` decides A ~ 0 (linear) and A ~ B ~ 0 (none) relative to the
// coefficients' scale, and clamps a slightly negative discriminant (rounding) to a double root.
template <class T>
QuadraticRoots<T> solveQuadratic(T A, T B, T C, T rel_eps = T(64) * std::numeric_limits<T>::epsilon()) {
  QuadraticRoots<T> out;
  const T scale = std::fmax(std::fabs(A), std::fmax(std::fabs(B), std::fabs(C)));
  if (!(scale > T(0)) || !std::isfinite(scale)) return out;
  const T a = A / scale, b = B / scale, c = C / scale;  // normalised: max |coefficient| = 1
  if (std::fabs(a) <= rel_eps) {
    if (std::fabs(b) <= rel_eps) return out;  // A = B = 0: no root (a flat, parallel bundle)
    out.count = 1;
    out.r0 = out.r1 = -c / b;
    return out;
  }
  T disc = b * b - T(4) * a * c;
  if (disc < T(0)) {
    if (disc < -rel_eps * (b * b + std::fabs(T(4) * a * c))) return out;  // complex pair
    disc = T(0);
  }
  const T q = T(-0.5) * (b + std::copysign(std::sqrt(disc), b));
  T x0 = q / a, x1 = q != T(0) ? c / q : x0;
  if (x0 > x1) std::swap(x0, x1);
  out.count = 2;
  out.r0 = x0;
  out.r1 = x1;
  return out;
}

}  // namespace caustica::live
