// Free-form casters (paper 002 §2.1; baker/include/caustica/baker/free_form.h): the exact
// intersection against independent root finding, the sphere base against the analytic sphere,
// the water surface's caustic by live against the reference, and the time parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "caustica/baker/error.h"
#include "caustica/baker/free_form.h"
#include "caustica/baker/receiver_reference.h"
#include "caustica/live/cpu_tracer.h"
#include "caustica/live/beam_pass.h"
#include "caustica/live/vulkan_live.h"
#include "caustica/baker/inscatter_reference.h"
#include "support/bake_fixture.h"
#include "support/vulkan.h"

namespace caustica {
namespace {

FreeFormDesc bumpyPlane() {
  FreeFormDesc f;
  f.b = glm::vec3(0.0f, 1.0f, 0.0f);  // F = y: water below y = 0
  f.bounds_min = glm::vec3(-2.0f, -1.5f, -2.0f);
  f.bounds_max = glm::vec3(2.0f, 0.3f, 2.0f);
  f.perturbations = {Perturbation{glm::vec3(-0.8f, 0.0f, -0.5f), 0.9f, 0.06f, glm::vec3(0.3f, 0.0f, 0.1f)},
                     Perturbation{glm::vec3(0.7f, 0.0f, 0.6f), 0.7f, -0.05f, glm::vec3(-0.2f, 0.0f, 0.2f)},
                     Perturbation{glm::vec3(0.2f, 0.0f, -0.9f), 0.5f, 0.04f, glm::vec3(0.0f), 0.5f}};
  f.open_interior = true;
  return f;
}

// The first crossing found by dense sampling of F' along the ray (10^5 steps) and bisection: an
// independent computation of what the Bernstein subdivision finds.
bool denseFirstRoot(const FreeFormSurface& s, const glm::dvec3& o, const glm::dvec3& d, double t0, double t1, double& root) {
  const int n = 100000;
  double prev = s.value(o + t0 * d), tp = t0;
  for (int k = 1; k <= n; ++k) {
    const double t = t0 + (t1 - t0) * k / n, v = s.value(o + t * d);
    if ((prev < 0.0) != (v < 0.0)) {
      double lo = tp, hi = t;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        if ((s.value(o + mid * d) < 0.0) == (prev < 0.0)) lo = mid;
        else hi = mid;
      }
      root = 0.5 * (lo + hi);
      return true;
    }
    prev = v, tp = t;
  }
  return false;
}

TEST(FreeForm, IntersectionAgreesWithDenseRootFinding) {
  // A bumpy sphere (solid): bumps in and out of a ball of radius 1.
  FreeFormDesc f;
  f.A = glm::mat3(1.0f);
  f.c = -1.0f;
  f.bounds_min = glm::vec3(-1.5f), f.bounds_max = glm::vec3(1.5f);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 12; ++i)
    f.perturbations.push_back(Perturbation{glm::normalize(glm::vec3(u(rng), u(rng), u(rng))), 0.4f + 0.2f * u(rng), 0.3f * u(rng)});
  const FreeFormSurface s(f);
  int hits = 0;
  for (int k = 0; k < 400; ++k) {
    const glm::dvec3 o = 3.0 * glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    const glm::dvec3 d = glm::normalize(0.4 * glm::dvec3(u(rng), u(rng), u(rng)) - o);
    FreeFormHit hit;
    double root = 0.0;
    const bool found = s.intersect(o, d, 0.0, 1e30, hit);
    // The dense search runs over the ray inside the box (the box entry is never a clip face here:
    // F' > 0 on the box's faces).
    const bool dense = denseFirstRoot(s, o, d, 0.0, 6.0, root);
    ASSERT_EQ(found, dense) << k;
    if (!found) continue;
    ++hits;
    EXPECT_FALSE(hit.clip_face);
    EXPECT_NEAR(hit.t, root, 1e-7) << k;  // kRootTolerance x the box diagonal is 5e-9
    // The normal: the normalised gradient, pointing out (the ray arrives against it).
    const glm::dvec3 g = glm::normalize(s.gradient(o + hit.t * d));
    EXPECT_NEAR(glm::dot(g, hit.normal), 1.0, 1e-12);
    EXPECT_LT(glm::dot(hit.normal, d), 0.0);
  }
  EXPECT_GT(hits, 200);
}

