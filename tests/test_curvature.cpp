// Curvature from normal rays ([000] §6) on surfaces with known curvature: the Dini surface
// of the paper, a torus and a sphere. Meshes are sampled parametric grids with vertex normals
// averaged from the face normals, as in the paper's test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "caustica/constants.h"
#include "caustica/live/curvature.h"

namespace caustica::live {
namespace {

using Surface = std::function<glm::dvec3(double, double)>;

// Exact H and K of a parametric surface from its fundamental forms (derivatives by central
// differences in double, step 1e-4: error ~1e-8), H with our sign (outward normal -> H > 0 on a
// sphere), the normal along x_u x x_v.
void exactCurvature(const Surface& f, double u, double v, double& H, double& K) {
  const double h = 1e-4;
  const glm::dvec3 fu = (f(u + h, v) - f(u - h, v)) / (2 * h), fv = (f(u, v + h) - f(u, v - h)) / (2 * h);
  const glm::dvec3 fuu = (f(u + h, v) - 2.0 * f(u, v) + f(u - h, v)) / (h * h);
  const glm::dvec3 fvv = (f(u, v + h) - 2.0 * f(u, v) + f(u, v - h)) / (h * h);
  const glm::dvec3 fuv = (f(u + h, v + h) - f(u + h, v - h) - f(u - h, v + h) + f(u - h, v - h)) / (4 * h * h);
  const glm::dvec3 n = glm::normalize(glm::cross(fu, fv));
  const double E = glm::dot(fu, fu), F = glm::dot(fu, fv), G = glm::dot(fv, fv);
  const double e = glm::dot(fuu, n), ff = glm::dot(fuv, n), g = glm::dot(fvv, n);
  K = (e * g - ff * ff) / (E * G - F * F);
  H = -(e * G - 2 * ff * F + g * E) / (2 * (E * G - F * F));
}

struct GridMesh {
  std::vector<glm::dvec3> p;
  std::vector<glm::uvec3> t;
  std::vector<glm::dvec2> uv;
  std::vector<bool> interior;
};

// nu x nv grid over [u0,u1] x [v0,v1], wound so that faces follow x_u x x_v.
GridMesh sample(const Surface& f, double u0, double u1, int nu, double v0, double v1, int nv) {
  GridMesh m;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = u0 + (u1 - u0) * i / (nu - 1), v = v0 + (v1 - v0) * j / (nv - 1);
      m.p.push_back(f(u, v));
      m.uv.emplace_back(u, v);
      m.interior.push_back(i > 1 && j > 1 && i < nu - 2 && j < nv - 2);
    }
  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i + 1 < nu; ++i) {
      const std::uint32_t a = j * nu + i, b = a + 1, c = a + nu, d = c + 1;
      m.t.emplace_back(a, b, d);
      m.t.emplace_back(a, d, c);
    }
  return m;
}

struct Errors {
  double H, K;  // mean absolute error over interior vertices, relative to the mean |exact|
};

// The normals: averaged from the faces (the paper's), or exact (to split the error between the
// normals and the stencil).
std::vector<glm::dvec3> exactNormals(const Surface& f, const GridMesh& m);

Errors measure(const Surface& f, const GridMesh& m, bool exact_normals = false) {
  const auto c = normalRayCurvature(m.p, exact_normals ? exactNormals(f, m) : averagedFaceNormals(m.p, m.t), m.t);
  double eh = 0, ek = 0, sh = 0, sk = 0;
  int n = 0;
  for (std::size_t k = 0; k < m.p.size(); ++k) {
    if (!m.interior[k]) continue;
    EXPECT_TRUE(c[k].valid);
    double H, K;
    exactCurvature(f, m.uv[k].x, m.uv[k].y, H, K);
    eh += std::fabs(c[k].H - H), ek += std::fabs(c[k].K - K), sh += std::fabs(H), sk += std::fabs(K);
    ++n;
  }
  return {eh / sh, ek / sk};
}

