// In-scattering of caustic beams along view rays (beam_inscatter.h states the method).
#include "caustica/beam_inscatter.h"

#include "caustica/ray_grid_ghosts.h"

#include "caustica/ray_grid_walk.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "caustica/basis.h"
#include "caustica/ray_sphere.h"
#include "float_lanes.h"

namespace caustica {
namespace {

using namespace float_lanes;  // (FloatLanes and its operations: float_lanes.h)

// q(t) = c0 + c1 t + c2 t^2.
struct Quadratic {
  double c0 = 0, c1 = 0, c2 = 0;
  [[nodiscard]] double at(double t) const { return (c2 * t + c1) * t + c0; }
};

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// Whether q's t^2 term is negligible over an interval of length `span` near t (relative 1e-12).
bool nearlyLinear(const Quadratic& q, double span, double t) {
  const double w = span + std::fabs(t);
  return std::fabs(q.c2) * w * w <= 1e-12 * (std::fabs(q.c1) * w + std::fabs(q.c0));
}

// The breakpoints of an interval of a view ray: its two ends and the roots found inside it.
struct Cuts {
  double t[10];
  int n = 0;
};

// The real roots of q strictly inside (lo, hi), appended to `out`; without cancellation.
void rootsInside(const Quadratic& q, double lo, double hi, Cuts& out) {
  auto keep = [&](double r) {
    if (r > lo && r < hi) out.t[out.n++] = r;
  };
  if (nearlyLinear(q, hi - lo, lo)) {
    if (q.c1 != 0.0) keep(-q.c0 / q.c1);
    return;
  }
  const double disc = q.c1 * q.c1 - 4.0 * q.c2 * q.c0;
  if (disc < 0.0) return;
  const double h = -0.5 * (q.c1 + std::copysign(std::sqrt(disc), q.c1));
  keep(h / q.c2);
  if (h != 0.0) keep(q.c0 / h);
}

// int_{s0}^{s1} dt / |q(t)| where q keeps one sign on (s0, s1): its antiderivative, the distances
// to a root floored at `floor_t` (at a focus crossed exactly the integral diverges as a log).
double inverseIntegral(const Quadratic& q, double s0, double s1) {
  const double floor_t = 1e-9 * (1.0 + std::fabs(s0) + std::fabs(s1));
  auto flog = [&](double x) { return std::log(std::max(std::fabs(x), floor_t)); };
  if (nearlyLinear(q, s1 - s0, s0)) {
    if (std::fabs(q.c1) * (s1 - s0) <= 1e-12 * std::fabs(q.c0)) return (s1 - s0) / std::fabs(q.c0);
    const double r = -q.c0 / q.c1;  // q = c1 (t - r)
    return std::fabs((flog(s1 - r) - flog(s0 - r)) / q.c1);
  }
  const double disc = q.c1 * q.c1 - 4.0 * q.c2 * q.c0;
  if (disc < 0.0) {
    const double k = std::sqrt(-disc);
    return std::fabs(2.0 / k * (std::atan((2.0 * q.c2 * s1 + q.c1) / k) - std::atan((2.0 * q.c2 * s0 + q.c1) / k)));
  }
  const double h = -0.5 * (q.c1 + std::copysign(std::sqrt(disc), q.c1));
  const double r1 = h / q.c2, r2 = h != 0.0 ? q.c0 / h : r1;
  if (std::fabs(r1 - r2) <= 1e-9 * (1.0 + std::fabs(r1))) {
    // A double root (a point focus): q = c2 (t - r)^2.
    auto inv = [&](double t) { return -1.0 / (q.c2 * std::copysign(std::max(std::fabs(t - r1), floor_t), t - r1)); };
    return std::fabs(inv(s1) - inv(s0));
  }
  // 1 / (c2 (t - r1)(t - r2)) = (1 / (c2 (r1 - r2))) (1 / (t - r1) - 1 / (t - r2)).
  auto prim = [&](double t) { return (flog(t - r1) - flog(t - r2)) / (q.c2 * (r1 - r2)); };
  return std::fabs(prim(s1) - prim(s0));
}

// int_{s0}^{s1} dt / |q(t)| by two-point Gauss-Legendre where 1/q is that smooth on the interval
// (q keeps one sign there): with q = A + A' x + c2 x^2 about the midpoint and rho = h (|A'| + h
// |c2|) / |A|, the rule's error is that of the x^4 term of 1/q's expansion, h^5 (1/80 - 1/144)
// (A'/A)^4 / A, i.e. 5.6e-3 rho^4 relative: under 1e-9 for rho < 0.02, as exact as the
// antiderivative's logs in double, without them. A beam crossed sideways, away from its focus,
// has rho ~ 1e-3. False (nothing computed) where rho is larger.
bool smoothInverseIntegral(const Quadratic& q, double s0, double s1, double& out) noexcept {
  const double h = s1 - s0, mid = 0.5 * (s0 + s1), A = q.at(mid), slope = 2.0 * q.c2 * mid + q.c1;
  if (!(h * (std::fabs(slope) + h * std::fabs(q.c2)) < 0.02 * std::fabs(A))) return false;
  const double x = h * 0.28867513459481288;  // h / (2 sqrt 3): the nodes mid -+ x
  const double qa = std::fabs(q.at(mid - x)), qb = std::fabs(q.at(mid + x));
  out = 0.5 * h * (qa + qb) / (qa * qb);
  return true;
}

// How many parts eq. 4 takes over an inside interval of length `span`: T = exp(-E), and its
// exponent E = c_e (l1 + l2) grows along the view ray at most 2 c_e a unit (the view's path l2 at
// rate 1, the light's l1 at most 1), so over the interval by dE <= 2 c_max span; a part each
// kPartExponent of it, at most `most` (BeamInscatterSettings::pieces) and at least one. On a
// part with dE <= kPartExponent the midpoint's T is within dE / 2 = 0.5 % of T anywhere on it (the
// error of the sum far less: it is first order only where 1/|a| piles up at one end), and the
// short intervals of beams crossed sideways take one part where they took four. (The Vulkan
// passes keep `most` parts: their float antiderivative over a whole interval at once was 5.9e-5
// rel. L1 from this double one where in parts it is 1.1e-5, InscatterBeams.VulkanMatchesTheCpu.)
constexpr double kPartExponent = 0.01;
int integralParts(double span, double c_max, int most) noexcept {
  most = std::max(1, most);
  const double exponent_parts = c_max * span * (2.0 / kPartExponent);
  if (!(exponent_parts > 1.0)) return 1;  // (most intervals: no ceil, a library call on x86-64's baseline)
  const double want = std::ceil(exponent_parts);
  return want >= double(most) ? most : int(want);
}

// A pixel's view ray o + t v from the eye (v unit): its interval [t0, t1] to integrate, clipped
// to the medium and the reach, and m0, the t where it entered the medium.
struct ViewRay {
  glm::vec3 v;
  float t0, t1, m0;
};

// The breakpoints of four view rays' intervals (BeamFromEye::cut): lane l's cut c is t[c][l],
// ascending in c, and bit l of inside[c] says that lane l is inside the beam between cuts c and
// c + 1. Cut 0 is the interval's start and the last its end; each cut between is the root of an
// edge function, or the start again. Which one a cut is rides in its two lowest mantissa bits
// (`what()`: 0, 1, 2 the edge function, kStart the start), so that sorting them is sorting
// values; that moves a float root by at most 3 ulp, which the refinement in double undoes.
struct LaneCuts {
  static constexpr int kCuts = 8;  // the interval's two ends and the edge functions' six roots
  static constexpr unsigned kStart = 3u;
  float t[kCuts][kFloatLanes];
  unsigned inside[kCuts - 1];
  [[nodiscard]] unsigned what(int c, int l) const noexcept {
    std::uint32_t bits;
    std::memcpy(&bits, &t[c][l], sizeof bits);
    return bits & 3u;
  }
};

// Sorts six lanes of values in ascending order, each lane on its own: a sorting network of 12
// compare-exchanges (Knuth, TAOCP vol. 3, 5.3.4), no branches.
void sortSix(FloatLanes* r) noexcept {
  static constexpr int kPairs[12][2] = {{0, 5}, {1, 3}, {2, 4}, {1, 2}, {3, 4}, {0, 3},
                                        {2, 5}, {0, 1}, {2, 3}, {4, 5}, {1, 2}, {3, 4}};
  for (const auto& p : kPairs) {
    const FloatLanes a = r[p[0]], b = r[p[1]];
    r[p[0]] = min(a, b), r[p[1]] = max(a, b);
  }
}

// One beam seen from one eye: what beamInscatter() computes once per beam, not per view ray
// (inscatterBeamsImage() integrates a beam along every pixel ray of its footprint from the same
// eye), and the integral along up to four view rays at once. Where the view ray meets the beam is
// found in float four rays at a time (cut()); each inside interval is integrated ray by ray in
// double (integrateInterval()).
class BeamFromEye {
 public:
  // False for a beam whose rays diverge by more than ~84 degrees: no beam.
  bool setup(const WaveBeam& beam, const glm::vec3& o) noexcept {
    // 1. The frame of ray 0: origin S, z along d; the plane basis (e1, e2).
    S_ = glm::dvec3(beam.x[0]), d_ = glm::normalize(glm::dvec3(beam.w[0]));
    orthonormalBasis(d_, e1_, e2_);
    glm::dvec3 mean_w(0.0);
    mean_x_ = glm::dvec3(0.0);
    double lambda_min = 0.0, cos_k[3];
    for (int k = 0; k < 3; ++k) {
      cos_k[k] = glm::dot(glm::dvec3(beam.w[k]), d_);
      if (!(cos_k[k] > 0.1)) return false;
      lambda_min = std::max(lambda_min, glm::dot(glm::dvec3(beam.x[k]) - S_, d_));
      mean_w += glm::dvec3(beam.w[k]);
      mean_x_ += glm::dvec3(beam.x[k]) / 3.0;
    }
    mean_w_ = glm::normalize(mean_w);
    const double cos_mean = glm::dot(mean_w_, d_);
    // 2. What of the view ray o + t v does not depend on v. In the plane z = lambda(t) = l0 + dv t
    //    (dv = v . d) the view point is x(t) = x0 + t X (X = (v . e1, v . e2)) and corner k is
    //    c_k(t) = p_k + t dv W_k: the ray meets that plane at mu_k = (lambda - (x_k - S) . d) / cos_k,
    //    so p_k is the corner at lambda = l0 and W_k = (w_k . e1, w_k . e2) / cos_k.
    od_ = glm::dvec3(o);
    const double l0 = glm::dot(od_ - S_, d_);
    const glm::dvec2 x0(glm::dot(od_ - S_, e1_), glm::dot(od_ - S_, e2_));
    glm::dvec2 p[3], w[3];
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 xk = glm::dvec3(beam.x[k]) - S_, wk(beam.w[k]);
      const glm::dvec3 at_l0 = xk + (l0 - glm::dot(xk, d_)) / cos_k[k] * wk;
      p[k] = glm::dvec2(glm::dot(at_l0, e1_), glm::dot(at_l0, e2_));
      w[k] = glm::dvec2(glm::dot(wk, e1_), glm::dot(wk, e2_)) / cos_k[k];
    }
    // 3. Edge function k, cross(c_{k+1} - c_k, x - c_k) = cross(P + t dv dW, R + t (X - dv W_k)),
    //    is the quadratic c0 + c1 t + c2 t^2 with c0 = cross(P, R), c1 = cross(P, X) + dv kappa,
    //    c2 = dv (cross(dW, X) - dv mu): kappa = cross(dW, R) - cross(P, W_k), mu = cross(dW, W_k).
    //    Twice the signed area, a = cross(c1 - c0, c2 - c0) = a0 + alpha dv t + beta dv^2 t^2 (the
    //    sum of the three edge functions).
    for (int k = 0; k < 3; ++k) {
      const int n = (k + 1) % 3;
      Edge& e = edge_[k];
      e.P = p[n] - p[k], e.R = x0 - p[k], e.dW = w[n] - w[k];
      e.c0 = cross2(e.P, e.R), e.kappa = cross2(e.dW, e.R) - cross2(e.P, w[k]), e.mu = cross2(e.dW, w[k]);
    }
    a0_ = cross2(p[1] - p[0], p[2] - p[0]);
    alpha_ = cross2(p[1] - p[0], w[2] - w[0]) + cross2(w[1] - w[0], p[2] - p[0]);
    beta_ = cross2(w[1] - w[0], w[2] - w[0]);
    lambda_gap_ = lambda_min - l0;  // the view ray is past the three exit planes where dv t >= this
    flux2_ = 2.0f * beam.flux / float(cos_mean);  // Phi / (|a| / 2 cos) = flux2 / |a|
    a_exit_ = std::fabs(glm::dot(glm::cross(glm::dvec3(beam.x[1] - beam.x[0]), glm::dvec3(beam.x[2] - beam.x[0])), d_));
    return true;
  }

