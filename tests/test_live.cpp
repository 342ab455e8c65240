// The live mode against truth: the closed-form ball lens, the brute-force reference, the bake,
// energy conservation of the flux splat, and CPU against Vulkan on the same frame.
#include <gtest/gtest.h>
#include <sstream>
#include <regex>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "caustica/constants.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/baker/receiver_reference.h"
#include "caustica/baker/surface_event.h"
#include "caustica/live/cpu_tracer.h"
#include "caustica/coverage_accumulation.h"
#include "caustica/wavefront_splat.h"
#include "caustica/baker/sampling.h"
#include "caustica/live/vulkan_live.h"
#include "gpu_harness.h"
#include "support/pixel_overlap.h"
#include "support/vulkan.h"
#include "support/ball_lens.h"
#include "support/sphere_assets.h"

namespace caustica::testing {
namespace {

constexpr double kD = 2.5;  // receiver distance behind the ball's centre (beyond the focus 1.5)

ReceiverPlane planeBehind(const glm::vec3& L, float extent, int res, double d = kD) {
  ReceiverPlane p;
  const glm::vec3 up = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  EXPECT_TRUE(ReceiverPlane::make(-float(d) * L, L, up, extent, res, p));
  return p;
}

double relL1(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  double l1 = 0, s = 0;
  for (std::size_t p = 0; p < a.size(); ++p)
    for (int c = 0; c < 3; ++c) l1 += std::fabs(a[p][c] - b[p][c]), s += std::fabs(b[p][c]);
  return l1 / s;
}

// The exact image: pixel averages (flux splat) or pixel-centre values (vertex splat).
std::vector<glm::vec3> exactImage(const ReceiverPlane& plane, bool averaged) {
  static const BallLensProfile profile(kD, 1.2);
  std::vector<glm::vec3> img(std::size_t(plane.res) * plane.res);
  const int sub = averaged ? 8 : 1;
  for (int j = 0; j < plane.res; ++j)
    for (int i = 0; i < plane.res; ++i) {
      double s = 0;
      for (int b = 0; b < sub * sub; ++b) {
        const float du = averaged ? ((b % sub) + 0.5f) / sub - 0.5f : 0.0f, dv = averaged ? ((b / sub) + 0.5f) / sub - 0.5f : 0.0f;
        const glm::vec3 q = plane.pixelCentre(i, j) + (2.0f * plane.extent / plane.res) * (du * plane.right + dv * plane.up);
        s += profile.at(glm::length(q - plane.centre));
      }
      img[std::size_t(j) * plane.res + i] = glm::vec3(float(s / (sub * sub)));
    }
  return img;
}

TEST(LiveSphere, AgainstTheClosedForm) {
  Baker baker(glassSphereScene(), BakeOptions{0, 1});
  const glm::vec3 L(0.0f, 0.0f, 1.0f);
  const ReceiverPlane plane = planeBehind(L, 0.6f, 48);
  const std::vector<glm::vec3> exact_avg = exactImage(plane, true), exact_point = exactImage(plane, false);
  double previous[2] = {1, 1};
  for (int m : {128, 256, 512}) {
    for (live::Splat splat : {live::Splat::Vertex, live::Splat::Flux}) {
      live::LiveSettings s;
      s.rays = m;
      s.splat = splat;
      s.fresnel = false;
      const bool flux = splat == live::Splat::Flux;
      const double e = relL1(live::renderLiveCpu(baker.caster(), L, plane, s), flux ? exact_avg : exact_point);
      std::printf("live M = %d, %s splat: rel L1 against the closed form %.5f\n", m, flux ? "flux" : "vertex", e);
      // Measured (M = 128 / 256 / 512): flux 1.0e-3 / 2.0e-4 / 4e-5 (the ray grid's
      // discretisation, no noise: it must shrink with M); vertex 1.45e-3 / 1.23e-3 / 1.19e-3,
      // which levels off at the bias of eps = 1e-3 C_in against |a| ~ C_in / 9 at the peak.
      // Bound 0.5 % (a wrong C_in, |d.N| or lambda_R would be off by > 5 %).
      EXPECT_LT(e, 0.005) << "M = " << m;
      EXPECT_LT(e, previous[flux] * (flux ? 0.7 : 1.0)) << "M = " << m << ": no convergence";
      previous[flux] = e;
    }
  }
}

TEST(LiveSphere, FluxSplatConservesEnergy) {
  Baker baker(glassSphereScene(), BakeOptions{0, 1});
  const glm::vec3 L(0.0f, 0.0f, 1.0f);
  const ReceiverPlane plane = planeBehind(L, 2.0f, 64, 1.2);  // close behind: nearly all light lands on it
  live::LiveSettings s;
  s.rays = 200;
  s.fresnel = false;
  const RayGrid grid = live::traceRayGridCpu(baker.caster(), L, s);
  const std::vector<glm::vec3> img = live::splatRayGrid(grid, plane, s);
  double on_plane = 0.0;
  for (const glm::vec3& p : img) on_plane += p.x * plane.pixelArea();
  // Each ray carries delta^2 of flux; count those that reach the square.
  double expected = 0.0;
  for (const ExitRay& r : grid.rays) {
    if (r.signature == 0) continue;
    const float den = glm::dot(r.direction, plane.normal);
    if (!(den < 0.0f)) continue;
    const glm::vec3 q = r.origin + glm::dot(plane.centre - r.origin, plane.normal) / den * r.direction;
    int i, j;
    if (plane.pixelOf(q, i, j)) expected += r.transmittance.x * grid.spacing * grid.spacing;
  }
  // Exact but for triangles straddling the square's border or leaving it (< 0.3 % here).
  EXPECT_NEAR(on_plane / expected, 1.0, 3e-3);
}

// The flux splat's share of each pixel is the exact overlap of the footprint with it (as a
// fraction of the footprint): small footprints (within 3 x 3 pixels, split into columns and
// pixels) and large ones (row spans, their edge pixels clipped; or signed-area accumulation,
// coverage_accumulation.h) against Sutherland-Hodgman in double. 3000 random triangles of 0.05 to 200 px^2, a third reaching out of the image: all the
// flux of those inside lands (to 1e-5), and no pixel's share is off
// by more than 2e-5 of the flux (float corners within ~10 px of their box's corner: area rounding
// ~1e-6 px^2, against footprints >= 0.05 px^2). Measured 1.9e-6 and 2.0e-6.
TEST(FluxSplat, SharesAreTheExactOverlaps) {
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0.0f), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 8.0f, 16, plane));  // 1 px = 1 unit
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  double worst = 0.0, worst_energy = 0.0;
  for (int t = 0; t < 3000; ++t) {
    // A third within 3 x 3 pixels, a third larger, a third reaching out of the 16 x 16 image.
    const float size = t % 3 == 0 ? 0.3f + 2.4f * u(rng) : t % 3 == 1 ? 2.0f + 8.0f * u(rng) : 4.0f + 16.0f * u(rng);
    const glm::vec2 base = t % 3 == 2 ? glm::vec2(-6.0f + 14.0f * u(rng), -6.0f + 14.0f * u(rng)) : glm::vec2(2.0f + 3.0f * u(rng), 2.0f + 3.0f * u(rng));
    glm::vec2 p[3];
    for (glm::vec2& c : p) c = base + size * glm::vec2(u(rng), u(rng));
    const double area = 0.5 * std::fabs(double((p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y)));
    if (area < 0.05) continue;
    // Odd triangles straight into the image, even ones (the large of them) through a coverage buffer.
    std::vector<glm::vec3> img(16 * 16, glm::vec3(0.0f));
    std::vector<glm::dvec3> coverage(coverageBufferSize(16), glm::dvec3(0.0));
    splatBeamFlux(p, glm::vec3(1.0f), plane, img.data(), 0, 1 << 30, t % 2 == 0 ? coverage.data() : nullptr);
    resolveCoverage(coverage.data(), 16, 0, 16, img.data());
    const glm::dvec2 tri[3] = {glm::dvec2(p[0]), glm::dvec2(p[1]), glm::dvec2(p[2])};
    const SplatShares shares = splatShares(img, 16, plane.pixelArea(), tri, area);
    worst = std::max(worst, shares.worst);
    if (t % 3 != 2) worst_energy = std::max(worst_energy, std::fabs(shares.landed - 1.0));
  }
  std::printf("flux splat: worst pixel share off by %.2e, worst total by %.2e\n", worst, worst_energy);
  EXPECT_LT(worst, 2e-5);
  EXPECT_LT(worst_energy, 1e-5);
}