TEST(FreeForm, BumpHeightIsExactAndClipFacesPassLight) {
  FreeFormDesc f = bumpyPlane();
  f.perturbations.resize(1);
  f.perturbations[0].velocity = glm::vec3(0.0f);
  const FreeFormSurface s(f);
  // Straight down through the bump's centre: the height h solves h = a (1 - h^2 / r^2)^3 (Q
  // includes the height), a contraction for a << r: iterated to double precision.
  FreeFormHit hit;
  const glm::dvec3 c(f.perturbations[0].centre);
  ASSERT_TRUE(s.intersect(c + glm::dvec3(0, 5, 0), glm::dvec3(0, -1, 0), 0.0, 1e30, hit));
  double h = 0.06;
  for (int it = 0; it < 100; ++it) h = 0.06 * std::pow(1.0 - h * h / (0.9 * 0.9), 3.0);
  EXPECT_NEAR(5.0 - hit.t, h, 1e-8);
  EXPECT_NEAR(hit.normal.y, 1.0, 1e-12);  // the top of the bump is level
  // From inside the water, down: the box floor is a clip face.
  ASSERT_TRUE(s.intersect(glm::dvec3(0.3, -0.5, 0.2), glm::dvec3(0, -1, 0), 0.0, 1e30, hit));
  EXPECT_TRUE(hit.clip_face);
  EXPECT_NEAR(hit.t, 1.0, 1e-12);
  EXPECT_EQ(hit.normal, glm::dvec3(0, -1, 0));
  // Into the water from the side, below the surface: the box's side is a clip face too.
  ASSERT_TRUE(s.intersect(glm::dvec3(-3, -0.5, 0), glm::dvec3(1, 0, 0), 0.0, 1e30, hit));
  EXPECT_TRUE(hit.clip_face);
  EXPECT_NEAR(hit.t, 1.0, 1e-12);
  EXPECT_EQ(hit.normal, glm::dvec3(-1, 0, 0));
  // Above the water the box is empty space: a ray along it meets nothing.
  EXPECT_FALSE(s.intersect(glm::dvec3(-3, 0.25, 1.9), glm::dvec3(1, 0, 0), 0.0, 1e30, hit));
}

// A sphere base without perturbations is the analytic sphere: the same photons give the same
// caustic (both intersectors are exact; float rounding of the hit points is all that differs).
TEST(FreeForm, SphereBaseEqualsTheAnalyticSphere) {
  SceneDesc sphere = testing::glassSphereScene();
  SceneDesc ff = sphere;
  ff.caster.shape = CasterDesc::Shape::FreeForm;
  ff.caster.free_form.A = glm::mat3(1.0f);
  ff.caster.free_form.c = -1.0f;
  ff.caster.free_form.bounds_min = glm::vec3(-1.0f), ff.caster.free_form.bounds_max = glm::vec3(1.0f);
  ff.caster.free_form.bound_radius = 1.0f;  // the base sphere's (as the parser sets it): the same photons
  const Caster a(sphere.caster), b(ff.caster);
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0, 0, -3), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 1.5f, 64, plane));
  const PathSettings path{true, 8};
  const ReferenceImage ia = traceReference(a, path, glm::vec3(0, 0, 1), plane, 200000, 5);
  const ReferenceImage ib = traceReference(b, path, glm::vec3(0, 0, 1), plane, 200000, 5);
  double diff = 0.0, sum = 0.0;
  for (std::size_t p = 0; p < ia.pixels.size(); ++p) diff += std::fabs(ia.pixels[p].x - ib.pixels[p].x), sum += ia.pixels[p].x;
  ASSERT_GT(sum, 0.0);
  // A photon whose float hit differs by an ulp may land one pixel over: 1e-3 of the light.
  EXPECT_LT(diff / sum, 1e-3);
}

