// Numerical stability under stress: the quadratic and the characteristic equation over a huge
// dynamic range in float against extended precision, degenerate ray bundles, hostile meshes,
// grazing and trapped light, lookups at the light-sample sphere's special directions, scene
// scales from 1e-3 to 1e4, and seeded property tests (pose invariance, exact symmetry). Every
// case also checks that no NaN or Inf comes out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "caustica/constants.h"
#include "caustica/baker/photon_path.h"
#include "caustica/baker/sampling.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/characteristic.h"
#include "caustica/live/cpu_tracer.h"
#include "caustica/live/vulkan_live.h"
#include "caustica/receiver_plane.h"
#include "support/vulkan.h"
#include "support/ball_lens.h"
#include "support/sphere_assets.h"

namespace caustica::testing {
namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// --- The quadratic -------------------------------------------------------------------------------

// Roots of A x^2 + B x + C in long double (64-bit mantissa), the reference for float.
struct LongRoots {
  int count = 0;
  long double r0 = 0, r1 = 0;
};
LongRoots referenceRoots(long double A, long double B, long double C) {
  LongRoots out;
  if (A == 0) {
    if (B != 0) out.count = 1, out.r0 = out.r1 = -C / B;
    return out;
  }
  const long double disc = B * B - 4 * A * C;
  if (disc < 0) return out;
  const long double q = -0.5L * (B + std::copysign(std::sqrt(disc), B));
  out.r0 = q / A, out.r1 = q != 0 ? C / q : out.r0;
  if (out.r0 > out.r1) std::swap(out.r0, out.r1);
  out.count = 2;
  return out;
}

TEST(Stability, QuadraticInFloatAgainstLongDoubleOverAHugeRange) {
  // Random roots r0, r1 with magnitudes 1e-6..1e6 and random signs, scaled by A = 10^(-20..20):
  // the coefficients span 1e-32..1e32 (float's range is 1e+-38). Each float root must meet the
  // forward-error bound of a backward-stable solver: |dr| <= k eps (|A| r^2 + |B r| + |C|) /
  // |2 A r + B| (the residual of rounding each coefficient, divided by the slope at the root),
  // k = 16 for the few roundings of normalising and of q.
  std::mt19937 rng(123);
  std::uniform_real_distribution<double> ex(-6.0, 6.0), ea(-20.0, 20.0), sign(-1.0, 1.0);
  const double eps = std::numeric_limits<float>::epsilon();
  double worst = 0.0;
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const double r0 = std::copysign(std::pow(10.0, ex(rng)), sign(rng)), r1 = std::copysign(std::pow(10.0, ex(rng)), sign(rng));
    const double a = std::copysign(std::pow(10.0, ea(rng)), sign(rng));
    const float A = float(a), B = float(-a * (r0 + r1)), C = float(a * r0 * r1);
    const QuadraticRoots<float> f = solveQuadratic(A, B, C);
    ASSERT_TRUE(std::isfinite(f.r0) && std::isfinite(f.r1)) << A << " " << B << " " << C;
    const LongRoots ref = referenceRoots(A, B, C);  // of the float coefficients: the solver's own problem
    if (ref.count != 2 || f.count != 2) continue;  // near-double roots may round either way
    for (int k = 0; k < 2; ++k) {
      const long double r = k ? ref.r1 : ref.r0, got = k ? f.r1 : f.r0;
      const long double slope = std::fabs(2 * (long double)A * r + B);
      const long double residual = std::fabs((long double)A) * r * r + std::fabs((long double)B * r) + std::fabs((long double)C);
      if (!(slope > 0)) continue;
      const long double err = std::fabs(got - r) / (eps * residual / slope);
      worst = std::max(worst, double(err));
      ++checked;
    }
  }
  std::printf("quadratic: worst float root error %.2f x eps (|A| r^2 + |B r| + |C|) / |2 A r + B| over %d roots\n", worst,
              checked);
  EXPECT_GT(checked, 300000);
  EXPECT_LT(worst, 16.0);
}