  // L / E0 along each of the n <= kFloatLanes view rays (beamInscatter()).
  void integrate(const ViewRay* const* rays, int n, const Medium& medium, const BeamInscatterSettings& s,
                 glm::vec3* out) const noexcept {
    LaneCuts cuts;
    cut(rays, n, cuts);
    unsigned any = 0;
    for (unsigned bits : cuts.inside) any |= bits;
    const glm::vec3 ce = medium.extinction();
    const double c_max = double(std::max({ce.x, ce.y, ce.z}));
    for (int l = 0; l < n; ++l) {
      out[l] = glm::vec3(0.0f);
      if (!((any >> l) & 1u)) continue;
      const DoubleRay ray = inDouble(*rays[l], medium);
      for (int c = 0; c + 1 < LaneCuts::kCuts; ++c) {
        if (!((cuts.inside[c] >> l) & 1u)) continue;
        // (two roots closer than the float cut can order come back in their true order)
        double s0 = exact(ray, cuts, c, l), s1 = exact(ray, cuts, c + 1, l);
        if (s1 < s0) std::swap(s0, s1);
        out[l] += integrateInterval(ray, s0, s1, medium, c_max, s);
      }
    }
  }

 private:
  struct Edge {
    glm::dvec2 P, R, dW;
    double c0, kappa, mu;
    [[nodiscard]] Quadratic onRay(double dv, const glm::dvec2& X) const noexcept {
      return {c0, cross2(P, X) + dv * kappa, dv * (cross2(dW, X) - dv * mu)};
    }
  };