SceneDesc waterScene() {
  SceneDesc s;
  s.caster.shape = CasterDesc::Shape::FreeForm;
  s.caster.free_form = bumpyPlane();
  s.caster.material.ior = glm::vec3(1.33f);
  s.bake.fresnel = false;
  return s;
}

// The pool floor under the animated surface: live's beams (M = 256) against the brute-force
// reference (2M photons), 4 x 4 pixel blocks. Measured 0.44 %; allowed 1.5 % (reference noise per
// block ~0.5 %, live's O(delta^2) beams and the 0.8 % of its flux in triangles that are no beam).
TEST(FreeForm, WaterFloorCausticLiveMatchesTheReference) {
  const Caster caster(waterScene().caster);
  const glm::vec3 L = glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f));
  ReceiverPlane floor;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0, -1.501f, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), 2.0f, 128, floor));
  const ReferenceImage ref = traceReference(caster, PathSettings{false, 8}, L, floor, 2000000, 1);
  live::LiveSettings settings;
  settings.rays = 256;
  settings.fresnel = false;
  const std::vector<glm::vec3> live_image = live::renderLiveCpu(caster, L, floor, settings);
  double diff = 0.0, sum = 0.0, contrast = 0.0;
  for (int by = 0; by < 32; ++by)
    for (int bx = 0; bx < 32; ++bx) {
      double a = 0.0, b = 0.0;
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
          const std::size_t p = std::size_t(4 * by + y) * 128 + std::size_t(4 * bx + x);
          a += live_image[p].x, b += ref.pixels[p].x;
        }
      diff += std::fabs(a - b), sum += b;
      contrast = std::max(contrast, b / 16.0);
    }
  std::printf("water floor: live against reference rel L1 %.4f (4x4 blocks), brightest block %.2f E0\n", diff / sum, contrast);
  EXPECT_LT(diff / sum, 0.015);
  EXPECT_GT(contrast, 1.2);  // the bumps focus light: a caustic, not a uniform floor
}