std::vector<glm::dvec3> exactNormals(const Surface& f, const GridMesh& m) {
  std::vector<glm::dvec3> n;
  const double h = 1e-5;
  for (const glm::dvec2& uv : m.uv)
    n.push_back(glm::normalize(glm::cross(f(uv.x + h, uv.y) - f(uv.x - h, uv.y), f(uv.x, uv.y + h) - f(uv.x, uv.y - h))));
  return n;
}

// The paper's own resolution, 32 x 32 over the same domain (its Figure 8): the one-ring's triplets
// summed (A, B, C over the ring, normalRayCurvature) with face-averaged normals. Measured H 2.29 %,
// K 2.88 %; fed the exact normals 2.57 % and 3.01 %: at this step the averaged normals are not
// what bounds the error, the stencil is (the one-ring spans 0.4 rad of u). Bounds: issue 15's
// goal, H 6 % and K 3 % (the computation is deterministic: no noise to allow for).
TEST(Curvature, DiniAtThePapersResolution) {
  const Surface dini = [](double u, double v) {
    return glm::dvec3(std::cos(u) * std::sin(v), std::sin(u) * std::sin(v), std::cos(v) + std::log(std::tan(v / 2)) + 0.2 * u);
  };
  const GridMesh m = sample(dini, 0.0, 4 * kPi, 32, 0.2, 1.5, 32);
  const Errors averaged = measure(dini, m), exact = measure(dini, m, true);
  std::printf("Dini 32 x 32: H %.4f, K %.4f (face-averaged normals); H %.4f, K %.4f (exact normals)\n", averaged.H, averaged.K,
              exact.H, exact.K);
  EXPECT_LT(averaged.H, 0.06);
  EXPECT_LT(averaged.K, 0.03);
}

TEST(Curvature, DiniSurface) {
  // Paper 000 Figure 8: x = cos u sin v, y = sin u sin v, z = cos v + ln tan(v/2) + 0.2 u,
  // u in [0, 4 pi], v in [0.2, 1.5]. Its Gaussian curvature is -1/(1 + 0.2^2) everywhere.
  const Surface dini = [](double u, double v) {
    return glm::dvec3(std::cos(u) * std::sin(v), std::sin(u) * std::sin(v), std::cos(v) + std::log(std::tan(v / 2)) + 0.2 * u);
  };
  double H, K;
  exactCurvature(dini, 1.0, 0.8, H, K);
  EXPECT_NEAR(K, -1.0 / 1.04, 1e-5);  // the exact-curvature helper itself
  for (int nu : {128, 256}) {
    const GridMesh m = sample(dini, 0.0, 4 * kPi, nu, 0.2, 1.5, nu / 4);
    const Errors e = measure(dini, m);
    std::printf("Dini %d x %d: mean relative error H %.4f, K %.4f\n", nu, nu / 4, e.H, e.K);
    // Measured 128 x 32: H 0.38 %, K 0.20 %; 256 x 64: H 0.12 %, K 0.05 % (about second
    // order in the grid step). Bounds 1 % and 0.3 %.
    EXPECT_LT(e.H, nu == 128 ? 0.01 : 0.003);
    EXPECT_LT(e.K, nu == 128 ? 0.01 : 0.003);
  }
}

