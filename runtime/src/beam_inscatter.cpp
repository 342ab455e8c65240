// In-scattering of caustic beams along view rays (beam_inscatter.h states the method).
#include "caustica/beam_inscatter.h"

#include "caustica/ray_grid_ghosts.h"

#include "caustica/ray_grid_walk.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "caustica/basis.h"
#include "caustica/ray_sphere.h"

namespace caustica {
namespace {

// q(t) = c0 + c1 t + c2 t^2.
struct Quadratic {
  double c0 = 0, c1 = 0, c2 = 0;
  [[nodiscard]] double at(double t) const { return (c2 * t + c1) * t + c0; }
};

// A 2D point moving linearly with t: p + t q.
struct Linear2 {
  glm::dvec2 p{0.0}, q{0.0};
};
double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }
Linear2 minus(const Linear2& a, const Linear2& b) { return {a.p - b.p, a.q - b.q}; }
// cross(a(t), b(t)): the product of two linear vectors, a quadratic.
Quadratic cross2(const Linear2& a, const Linear2& b) {
  return {cross2(a.p, b.p), cross2(a.p, b.q) + cross2(a.q, b.p), cross2(a.q, b.q)};
}

// Whether q's t^2 term is negligible over an interval of length `span` near t (relative 1e-12).
bool nearlyLinear(const Quadratic& q, double span, double t) {
  const double w = span + std::fabs(t);
  return std::fabs(q.c2) * w * w <= 1e-12 * (std::fabs(q.c1) * w + std::fabs(q.c0));
}

// The breakpoints of a view ray's interval: its two ends and at most eight roots.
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

// inverseIntegral(q, u[p], u[p + 1]) for each part p < parts of one interval (at most
// kMaxPieces), each the same value: the roots found once, and the antiderivative at a breakpoint
// two parts share evaluated once where neither part's floor applies there (so both would compute
// it alike).
constexpr int kMaxPieces = 16;
void inverseIntegralPieces(const Quadratic& q, const double* u, int parts, double* out) {
  const double disc = q.c1 * q.c1 - 4.0 * q.c2 * q.c0;
  double k = 0.0, r1 = 0.0, r2 = 0.0;
  bool simple = false;  // two distinct real roots
  if (disc < 0.0) {
    k = std::sqrt(-disc);
  } else {
    const double h = -0.5 * (q.c1 + std::copysign(std::sqrt(disc), q.c1));
    r1 = h / q.c2, r2 = h != 0.0 ? q.c0 / h : r1;
    simple = !(std::fabs(r1 - r2) <= 1e-9 * (1.0 + std::fabs(r1)));
  }
  double floor_t[kMaxPieces];
  bool general[kMaxPieces];  // the part takes the quadratic's branch of inverseIntegral()
  for (int p = 0; p < parts; ++p) {
    floor_t[p] = 1e-9 * (1.0 + std::fabs(u[p]) + std::fabs(u[p + 1]));
    general[p] = !nearlyLinear(q, u[p + 1] - u[p], u[p]) && (disc < 0.0 || simple);
  }
  // The antiderivative at breakpoint b for part p (its floor).
  auto prim = [&](int b, int p) {
    if (disc < 0.0) return std::atan((2.0 * q.c2 * u[b] + q.c1) / k);
    auto flog = [&](double x) { return std::log(std::max(std::fabs(x), floor_t[p])); };
    return (flog(u[b] - r1) - flog(u[b] - r2)) / (q.c2 * (r1 - r2));
  };
  double shared = 0.0;  // the antiderivative at u[p], when part p - 1 left it for part p
  bool have_shared = false;
  for (int p = 0; p < parts; ++p) {
    if (!general[p]) {
      out[p] = inverseIntegral(q, u[p], u[p + 1]);
      have_shared = false;
      continue;
    }
    const double at0 = have_shared ? shared : prim(p, p);
    const double at1 = prim(p + 1, p);
    out[p] = disc < 0.0 ? std::fabs(2.0 / k * (at1 - at0)) : std::fabs(at1 - at0);
    // Part p + 1 may reuse at1 where no floor touches it: for the atan form always, else where
    // u[p + 1] is farther from both roots than either part's floor.
    have_shared = p + 1 < parts && general[p + 1] &&
                  (disc < 0.0 || std::min(std::fabs(u[p + 1] - r1), std::fabs(u[p + 1] - r2)) > std::max(floor_t[p], floor_t[p + 1]));
    shared = at1;
  }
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
  const double want = std::ceil(2.0 * c_max * span / kPartExponent);
  return want >= double(most) ? most : std::max(1, int(want));
}

// One beam seen from one eye: what beamInscatter() computes once per beam, not per view ray
// (inscatterBeamsImage() integrates a beam along every pixel ray of its footprint from the same
// eye). Each value is the one the integral would compute itself, in the same order: the images
// keep their bits.
class BeamFromEye {
 public:
  // False for a beam whose rays diverge by more than ~84 degrees: no beam.
  bool setup(const WaveBeam& beam, const glm::vec3& o) noexcept {
    // 1. The frame of ray 0: origin S, z along d; the plane basis (e1, e2).
    S_ = glm::dvec3(beam.x[0]), d_ = glm::normalize(glm::dvec3(beam.w[0]));
    orthonormalBasis(d_, e1_, e2_);
    glm::dvec3 mean_w(0.0);
    mean_x_ = glm::dvec3(0.0);
    lambda_min_ = 0.0;
    for (int k = 0; k < 3; ++k) {
      cos_k_[k] = glm::dot(glm::dvec3(beam.w[k]), d_);
      if (!(cos_k_[k] > 0.1)) return false;
      lambda_min_ = std::max(lambda_min_, glm::dot(glm::dvec3(beam.x[k]) - S_, d_));
      mean_w += glm::dvec3(beam.w[k]);
      mean_x_ += glm::dvec3(beam.x[k]) / 3.0;
    }
    mean_w_ = glm::normalize(mean_w);
    const double cos_mean = glm::dot(mean_w_, d_);
    // 2. What of the view ray o + t v does not depend on v: lambda(t) = l0 + l1 t, the view
    //    point's and the corners' constant parts (corner k at mu_k = (lambda - (x_k - S) . d) / (w_k . d)).
    od_ = glm::dvec3(o);
    l0_ = glm::dot(od_ - S_, d_);
    x_p_ = glm::dvec2(glm::dot(od_ - S_, e1_), glm::dot(od_ - S_, e2_));
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 xk = glm::dvec3(beam.x[k]) - S_;
      w_[k] = glm::dvec3(beam.w[k]);
      const double m0 = (l0_ - glm::dot(xk, d_)) / cos_k_[k];
      const glm::dvec3 p = xk + m0 * w_[k];
      corner_p_[k] = glm::dvec2(glm::dot(p, e1_), glm::dot(p, e2_));
    }
    flux2_ = 2.0f * beam.flux / float(cos_mean);  // Phi / (|a| / 2 cos) = flux2 / |a|
    a_exit_ = std::fabs(glm::dot(glm::cross(glm::dvec3(beam.x[1] - beam.x[0]), glm::dvec3(beam.x[2] - beam.x[0])), d_));
    return true;
  }