TEST(LiveSphere, AgainstReferenceAndBake) {
  const glm::vec3 L = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
  const ReceiverPlane plane = planeBehind(L, 0.6f, 48);
  Baker baker(glassSphereScene(), BakeOptions{0, 1});
  live::LiveSettings s;
  s.rays = 384;
  s.fresnel = false;
  const std::vector<glm::vec3> live_map = live::renderLiveCpu(baker.caster(), L, plane, s);
  const ReferenceImage ref = traceReference(baker.caster(), baker.pathSettings(), L, plane, 2000000, 7);
  const double e_ref = relL1(live_map, ref.pixels);
  const CausticAsset asset = bakeRuntimeAsset(sphereAssetScene(format::VolumeType::Grid), "live_vs_bake.caustic");
  const CausticFrame frame = asset.prepare(L, glm::mat4(1.0f));
  std::vector<glm::vec3> baked(live_map.size());
  for (int j = 0; j < plane.res; ++j)
    for (int i = 0; i < plane.res; ++i) baked[std::size_t(j) * plane.res + i] = asset.lookup(frame, plane.pixelCentre(i, j), plane.normal);
  const double e_bake = relL1(baked, live_map);
  std::printf("live (M = 384, flux) against reference (2e6 photons): %.4f; bake (64^3 grid) against live: %.4f\n", e_ref, e_bake);
  // Reference noise dominates (measured 0.3 %); the bake's 64^3 grid smooths the peak (0.6-0.8 %).
  EXPECT_LT(e_ref, 0.01);
  EXPECT_LT(e_bake, 0.015);
}