TEST(Curvature, TorusAndSphere) {
  const double R = 2.0, r = 0.5, S = 3.0;
  const Surface torus = [&](double u, double v) {  // u around the tube, v around the axis: x_u x x_v points in
    return glm::dvec3((R + r * std::cos(u)) * std::cos(v), (R + r * std::cos(u)) * std::sin(v), r * std::sin(u));
  };
  const Surface sphere = [&](double u, double v) {  // v polar from 0.3 to pi-0.3 (no poles), u azimuth
    return S * glm::dvec3(std::sin(v) * std::cos(u), std::sin(v) * std::sin(u), std::cos(v));
  };
  const Errors et = measure(torus, sample(torus, 0.0, 2 * kPi, 96, 0.0, 2 * kPi, 192));
  const GridMesh sm = sample(sphere, 0.0, 2 * kPi, 192, 0.3, kPi - 0.3, 96);
  const auto sc = normalRayCurvature(sm.p, averagedFaceNormals(sm.p, sm.t), sm.t);
  double H, K;
  exactCurvature(torus, 0.0, 0.0, H, K);
  EXPECT_NEAR(H, -(R + 2 * r) / (2 * r * (R + r)), 1e-5);  // outer equator; inward normal flips H
  exactCurvature(sphere, 1.0, 1.0, H, K);
  EXPECT_NEAR(H, -1.0 / S, 1e-5);  // x_u x x_v points inwards on this parametrisation
  const Errors es = measure(sphere, sm);
  std::printf("torus 96 x 192: H %.4f, K %.4f; sphere 192 x 96: H %.4f, K %.4f\n", et.H, et.K, es.H, es.K);
  // Measured: torus H 0.05 %, K 0.06 %; sphere below 0.005 % (normal rays of a sphere meet
  // exactly at its centre). Bounds 0.3 % and 0.05 %.
  EXPECT_LT(et.H, 0.003);
  EXPECT_LT(et.K, 0.003);
  EXPECT_LT(es.H, 5e-4);
  EXPECT_LT(es.K, 5e-4);
  // With the normal flipped outwards the sphere gives H = 1/R, K = 1/R^2 (docs/DESIGN.md).
  std::vector<glm::uvec3> flipped = sm.t;
  for (auto& t : flipped) std::swap(t.y, t.z);
  const auto out = normalRayCurvature(sm.p, averagedFaceNormals(sm.p, flipped), flipped);
  const std::size_t mid = sm.p.size() / 2 + 50;
  EXPECT_NEAR(out[mid].H, 1.0 / S, 2e-3 / S);
  EXPECT_NEAR(out[mid].K, 1.0 / (S * S), 4e-3 / (S * S));
}

TEST(Curvature, CommandKeepsTheObjVertexOrder) {
  // An OBJ sphere written with its vertices shuffled: the output follows the `v` lines.
  const double S = 2.0;
  const Surface sphere = [&](double u, double v) {
    return S * glm::dvec3(std::sin(v) * std::cos(u), std::sin(v) * std::sin(u), std::cos(v));
  };
  GridMesh m = sample(sphere, 0.0, 2 * kPi, 64, 0.4, kPi - 0.4, 32);
  const std::string obj = "/tmp/caustica_curv_" + std::to_string(::getpid()) + ".obj", out = obj + ".txt";
  {
    std::ofstream f(obj);
    const std::size_t n = m.p.size();
    std::vector<std::size_t> perm(n);  // file position of vertex k: a fixed shuffle
    for (std::size_t k = 0; k < n; ++k) perm[k] = (k * 7919) % n;
    std::vector<glm::dvec3> file(n);
    for (std::size_t k = 0; k < n; ++k) file[perm[k]] = m.p[k];
    for (const glm::dvec3& p : file) f << "v " << p.x << " " << p.y << " " << p.z << "\n";
    for (const glm::uvec3& t : m.t) f << "f " << perm[t.x] + 1 << " " << perm[t.z] + 1 << " " << perm[t.y] + 1 << "\n";
  }
  ASSERT_EQ(std::system((std::string(CAUSTICA_CLI) + " curvature " + obj + " -o " + out).c_str()), 0);
  std::ifstream in(out);
  std::size_t lines = 0, checked = 0;
  std::string h, k;
  while (in >> h >> k) {
    ++lines;
    const std::size_t vertex = [&] {  // inverse of the shuffle
      for (std::size_t q = 0; q < m.p.size(); ++q)
        if ((q * 7919) % m.p.size() == lines - 1) return q;
      return std::size_t(0);
    }();
    if (!m.interior[vertex]) continue;
    EXPECT_NEAR(std::stod(h), 1.0 / S, 0.02 / S) << "line " << lines;
    EXPECT_NEAR(std::stod(k), 1.0 / (S * S), 0.04 / (S * S)) << "line " << lines;
    ++checked;
  }
  EXPECT_EQ(lines, m.p.size());
  EXPECT_GT(checked, 1000u);
  std::remove(obj.c_str());
  std::remove(out.c_str());
}

}  // namespace
}  // namespace caustica::live