TEST(Stability, QuadraticEdgeCasesStayFinite) {
  const float tiny = std::numeric_limits<float>::denorm_min(), huge = std::numeric_limits<float>::max();
  for (float A : {0.0f, tiny, -tiny, 1e-30f, 1.0f, 1e30f, huge})
    for (float B : {0.0f, tiny, 1e-20f, -1.0f, 1e20f, -huge})
      for (float C : {0.0f, -tiny, 1.0f, -1e30f, huge}) {
        const QuadraticRoots<float> r = solveQuadratic(A, B, C);
        ASSERT_TRUE(r.count == 0 || (std::isfinite(r.r0) && std::isfinite(r.r1))) << A << " " << B << " " << C << ": " << r.r0 << " " << r.r1;
        if (r.count > 0) {  // each root is a root: the residual is small against the terms' size,
                            // allowing for a root below float's range rounding to 0 or a denormal
          for (double x : {double(r.r0), double(r.r1)}) {
            const double res = (double(A) * x + B) * x + C, size = std::fabs(double(A) * x * x) + std::fabs(double(B) * x) + std::fabs(double(C));
            const double underflow = (std::fabs(double(B)) + 1.0) * double(tiny);
            if (std::isfinite(size) && size > 0) {
              EXPECT_LE(std::fabs(res), 1e-5 * size + underflow) << A << " " << B << " " << C;
            }
          }
        }
      }
  // NaN and Inf coefficients: no roots rather than NaN roots.
  EXPECT_EQ(solveQuadratic(std::nanf(""), 1.0f, 1.0f).count, 0);
  EXPECT_EQ(solveQuadratic(1.0f, INFINITY, 1.0f).count, 0);
}

// --- The characteristic equation -------------------------------------------------------------

// A triplet around a central ray at S with direction d whose two neighbours, spaced delta,
// converge to caustic depths f1 and f2 along their two axes (an astigmatic bundle), at scale L.
struct Triplet {
  glm::dvec3 S, d, S1, d1, S2, d2;
  double f1, f2;
};
Triplet randomTriplet(std::mt19937& rng, double L, double delta) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Triplet t;
  t.d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
  glm::dvec3 x, y;
  orthonormalBasis(t.d, x, y);
  t.S = L * glm::dvec3(u(rng), u(rng), u(rng));
  auto depth = [&] {  // |f| in [0.1, 10] L, either sign
    return std::copysign(L * std::pow(10.0, u(rng)), u(rng));
  };
  t.f1 = depth(), t.f2 = depth();
  t.S1 = t.S + delta * x, t.S2 = t.S + delta * y;
  t.d1 = glm::normalize(t.d - (delta / t.f1) * x);  // meets the central ray's line at depth f1
  t.d2 = glm::normalize(t.d - (delta / t.f2) * y);
  return t;
}

TEST(Stability, CharacteristicRootsInFloatAgainstDoubleAtEveryScale) {
  // Scene scales 1e-3 to 1e4 (metres), ray spacing L/256 (the live grid at M = 256), origins
  // within L of the object's centre (object space). The roots are the caustic depths: float's
  // error comes from u = p_x - p_z sigma with |p| ~ delta, relative ~ eps |S| / delta ~ 256 eps
  // in the offsets, and an ill-conditioned depth where two focal lines nearly meet.
  std::mt19937 rng(7);
  for (double L : {1e-3, 1.0, 1e4}) {
    double worst = 0.0, sum = 0.0;
    int n = 0;
    for (int i = 0; i < 20000; ++i) {
      const Triplet t = randomTriplet(rng, L, L / 256.0);
      if (std::fabs(t.f1 - t.f2) < 0.05 * std::max(std::fabs(t.f1), std::fabs(t.f2))) continue;  // near-umbilic: below
      const auto cd = tripletCharacteristic(t.S, t.d, t.S1, t.d1, t.S2, t.d2);
      const auto cf = tripletCharacteristic(glm::vec3(t.S), glm::vec3(t.d), glm::vec3(t.S1), glm::vec3(t.d1),
                                                  glm::vec3(t.S2), glm::vec3(t.d2));
      ASSERT_TRUE(std::isfinite(cf.A) && std::isfinite(cf.B) && std::isfinite(cf.C));
      const auto rd = solveQuadratic(cd.A, cd.B, cd.C);
      const auto rf = solveQuadratic(cf.A, cf.B, cf.C);
      ASSERT_EQ(rd.count, 2);
      ASSERT_EQ(rf.count, 2);
      // The double roots are the constructed depths (to ~1e-4 relative: the neighbours' own
      // offsets along d shift them by delta^2 / f).
      EXPECT_NEAR(rd.r0, std::min(t.f1, t.f2), 1e-3 * L + 1e-3 * std::fabs(rd.r0));
      for (int k = 0; k < 2; ++k) {
        const double a = k ? rd.r1 : rd.r0, b = k ? rf.r1 : rf.r0;
        const double e = std::fabs(b - a) / std::max(std::fabs(a), L);
        worst = std::max(worst, e), sum += e, ++n;
      }
    }
    std::printf("characteristic at scale %g: float roots against double, mean rel. error %.2e, worst %.2e (%d roots)\n", L,
                sum / n, worst, n);
    // Measured 1.3e-5 mean and 3.3e-4 worst at every scale: the error is relative to the scale,
    // not to the coordinates' size (before the solver took the units out, at 1e4 it lost the
    // far caustic: A / C ~ 1e-10 looked like A = 0). Bounds 1e-4 mean, 2e-3 worst; a lost
    // digit of scale would show as 1e3 times more.
    EXPECT_LT(sum / n, 1e-4);
    EXPECT_LT(worst, 2e-3);
  }
}