// The pool floor along its patch's edges (the lit square ends where the light enters the box's
// side faces, which the ray grid's triangles straddle): each 4 x 4 block of live's floor against
// the reference's, in units of the reference's own noise there (Poisson: each of N photons adds
// A_disk / N / (16 pixel areas) to a block's mean). The triangles split between the paths that
// meet the surface and those that meet a clip face went down as three photons each: a dotted
// line one pixel wide at the ray spacing (README "Volume caustics", the demo's pool_view.png):
// measured 5.8 sigma at worst, 4 of the 992 lit blocks beyond 5 sigma, all on the edge; as ghost
// beams (NonBeams::Ghosts, what a wavefront asset stores) their light lies over the part of each
// triangle its path covers: 1.6 sigma at worst, none beyond 5. Held: the photons must show the
// line (a block beyond 5 sigma: the test sees the defect), the ghosts no block beyond 4 sigma
// (the largest of ~1000 blocks of pure noise is ~3.3 sigma; this sigma, from the larger of the
// two means, is an upper bound, hence the measured 1.6).
TEST(FreeForm, SplitTrianglesDrawNoLineAlongThePatchEdge) {
  const Caster caster(waterScene().caster);
  const glm::vec3 L = glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f));
  constexpr int kRes = 128, kBlocks = kRes / 4;
  constexpr std::uint64_t kPhotons = 2000000;
  ReceiverPlane floor;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0, -1.501f, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), 2.0f, kRes, floor));
  const ReferenceImage ref = traceReference(caster, PathSettings{false, 8}, L, floor, kPhotons, 1);
  const float r_b = caster.geometry().bound_radius;
  const double photon = 3.14159265358979 * double(r_b) * double(r_b) / double(kPhotons) / (16.0 * double(floor.pixelArea()));
  auto blockMean = [&](const std::vector<glm::vec3>& img, int bx, int by) {
    double v = 0.0;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) v += img[std::size_t(4 * by + y) * kRes + std::size_t(4 * bx + x)].x;
    return v / 16.0;
  };
  for (NonBeams mode : {NonBeams::Photons, NonBeams::Ghosts}) {
    live::LiveSettings settings;
    settings.rays = 256;
    settings.fresnel = false;
    settings.non_beams = mode;
    const std::vector<glm::vec3> image = live::renderLiveCpu(caster, L, floor, settings);
    double worst = 0.0;
    int beyond = 0, lit = 0;
    for (int by = 0; by < kBlocks; ++by)
      for (int bx = 0; bx < kBlocks; ++bx) {
        const double b = blockMean(ref.pixels, bx, by), a = blockMean(image, bx, by);
        const double sigma = std::sqrt(std::max(b, a) * photon + photon * photon);
        const double z = std::fabs(a - b) / sigma;
        worst = std::max(worst, z), beyond += z > 5.0, lit += b > 0.0;
      }
    std::printf("%s: worst 4x4 block %.1f sigma off the reference, %d of %d lit blocks beyond 5 sigma\n",
                mode == NonBeams::Photons ? "photons" : "ghost beams", worst, beyond, lit);
    EXPECT_GT(lit, kBlocks * kBlocks / 2);
    if (mode == NonBeams::Photons) EXPECT_GT(beyond, 0) << "the photons' line along the edge is gone: this test no longer sees it";
    else EXPECT_LT(worst, 4.0);
  }
}

// Time: a bump moving with velocity v is, at time T, the bump at c + v T at time 0.
TEST(FreeForm, TimeMovesThePerturbations) {
  SceneDesc moving = waterScene();
  moving.caster.free_form.perturbations.resize(2);
  moving.caster.free_form.time = 3.0f;
  SceneDesc moved = moving;
  moved.caster.free_form.time = 0.0f;
  for (Perturbation& p : moved.caster.free_form.perturbations) p.centre += 3.0f * p.velocity, p.velocity = glm::vec3(0.0f);
  SceneDesc still = moving;
  still.caster.free_form.time = 0.0f;
  const glm::vec3 L(0.0f, 1.0f, 0.0f);
  ReceiverPlane floor;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0, -1.501f, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), 2.0f, 64, floor));
  live::LiveSettings settings;
  settings.rays = 128;
  settings.fresnel = false;
  const std::vector<glm::vec3> a = live::renderLiveCpu(Caster(moving.caster), L, floor, settings);
  const std::vector<glm::vec3> b = live::renderLiveCpu(Caster(moved.caster), L, floor, settings);
  const std::vector<glm::vec3> c = live::renderLiveCpu(Caster(still.caster), L, floor, settings);
  double ab = 0.0, ac = 0.0, sum = 0.0;
  for (std::size_t p = 0; p < a.size(); ++p) ab += std::fabs(a[p].x - b[p].x), ac += std::fabs(a[p].x - c[p].x), sum += a[p].x;
  EXPECT_LT(ab / sum, 1e-4);  // the same surface (centres equal to float rounding)
  EXPECT_GT(ac / sum, 0.05);  // and not the surface of time 0
}

// The pool's sun and its water (samples/water_surface.json): below the surface, absorbing red.
glm::vec3 poolSun() { return glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f)); }
Medium poolWater() {
  Medium water;
  water.scattering = glm::vec3(0.15f);
  water.absorption = glm::vec3(0.45f, 0.08f, 0.03f);
  water.g = 0.6f;
  water.region.type = MediumRegion::Type::Below;
  water.region.normal = glm::vec3(0, 1, 0);
  return water;
}