SceneDesc meshScene(const char* mesh, bool metal) {
  SceneDesc s;
  s.caster.shape = CasterDesc::Shape::Mesh;
  s.caster.mesh_path = std::string(CAUSTICA_SAMPLES) + "/meshes/" + mesh;
  if (metal) {
    s.caster.material.type = format::MaterialType::Metal;
    s.caster.material.reflectance = glm::vec3(0.95f, 0.8f, 0.5f);
  }
  s.bake.fresnel = false;  // the reference then follows the live mode's paths exactly
  return s;
}

TEST(LiveMesh, BunnyAndRingAgainstReference) {
  struct Case {
    const char* name;
    SceneDesc scene;
    glm::vec3 light;
    glm::vec3 centre, normal, up;
    float extent;
    double bound;
  };
  // The bunny on its floor lit from above at an angle; the ring's cardioid on the plane of its
  // base, lit from the side ([001] and 003).
  const Case cases[] = {
      {"bunny", meshScene("bunny.obj", false), glm::normalize(glm::vec3(-1.0f, 1.1f, -0.7f)), glm::vec3(2, 0, 2),
       glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), 7.0f, 0.08},
      {"ring", meshScene("ring.obj", true), glm::normalize(glm::vec3(1.0f, 0.0f, 0.45f)), glm::vec3(0, 0, -0.25f),
       glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 1.1f, 0.015},
  };
  for (const Case& c : cases) {
    Baker baker(c.scene, BakeOptions{0, 1});
    ReceiverPlane plane;
    ASSERT_TRUE(ReceiverPlane::make(c.centre, c.normal, c.up, c.extent, 64, plane));
    live::LiveSettings s;
    s.rays = 768;
    s.fresnel = false;
    const std::vector<glm::vec3> live_map = live::renderLiveCpu(baker.caster(), c.light, plane, s);
    const ReferenceImage ref = traceReference(baker.caster(), baker.pathSettings(), c.light, plane, 4000000, 3);
    const double e = relL1(live_map, ref.pixels);
    double sl = 0, sr = 0;
    for (std::size_t p = 0; p < live_map.size(); ++p) sl += live_map[p].x, sr += ref.pixels[p].x;
    std::printf("%s: live (M = 768, flux) against reference (4e6 photons): rel L1 %.4f, energy ratio %.4f\n", c.name, e,
                sl / sr);
    EXPECT_GT(sr, 0.0) << c.name << ": the receiver must see caustic light";
    // Without Fresnel both follow the same paths, so they estimate the same irradiance: energy
    // measured 0.9998 (bunny) and 1.0005 (ring), bound 1 %. (With Fresnel the live mode keeps
    // 1 - F and drops the reflected branches: 0.88 of the reference on the bunny's floor.)
    // Per pixel, measured 5.5 % (bunny: the reference's noise on its sharp caustics and beams
    // split at the many silhouettes) and 0.5 % (ring); bounds 8 % and 1.5 %.
    EXPECT_NEAR(sl / sr, 1.0, 0.01) << c.name;
    EXPECT_LT(e, c.bound) << c.name;
  }
}