TEST(Stability, DegenerateBundles) {
  const glm::vec3 S(0.3f, -0.2f, 0.1f), d = glm::normalize(glm::vec3(0.1f, 0.2f, 1.0f));
  glm::vec3 x, y;
  orthonormalBasis(d, x, y);
  const float delta = 1e-3f;
  // Parallel rays: A = B = 0 but for the frame's rounding (~1e-8 in the directions), so no
  // caustic, or one at least 1e6 spacings away; a(lambda) = C = delta^2 everywhere.
  auto c = tripletCharacteristic(S, d, S + delta * x, d, S + delta * y, d);
  const auto parallel = solveQuadratic(c.A, c.B, c.C);
  EXPECT_TRUE(parallel.count == 0 || std::fmin(std::fabs(parallel.r0), std::fabs(parallel.r1)) > 1e6f * delta)
      << parallel.r0 << " " << parallel.r1;
  EXPECT_NEAR(c.area2(5.0f), delta * delta, 1e-3f * delta * delta);
  // Rays through one point (a perfect focus, an umbilic): a double root at the focus.
  const float f = 2.0f;
  const glm::vec3 P = S + f * d;
  c = tripletCharacteristic(S, d, S + delta * x, glm::normalize(P - (S + delta * x)), S + delta * y,
                                  glm::normalize(P - (S + delta * y)));
  auto r = solveQuadratic(c.A, c.B, c.C);
  ASSERT_EQ(r.count, 2);
  EXPECT_NEAR(r.r0, f, 1e-3f);
  EXPECT_NEAR(r.r1, f, 1e-3f);
  // Nearly parallel (focus 1e7 away): the far root leaves, the other stays, nothing blows up.
  c = tripletCharacteristic(S, d, S + delta * x, glm::normalize(d - 1e-10f * x), S + delta * y,
                                  glm::normalize(d - (delta / 3.0f) * y));
  r = solveQuadratic(c.A, c.B, c.C);
  ASSERT_GE(r.count, 1);
  EXPECT_TRUE(std::isfinite(r.r0) && std::isfinite(r.r1));
  EXPECT_NEAR(r.r0, 3.0f, 1e-2f);
  // A neighbour travelling backwards cannot form a triplet.
  EXPECT_FALSE(tripletCharacteristic(S, d, S + delta * x, -d, S + delta * y, d).valid);
}

// A hand-made ray grid: an M x M bundle over [-1, 1]^2 focusing to one point at depth f (f < 0:
// diverging from one), each ray with transmittance 1.
RayGrid focusingGrid(int m, float f) {
  RayGrid g;
  g.m = m;
  g.spacing = 2.0f / float(m);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const glm::vec3 o(-1.0f + (float(i) + 0.5f) * g.spacing, -1.0f + (float(j) + 0.5f) * g.spacing, 0.0f);
      const glm::vec3 dir = glm::normalize(glm::vec3(0, 0, -f) - o) * (f > 0 ? 1.0f : -1.0f);
      g.rays.push_back(ExitRay{o, f > 0 ? dir : glm::normalize(glm::vec3(o.x, o.y, -f)), glm::vec3(1.0f), 1u});
    }
  return g;
}