  // L / E0 along o + t v, t in [t0, t1] (beamInscatter()).
  [[nodiscard]] glm::vec3 integrate(const glm::vec3& v, float t0, float t1, float medium_start, const Medium& medium,
                                    const BeamInscatterSettings& s) const noexcept {
    if (!(t0 < t1)) return glm::vec3(0.0f);
    // 2. Along the view ray: the view point and the corners in the plane's 2D coordinates, each
    //    linear in t.
    const glm::dvec3 vd(v);
    const double l1 = glm::dot(vd, d_);
    const Linear2 x{x_p_, glm::dvec2(glm::dot(vd, e1_), glm::dot(vd, e2_))};
    Linear2 corner[3];
    for (int k = 0; k < 3; ++k) {
      // mu_k(t) = (l0 + l1 t - xk . d) / cos_k
      const double m1 = l1 / cos_k_[k];
      const glm::dvec3 q = m1 * w_[k];
      corner[k] = Linear2{corner_p_[k], glm::dvec2(glm::dot(q, e1_), glm::dot(q, e2_))};
    }
    Quadratic edge[3];
    for (int k = 0; k < 3; ++k) edge[k] = cross2(minus(corner[(k + 1) % 3], corner[k]), minus(x, corner[k]));
    const Quadratic area2 = cross2(minus(corner[1], corner[0]), minus(corner[2], corner[0]));  // a(lambda(t))

    // 3. The view ray past the three exit planes: lambda(t) >= lambda_min.
    double lo = double(t0), hi = double(t1);
    if (l1 > 0.0) lo = std::max(lo, (lambda_min_ - l0_) / l1);
    else if (l1 < 0.0) hi = std::min(hi, (lambda_min_ - l0_) / l1);
    else if (l0_ < lambda_min_) return glm::vec3(0.0f);
    if (!(lo < hi)) return glm::vec3(0.0f);

    // 4. The breakpoints: every root of the edge functions and of a; inside between two of them
    //    where the three edge functions share a's sign.
    Cuts cuts;
    cuts.t[cuts.n++] = lo, cuts.t[cuts.n++] = hi;
    for (const Quadratic& q : edge) rootsInside(q, lo, hi, cuts);
    rootsInside(area2, lo, hi, cuts);
    std::sort(cuts.t, cuts.t + cuts.n);

    const glm::vec3 ce = medium.extinction();
    const double c_max = double(std::max({ce.x, ce.y, ce.z}));
    const float phase = henyeyGreenstein(float(glm::dot(mean_w_, -vd)), medium.g);
    const glm::vec3 scatter = medium.scattering * phase;
    auto transmittance = [&](double t) {
      const glm::dvec3 p = od_ + t * vd;
      const double back = std::max(0.0, glm::dot(p - mean_x_, mean_w_));  // the light's path since the beam left
      const float light = medium.region.lengthInside(glm::vec3(p - back * mean_w_), glm::vec3(p));
      return attenuation(medium, float(t - double(medium_start)) + light);
    };
    glm::vec3 sum(0.0f);
    // Roundoff: roots of an edge function and of a that coincide (where the triangle degenerates)
    // leave slivers whose signs are noise; slivers and triangles degenerate to 1e-6 of the beam's
    // exit area are skipped (the beam's light crossed there exactly is a set of measure zero).
    for (int c = 0; c + 1 < cuts.n; ++c) {
      const double s0 = cuts.t[c], s1 = cuts.t[c + 1];
      if (!(s1 - s0 > 1e-7 * (1.0 + std::fabs(s0)))) continue;
      const double mid = 0.5 * (s0 + s1), a = area2.at(mid);
      if (!(std::fabs(a) > 1e-6 * a_exit_)) continue;
      bool inside = true;
      for (const Quadratic& q : edge) inside = inside && q.at(mid) * a >= 0.0;
      if (!inside) continue;
      if (s.integral == BeamIntegral::OneSample) {
        // Eq. 5: the interval's length times the integrand at its middle.
        sum += float((s1 - s0) / std::fabs(a)) * flux2_ * scatter * transmittance(mid);
        continue;
      }
      // Eq. 4: 1/|a| exactly over each part, T at the part's middle, in as many parts as T needs.
      const int parts = integralParts(s1 - s0, c_max, s.pieces);
      for (int first = 0; first < parts; first += kMaxPieces) {  // (kMaxPieces parts at a time)
        const int n = std::min(kMaxPieces, parts - first);
        double u[kMaxPieces + 1], part[kMaxPieces];
        for (int p = 0; p <= n; ++p) u[p] = s0 + (s1 - s0) * (first + p) / parts;
        inverseIntegralPieces(area2, u, n, part);
        for (int p = 0; p < n; ++p) sum += float(part[p]) * flux2_ * scatter * transmittance(0.5 * (u[p] + u[p + 1]));
      }
    }
    return sum;
  }