  // 4. The breakpoints of four view rays at once (float): the ends of [t0, t1] past the exit
  //    planes and every root of the three edge functions between them; inside between two of them
  //    where the three edge functions share a's sign. a's own roots are no breakpoint: the edge
  //    functions sum to a, so near a root of a where they do not all vanish they cannot all share
  //    its sign (integrateInterval() splits the rare interval that holds one all the same).
  void cut(const ViewRay* const* rays, int n, LaneCuts& out) const noexcept {
    static_assert(kFloatLanes == 4, "the gather below takes four rays");
    const ViewRay &ray0 = *rays[0], &ray1 = *rays[n > 1 ? 1 : 0], &ray2 = *rays[n > 2 ? 2 : 0], &ray3 = *rays[n > 3 ? 3 : 0];
    // (lanes past n repeat ray 0; their bits are cleared below)
    const FloatLanes vx = lanesOf(ray0.v.x, ray1.v.x, ray2.v.x, ray3.v.x), vy = lanesOf(ray0.v.y, ray1.v.y, ray2.v.y, ray3.v.y),
                     vz = lanesOf(ray0.v.z, ray1.v.z, ray2.v.z, ray3.v.z);
    auto dot = [&](const glm::dvec3& a) { return vx * splat(float(a.x)) + vy * splat(float(a.y)) + vz * splat(float(a.z)); };
    const FloatLanes dv = dot(d_), Xx = dot(e1_), Xy = dot(e2_);
    // The view ray past the three exit planes: dv t >= lambda_gap.
    FloatLanes lo = lanesOf(ray0.t0, ray1.t0, ray2.t0, ray3.t0), hi = lanesOf(ray0.t1, ray1.t1, ray2.t1, ray3.t1);
    const FloatLanes zero = splat(0.0f), gap = splat(float(lambda_gap_)), at_gap = gap / dv;
    lo = select(dv > zero, max(lo, at_gap), lo);
    hi = select(dv < zero, min(hi, at_gap), hi);
    if (lambda_gap_ > 0.0) hi = select(dv == zero, lo, hi);
    const LaneMask open = lo < hi;
    // The edge functions' coefficients and roots, each root inside (lo, hi) or put at lo (an empty
    // interval). The roots without cancellation: h = -(c1 + sign(c1) sqrt(disc)) / 2, roots h / c2
    // and c0 / h (a nearly linear edge's second root is -c0 / c1; a NaN of a degenerate one fails
    // the comparisons and goes to lo).
    FloatLanes c0[3], c1[3], c2[3], root[6];
    const FloatLanes start = withLowBits(lo, LaneCuts::kStart);
    for (int k = 0; k < 3; ++k) {
      const Edge& e = edge_[k];
      c0[k] = splat(float(e.c0));
      c1[k] = (splat(float(e.P.x)) * Xy - splat(float(e.P.y)) * Xx) + dv * splat(float(e.kappa));
      c2[k] = dv * ((splat(float(e.dW.x)) * Xy - splat(float(e.dW.y)) * Xx) - dv * splat(float(e.mu)));
      const FloatLanes disc = c1[k] * c1[k] - splat(4.0f) * c2[k] * c0[k];
      const FloatLanes h = splat(-0.5f) * (c1[k] + copysign(sqrt(max(disc, zero)), c1[k]));
      const LaneMask real = disc >= zero;
      const FloatLanes r1 = h / c2[k], r2 = c0[k] / h;
      const LaneMask keep1 = real & (r1 > lo) & (r1 < hi), keep2 = real & (r2 > lo) & (r2 < hi);
      root[2 * k] = select(keep1, withLowBits(r1, unsigned(k)), start);
      root[2 * k + 1] = select(keep2, withLowBits(r2, unsigned(k)), start);
    }
    sortSix(root);
    const FloatLanes A1 = splat(float(alpha_)) * dv, A2 = splat(float(beta_)) * dv * dv, A0 = splat(float(a0_));
    FloatLanes t[LaneCuts::kCuts];
    t[0] = start, t[LaneCuts::kCuts - 1] = hi;
    for (int c = 0; c < 6; ++c) t[c + 1] = root[c];
    // Roundoff: roots of an edge function and of a that coincide (where the triangle degenerates)
    // leave slivers whose signs are noise; slivers and triangles degenerate to 1e-6 of the beam's
    // exit area are skipped (the beam's light crossed there exactly is a set of measure zero).
    const FloatLanes min_area = splat(float(1e-6 * a_exit_));
    const unsigned used = (1u << n) - 1u;
    for (int c = 0; c + 1 < LaneCuts::kCuts; ++c) {
      const FloatLanes s0 = t[c], s1 = t[c + 1];
      const LaneMask wide = open & (s1 - s0 > splat(1e-7f) * (splat(1.0f) + abs(s0)));
      out.inside[c] = 0;
      if ((laneBits(wide) & used) == 0) continue;  // (the roots put at the start: empty in every lane)
      const FloatLanes mid = splat(0.5f) * (s0 + s1), a = (A2 * mid + A1) * mid + A0;
      LaneMask in = wide & (abs(a) > min_area);
      for (int k = 0; k < 3; ++k) in = in & (((c2[k] * mid + c1[k]) * mid + c0[k]) * a >= zero);
      out.inside[c] = laneBits(in) & used;
    }
    for (int c = 0; c < LaneCuts::kCuts; ++c) storeLanes(out.t[c], t[c]);
  }