TEST(Stability, ReceiverOnTheCausticAndGrazingReceiversStayFinite) {
  // The rays travel along -z and focus 2 below the grid. Receivers: exactly through the focus
  // (a(lambda_R) = 0 for every triplet), just off it, and planes tilted until they graze the
  // rays (d . N -> 0).
  const RayGrid grid = focusingGrid(48, 2.0f);
  for (const float depth : {2.0f, 2.0f + 1e-6f, 1.0f, 3.0f}) {
    for (const float tilt_deg : {0.0f, 60.0f, 89.9f, 90.0f}) {
      const float t = glm::radians(tilt_deg);
      ReceiverPlane plane;
      ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0, 0, -depth), glm::vec3(0, std::sin(t), std::cos(t)), glm::vec3(1, 0, 0),
                                      1.5f, 32, plane));
      for (live::Splat splat : {live::Splat::Vertex, live::Splat::Flux}) {
        live::LiveSettings s;
        s.splat = splat;
        const std::vector<glm::vec3> img = live::splatRayGrid(grid, plane, s);
        double sum = 0.0;
        for (const glm::vec3& p : img) {
          ASSERT_TRUE(finite(p)) << "depth " << depth << " tilt " << tilt_deg;
          ASSERT_GE(p.x, 0.0f);
          sum += p.x;
        }
        // The flux splat conserves energy on any plane the bundle crosses before or after the
        // focus at small tilts: the plane's pixel area times the sum is the bundle's 4 (its
        // area), when the footprint fits (depth 1 and 3: half and the same size).
        const double px = double(plane.extent) * 2.0 / plane.res;
        if (splat == live::Splat::Flux && tilt_deg == 0.0f && (depth == 1.0f || depth == 3.0f)) {
          EXPECT_NEAR(sum * px * px, 4.0 * (48.0 - 1.0) * (48.0 - 1.0) / (48.0 * 48.0), 0.02) << depth;
        }
      }
    }
  }
}

// --- Tracing ---------------------------------------------------------------------------------------

std::string writeObj(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path) << text;
  return path;
}