// The light shafts in the water (the medium below the surface, absorbing red): live's beams
// against the reference, 2 x 2 blocks of a 64^2 view from under water. Measured 2.3 % at 192^2
// with 2M photons (M = 256); here 1M photons at 64^2, M = 128: allowed 5 % (reference noise per
// block ~1.5 %, and the 2.5 % of the flux in triangles that are no beam at M = 128).
TEST(FreeForm, WaterLightShaftsLiveMatchesTheReference) {
  const Caster caster(waterScene().caster);
  const glm::vec3 L = poolSun();
  const Medium water = poolWater();
  PinholeCamera camera;
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(3.5f, -0.9f, 0.5f), glm::vec3(0.0f, -0.9f, 0.0f), 60.0f, 64, camera));
  InscatterSettings rs;
  rs.reach = 3.0f;
  const InscatterImage ref = traceInscatterReference(caster, PathSettings{false, 8}, L, camera, water, 1000000, 2, rs);
  live::LiveSettings settings;
  settings.rays = 128;
  settings.fresnel = false;
  const std::vector<glm::vec3> beams = live::renderBeamsCpu(caster, L, camera, water, settings, BeamIntegral::Integrated, 3.0f);
  for (int c = 0; c < 3; ++c) {
    double diff = 0.0, sum = 0.0;
    for (int by = 0; by < 32; ++by)
      for (int bx = 0; bx < 32; ++bx) {
        double a = 0.0, b = 0.0;
        for (int k = 0; k < 4; ++k) {
          const std::size_t p = std::size_t(2 * by + k / 2) * 64 + std::size_t(2 * bx + k % 2);
          a += beams[p][c], b += ref.pixels[p][c];
        }
        diff += std::fabs(a - b), sum += b;
      }
    std::printf("water shafts, channel %d: beams against reference rel L1 %.4f\n", c, diff / sum);
    EXPECT_LT(diff / sum, 0.05) << c;
  }
}

// The water's light shafts on Vulkan: the patch traced by Embree on the CPU (the GPU tracer takes
// spheres and meshes), the beams integrated by inscatter_beams.comp, against the CPU's frame. Float
// against double, as InscatterBeams.VulkanMatchesTheCpu: allowed 1e-4 over the image.
TEST(FreeForm, WaterLightShaftsOnVulkanMatchTheCpu) {
  const Caster caster(waterScene().caster);
  live::VulkanLive gpu;
  const std::string why = testing::vulkanUnavailable([&] { gpu.initCompute(); });
  if (!why.empty()) GTEST_SKIP() << "no Vulkan device: " << why;
  const glm::vec3 L = poolSun();
  const Medium water = poolWater();
  PinholeCamera camera;
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(3.5f, -0.9f, 0.5f), glm::vec3(0.0f, -0.9f, 0.0f), 60.0f, 32, camera));
  live::LiveSettings settings;
  settings.rays = 48;
  settings.fresnel = false;
  const std::vector<glm::vec3> cpu = live::renderBeamsCpu(caster, L, camera, water, settings, BeamIntegral::Integrated, 3.0f);
  const std::vector<glm::vec3> vk = live::renderBeamsVulkan(gpu, caster, L, camera, water, settings, BeamIntegral::Integrated, 3.0f);
  double diff = 0.0, sum = 0.0;
  for (std::size_t p = 0; p < cpu.size(); ++p)
    for (int c = 0; c < 3; ++c) diff += std::fabs(vk[p][c] - cpu[p][c]), sum += cpu[p][c];
  ASSERT_GT(sum, 0.0);
  std::printf("water shafts on vulkan against the cpu: rel L1 %.2e\n", diff / sum);
  EXPECT_LT(diff / sum, 1e-4);
}

}  // namespace
}  // namespace caustica