  // A view ray in double: its quadratics, and what of its integrand does not depend on t.
  struct DoubleRay {
    const ViewRay* ray;
    glm::dvec3 v;
    double dv;
    Quadratic edge[3], area2;
    glm::vec3 scatter;  // c_s times the phase function towards the eye
  };
  [[nodiscard]] DoubleRay inDouble(const ViewRay& r, const Medium& medium) const noexcept {
    DoubleRay a;
    a.ray = &r;
    a.v = glm::dvec3(r.v);
    a.dv = glm::dot(a.v, d_);
    const glm::dvec2 X(glm::dot(a.v, e1_), glm::dot(a.v, e2_));
    for (int k = 0; k < 3; ++k) a.edge[k] = edge_[k].onRay(a.dv, X);
    a.area2 = Quadratic{a0_, alpha_ * a.dv, beta_ * a.dv * a.dv};
    a.scatter = medium.scattering * henyeyGreenstein(float(glm::dot(mean_w_, -a.v)), medium.g);
    return a;
  }

  // Cut c of lane l in double: an end as the interval's, a root as the root of its edge function
  // in double nearest to the float one (float roots of a thin beam far off are ~1e-6 off, a
  // percent of its width: InscatterBeams.AThinBeamFarAwayIsIntegratedInDouble).
  [[nodiscard]] double exact(const DoubleRay& a, const LaneCuts& cuts, int c, int l) const noexcept {
    const float t = cuts.t[c][l];
    if (c + 1 == LaneCuts::kCuts) return a.dv < 0.0 ? std::min(double(a.ray->t1), lambda_gap_ / a.dv) : double(a.ray->t1);
    const unsigned what = cuts.what(c, l);
    if (what == LaneCuts::kStart) return a.dv > 0.0 ? std::max(double(a.ray->t0), lambda_gap_ / a.dv) : double(a.ray->t0);
    // Newton's step from the float root (its error squared after: ~1e-12 relative); where the
    // step is not small (a root nearly double, the view ray grazing the side), the root in double
    // nearest to the float one.
    const Quadratic& q = a.edge[what];
    const double t0 = double(t), slope = 2.0 * q.c2 * t0 + q.c1, step = q.at(t0) / slope;
    if (std::fabs(step) <= 1e-5 * (1.0 + std::fabs(t0))) return t0 - step;
    const double disc = q.c1 * q.c1 - 4.0 * q.c2 * q.c0;
    if (!(disc >= 0.0)) return t0;
    const double h = -0.5 * (q.c1 + std::copysign(std::sqrt(disc), q.c1));
    const double r1 = h / q.c2, r2 = q.c0 / h, d1 = std::fabs(r1 - t0), d2 = std::fabs(r2 - t0);
    const double r = d2 < d1 || !(d1 == d1) ? r2 : r1;
    return std::isfinite(r) ? r : t0;
  }