// The OBJ lines of a cube [-1, 1]^3 + offset (two triangles a side), counter-clockwise from
// outside unless flipped; its vertices are numbered from base + 1.
std::string cubeObj(glm::vec3 offset = glm::vec3(0.0f), bool flip = false, int base = 0) {
  std::string s;
  char line[128];
  for (int i = 0; i < 8; ++i) {
    std::snprintf(line, sizeof line, "v %g %g %g\n", (i & 1 ? 1.0 : -1.0) + offset.x, (i & 2 ? 1.0 : -1.0) + offset.y,
                  (i & 4 ? 1.0 : -1.0) + offset.z);
    s += line;
  }
  const int quads[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (const auto& q : quads) {
    const int a = q[0] + base, b = (flip ? q[3] : q[1]) + base, c = q[2] + base, d = (flip ? q[1] : q[3]) + base;
    std::snprintf(line, sizeof line, "f %d %d %d\nf %d %d %d\n", a, b, c, a, c, d);
    s += line;
  }
  return s;
}

SceneDesc meshSceneAt(const std::string& path, float ior, std::uint32_t bounces) {
  SceneDesc s;
  s.caster.shape = CasterDesc::Shape::Mesh;
  s.caster.mesh_path = path;
  s.caster.material.ior = glm::vec3(ior);
  s.caster.transform.rotate_deg = glm::vec3(17, 29, 8);
  s.bake.light_level = 0;
  s.bake.photons = 20000;
  s.bake.max_bounces = bounces;
  s.bake.fresnel = true;
  s.bake.symmetry = "none";
  s.bake.volume.resolution = 16;
  return s;
}

TEST(Stability, HostileMeshesNeverPutNaNInAnAsset) {
  // Degenerate triangles (zero area, collinear, repeated vertices), a coincident duplicate
  // surface, inverted winding, a non-manifold fin and a second cube sharing an edge; and a
  // diamond-like IOR 2.4 whose total internal reflections chain up to 256 bounces.
  const std::string degenerate =
      cubeObj() + "v 0 0 0\nv 0 0 0\nv 1 1 1\nv 2 2 2\nf 9 10 11\nf 9 11 12\nf 1 1 2\nv 0.5 0.5 2\nf 13 13 13\n";
  struct Case {
    const char* name;
    std::string obj;
    float ior;
    std::uint32_t bounces;
  };
  // The same cube twice: every surface coincides with another.
  const std::string doubled = cubeObj() + cubeObj(glm::vec3(0.0f), false, 8);
  const Case cases[] = {
      {"degenerate", degenerate, 1.5f, 8},
      {"coincident", doubled, 1.5f, 8},
      {"inverted", cubeObj(glm::vec3(0.0f), true), 1.5f, 8},
      {"fin", cubeObj() + "v 0 3 0\nf 3 4 9\n", 1.5f, 8},  // a single triangle on an edge of the cube
      {"edge-sharing", cubeObj() + cubeObj(glm::vec3(2.0f, 2.0f, 0.0f), false, 8), 1.5f, 8},
      {"tir-chains", cubeObj(), 2.4f, 256},
  };
  for (const Case& c : cases) {
    const std::string path = writeObj(std::string("hostile_") + c.name + ".obj", c.obj);
    const SceneDesc scene = meshSceneAt(path, c.ior, c.bounces);
    BakeSummary summary;
    format::AssetFile asset = bakeToAsset(scene, BakeOptions{0, 0}, std::string("hostile_") + c.name + ".caustic", &summary);
    std::remove(path.c_str());
    const format::AssetView& v = asset.view();
    double total = 0.0;
    // The writer refuses a non-finite value (AssetWriter.RefusesNonFiniteValues), so that the bake
    // finished is the proof that no NaN or infinity reached a cell; what is left to check is that
    // no deposit went negative.
    for (std::size_t s = 0; s < v.sampleCount(); ++s)
      for (std::uint64_t i = 0; i < v.cellsPerSample(); ++i) {
        const format::Cell cell = v.cell(s, i);
        for (float x : cell.rgb) {
          ASSERT_GE(x, 0.0f) << c.name;
          total += x;
        }
      }
    EXPECT_GT(total, 0.0) << c.name << ": light must reach the volume";
    std::printf("%s: %llu paths, %llu stopped at %u bounces, %llu by roulette\n", c.name,
                (unsigned long long)summary.stats.photons, (unsigned long long)summary.stats.truncated, c.bounces,
                (unsigned long long)summary.stats.roulette);
  }
}

// A sink that checks every deposited segment.
// (The segment leaving the caster has length +inf: the volumes clip it.)
struct CheckingSink {
  int segments = 0;
  bool all_finite = true;
  void segment(const glm::vec3& o, const glm::vec3& d, float len, const glm::vec3& w) {
    ++segments;
    all_finite = all_finite && finite(o) && finite(d) && len > 0.0f && !std::isnan(len) && finite(w) &&
                 std::fabs(glm::length(d) - 1.0f) < 1e-4f;
  }
};

TEST(Stability, RaysGrazingTheSilhouetteStayFinite) {
  // Sphere: rays at impact parameters within 1e-7 of its radius meet the surface at grazing
  // incidence (cos theta ~ 3e-4). Cube: rays 1e-6 rad off each face's plane, aimed at its
  // centre. Snell's law, Fresnel and total internal reflection there must not produce NaN.
  for (const char* shape : {"sphere", "mesh"}) {
    const bool mesh = std::string(shape) == "mesh";
    const std::string path = writeObj("graze_cube.obj", cubeObj());
    SceneDesc scene = mesh ? meshSceneAt(path, 1.5f, 16) : glassSphereScene();
    scene.bake.fresnel = true;
    Baker baker(scene, BakeOptions{1, 1});
    std::remove(path.c_str());
    const CasterGeometry& g = baker.caster().geometry();
    PhotonStats stats;
    Pcg32 rng(5);
    CheckingSink sink;
    std::vector<std::pair<glm::vec3, glm::vec3>> rays;  // origin, direction
    if (!mesh) {
      const glm::vec3 L = glm::normalize(glm::vec3(0.3f, 0.4f, 1.0f));
      glm::vec3 u, v;
      orthonormalBasis(L, u, v);
      for (int k = 0; k < 4000; ++k) {
        const float phi = 2.0f * float(kPi) * float(k) / 4000.0f;
        for (float b : {1.0f - 1e-7f, 1.0f - 1e-4f, 1.0f, 1.0f + 1e-7f})
          rays.push_back({g.bound_centre + 3.0f * g.bound_radius * L + b * g.bound_radius * (std::cos(phi) * u + std::sin(phi) * v), -L});
      }
    } else {
      for (const glm::uvec3& t : g.mesh.triangles) {
        const glm::vec3 a = g.mesh.positions[t.x], b = g.mesh.positions[t.y], c = g.mesh.positions[t.z];
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a)), centroid = (a + b + c) / 3.0f;
        for (int k = 0; k < 500; ++k) {
          const float phi = 2.0f * float(kPi) * float(k) / 500.0f;
          glm::vec3 e1, e2;
          orthonormalBasis(n, e1, e2);
          const glm::vec3 d = glm::normalize(std::cos(phi) * e1 + std::sin(phi) * e2 - 1e-6f * n);  // into the face
          rays.push_back({centroid - 3.0f * g.bound_radius * d, d});
        }
      }
    }
    for (const auto& [o, d] : rays) tracePhotonPath(baker.caster(), baker.pathSettings(), o, d, glm::vec3(1.0f), 3, rng, sink, stats);
    EXPECT_TRUE(sink.all_finite) << shape;
    EXPECT_GT(sink.segments, 1000) << shape;
  }
}

