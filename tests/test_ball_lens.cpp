// The analytic glass sphere (R = 1, IOR 1.5, fresnel off) against the closed-form ball lens.
//
// Beyond the paraxial focus f = nR/(2(n-1)) = 1.5 the on-axis irradiance is exactly
// 1/(1 - d/f)^2. A baked cell, however, averages the irradiance over its volume, and near the
// focus the exact profile falls off steeply away from the axis (spherical aberration: at d = 2,
// E(rho = 0.0625)/E(0) = 0.84). So the test compares the baked trilinear value with the same
// trilinear interpolation of exact cell averages (the zone sum of support/ball_lens.h), which
// leaves only Monte-Carlo noise, and also states the raw deviation from the paraxial value.
#include <gtest/gtest.h>

#include <cstdio>

#include "caustica/geodesic_sphere.h"
#include "support/ball_lens.h"
#include "support/bake_fixture.h"

namespace caustica::testing {
namespace {

constexpr double kR = 1.0, kIor = 1.5;

TEST(BallLens, ZoneSumMatchesParaxialOnAxis) {
  // Two independent derivations of the same optics agree as rho -> 0 beyond the focus.
  for (double d : {1.8, 2.0, 2.5, 3.0}) {
    EXPECT_NEAR(ballLensExactE(1e-4, d, kR, kIor) / ballLensAxialE(d, kR, kIor), 1.0, 1e-4) << "d = " << d;
  }
}

// Cell-centred trilinear weights of point p in an n^3 grid of half-width w around the origin.
template <class CellValue>
double trilinear(const glm::dvec3& p, int n, double w, CellValue&& value) {
  const double cell = 2.0 * w / n;
  const glm::dvec3 g = (p + w) / cell - 0.5;
  const glm::ivec3 i0 = glm::ivec3(glm::floor(g));
  const glm::dvec3 f = g - glm::dvec3(i0);
  double v = 0;
  for (int k = 0; k < 8; ++k) {
    const glm::ivec3 o(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const double wt = (o.x ? f.x : 1 - f.x) * (o.y ? f.y : 1 - f.y) * (o.z ? f.z : 1 - f.z);
    v += wt * value(i0 + o);
  }
  return v;
}

TEST(BallLens, GridAlongAxisMatchesClosedForm) {
  const int n = 96;
  const double w = 3.0;
  const FirstSample baked = bakeFirstSample(glassSphereScene(float(kIor), n, float(w)), 1000000);
  const std::vector<format::Cell>& cells = baked.cells;
  const glm::dvec3 L = baked.light;
  const double cell = 2.0 * w / n;

  // Exact average over one cell of E on surfaces facing the centre (3^3 Gauss-Legendre points).
  auto exactCellAverage = [&](const glm::ivec3& c) {
    const double gl[3] = {-0.7745966692414834, 0.0, 0.7745966692414834}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
    double sum = 0;
    for (int a = 0; a < 27; ++a) {
      const glm::dvec3 q = glm::dvec3(c) + 0.5 + 0.5 * glm::dvec3(gl[a % 3], gl[(a / 3) % 3], gl[a / 9]);
      const glm::dvec3 p = q * cell - w;
      const double d = -glm::dot(p, L);
      const double rho = glm::length(p + d * L);
      sum += gw[a % 3] * gw[(a / 3) % 3] * gw[a / 9] / 8.0 * ballLensExactE(rho, d, kR, kIor);
    }
    return sum;
  };

  for (double d : {2.0, 2.2, 2.4, 2.6, 2.8}) {
    const glm::dvec3 p = -d * L;
    const double baked = trilinear(p, n, w, [&](const glm::ivec3& i) {
      return double(cells[(std::size_t(i.z) * n + i.y) * n + i.x].rgb[0]);
    });
    const double expected = trilinear(p, n, w, exactCellAverage);
    const double paraxial = ballLensAxialE(d, kR, kIor);
    std::printf("d = %.1f  baked %.4f  exact cell average %.4f (ratio %.4f)  paraxial %.4f (ratio %.4f)\n", d,
                baked, expected, baked / expected, paraxial, baked / paraxial);
    // Tolerance 0.75 %: the Monte-Carlo noise of 1e6 photons. Near the axis a cell collects
    // about 1e4 photon tracks, so independent photons would give ~1 % per cell and ~0.5 % for
    // the trilinear blend of 8 cells; the stratified (Hammersley) photons measure 0.04-0.15 %.
    // A 1 % bias in the estimator fails it. The cosine to the cell's fixed normal differs from
    // the plane's by < 1e-3 here.
    EXPECT_NEAR(baked / expected, 1.0, 0.0075) << "d = " << d;
    // Far enough from the focus the cells' averaging bias is small and the paraxial closed form
    // itself holds: within 2.5 % at d >= 2.6 (exact bias 1.7 % at 2.6, 1.1 % at 2.8, plus noise).
    if (d >= 2.6) {
      EXPECT_NEAR(baked / paraxial, 1.0, 0.025) << "d = " << d;
    }
  }
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

// The shell estimator: the vertex of each shell on the axis holds the hat-weighted average of
// the irradiance over its triangles (the barycentric deposit weights, divided by the dual area).
// The exact expectation integrates the zone-sum irradiance against the same hat function over
// the gnomonic parametrisation of each triangle (dOmega = h dA_plane / |P|^3).
TEST(BallLens, ShellsAlongAxisMatchClosedForm) {
  SceneDesc scene = glassSphereScene(float(kIor));
  scene.bake.volume.type = format::VolumeType::Shells;
  scene.bake.volume.shells = 17;  // radii 0.25 * 12^(i/16): 1.87 ... 3.0 from i = 13 on, beyond the focus
  scene.bake.volume.level = 5;
  const FirstSample baked = bakeFirstSample(scene, 1000000);
  const std::vector<format::Cell>& cells = baked.cells;
  const glm::dvec3 L = baked.light;

  const GeodesicSphere sphere(5);
  const std::vector<double> dual = sphere.dualAreas();
  // The antipode of an icosahedron vertex is a vertex: the one on the axis behind the ball.
  std::uint32_t axis_vertex = 0;
  for (std::uint32_t v = 0; v < sphere.vertices().size(); ++v)
    if (glm::dot(glm::dvec3(sphere.vertices()[v]), -L) > glm::dot(glm::dvec3(sphere.vertices()[axis_vertex]), -L))
      axis_vertex = v;
  ASSERT_GT(glm::dot(glm::dvec3(sphere.vertices()[axis_vertex]), -L), 1.0 - 1e-6);

  for (std::size_t s = 0; s < baked.radii.size(); ++s) {
    const double r = baked.radii[s];
    if (r < 1.8) continue;  // before the focus the axis is a line caustic: no finite closed form
    double integral = 0.0;  // of hat * E over the unit-sphere solid angle
    for (const auto& f : sphere.faces()) {
      int corner = -1;
      for (int k = 0; k < 3; ++k)
        if (f[k] == axis_vertex) corner = k;
      if (corner < 0) continue;
      const glm::dvec3 a(sphere.vertices()[f[corner]]), b(sphere.vertices()[f[(corner + 1) % 3]]),
          c(sphere.vertices()[f[(corner + 2) % 3]]);
      const glm::dvec3 nrm = glm::cross(b - a, c - a);
      const double area_plane = 0.5 * glm::length(nrm);
      const double h = glm::dot(a, glm::normalize(nrm));
      const int m = 12;  // m^2 sub-triangles, midpoint rule
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m - i; ++j)
          for (int up = 0; up < (j < m - i - 1 ? 2 : 1); ++up) {
            const double bi = up ? (i + 2.0 / 3.0) / m : (i + 1.0 / 3.0) / m;
            const double bj = up ? (j + 2.0 / 3.0) / m : (j + 1.0 / 3.0) / m;
            const double alpha = 1.0 - bi - bj;  // weight of the axis vertex
            const glm::dvec3 P = alpha * a + bi * b + bj * c;
            const double len = glm::length(P);
            const glm::dvec3 q = r * P / len;
            const double d = -glm::dot(q, L);
            const double rho = glm::length(q + d * L);
            integral += alpha * ballLensExactE(rho, d, kR, kIor, 200) * h / (len * len * len) * area_plane / (m * m);
          }
    }
    const double expected = integral / dual[axis_vertex];
    const double baked = cells[s * sphere.vertices().size() + axis_vertex].rgb[0];
    const double paraxial = ballLensAxialE(r, kR, kIor);
    std::printf("shell r = %.3f  baked %.4f  exact hat average %.4f (ratio %.4f)  paraxial %.4f (ratio %.4f)\n", r,
                baked, expected, baked / expected, paraxial, baked / paraxial);
    // Tolerance 0.75 %: one vertex collects ~1.4e4 photons here (dual area 4.9e-3 r^2 at
    // E/E0 ~ 9 down to 1), so independent photons would give 0.8-1.5 %; the stratified photons
    // measure 0.04-0.11 %. The hat integral's quadrature error is < 1e-3 and the obliquity of
    // the rays to the sphere (< 1e-3) is neglected. A wrong dual-area normalisation or
    // barycentric weight fails by > 5 %.
    EXPECT_NEAR(baked / expected, 1.0, 0.0075) << "r = " << r;
  }
}

}  // namespace
}  // namespace caustica::testing