TEST(LiveVulkan, MatchesCpuOnTheSameFrame) {
  struct Case {
    const char* name;
    SceneDesc scene;
    glm::vec3 light;
  };
  const Case cases[] = {{"sphere", glassSphereScene(), glm::normalize(glm::vec3(0.2f, 0.1f, 1.0f))},
                        {"bunny", meshScene("bunny.obj", false), glm::normalize(glm::vec3(-1.0f, 1.1f, -0.7f))}};
  for (const Case& c : cases) {
    Baker baker(c.scene, BakeOptions{0, 1});
    live::VulkanLive gpu;
    const std::string why = vulkanUnavailable([&] { gpu.init(baker.caster()); });
    if (!why.empty()) GTEST_SKIP() << "NO VULKAN DEVICE, CPU-against-Vulkan check NOT RUN: " << why;
    std::printf("Vulkan device: %s\n", gpu.deviceName().c_str());
    const CasterGeometry& g = baker.caster().geometry();
    ReceiverPlane plane;
    ASSERT_TRUE(ReceiverPlane::make(g.bound_centre - 2.5f * g.bound_radius * c.light, c.light, glm::vec3(0, 1, 0),
                                    1.5f * g.bound_radius, 96, plane));
    for (live::Splat splat : {live::Splat::Vertex, live::Splat::Flux}) {
      live::LiveSettings s;
      s.rays = 256;
      s.splat = splat;
      const std::vector<glm::vec3> on_gpu = gpu.render(c.light, plane, s);
      const std::vector<glm::vec3> on_cpu = live::renderLiveCpu(baker.caster(), c.light, plane, s);
      const double e = relL1(on_gpu, on_cpu);
      std::printf("%s, %s splat: Vulkan against CPU rel L1 %.2e\n", c.name, splat == live::Splat::Flux ? "flux" : "vertex", e);
      // Same algorithm in float on both sides; they differ by the triangle intersector (Embree's
      // against the shader's Moller-Trumbore, hit points ~1e-6 apart) and the summation order.
      // Measured: sphere 4e-6 (both splats); bunny 1.1e-3 (flux) and 9.1e-3 (vertex, whose
      // 1/|a| amplifies position differences near its many caustics; 0.1 % of the bunny's exit
      // rays, on long internal paths, leave up to 0.02 rad apart on the two devices). Bounds:
      // 1e-4 for the sphere, 5e-3 (flux) and 1.5e-2 (vertex) for the bunny.
      const bool sphere = std::string(c.name) == "sphere";
      EXPECT_LT(e, sphere ? 1e-4 : splat == live::Splat::Flux ? 5e-3 : 1.5e-2) << c.name;
    }
    live::LiveSettings s;
    s.rays = 64;
    const RayGrid a = gpu.traceOnly(c.light, s), b = live::traceRayGridCpu(baker.caster(), c.light, s);
    int same_signature = 0;
    for (std::size_t k = 0; k < a.rays.size(); ++k) same_signature += (a.rays[k].signature == b.rays[k].signature);
    std::printf("%s: %d of %zu exit rays with the same signature on both devices\n", c.name, same_signature, a.rays.size());
    EXPECT_GE(same_signature, int(a.rays.size()) - 2) << c.name << ": exit rays classified differently";
  }
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

TEST(LiveVulkan, ImageSpaceCurvatureOfASphere) {
  // A UV sphere of radius 2 seen from outside: every interior pixel's normal-ray triplet gives
  // H = 1/R and K = 1/R^2 up to the linear interpolation of normals across the facets.
  CasterGeometry g;
  const float R = 2.0f;
  const int nu = 128, nv = 64;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const float u = 2.0f * float(kPi) * i / nu, v = 0.05f + (float(kPi) - 0.1f) * j / (nv - 1);
      const glm::vec3 p(R * std::sin(v) * std::cos(u), R * std::cos(v), R * std::sin(v) * std::sin(u));
      g.mesh.positions.push_back(p);
      g.mesh.normals.push_back(p / R);
    }
  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = j * nu + i, b = j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
      g.mesh.triangles.emplace_back(a, b, d);
      g.mesh.triangles.emplace_back(a, d, c);
    }
  g.mesh.patch.assign(g.mesh.triangles.size(), 0);
  g.bound_radius = R;
  live::VulkanLive gpu;
  if (const std::string why = vulkanUnavailable([&] { gpu.initMesh(g); }); !why.empty()) GTEST_SKIP() << "NO VULKAN DEVICE, image-space curvature NOT RUN: " << why;
  const std::vector<glm::vec3> img = gpu.curvatureImage(glm::vec3(0, 0, 8), glm::vec3(0), 30.0f, 160, 120);
  double eh = 0, ek = 0;
  int n = 0;
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 160; ++i) {
      const glm::vec3& p = img[std::size_t(j) * 160 + i];
      // Central part of the disk: away from the silhouette, where normals turn edge-on.
      const float x = (i - 80.0f) / 80.0f, y = (j - 60.0f) / 60.0f;
      if (p.z == 0.0f || x * x + y * y > 0.25f) continue;
      eh += std::fabs(p.x * R - 1.0f), ek += std::fabs(p.y * R * R - 1.0f);
      ++n;
    }
  ASSERT_GT(n, 1000);
  std::printf("image-space curvature of a sphere: mean relative error H %.4f, K %.4f over %d pixels\n", eh / n, ek / n, n);
  // Interpolated normals make the normal field piecewise linear: pixel triplets inside one facet
  // see the mean curvature the normals describe; with exact vertex normals of a sphere that is
  // 1/R up to float: measured 0.04 % (H) and 0.08 % (K). Bounds 0.5 %.
  EXPECT_LT(eh / n, 0.005);
  EXPECT_LT(ek / n, 0.005);
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