// --- Lookups at special light directions and scales ------------------------------------------

const CausticAsset& cubeLevel1Asset() {
  static const CausticAsset asset = [] {
    const std::string path = writeObj("lookup_cube.obj", cubeObj());
    SceneDesc s = meshSceneAt(path, 1.5f, 8);
    s.bake.light_level = 1;
    s.bake.photons = 20000;
    CausticAsset a = bakeRuntimeAsset(s, "lookup_cube.caustic");
    std::remove(path.c_str());
    return a;
  }();
  return asset;
}

TEST(Stability, LookupsAtSampleVerticesEdgesPolesAndAntipodesAreFiniteAndContinuous) {
  const CausticAsset& asset = cubeLevel1Asset();
  const GeodesicSphere sphere(1);
  std::vector<glm::vec3> dirs;
  for (const glm::vec3& v : sphere.vertices()) dirs.push_back(v), dirs.push_back(-v);  // on and opposite samples
  for (const auto& f : sphere.faces()) {
    dirs.push_back(glm::normalize(sphere.vertices()[f[0]] + sphere.vertices()[f[1]]));  // on an edge
    dirs.push_back(glm::normalize(sphere.vertices()[f[0]] + sphere.vertices()[f[1]] + sphere.vertices()[f[2]]));
  }
  for (int a = 0; a < 3; ++a)
    for (float s : {1.0f, -1.0f}) {  // the axes (poles), and denormal off-axis components
      glm::vec3 d(0.0f);
      d[a] = s;
      dirs.push_back(d);
      d[(a + 1) % 3] = std::numeric_limits<float>::denorm_min();
      dirs.push_back(d);
    }
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<glm::vec3> points(200);
  for (auto& p : points) p = glm::vec3(u(rng), u(rng), u(rng));
  const glm::vec3 n = glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f));
  double worst_jump = 0.0;
  for (const glm::vec3& L : dirs) {
    for (float length : {1.0f, 1e-30f, 1e30f}) {  // the light vector need not be unit
      const CausticFrame frame = asset.prepare(L * length, glm::mat4(1.0f));
      ASSERT_TRUE(frame.valid);
      float wsum = 0.0f;
      for (int k = 0; k < frame.count; ++k) {
        ASSERT_TRUE(std::isfinite(frame.weight[k]));
        wsum += frame.weight[k];
      }
      EXPECT_NEAR(wsum, 1.0f, 1e-5f);
      for (const glm::vec3& p : points) ASSERT_TRUE(finite(asset.lookup(frame, p, n)));
    }
    // Continuity: a light moved by 1e-5 rad changes the result by O(1e-5), whichever side of
    // an edge or vertex it lands (the weights go to zero continuously there).
    glm::vec3 a, b;
    orthonormalBasis(L, a, b);
    const CausticFrame f0 = asset.prepare(glm::normalize(L + 1e-5f * a), glm::mat4(1.0f));
    const CausticFrame f1 = asset.prepare(glm::normalize(L - 1e-5f * a + 1e-5f * b), glm::mat4(1.0f));
    double diff = 0.0, sum = 0.0;
    for (const glm::vec3& p : points) {
      const glm::vec3 x = asset.lookup(f0, p, n), y = asset.lookup(f1, p, n);
      diff += std::fabs(x.x - y.x), sum += 0.5 * (x.x + y.x);
    }
    if (sum > 0) worst_jump = std::max(worst_jump, diff / sum);
  }
  std::printf("lookup: worst relative change for a 1.4e-5 rad move of the light at special directions: %.2e\n", worst_jump);
  // A 1.4e-5 rad move shifts weights by ~1.4e-5 / 0.55 rad (level-1 edge length) and rotates the
  // points by 1.4e-5 rad; measured 1.4e-4; a pop at an edge would be O(1). Bound 1e-3.
  EXPECT_LT(worst_jump, 1e-3);
}