namespace caustica {
namespace {

TEST(FreeFormScene, ParsesAndRefusesWithOneLineErrors) {
  const std::string ok = R"({"caster": {"shape": {"type": "free_form",
      "base": {"type": "plane", "point": [0, 0.5, 0], "normal": [0, 2, 0]},
      "bounds": {"min": [-1, -1, -1], "max": [1, 1, 1]},
      "perturbations": [{"centre": [0, 0.5, 0], "radius": 0.5, "amplitude": 0.1, "velocity": [1, 0, 0], "frequency": 2, "phase": 0.5}],
      "time": 0.25}, "material": {"type": "dielectric", "ior": 1.33}},
      "medium": {"scattering": [0.1, 0.2, 0.3], "region": {"type": "below", "point": [0, 0.5, 0], "normal": [0, 1, 0]}}})";
  const SceneDesc s = parseScene(ok, ".");
  ASSERT_EQ(s.caster.shape, CasterDesc::Shape::FreeForm);
  const FreeFormDesc& f = s.caster.free_form;
  EXPECT_EQ(f.b, glm::vec3(0, 1, 0));  // the normal made unit
  EXPECT_FLOAT_EQ(f.c, -0.5f);
  EXPECT_TRUE(f.open_interior);        // a plane base: water
  ASSERT_EQ(f.perturbations.size(), 1u);
  EXPECT_FLOAT_EQ(f.perturbations[0].frequency, 2.0f);
  EXPECT_FLOAT_EQ(f.time, 0.25f);
  EXPECT_TRUE(s.has_medium);
  EXPECT_TRUE(s.bake.volume.fluence);  // a scene with a medium bakes the fluence
  EXPECT_EQ(s.medium.region.type, MediumRegion::Type::Below);
  auto error = [](const std::string& json) {
    try {
      (void)parseScene(json, ".");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string material = R"(, "material": {"type": "dielectric"}})";
  EXPECT_NE(error(R"({"caster": {"shape": {"type": "free_form", "base": {"type": "plane", "point": [0,0,0], "normal": [0,1,0]}})" + material + "}")
                .find("needs 'bounds'"), std::string::npos);
  EXPECT_NE(error(R"({"caster": {"shape": {"type": "free_form", "base": {"type": "cone"}})" + material + "}").find("must be 'plane', 'sphere' or 'quadric'"),
            std::string::npos);
  EXPECT_NE(error(R"({"caster": {"shape": {"type": "free_form", "base": {"type": "sphere", "radius": 1}}, "transform": {"scale": 2})" + material + "}")
                .find("does not apply to a free_form shape"), std::string::npos);
  EXPECT_NE(error(R"({"caster": {"shape": {"type": "free_form", "base": {"type": "sphere", "radius": 1}, "interior": "wet"})" + material + "}")
                .find("must be 'open' or 'solid'"), std::string::npos);
  EXPECT_NE(error(R"({"caster": {"shape": {"type": "sphere"})" + material + R"(, "medium": {"scattering": 0.1, "region": {"type": "cloud"}}})")
                .find("medium.region.type must be"), std::string::npos);
  EXPECT_NE(error(R"({"caster": {"shape": {"type": "sphere"})" + material + R"(, "medium": {"scattering": 0.1, "g": 1}})").find("medium.g must be in (-1, 1)"),
            std::string::npos);
  // A sphere base is a solid by default, bounded by its radius grown by the bumps.
  const SceneDesc ball = parseScene(R"({"caster": {"shape": {"type": "free_form", "base": {"type": "sphere", "radius": 1},
      "perturbations": [{"centre": [1, 0, 0], "radius": 0.3, "amplitude": 0.21}]}, "material": {"type": "dielectric"}}})", ".");
  EXPECT_FALSE(ball.caster.free_form.open_interior);
  EXPECT_NEAR(ball.caster.free_form.bound_radius, std::sqrt(1.21f) * 1.001f, 1e-5f);
}

}  // namespace
}  // namespace caustica