TEST(LiveSphere, ArbitraryReceiverPointsMatchTheClosedForm) {
  Baker baker(glassSphereScene(), BakeOptions{0, 1});
  const glm::vec3 L = glm::normalize(glm::vec3(0.4f, 0.2f, 1.0f));
  live::LiveSettings s;
  s.rays = 512;
  s.fresnel = false;
  const RayGrid grid = live::traceRayGridCpu(baker.caster(), L, s);
  std::vector<glm::vec3> p, n;
  std::vector<double> exact;
  glm::vec3 u, v;
  orthonormalBasis(L, u, v);
  for (double d : {2.0, 2.5, 3.0}) {
    const BallLensProfile profile(d, 0.5);
    for (int k = 0; k < 5; ++k) {
      const float rho = 0.08f * float(k) + (k == 0 ? 0.0f : 0.013f), phi = 0.7f * float(k);
      p.push_back(-float(d) * L + rho * (std::cos(phi) * u + std::sin(phi) * v));
      n.push_back(L);  // a receiver facing the light, perpendicular to it
      exact.push_back(profile.at(rho));
    }
  }
  for (live::Splat splat : {live::Splat::Flux, live::Splat::Vertex}) {
    s.splat = splat;
    const std::vector<glm::vec3> got = live::evaluatePoints(grid, p, n, s);
    double worst = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      worst = std::max(worst, std::fabs(got[k].x / exact[k] - 1.0));
      if (std::getenv("CAUSTICA_VERBOSE")) std::printf("  point %zu: %.5f against %.5f\n", k, got[k].x, exact[k]);
    }
    std::printf("live points (M = 512, %s): worst relative error %.5f\n", splat == live::Splat::Flux ? "flux" : "vertex", worst);
    // The flux splat at a point is the beam triangle's mean flux density: first order in the
    // triangle's size (here ~2.6e-3 wide where E falls by 3.3 per unit), so up to ~0.4 %;
    // measured 0.29 % worst over these points (on the axis, where E is flat, 0.014 %). The
    // vertex splat interpolates ray intensities (second order) but carries its eps bias
    // (1e-3 C_in against |a| ~ C_in / 9 on the axis at d = 2): measured 0.9 %. Bounds 1 % / 1.5 %.
    EXPECT_LT(worst, splat == live::Splat::Flux ? 0.01 : 0.015);
  }
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