TEST(Stability, BakesAndLookupsAreScaleInvariantFrom1e3To1e4) {
  // The same glass ball at radius 1e-3 and 1e4: g is dimensionless, the ray offsets scale with
  // the scene, so the payloads equal the unit ball's up to float rounding of positions.
  auto bake = [](float radius) {
    SceneDesc s = glassSphereScene(1.5f, 24, 3.0f);
    s.caster.sphere_radius = radius;
    s.bake.symmetry = "sphere";
    s.bake.photons = 50000;
    return bakeToAsset(s, BakeOptions{0, 0}, "scale_" + std::to_string(radius) + ".caustic");
  };
  const format::AssetFile unit = bake(1.0f);
  for (float radius : {1e-3f, 1e4f}) {
    const format::AssetFile scaled = bake(radius);
    double diff = 0.0, sum = 0.0;
    for (std::uint64_t i = 0; i < unit.view().cellsPerSample(); ++i) {
      const format::Cell a = unit.view().cell(0, i), b = scaled.view().cell(0, i);
      diff += std::fabs(double(a.rgb[0]) - b.rgb[0]), sum += a.rgb[0];
    }
    std::printf("scale %g: payload rel. L1 against the unit ball %.2e\n", radius, diff / sum);
    // Rounding moves a few photons across cell borders (each carries ~1e-4 of a cell's value
    // at 5e4 photons); measured 3e-6 and 4e-6. A ray offset that did not scale would change
    // whole paths (1e-2 and more). Bound 1e-4.
    EXPECT_LT(diff / sum, 1e-4) << radius;
  }
}

// --- Seeded property tests ---------------------------------------------------------------------

TEST(Stability, EnergyIsConservedForRandomCastersLightsAndMaterials) {
  // Random IOR in [1.1, 2.4], Fresnel on or off, the ball or a tilted cube, a random light sample
  // of level 1: with no absorption every path that enters leaves with its whole weight (Fresnel
  // splitting by roulette keeps weights at 1), except those stopped by max_bounces. So the flux
  // through the outermost shell is pi r_b^2 (entered - truncated) / photons, up to the float
  // storage of g (1e-7 a vertex) and the shells' dual-area quadrature of a flux that crosses
  // each vertex's cell whole (exact). Measured |ratio - 1| < 1e-6 in all eight; tolerance 1e-4.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> ior(1.1f, 2.4f);
  const std::string cube = writeObj("energy_cube.obj", cubeObj());
  for (int trial = 0; trial < 8; ++trial) {
    SceneDesc s = trial % 2 ? meshSceneAt(cube, ior(rng), 16) : glassSphereScene(ior(rng));
    s.bake.fresnel = (trial / 2) % 2 == 1;
    s.bake.light_level = 1;
    s.bake.photons = 40000;
    s.bake.volume.type = format::VolumeType::Shells;
    s.bake.volume.shells = 3;
    s.bake.volume.level = 4;
    s.bake.volume.radius = 3.0f;
    Baker baker(s, BakeOptions{0, 0});
    const std::uint32_t sample = std::uint32_t(rng() % baker.lights().size());
    std::vector<format::Cell> cells;
    PhotonStats stats;
    baker.bakeSample(sample, cells, stats);
    const GeodesicSphere shell(s.bake.volume.level);
    const std::vector<double> dual = shell.dualAreas();
    const double r = baker.shellRadii().back(), rb = baker.caster().geometry().bound_radius;
    double flux = 0.0;
    for (std::size_t v = 0; v < dual.size(); ++v) flux += double(cells[(baker.shellRadii().size() - 1) * dual.size() + v].rgb[1]) * dual[v] * r * r;
    const double expected = kPi * rb * rb * double(stats.entered - stats.truncated) / double(stats.photons);
    std::printf("energy: %s n = %.3f fresnel %d sample %u: flux / expected = %.6f (entered %.3f, truncated %llu)\n",
                trial % 2 ? "cube" : "ball", double(s.caster.material.ior.x), int(s.bake.fresnel), sample, flux / expected,
                double(stats.entered) / double(stats.photons), (unsigned long long)stats.truncated);
    EXPECT_NEAR(flux / expected, 1.0, 1e-4) << "trial " << trial;
  }
  std::remove(cube.c_str());
}