  // Whether q keeps one sign on [s0, s1] (no root inside), without its roots or a division: its
  // ends share a sign, and where its slope changes sign inside (its extremum is there) so does
  // the extremum's value c0 - c1^2 / (4 c2), whose sign is that of (4 c2 c0 - c1^2) c2.
  [[nodiscard]] static bool keepsSign(const Quadratic& q, double s0, double s1) noexcept {
    const double q0 = q.at(s0), q1 = q.at(s1);
    if (!(q0 * q1 > 0.0)) return false;
    const double slope0 = 2.0 * q.c2 * s0 + q.c1, slope1 = 2.0 * q.c2 * s1 + q.c1;
    if (!(slope0 * slope1 < 0.0)) return true;
    return (4.0 * q.c2 * q.c0 - q.c1 * q.c1) * q.c2 * q0 > 0.0;
  }

  // 5. One interval [s0, s1] of a view ray found inside the beam in float, in double: cut again
  //    where a has a root in it (the float cut misses that the edge functions vanish with a near a
  //    focus), each part inside as step 4 says, then eq. 4 or eq. 5.
  [[nodiscard]] glm::vec3 integrateInterval(const DoubleRay& ray, double s0, double s1, const Medium& medium, double c_max,
                                            const BeamInscatterSettings& s) const noexcept {
    Cuts cuts;
    cuts.t[cuts.n++] = s0, cuts.t[cuts.n++] = s1;
    if (!keepsSign(ray.area2, s0, s1)) {
      rootsInside(ray.area2, s0, s1, cuts);
      std::sort(cuts.t, cuts.t + cuts.n);
    }
    glm::vec3 sum(0.0f);
    for (int c = 0; c + 1 < cuts.n; ++c) {
      const double u0 = cuts.t[c], u1 = cuts.t[c + 1];
      if (!(u1 - u0 > 1e-7 * (1.0 + std::fabs(u0)))) continue;
      const double mid = 0.5 * (u0 + u1), a = ray.area2.at(mid);
      if (!(std::fabs(a) > 1e-6 * a_exit_)) continue;
      bool inside = true;
      for (const Quadratic& e : ray.edge) inside = inside && e.at(mid) * a >= 0.0;
      if (inside) sum += integrateInside(ray, u0, u1, medium, c_max, s);
    }
    return sum;
  }