TEST(Pilot, AutoRadiusOfTheBallLensMatchesTheClosedForm) {
  // Behind the ball the paraxial beam's E/E0 = 1/(1 - d/f)^2 (f = 1.5) falls to a tolerance t at
  // d = f (1 + 1/sqrt(t)): 6.24 r_b for t = 0.1 and 4.5 r_b for t = 0.25; the pilot's
  // flux-weighted 99th percentile of the beams' reach is that paraxial beam's. The baker runs the
  // pilot itself, for a grid and for a vdb volume alike: the vdb's prune threshold (1e-3) is a
  // different key and must not size it (sized against 1e-3 every volume would hit the 8 r_b cap).
  for (auto type : {format::VolumeType::Grid, format::VolumeType::Sparse})
    for (auto [tol, expected] : {std::pair{0.1f, 1.5 * (1 + 1 / std::sqrt(0.1))}, std::pair{0.25f, 4.5}}) {
      SceneDesc scene = glassSphereScene(1.5f, 16);
      scene.bake.volume.type = type;
      scene.bake.volume.voxel = 0.25f;
      scene.bake.volume.radius_auto = true;
      scene.bake.volume.auto_tolerance = tol;
      const Baker baker(scene, BakeOptions{0, 1});
      ASSERT_NE(baker.pilot(), nullptr);
      const PilotResult& r = *baker.pilot();
      std::printf("pilot (%s): auto_tolerance %.2f -> radius %.3f r_b (closed form %.3f), focal %.3f, outside %.4f\n",
                  type == format::VolumeType::Grid ? "grid" : "vdb", tol, r.radius, expected, r.focal_radius, r.flux_outside);
      // Measured 0.26 % and 0.02 % off: the ray grid's discretisation and the search's 2 % steps
      // in lambda (at most 2 % of the distance past the focus). Bound 1 %.
      EXPECT_NEAR(r.radius, expected, 0.01 * expected);
      EXPECT_NEAR(r.focal_radius, 1.5, 0.05);  // the paraxial focus f = nR / (2(n - 1))
      EXPECT_LE(r.flux_outside, 0.011);
      // The volume is that radius: the grid's half-width exactly; the vdb's cube rounds up to
      // whole tiles of its coarsest bricks (32 voxels of 0.25 r_b here: at most 8 r_b more).
      const double half_width = baker.header().volume_radius / baker.frameRadius();
      if (type == format::VolumeType::Grid) EXPECT_NEAR(half_width, r.radius, 1e-5 * r.radius);
      else EXPECT_TRUE(half_width >= r.radius - 1e-5 && half_width <= r.radius + 4.0) << half_width;
    }
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

// A flat-shaded export of a glass ball: a geodesic sphere (level 4, 5120 triangles) written with
// one `vn` per face, as STL and many OBJ exporters do. The scene's default normals ("auto": the
// file's are per face, so smooth at 30 degrees) must give the ball lens; the file's own normals
// give the faceted caustic they describe. The bake, the reference and the live mode all trace the
// one Caster, so they see the same normals; here the live mode and the reference are measured.
TEST(LiveMesh, FlatShadedFilesAreSmoothedAndGiveTheBallLens) {
  const std::string path = tempPath("faceted_ball.obj");
  {
    const GeodesicSphere g(4);
    std::ofstream f(path);
    for (const glm::vec3& v : g.vertices()) f << "v " << v.x << " " << v.y << " " << v.z << "\n";
    std::size_t k = 0;
    for (const GeodesicSphere::Face& t : g.faces()) {
      const glm::vec3 n = glm::normalize(glm::cross(g.vertices()[t[1]] - g.vertices()[t[0]], g.vertices()[t[2]] - g.vertices()[t[0]]));
      f << "vn " << n.x << " " << n.y << " " << n.z << "\n";
      ++k;
      f << "f " << t[0] + 1 << "//" << k << " " << t[1] + 1 << "//" << k << " " << t[2] + 1 << "//" << k << "\n";
    }
  }
  const glm::vec3 L(0.0f, 0.0f, 1.0f);
  const ReceiverPlane plane = planeBehind(L, 0.8f, 64);
  live::LiveSettings s;
  s.rays = 384;
  s.fresnel = false;
  double error[2] = {0, 0};
  for (int faceted = 0; faceted < 2; ++faceted) {
    SceneDesc scene = glassSphereScene();
    scene.caster.shape = CasterDesc::Shape::Mesh;
    scene.caster.mesh_path = path;
    scene.caster.normals = faceted ? NormalsMode::File : NormalsMode::Auto;
    const Caster caster(scene.caster);
    const std::vector<glm::vec3> img = live::renderLiveCpu(caster, L, plane, s);
    error[faceted] = ballLensError(plane, kD, [&](int i, int j, const glm::vec3&) {
                       return double(img[std::size_t(j) * std::size_t(plane.res) + std::size_t(i)].x);
                     }).rel_l1;
    const ReferenceImage ref = traceReference(caster, PathSettings{false, 8}, L, plane, 1000000, 3);
    const double e_ref = relL1(img, ref.pixels);
    std::printf("faceted ball, %s normals: live against the ball lens %.4f, against the reference %.4f\n",
                faceted ? "file (per face)" : "auto (smooth)", error[faceted], e_ref);
    // The live mode and the reference trace the same caster. Smooth: they agree to the
    // reference's noise (1e6 stratified photons over 64^2 pixels; measured 1.1 %, bound 3 %).
    // Faceted: every facet is a patch of its own, and the ray triplets that straddle two facets
    // fall back to photons, a coarser estimate of the mosaic's sharp edges (measured 7.1 %,
    // bound 12 %).
    EXPECT_LT(e_ref, faceted ? 0.12 : 0.03);
  }
  // Smooth: the tessellation alone (level 4: facets 0.07 rad across) moves the caustic slightly
  // (measured 2.2 %, bound 5 %). Faceted: every facet is a flat prism and the caustic a mosaic of
  // their images, far from the ball's (measured 40 %).
  EXPECT_LT(error[0], 0.05);
  EXPECT_GT(error[1], 5.0 * error[0]);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

// The one surface event in C++ (surface_event.h) and its GLSL mirror (surface_event.glsl) on the
// same 20000 random hits: dielectrics entered and left (total internal reflection included) and
// metals; every Fresnel mode (Off, Sample, Transmit, Reflect); shading normals tilted up to 0.6 rad off the geometric normal, so
// that the wrong-side fallback (step 4) runs too.
TEST(Optics, GlslSurfaceEventMatchesTheCpu) {
  GpuHarness gpu;
  if (const std::string why = vulkanUnavailable([&] { gpu.init(); }); !why.empty())
    GTEST_SKIP() << "NO VULKAN DEVICE, GLSL surface event NOT CHECKED: " << why;
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> g;
  auto unit = [&] { return glm::normalize(glm::vec3(g(rng), g(rng), g(rng))); };
  std::vector<SurfaceEventCase> cases(20000);
  int fallbacks = 0, tir = 0, metals = 0;
  for (SurfaceEventCase& c : cases) {
    c.hit.geometric_normal = unit();
    glm::vec3 ns = glm::normalize(c.hit.geometric_normal + 0.6f * u(rng) * unit());
    if (glm::dot(ns, c.hit.geometric_normal) < 0.0f) ns = -ns;  // on the geometric side, as hits give it
    c.hit.shading_normal = ns;
    c.dir = unit();
    c.hit.t = 0.01f + 2.0f * u(rng);
    c.origin = 3.0f * unit();
    c.material.type = u(rng) < 0.2f ? format::MaterialType::Metal : format::MaterialType::Dielectric;
    c.material.absorption = glm::vec3(u(rng), u(rng), 0.2f * u(rng));
    c.material.reflectance = glm::vec3(u(rng), u(rng), u(rng));
    c.ior = 1.1f + 1.3f * u(rng);
    c.mode = FresnelMode(std::uint32_t(4.0f * u(rng)) % 4u);
    c.offset = 1e-4f;
    c.u = u(rng);
  }
  const std::vector<SurfaceEvent> on_gpu = gpu.surfaceEvents(cases);
  ASSERT_EQ(on_gpu.size(), cases.size());
  int decisions_differ = 0;
  double worst = 0.0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const SurfaceEventCase& c = cases[k];
    const SurfaceEvent cpu = scatterAtSurface(c.origin, c.dir, c.hit, c.material, c.ior, c.mode, c.offset, [&] { return c.u; });
    const SurfaceEvent& gpu_e = on_gpu[k];
    fallbacks += cpu.geometric;
    tir += cpu.kind == SurfaceEventKind::Reflect;
    metals += cpu.kind == SurfaceEventKind::Metal;
    // A decision (refract or reflect, fallback or not) taken on the other side of a threshold
    // by one float rounding: rare, and then the results may differ entirely.
    if (cpu.kind != gpu_e.kind || cpu.inside != gpu_e.inside || cpu.geometric != gpu_e.geometric) {
      ++decisions_differ;
      continue;
    }
    worst = std::max({worst, double(glm::length(cpu.direction - gpu_e.direction)), double(glm::length(cpu.origin - gpu_e.origin)),
                      double(glm::length(cpu.weight - gpu_e.weight))});
  }
  std::printf("surface events, C++ against GLSL: %zu hits (%d fallbacks, %d reflections, %d metal), %d decisions differ, "
              "worst difference %.2e\n", cases.size(), fallbacks, tir, metals, decisions_differ, worst);
  EXPECT_GT(fallbacks, 200);  // the cases reach every branch
  EXPECT_GT(tir, 1000);
  // The same float arithmetic: directions, origins and weights agree to a few ulps of the unit
  // vectors and the 3-unit coordinates (bound 1e-5); decisions differ only at thresholds (bound
  // 0.1 % of the hits).
  EXPECT_LT(worst, 1e-5);
  EXPECT_LE(decisions_differ, int(cases.size() / 1000));
}

}  // namespace
// The beam records the host writes are the shaders' `struct Beam`s: each shader's struct, all
// vec4 members (std430: 16 bytes each, arrays too), sums to the size the host structs are
// static_asserted against (live/include/caustica/live/vulkan_live.h).
TEST(Live, GpuRecordsMatchTheShaders) {
  auto beamBytes = [](const std::string& shader) -> long {
    std::ifstream f(std::string(CAUSTICA_SOURCE_DIR) + "/live/shaders/" + shader);
    std::stringstream text;
    text << f.rdbuf();
    const std::string src = text.str();
    const std::size_t a = src.find("struct Beam {"), b = src.find("};", a);
    if (a == std::string::npos || b == std::string::npos) return -1;
    std::stringstream body(src.substr(a + 13, b - a - 13));
    long bytes = 0;
    for (std::string line; std::getline(body, line);) {
      line = line.substr(0, line.find("//"));
      std::smatch m;
      if (std::regex_search(line, m, std::regex(R"(^\s*vec4\s+\w+(\[(\d+)\])?\s*;)")))
        bytes += 16 * (m[2].matched ? std::stol(m[2].str()) : 1);
      else if (line.find_first_not_of(" \t") != std::string::npos)
        return -2;  // a member that is no vec4: its std430 size is not 16 x count
    }
    return bytes;
  };
  EXPECT_EQ(beamBytes("beam_splat.comp"), long(live::kGpuSplatBeamBytes));
  EXPECT_EQ(beamBytes("beam_raster.vert"), long(live::kGpuSplatBeamBytes));  // the rasterised light map reads the same record
  EXPECT_EQ(beamBytes("beam_cover.vert"), long(live::kGpuSplatBeamBytes));   // and its exact-coverage draw
  EXPECT_EQ(beamBytes("inscatter_beam.glsl"), long(live::kGpuInscatterBeamBytes));  // both beam passes in a medium include it
}

}  // namespace caustica::testing