TEST(Stability, PoseInvarianceOverRandomPosesAndScales) {
  const CausticAsset& asset = cubeLevel1Asset();
  std::mt19937 rng(99);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> u(-2.0f, 2.0f), logs(-3.0f, 4.0f);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const glm::vec3 L = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const float scale = std::pow(10.0f, logs(rng));
    glm::mat4 pose = glm::translate(glm::mat4(1.0f), scale * 3.0f * glm::vec3(g(rng), g(rng), g(rng)));
    pose = glm::rotate(pose, 6.0f * u(rng), glm::normalize(glm::vec3(g(rng), g(rng), g(rng))));
    pose = glm::scale(pose, glm::vec3(scale));
    const glm::mat3 rot = glm::mat3(pose) / scale;
    const CausticFrame base = asset.prepare(L, glm::mat4(1.0f)), moved = asset.prepare(rot * L, pose);
    double diff = 0.0, sum = 0.0;
    for (int k = 0; k < 300; ++k) {
      const glm::vec3 p(u(rng), u(rng), u(rng)), n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
      const glm::vec3 a = asset.lookup(base, p, n), b = asset.lookup(moved, glm::vec3(pose * glm::vec4(p, 1.0f)), rot * n);
      ASSERT_TRUE(finite(b));
      diff += std::fabs(a.x - b.x), sum += a.x;
    }
    if (sum > 0) worst = std::max(worst, diff / sum);
  }
  std::printf("pose invariance: worst rel. L1 over 40 random poses, scales 1e-3..1e4: %.2e\n", worst);
  // Float rounding of the composed transform: ~1e-6 cells at scale 1 and a few 1e-6 relative of
  // the translation at 1e4 (|t| ~ 3e4); measured 1.8e-6. Bound 1e-4 (a wrong rotation or
  // scale gives O(1)).
  EXPECT_LT(worst, 1e-4);
}

TEST(Stability, SphericalSymmetryIsExactForRandomLights) {
  // One sample serves every direction, rotated onto it exactly: for random lights the lookup on
  // the plane 2.5 behind the ball matches the closed form as well as at the baked direction
  // itself (no interpolation between light samples, whatever the light).
  SceneDesc s = glassSphereScene(1.5f, 64, 3.0f);
  s.bake.symmetry = "sphere";
  s.bake.photons = 300000;
  const CausticAsset asset = bakeRuntimeAsset(s, "symmetry_property.caustic");
  auto error = [&](const glm::vec3& L) {
    ReceiverPlane plane;
    const glm::vec3 up = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    EXPECT_TRUE(ReceiverPlane::make(-2.5f * L, L, up, 0.6f, 48, plane));
    return ballLensLookupError(asset, asset.prepare(L, glm::mat4(1.0f)), plane).rel_l1;
  };
  const double at_sample = error(glm::vec3(0, 0, 1));
  std::mt19937 rng(41);
  std::normal_distribution<float> g;
  double worst = 0.0;
  for (int trial = 0; trial < 12; ++trial) worst = std::max(worst, error(glm::normalize(glm::vec3(g(rng), g(rng), g(rng)))));
  std::printf("spherical symmetry: rel. L1 against the closed form %.4f at the sample, worst %.4f over 12 random lights\n",
              at_sample, worst);
  // The grid's cells meet the rotated plane at other angles, which changes only its own
  // interpolation error (measured 0.68 % at the sample and at worst over the random lights).
  // Bound: 1.5 x the error at the sample plus 0.2 % of photon noise.
  EXPECT_LT(worst, 1.5 * at_sample + 0.002);
}

TEST(Stability, CpuAndVulkanAgreeOnRandomLights) {
  // The live trace on both devices for random light directions: the same exit rays.
  SceneDesc s = glassSphereScene();
  Baker baker(s, BakeOptions{0, 1});
  live::VulkanLive gpu;
  if (const std::string why = vulkanUnavailable([&] { gpu.init(baker.caster()); }); !why.empty()) GTEST_SKIP() << "NO VULKAN DEVICE, CPU-against-Vulkan NOT RUN: " << why;
  std::mt19937 rng(8);
  std::normal_distribution<float> g;
  double worst = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const glm::vec3 L = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    live::LiveSettings ls;
    ls.rays = 64;
    const RayGrid a = gpu.traceOnly(L, ls), b = live::traceRayGridCpu(baker.caster(), L, ls);
    for (std::size_t k = 0; k < a.rays.size(); ++k) {
      if (a.rays[k].signature == 0 || b.rays[k].signature == 0) continue;
      ASSERT_TRUE(finite(a.rays[k].origin) && finite(a.rays[k].direction));
      worst = std::max(worst, double(glm::length(a.rays[k].origin - b.rays[k].origin)) +
                                  double(glm::length(a.rays[k].direction - b.rays[k].direction)));
    }
  }
  std::printf("CPU against Vulkan, 8 random lights: worst exit-ray difference %.2e\n", worst);
  EXPECT_LT(worst, 1e-4);  // the analytic sphere in float on both: rounding only (measured 1.7e-5)
}

}  // namespace
}  // namespace caustica::testing