  // L / E0 of an interval [s0, s1] of the view ray inside the beam, where a keeps its sign.
  [[nodiscard]] glm::vec3 integrateInside(const DoubleRay& ray, double s0, double s1, const Medium& medium, double c_max,
                                          const BeamInscatterSettings& s) const noexcept {
    const Quadratic& area2 = ray.area2;
    const glm::vec3 scatter = ray.scatter;
    auto transmittance = [&](double t) {
      const glm::dvec3 p = od_ + t * ray.v;
      const double back = std::max(0.0, glm::dot(p - mean_x_, mean_w_));  // the light's path since the beam left
      // (the path is `back` long: w is a unit vector)
      const float light = medium.region.lengthInside(glm::vec3(p - back * mean_w_), glm::vec3(p), float(back));
      return attenuation(medium, float(t - double(ray.ray->m0)) + light);
    };
    if (s.integral == BeamIntegral::OneSample) {
      // Eq. 5: the interval's length times the integrand at its middle.
      const double mid = 0.5 * (s0 + s1);
      return float((s1 - s0) / std::fabs(area2.at(mid))) * flux2_ * scatter * transmittance(mid);
    }
    // Eq. 4: 1/|a| over each part (by Gauss-Legendre where 1/a is smooth there, else by its
    // antiderivative), T at the part's middle, in as many parts as T needs.
    glm::vec3 sum(0.0f);
    const int parts = integralParts(s1 - s0, c_max, s.pieces);
    const double h = parts == 1 ? s1 - s0 : (s1 - s0) / parts;
    for (int p = 0; p < parts; ++p) {
      const double u0 = p == 0 ? s0 : s0 + h * p, u1 = p + 1 == parts ? s1 : s0 + h * (p + 1);
      double part;
      if (!smoothInverseIntegral(area2, u0, u1, part)) part = inverseIntegral(area2, u0, u1);
      sum += float(part) * flux2_ * scatter * transmittance(0.5 * (u0 + u1));
    }
    return sum;
  }

