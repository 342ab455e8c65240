#include "caustica/baker/free_form.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/constants.h"

namespace caustica {
namespace {

constexpr int kMaxDegree = 6;
using Poly = std::array<double, kMaxDegree + 1>;  // power basis, coefficient k of t^k

Poly mul(const Poly& a, const Poly& b) {
  Poly r{};
  for (int i = 0; i <= kMaxDegree; ++i)
    for (int j = 0; i + j <= kMaxDegree; ++j) r[std::size_t(i + j)] += a[std::size_t(i)] * b[std::size_t(j)];
  return r;
}

// The real roots of c0 + c1 t + c2 t^2 in (lo, hi), sorted, without cancellation.
int quadraticRoots(double c0, double c1, double c2, double lo, double hi, double out[2]) {
  int n = 0;
  auto keep = [&](double r) {
    if (r > lo && r < hi) out[n++] = r;
  };
  if (c2 == 0.0) {
    if (c1 != 0.0) keep(-c0 / c1);
    return n;
  }
  const double disc = c1 * c1 - 4.0 * c2 * c0;
  if (disc < 0.0) return 0;
  const double h = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
  keep(h / c2);
  if (h != 0.0) keep(c0 / h);
  if (n == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
  return n;
}

// The first root of p in [a, b] by Bernstein subdivision: p on [a, b] as a polynomial in u in
// [0, 1], its Bernstein coefficients; no sign change among them, no root (the convex hull); else
// halve (de Casteljau), left half first, down to width `tol`, and accept a leaf whose end values
// change sign (a crossing; a touch is none).
bool firstRoot(const Poly& p, double a, double b, double tol, double& root) {
  // 1. p(a + (b - a) u): Taylor shift to a, then scale.
  Poly q = p;
  for (int i = 0; i < kMaxDegree; ++i)
    for (int k = kMaxDegree - 1; k >= i; --k) q[std::size_t(k)] += a * q[std::size_t(k + 1)];
  double scale = 1.0;
  for (int k = 0; k <= kMaxDegree; ++k, scale *= (b - a)) q[std::size_t(k)] *= scale;
  // 2. Power to Bernstein of degree n: beta_j = sum_{k <= j} C(j, k) / C(n, k) q_k.
  constexpr int n = kMaxDegree;
  static const double binom[n + 1][n + 1] = {{1, 0, 0, 0, 0, 0, 0},  {1, 1, 0, 0, 0, 0, 0},   {1, 2, 1, 0, 0, 0, 0},
                                             {1, 3, 3, 1, 0, 0, 0},  {1, 4, 6, 4, 1, 0, 0},   {1, 5, 10, 10, 5, 1, 0},
                                             {1, 6, 15, 20, 15, 6, 1}};
  std::array<double, n + 1> beta{};
  for (int j = 0; j <= n; ++j)
    for (int k = 0; k <= j; ++k) beta[std::size_t(j)] += binom[j][k] / binom[n][k] * q[std::size_t(k)];
  // 3. Depth-first subdivision, the left half first.
  struct Node {
    std::array<double, n + 1> beta;
    double u0, u1;
  };
  // Depth first, so the stack holds one node per level and one more: 64 levels reach widths of
  // 2^-63 of [a, b], far below any tolerance; a node that deep is taken as a leaf.
  constexpr int kStack = 64;
  std::array<Node, kStack + 1> stack;
  int top = 0;
  stack[top++] = Node{beta, 0.0, 1.0};
  const double tol_u = tol / (b - a);
  while (top > 0) {
    const Node node = stack[std::size_t(--top)];
    double mn = node.beta[0], mx = node.beta[0];
    for (double v : node.beta) mn = std::min(mn, v), mx = std::max(mx, v);
    if (mn > 0.0 || mx < 0.0) continue;
    if (node.u1 - node.u0 <= tol_u || top >= kStack - 1) {
      if (node.beta[0] * node.beta[n] <= 0.0 && !(node.beta[0] == 0.0 && node.beta[n] == 0.0)) {
        root = a + (b - a) * 0.5 * (node.u0 + node.u1);
        return true;
      }
      continue;
    }
    // de Casteljau at 1/2.
    std::array<double, n + 1> w = node.beta, left{}, right{};
    for (int r = 0; r <= n; ++r) {
      left[std::size_t(r)] = w[0];
      right[std::size_t(n - r)] = w[std::size_t(n - r)];
      for (int k = 0; k < n - r; ++k) w[std::size_t(k)] = 0.5 * (w[std::size_t(k)] + w[std::size_t(k + 1)]);
    }
    const double mid = 0.5 * (node.u0 + node.u1);
    stack[std::size_t(top++)] = Node{right, mid, node.u1};
    stack[std::size_t(top++)] = Node{left, node.u0, mid};
  }
  return false;
}

}  // namespace

FreeFormSurface::FreeFormSurface(const FreeFormDesc& desc)
    : A_(desc.A), b_(desc.b), c_(desc.c), lo_(desc.bounds_min), hi_(desc.bounds_max) {
  for (const Perturbation& p : desc.perturbations) {
    double a = p.amplitude;
    if (p.frequency != 0.0f) a *= std::cos(2.0 * kPi * double(p.frequency) * double(desc.time) + double(p.phase));
    bumps_.push_back(Bump{glm::dvec3(p.centre) + double(desc.time) * glm::dvec3(p.velocity), 1.0 / (double(p.radius) * p.radius), a});
  }
  tolerance_ = kRootTolerance * glm::length(glm::dvec3(hi_ - lo_));
}

bool FreeFormSurface::inBox(const glm::dvec3& x) const {
  return x.x >= lo_.x && x.y >= lo_.y && x.z >= lo_.z && x.x <= hi_.x && x.y <= hi_.y && x.z <= hi_.z;
}

double FreeFormSurface::value(const glm::dvec3& x) const {
  double f = glm::dot(x, A_ * x) + glm::dot(b_, x) + c_;
  for (const Bump& bump : bumps_) {
    const glm::dvec3 r = x - bump.centre;
    const double q = 1.0 - glm::dot(r, r) * bump.inv_r2;
    if (q > 0.0) f -= bump.amplitude * q * q * q;
  }
  return f;
}

glm::dvec3 FreeFormSurface::gradient(const glm::dvec3& x) const {
  glm::dvec3 g = 2.0 * (A_ * x) + b_;  // A symmetric
  for (const Bump& bump : bumps_) {
    const glm::dvec3 r = x - bump.centre;
    const double q = 1.0 - glm::dot(r, r) * bump.inv_r2;
    // d/dx (a Q^3) = 3 a Q^2 grad Q, grad Q = -2 r / r_i^2.
    if (q > 0.0) g -= bump.amplitude * 3.0 * q * q * (-2.0 * bump.inv_r2) * r;
  }
  return g;
}

bool FreeFormSurface::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_near, double t_far, FreeFormHit& hit) const {
  // 1. The ray in the box: [t0, t1], and the face it enters and leaves by.
  double t0 = -INFINITY, t1 = INFINITY;
  int axis0 = -1, axis1 = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo_[a] || o[a] > hi_[a]) return false;
      continue;
    }
    double ta = (double(lo_[a]) - o[a]) / d[a], tb = (double(hi_[a]) - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) t0 = ta, axis0 = a;
    if (tb < t1) t1 = tb, axis1 = a;
  }
  const double start = std::max(t0, t_near), end = std::min(t1, t_far);
  if (!(start < end)) return false;
  auto faceNormal = [&](int axis, double sign) {
    glm::dvec3 n(0.0);
    if (axis >= 0) n[axis] = sign * (d[axis] > 0.0 ? 1.0 : -1.0);
    return n;
  };
  // 2. Entering the box where the solid is: its clip face.
  if (t0 > t_near && t0 < t_far && value(o + t0 * d) < 0.0) {
    hit = FreeFormHit{t0, faceNormal(axis0, -1.0), true};
    return true;
  }
  // 3. F'(o + t d) piece by piece between the bumps' rims: its first root.
  Poly base{};
  // x^T A x + b . x + c along the ray: (o + t d)^T A (o + t d) = o.Ao + 2 t o.Ad + t^2 d.Ad.
  base[0] = glm::dot(o, A_ * o) + glm::dot(b_, o) + c_;
  base[1] = 2.0 * glm::dot(o, A_ * d) + glm::dot(b_, d);
  base[2] = glm::dot(d, A_ * d);
  // Per-thread scratch (Embree calls this from its threads): no allocation once warm.
  struct BumpAlong {
    Poly q3;        // a Q^3 along the ray
    double c0, c1, c2;  // Q along the ray
  };
  thread_local std::vector<double> cuts;
  thread_local std::vector<BumpAlong> along;
  cuts.assign({start, end});
  along.clear();
  for (const Bump& bump : bumps_) {
    const glm::dvec3 r = o - bump.centre;
    // Q(t) = 1 - |r + t d|^2 / r_i^2
    const double c0 = 1.0 - glm::dot(r, r) * bump.inv_r2, c1 = -2.0 * glm::dot(r, d) * bump.inv_r2, c2 = -glm::dot(d, d) * bump.inv_r2;
    double roots[2];
    const int k = quadraticRoots(c0, c1, c2, start, end, roots);
    // Q <= 0 all along (no root and negative): this bump never touches the ray.
    if (k == 0 && c0 + c1 * (0.5 * (start + end)) + c2 * (0.25 * (start + end) * (start + end)) <= 0.0) continue;
    for (int i = 0; i < k; ++i) cuts.push_back(roots[i]);
    const Poly q{c0, c1, c2};
    Poly q3 = mul(mul(q, q), q);
    for (double& v : q3) v *= bump.amplitude;
    along.push_back(BumpAlong{q3, c0, c1, c2});
  }
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    const double mid = 0.5 * (a + b);
    Poly p = base;
    for (const BumpAlong& bump : along)
      if (bump.c0 + mid * (bump.c1 + mid * bump.c2) > 0.0)
        for (int i = 0; i <= kMaxDegree; ++i) p[std::size_t(i)] -= bump.q3[std::size_t(i)];
    double root;
    if (firstRoot(p, a, b, tolerance_, root)) {
      const glm::dvec3 x = o + root * d;
      glm::dvec3 n = gradient(x);
      const double len = glm::length(n);
      if (!(len > 0.0)) continue;  // a singular point of the surface: no normal, no event
      hit = FreeFormHit{root, n / len, false};
      return true;
    }
  }
  // 4. Leaving the box from inside the solid: its clip face.
  if (t1 < t_far && t1 > t_near && value(o + t1 * d) < 0.0) {
    hit = FreeFormHit{t1, faceNormal(axis1, 1.0), true};
    return true;
  }
  return false;
}

}  // namespace caustica