 private:
  glm::dvec3 S_, d_, e1_, e2_, mean_w_, mean_x_, od_;
  glm::dvec3 w_[3];
  glm::dvec2 x_p_, corner_p_[3];
  double cos_k_[3], lambda_min_, l0_, a_exit_;
  glm::vec3 flux2_;
};

}  // namespace

glm::vec3 beamInscatter(const WaveBeam& beam, const glm::vec3& o, const glm::vec3& v, float t0, float t1, float medium_start,
                        const Medium& medium, const BeamInscatterSettings& s) noexcept {
  if (!(t0 < t1)) return glm::vec3(0.0f);
  BeamFromEye b;
  return b.setup(beam, o) ? b.integrate(v, t0, t1, medium_start, medium, s) : glm::vec3(0.0f);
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
  // 1. Per pixel of the rows: its ray, clipped to the medium (from m0) and to the reach ([a, b]).
  struct PixelRay {
    glm::vec3 v;
    float a, b, m0;
  };
  std::vector<PixelRay> rays;
  try {
    rays.resize(std::size_t(row_end - row_begin) * std::size_t(res));
  } catch (...) {
    return 0;
  }
  for (int j = row_begin; j < row_end; ++j)
    for (int i = 0; i < res; ++i) {
      PixelRay& r = rays[std::size_t(j - row_begin) * std::size_t(res) + std::size_t(i)];
      r.v = camera.direction(float(i) + 0.5f, float(j) + 0.5f);
      float m0 = 0.0f, m1 = INFINITY, v0, v1;
      r.a = 0.0f, r.b = -1.0f, r.m0 = 0.0f;
      if (!medium.region.clip(camera.eye, r.v, m0, m1) || !raySphereInterval(camera.eye, r.v, s.centre, s.reach, v0, v1)) continue;
      r.a = std::max(m0, v0), r.b = std::min(m1, v1), r.m0 = m0;
      if (depth != nullptr) r.b = std::min(r.b, depth[std::size_t(j) * std::size_t(res) + std::size_t(i)]);
    }
  // 2. Per beam, the pixels of its footprint's rows.
  std::size_t evaluated = 0;
  for (std::size_t b = 0; b < count; ++b) {
    const WaveBeam& beam = beams[b];
    const BeamFootprint f = footprints != nullptr ? footprints[b] : beamFootprint(beam, camera, s.centre, s.reach);
    if (f.count == 0 && !f.everywhere) continue;
    BeamFromEye seen;  // the beam's own part of every pixel's integral, once
    const bool integrable = seen.setup(beam, camera.eye);
    const int j0 = f.everywhere ? row_begin : std::max(row_begin, int(std::floor(f.y_min - 0.5f))),
              j1 = f.everywhere ? row_end - 1 : std::min(row_end - 1, int(std::ceil(f.y_max - 0.5f)));
    for (int j = j0; j <= j1; ++j) {
      int i0, i1;
      footprintRow(f, j, res, i0, i1);
      for (int i = i0; i <= i1; ++i) {
        const PixelRay& r = rays[std::size_t(j - row_begin) * std::size_t(res) + std::size_t(i)];
        if (!(r.a < r.b)) continue;
        if (integrable) image[std::size_t(j) * std::size_t(res) + std::size_t(i)] += seen.integrate(r.v, r.a, r.b, r.m0, medium, s);
        ++evaluated;
      }
    }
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