  glm::dvec3 S_, d_, e1_, e2_, mean_w_, mean_x_, od_;
  Edge edge_[3];
  double a0_, alpha_, beta_, lambda_gap_, a_exit_;
  glm::vec3 flux2_;
};

}  // namespace

glm::vec3 beamInscatter(const WaveBeam& beam, const glm::vec3& o, const glm::vec3& v, float t0, float t1, float medium_start,
                        const Medium& medium, const BeamInscatterSettings& s) noexcept {
  if (!(t0 < t1)) return glm::vec3(0.0f);
  BeamFromEye b;
  if (!b.setup(beam, o)) return glm::vec3(0.0f);
  const ViewRay ray{v, t0, t1, medium_start};
  const ViewRay* rays[1] = {&ray};
  glm::vec3 out;
  b.integrate(rays, 1, medium, s, &out);
  return out;
}

void beamScreenRect(const WaveBeam& beam, const PinholeCamera& camera, const BeamInscatterSettings& s, int rect[4]) noexcept {
  const int res = camera.res;
  const BeamFootprint f = beamFootprint(beam, camera, s.centre, s.reach);
  rect[0] = 0, rect[1] = res - 1, rect[2] = 0, rect[3] = res - 1;
  if (f.everywhere) return;
  if (f.count == 0) {
    rect[1] = -1;
    return;
  }
  // Pixel centres within half a pixel of the polygon's box (clamped; empty when it is off-screen).
  float x0 = f.corner[0].x, x1 = x0;
  for (int c = 1; c < f.count; ++c) x0 = std::min(x0, f.corner[c].x), x1 = std::max(x1, f.corner[c].x);
  rect[0] = std::max(0, int(std::floor(std::max(x0 - 0.5f, -1.0f))));
  rect[1] = std::min(res - 1, int(std::ceil(std::min(x1 + 0.5f, float(res)))));
  rect[2] = std::max(0, int(std::floor(std::max(f.y_min - 0.5f, -1.0f))));
  rect[3] = std::min(res - 1, int(std::ceil(std::min(f.y_max + 0.5f, float(res)))));
}

void beamFootprints(const WaveBeam* beams, std::size_t count, const PinholeCamera& camera, const BeamInscatterSettings& s,
                    std::vector<BeamFootprint>& out) {
  out.resize(count);
  for (std::size_t b = 0; b < count; ++b) out[b] = beamFootprint(beams[b], camera, s.centre, s.reach);
}

std::size_t inscatterBeamsImage(const WaveBeam* beams, std::size_t count, const PinholeCamera& camera, const Medium& medium,
                                const BeamInscatterSettings& s, glm::vec3* image, int row_begin, int row_end,
                                const BeamFootprint* footprints, const float* depth) noexcept {
  const int res = camera.res;
  row_begin = std::max(row_begin, 0), row_end = std::min(row_end, res);
  if (row_begin >= row_end || medium.empty()) return 0;
  // 1. Per pixel of the rows: its ray, clipped to the medium (from m0) and to the reach ([t0, t1]).
  std::vector<ViewRay> rays;
  try {
    rays.resize(std::size_t(row_end - row_begin) * std::size_t(res));
  } catch (...) {
    return 0;
  }
  for (int j = row_begin; j < row_end; ++j)
    for (int i = 0; i < res; ++i) {
      ViewRay& r = rays[std::size_t(j - row_begin) * std::size_t(res) + std::size_t(i)];
      r.v = camera.direction(float(i) + 0.5f, float(j) + 0.5f);
      float m0 = 0.0f, m1 = INFINITY, v0, v1;
      r.t0 = 0.0f, r.t1 = -1.0f, r.m0 = 0.0f;
      if (!medium.region.clip(camera.eye, r.v, m0, m1) || !raySphereInterval(camera.eye, r.v, s.centre, s.reach, v0, v1)) continue;
      r.t0 = std::max(m0, v0), r.t1 = std::min(m1, v1), r.m0 = m0;
      if (depth != nullptr) r.t1 = std::min(r.t1, depth[std::size_t(j) * std::size_t(res) + std::size_t(i)]);
    }
  // 2. Per beam, the pixels of its footprint's rows, kFloatLanes rays at a time.
  std::size_t evaluated = 0;
  const ViewRay* batch[kFloatLanes];
  std::size_t pixel[kFloatLanes];
  glm::vec3 result[kFloatLanes];
  BeamFootprint own;  // (each beam's, computed here only without `footprints`)
  for (std::size_t b = 0; b < count; ++b) {
    const WaveBeam& beam = beams[b];
    if (footprints == nullptr) own = beamFootprint(beam, camera, s.centre, s.reach);
    const BeamFootprint& f = footprints != nullptr ? footprints[b] : own;
    if (f.count == 0 && !f.everywhere) continue;
    const int j0 = f.everywhere ? row_begin : std::max(row_begin, int(std::floor(f.y_min - 0.5f))),
              j1 = f.everywhere ? row_end - 1 : std::min(row_end - 1, int(std::ceil(f.y_max - 0.5f)));
    if (j0 > j1) continue;
    BeamFromEye seen;  // the beam's own part of every pixel's integral, once
    const bool integrable = seen.setup(beam, camera.eye);
    int batched = 0;
    auto flush = [&] {
      if (integrable && batched > 0) {
        seen.integrate(batch, batched, medium, s, result);
        for (int l = 0; l < batched; ++l) image[pixel[l]] += result[l];
      }
      batched = 0;
    };
    for (int j = j0; j <= j1; ++j) {
      int i0, i1;
      footprintRow(f, j, res, i0, i1);
      for (int i = i0; i <= i1; ++i) {
        const ViewRay& r = rays[std::size_t(j - row_begin) * std::size_t(res) + std::size_t(i)];
        if (!(r.t0 < r.t1)) continue;
        batch[batched] = &r, pixel[batched] = std::size_t(j) * std::size_t(res) + std::size_t(i);
        if (++batched == kFloatLanes) flush();
        ++evaluated;
      }
    }
    flush();
  }
  return evaluated;
}

void rayGridBeams(const RayGrid& grid, std::vector<WaveBeam>& out, glm::vec3* dropped, std::vector<LooseRay>* loose, bool ghosts) {
  const float tri_flux = 0.5f * grid.spacing * grid.spacing;
  glm::vec3 lost(0.0f);
  auto beamOf = [&](const ExitRay* const* r, const glm::vec3& flux, const GridTriangle& g) {
    WaveBeam b;
    for (int k = 0; k < 3; ++k) b.x[k] = r[k]->origin, b.w[k] = r[k]->direction;
    b.flux = flux;
    b.grid[0] = g.centroid[0];  // the triangle's centroid
    b.grid[1] = g.centroid[1];
    out.push_back(b);
  };
  // The grid's triangles (ray_grid_walk.h): beams kept, the others' paths as ghost beams or their
  // rays as loose photons.
  if (grid.m >= 2)
    forEachGridTriangle(0, std::uint32_t(grid.m - 1), 0, std::uint32_t(grid.m - 1), [&](const GridTriangle& g) {
      const ExitRay* r[3];
      for (int k = 0; k < 3; ++k) r[k] = &grid.at(int(g.i[k]), int(g.j[k]));
      const glm::vec3 flux = tri_flux * (r[0]->transmittance + r[1]->transmittance + r[2]->transmittance) / 3.0f;
      if (isBeam(r[0]->signature, r[1]->signature, r[2]->signature)) return beamOf(r, flux, g);
      // Not one beam (its rays left on different paths, or one never left). The rays of the path
      // through vertex `first` dropped: counted, and sent down loose.
      auto drop = [&](int first) {
        for (int k = 0; k < 3; ++k)
          if (r[k]->signature != 0 && r[k]->signature == r[first]->signature) {
            lost += r[k]->transmittance * (tri_flux / 3.0f);
            if (loose != nullptr) loose->push_back(LooseRay{r[k]->origin, r[k]->direction, r[k]->transmittance * (tri_flux / 3.0f)});
          }
      };
      if (!ghosts) {
        if (r[0]->signature != 0 || r[1]->signature != 0 || r[2]->signature != 0) lost += flux;
        if (loose != nullptr)
          for (int k = 0; k < 3; ++k)
            if (r[k]->signature != 0) loose->push_back(LooseRay{r[k]->origin, r[k]->direction, r[k]->transmittance * (tri_flux / 3.0f)});
        return;
      }
      forEachGhostBeam(
          grid, g,
          [&](int, const ExitRay* const* member, float share) {
            beamOf(member, share * tri_flux * (member[0]->transmittance + member[1]->transmittance + member[2]->transmittance) / 3.0f, g);
          },
          [&](int first, float) { drop(first); });
    });
  if (dropped != nullptr) *dropped = lost;
}

}  // namespace caustica
