// Volume caustics (docs/DESIGN.md "Volume caustics"): the medium, the closed form of the glass
// ball in fog, the brute-force reference and the baked fluence channel, each against the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/baker/ball_lens_inscatter.h"
#include "caustica/baker/inscatter_reference.h"
#include "caustica/beam_inscatter.h"
#include "caustica/characteristic.h"
#include "caustica/live/beam_pass.h"
#include "caustica/live/cpu_tracer.h"
#include "caustica/live/vulkan_live.h"
#include "support/vulkan.h"
#include "caustica/medium.h"
#include "caustica/pinhole_camera.h"
#include "caustica/ray_sphere.h"
#include "caustica/runtime.h"
#include "support/bake_fixture.h"
#include "support/cli_fixture.h"
#include "support/sphere_assets.h"

namespace caustica {
namespace {

// The glass ball (R = 1, n = 1.5, no Fresnel) lit along -z (L = +z) in a thin fog, seen from the
// side: the camera's central row lies in the plane y = 0, which holds the optical axis, and its
// rays cross the axis between z = -3.6 and -1.9, beyond the paraxial focus (z = -1.5).
constexpr int kRes = 65, kRow = kRes / 2;
const glm::vec3 kLight(0.0f, 0.0f, 1.0f);

PinholeCamera sideCamera() {
  PinholeCamera c;
  EXPECT_TRUE(PinholeCamera::make(glm::vec3(4.0f, 0.0f, -2.75f), glm::vec3(0.0f, 0.0f, -2.75f), 24.0f, kRes, c));
  return c;
}

Medium fog(float scattering = 0.05f, float absorption = 0.0f, float g = 0.0f) {
  Medium m;
  m.scattering = glm::vec3(scattering);
  m.absorption = glm::vec3(absorption);
  m.g = g;
  return m;
}

// The closed form along the central row: each pixel the mean over `columns` rays across its
// width, `zones` pupil zones each (ConvergedInZonesAndColumns: within 1e-5 of 8 x 100000).
std::vector<double> closedFormRow(const PinholeCamera& camera, const Medium& medium, int columns = 4, int zones = 20000) {
  std::vector<double> row(std::size_t(camera.res));
  for (int i = 0; i < camera.res; ++i) {
    double sum = 0.0;
    for (int k = 0; k < columns; ++k) {
      const glm::vec3 v = camera.direction(float(i) + (float(k) + 0.5f) / float(columns), float(kRow) + 0.5f);
      sum += analytic::ballLensInscatter(glm::dvec3(0.0), glm::dvec3(kLight), glm::dvec3(camera.eye), glm::dvec3(v), INFINITY,
                                         1.0, 1.5, medium, zones).x;
    }
    row[std::size_t(i)] = sum / double(columns);
  }
  return row;
}


double relL1(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0, s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d += std::fabs(a[i] - b[i]), s += std::fabs(b[i]);
  return d / s;
}

double energyRatio(const std::vector<double>& a, const std::vector<double>& b) {
  double sa = 0.0, sb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sa += a[i], sb += b[i];
  return sa / sb;
}

TEST(InscatterClosedForm, ConvergedInZonesAndColumns) {
  const PinholeCamera camera = sideCamera();
  const std::vector<double> fine = closedFormRow(camera, fog(), 8, 100000), used = closedFormRow(camera, fog());
  const double e = relL1(used, fine);
  std::printf("closed form: 4 columns x 20000 zones against 8 x 100000: rel L1 %.2e\n", e);
  EXPECT_LT(e, 2e-3);
}

TEST(Medium, HenyeyGreensteinIsANormalisedPhaseFunctionWithMeanCosineG) {
  // 2 pi int p(mu) dmu = 1 and 2 pi int mu p(mu) dmu = g (the definition of g); midpoint rule on
  // 400000 cosines, exact to ~1e-6 even for the peak of g = 0.9 (width 1 - g = 0.1 in mu).
  for (float g : {-0.7f, 0.0f, 0.5f, 0.9f}) {
    double total = 0.0, mean = 0.0;
    const int n = 400000;
    for (int k = 0; k < n; ++k) {
      const double mu = -1.0 + (k + 0.5) * 2.0 / n;
      const double p = henyeyGreenstein(float(mu), g);
      total += 2.0 * kPi * p * 2.0 / n;
      mean += 2.0 * kPi * mu * p * 2.0 / n;
    }
    EXPECT_NEAR(total, 1.0, 1e-4) << g;
    EXPECT_NEAR(mean, g, 1e-4) << g;
  }
  EXPECT_FLOAT_EQ(henyeyGreenstein(0.3f, 0.0f), float(1.0 / (4.0 * kPi)));
}

TEST(Medium, RegionsClipRaysToWhereTheMediumIs) {
  Medium m = fog();
  const glm::vec3 o(0.0f, 5.0f, 0.0f), down(0.0f, -1.0f, 0.0f);
  float t0 = 0.0f, t1 = 100.0f;
  EXPECT_TRUE(m.region.clip(o, down, t0, t1));  // everywhere
  EXPECT_EQ(t0, 0.0f);
  EXPECT_EQ(t1, 100.0f);
  // Water below y = 1: a ray down from y = 5 enters it at t = 4.
  m.region.type = MediumRegion::Type::Below;
  m.region.point = glm::vec3(0.0f, 1.0f, 0.0f);
  m.region.normal = glm::vec3(0.0f, 1.0f, 0.0f);
  t0 = 0.0f, t1 = 100.0f;
  EXPECT_TRUE(m.region.clip(o, down, t0, t1));
  EXPECT_FLOAT_EQ(t0, 4.0f);
  EXPECT_EQ(t1, 100.0f);
  t0 = 0.0f, t1 = 100.0f;
  EXPECT_FALSE(m.region.clip(o, -down, t0, t1));  // upwards from above the water: never in it
  EXPECT_FLOAT_EQ(m.region.lengthInside(glm::vec3(0, 3, 0), glm::vec3(0, -1, 0)), 2.0f);
  // A box: [-1, 1]^3 crossed along x from x = -3: inside for t in [2, 4].
  m.region.type = MediumRegion::Type::Box;
  m.region.min = glm::vec3(-1.0f), m.region.max = glm::vec3(1.0f);
  t0 = 0.0f, t1 = INFINITY;
  EXPECT_TRUE(m.region.clip(glm::vec3(-3, 0, 0), glm::vec3(1, 0, 0), t0, t1));
  EXPECT_FLOAT_EQ(t0, 2.0f);
  EXPECT_FLOAT_EQ(t1, 4.0f);
  EXPECT_TRUE(m.region.contains(glm::vec3(0.5f)));
  EXPECT_FALSE(m.region.contains(glm::vec3(1.5f, 0, 0)));
  // Beer-Lambert per channel.
  m.absorption = glm::vec3(0.1f, 0.2f, 0.3f);
  const glm::vec3 a = attenuation(m, 2.0f);
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(a[c], std::exp(-(0.05f + m.absorption[c]) * 2.0f));
}

// The reference converges to the closed form: per pixel of the central row a z-test against its
// (conservative, per-photon) standard deviation, and the row's relative L1. The tolerance: the
// reference averages each pixel over its height too, where the closed form holds the row's plane
// alone; the in-scattered light varies across the 0.02-unit pixel by well under 1 % (measured
// 0.7 % energy difference at 2M photons), and 1M photons leave ~0.4 % noise per pixel.
TEST(InscatterClosedForm, ReferenceConvergesToIt) {
  const Caster caster(testing::glassSphereScene().caster);
  const PinholeCamera camera = sideCamera();
  const Medium medium = fog();
  const InscatterImage ref = traceInscatterReference(caster, PathSettings{false, 8}, kLight, camera, medium, 1000000, 7);
  const std::vector<double> exact = closedFormRow(camera, medium);
  std::vector<double> row(kRes);
  double peak = 0.0;
  for (double e : exact) peak = std::max(peak, e);
  int tested = 0, outliers = 0;
  for (int i = 0; i < kRes; ++i) {
    const std::size_t p = std::size_t(kRow) * kRes + std::size_t(i);
    row[std::size_t(i)] = ref.pixels[p].x;
    if (exact[std::size_t(i)] < 0.05 * peak) continue;
    ++tested;
    // The bias allowance (1 % of the value) added to the noise in quadrature.
    const double sigma = std::sqrt(double(ref.variance[p].x) + std::pow(0.01 * exact[std::size_t(i)], 2));
    outliers += std::fabs(row[std::size_t(i)] - exact[std::size_t(i)]) > 3.0 * sigma;
  }
  EXPECT_GT(tested, 40);
  std::printf("reference, 1M photons: rel L1 %.4f, energy %.4f, %d of %d pixels beyond 3 sigma\n", relL1(row, exact),
              energyRatio(row, exact), outliers, tested);
  EXPECT_LE(outliers, 1) << "pixels beyond 3 sigma of " << tested;
  EXPECT_LT(relL1(row, exact), 0.015);
  EXPECT_NEAR(energyRatio(row, exact), 1.0, 0.012);
}

// Beer-Lambert inside the caustic region: with absorption the reference keeps matching the
// closed form, whose every path carries exp(-c_e (t + s)) exactly; the ratio to the medium
// without absorption must be the closed form's, far from 1 (the light travels ~3-6 units).
TEST(InscatterClosedForm, ReferenceAttenuatesAsBeerLambert) {
  const Caster caster(testing::glassSphereScene().caster);
  const PinholeCamera camera = sideCamera();
  const Medium clear = fog(), murky = fog(0.05f, 0.3f);
  const std::vector<double> exact_clear = closedFormRow(camera, clear), exact_murky = closedFormRow(camera, murky);
  const double expected = energyRatio(exact_murky, exact_clear);
  EXPECT_LT(expected, 0.4);
  const InscatterImage ref = traceInscatterReference(caster, PathSettings{false, 8}, kLight, camera, murky, 500000, 3);
  std::vector<double> row(kRes);
  for (int i = 0; i < kRes; ++i) row[std::size_t(i)] = ref.pixels[std::size_t(kRow) * kRes + std::size_t(i)].x;
  std::printf("absorbing: closed-form ratio %.4f; reference rel L1 %.4f, energy %.4f\n", expected, relL1(row, exact_murky),
              energyRatio(row, exact_murky));
  EXPECT_LT(relL1(row, exact_murky), 0.02);
  EXPECT_NEAR(energyRatio(row, exact_murky), 1.0, 0.015);
}

TEST(InscatterReference, SameBitsForAnyThreadCount) {
  const Caster caster(testing::glassSphereScene().caster);
  PinholeCamera camera;
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(4.0f, 1.0f, -2.0f), glm::vec3(0.0f, 0.0f, -2.0f), 40.0f, 24, camera));
  const InscatterImage one = traceInscatterReference(caster, PathSettings{true, 8}, kLight, camera, fog(0.1f, 0.1f, 0.4f), 20000, 5, {}, 1);
  const InscatterImage two = traceInscatterReference(caster, PathSettings{true, 8}, kLight, camera, fog(0.1f, 0.1f, 0.4f), 20000, 5, {}, 2);
  ASSERT_EQ(one.pixels.size(), two.pixels.size());
  double total = 0.0;
  for (std::size_t p = 0; p < one.pixels.size(); ++p) {
    EXPECT_EQ(one.pixels[p], two.pixels[p]) << p;
    EXPECT_EQ(one.variance[p], two.variance[p]) << p;
    total += one.pixels[p].x;
  }
  EXPECT_GT(total, 0.0);
}

Caster caster(const SceneDesc& scene) { return Caster(scene.caster); }

// A baked asset of the ball in fog with the fluence channel.
CausticAsset bakeFogAsset(format::VolumeType type, const std::string& name) {
  SceneDesc s = testing::glassSphereScene(1.5f, 80, 5.0f);
  s.bake.volume.type = type;
  s.bake.volume.fluence = true;
  s.bake.volume.shells = 48;
  s.bake.volume.level = 5;
  s.bake.volume.voxel = 0.0625f;
  s.bake.symmetry = "sphere";
  return testing::bakeRuntimeAsset(s, name);
}

std::vector<double> bakedRow(const CausticAsset& asset, const CausticFrame& frame, const PinholeCamera& camera,
                             const Medium& medium) {
  std::vector<double> row(std::size_t(camera.res));
  for (int i = 0; i < camera.res; ++i)
    row[std::size_t(i)] = asset.inscatter(frame, camera.eye, camera.direction(float(i) + 0.5f, float(kRow) + 0.5f), INFINITY, medium).x;
  return row;
}

// The baked fluence channel marched by the runtime (CausticAsset::inscatter) against the closed
// form. Tolerances from the volumes' resolution: a cell averages the fluence over its volume, and
// the view ray crosses the light cone through its axis, so the blur across the ray moves light
// out of it: measured 3.7 % low for the grid's 0.125 cells, 3.1 % for the vdb's 0.0625 voxels
// (coarsened to 2 and 4 voxels where the light is smooth) and 1.5 % for 48 shells of level 5;
// each allowed 1.5 times that. Anisotropic scattering (g = 0.5) weighs each cell's light by its
// mean direction: exact where the light in a cell comes from one direction.
TEST(InscatterBaked, GridShellsAndVdbMatchTheClosedForm) {
  const PinholeCamera camera = sideCamera();
  const Medium iso = fog(), forward = fog(0.05f, 0.0f, 0.5f), murky = fog(0.05f, 0.3f);
  const std::vector<double> exact = closedFormRow(camera, iso);
  const std::vector<double> exact_forward = closedFormRow(camera, forward), exact_murky = closedFormRow(camera, murky);
  struct Case {
    format::VolumeType type;
    const char* name;
    double tolerance;
  };
  for (const Case& c : {Case{format::VolumeType::Grid, "grid", 0.055}, Case{format::VolumeType::Shells, "shells", 0.025},
                        Case{format::VolumeType::Sparse, "vdb", 0.045}}) {
    const CausticAsset asset = bakeFogAsset(c.type, std::string("fog_") + c.name + ".caustic");
    ASSERT_TRUE(assetView(asset).hasFluence()) << c.name;
    const CausticFrame frame = asset.prepare(kLight, glm::mat4(1.0f));
    ASSERT_TRUE(frame.valid);
    const std::vector<double> row = bakedRow(asset, frame, camera, iso);
    const double e_fwd = relL1(bakedRow(asset, frame, camera, forward), exact_forward);
    const double e_murky = relL1(bakedRow(asset, frame, camera, murky), exact_murky);
    std::printf("%s: rel L1 %.4f, energy %.4f; g = 0.5: %.4f; absorbing: %.4f\n", c.name, relL1(row, exact),
                energyRatio(row, exact), e_fwd, e_murky);
    EXPECT_LT(relL1(row, exact), c.tolerance) << c.name;
    EXPECT_NEAR(energyRatio(row, exact), 1.0, c.tolerance) << c.name;
    EXPECT_LT(e_fwd, c.tolerance + 0.02) << c.name << " g = 0.5";
    EXPECT_LT(e_murky, c.tolerance + 0.02) << c.name << " absorbing";
  }
}

// The bake's medium attenuates the fluence channel's light along each photon's path exactly
// (AssetHeader::light_extinction), and the runtime then applies the view path's alone: against
// the closed form in the absorbing medium, as accurate as the clear one (the grid's 5.5 %).
TEST(InscatterBaked, TheBakesMediumAttenuatesTheLightExactly) {
  SceneDesc s = testing::glassSphereScene(1.5f, 80, 5.0f);
  s.bake.volume.fluence = true;
  s.bake.symmetry = "sphere";
  s.has_medium = true;
  s.medium = fog(0.05f, 0.3f);
  const CausticAsset asset = testing::bakeRuntimeAsset(s, "fog_murky.caustic");
  EXPECT_FLOAT_EQ(asset.header().light_extinction[0], 0.35f);
  const PinholeCamera camera = sideCamera();
  const CausticFrame frame = asset.prepare(kLight, glm::mat4(1.0f));
  const std::vector<double> exact = closedFormRow(camera, s.medium);
  const std::vector<double> row = bakedRow(asset, frame, camera, s.medium);
  std::printf("grid, the bake's medium: rel L1 %.4f, energy %.4f\n", relL1(row, exact), energyRatio(row, exact));
  EXPECT_LT(relL1(row, exact), 0.055);
  EXPECT_NEAR(energyRatio(row, exact), 1.0, 0.055);
}

// The same caustic in a posed world: the object moved, turned and scaled by 2, the camera moved
// with it and the medium's coefficients per world unit halved. Radiance per unit E0 is the same.
TEST(InscatterBaked, PoseInvariant) {
  const CausticAsset asset = bakeFogAsset(format::VolumeType::Grid, "fog_pose.caustic");
  const PinholeCamera camera = sideCamera();
  const Medium medium = fog(0.05f, 0.1f, 0.3f);
  const CausticFrame frame = asset.prepare(kLight, glm::mat4(1.0f));
  glm::mat4 pose = glm::translate(glm::mat4(1.0f), glm::vec3(3.0f, -1.0f, 2.0f));
  pose = glm::rotate(pose, 0.7f, glm::normalize(glm::vec3(1.0f, 2.0f, 0.5f)));
  pose = glm::scale(pose, glm::vec3(2.0f));
  const CausticFrame posed = asset.prepare(glm::mat3(pose) * kLight, pose);
  ASSERT_TRUE(posed.valid);
  Medium world = medium;
  world.scattering /= 2.0f, world.absorption /= 2.0f;
  double max_rel = 0.0, peak = 0.0;
  for (int i = 0; i < kRes; i += 4) {
    const glm::vec3 v = camera.direction(float(i) + 0.5f, float(kRow) + 0.5f);
    const float a = asset.inscatter(frame, camera.eye, v, INFINITY, medium).x;
    const float b = asset.inscatter(posed, glm::vec3(pose * glm::vec4(camera.eye, 1.0f)), glm::mat3(pose) * v, INFINITY, world).x;
    peak = std::max(peak, double(a));
    max_rel = std::max(max_rel, std::fabs(double(b) - double(a)));
  }
  ASSERT_GT(peak, 0.0);
  // The march's steps land on other points of the cells in the posed frame: 1 % of the peak.
  EXPECT_LT(max_rel / peak, 0.01);
}

// The fluence channel of a grid: per cell at least g (g is F times a cosine <= 1 for light
// leaving O, and counts none travelling towards it); where the light leaves O radially (on the
// axis behind the ball, beyond the focus) F equals g.
TEST(InscatterBaked, FluenceIsAtLeastTheIrradianceAndEqualsItForRadialLight) {
  SceneDesc s = testing::glassSphereScene(1.5f, 32, 4.0f);
  s.bake.volume.fluence = true;
  s.bake.symmetry = "sphere";
  const testing::FirstSample sample = testing::bakeFirstSample(s, 200000);
  const std::size_t n = 32 * 32 * 32;
  ASSERT_EQ(sample.cells.size(), 2 * n);
  double g_sum = 0.0, f_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const float g = sample.cells[i].rgb[c], f = sample.cells[n + i].rgb[c];
      EXPECT_GE(f, g * (1.0f - 1e-5f) - 1e-9f) << i;
      g_sum += g, f_sum += f;
    }
  EXPECT_GT(f_sum, g_sum);
  // Cell (16, 16, 2): on the axis at z = -3.25, where the light from beyond the focus travels
  // within ~10 degrees of radially.
  const std::size_t axis = (std::size_t(2) * 32 + 16) * 32 + 16;
  ASSERT_GT(sample.cells[axis].rgb[0], 0.0f);
  EXPECT_NEAR(sample.cells[n + axis].rgb[0] / sample.cells[axis].rgb[0], 1.0, 0.03);
}

// Eq. 4 for one beam by brute force: a midpoint sum over `steps` steps of [0, t1] of the fluence
// Phi / (|a(lambda)| / 2 cos) from the characteristic polynomial of characteristic.h (an
// independent computation: its own two-plane frame), a barycentric inside test of each point, and
// the medium's attenuation of both paths (channel 0; the light's path from the beam's mean exit
// point, the view's from o; a medium everywhere).
// Over [t0, t1] (the view's path still measured from o).
double bruteForceBeam(const WaveBeam& beam, const glm::vec3& o, const glm::vec3& v, double t0, double t1, const Medium& medium,
                      int steps) {
  const glm::dvec3 S(beam.x[0]), d(beam.w[0]);
  const Characteristic<double> ch = tripletCharacteristic(S, d, glm::dvec3(beam.x[1]), glm::dvec3(beam.w[1]), glm::dvec3(beam.x[2]), glm::dvec3(beam.w[2]));
  glm::dvec3 wm(0.0), xm(0.0);
  for (int k = 0; k < 3; ++k) wm += glm::dvec3(beam.w[k]), xm += glm::dvec3(beam.x[k]) / 3.0;
  wm = glm::normalize(wm);
  const double phase = henyeyGreenstein(float(glm::dot(wm, -glm::dvec3(v))), medium.g);
  const double scattering = double(medium.scattering.x), extinction = double(medium.extinction().x);
  double brute = 0.0;
  const double dt = (t1 - t0) / steps;
  for (int n = 0; n < steps; ++n) {
    const double t = t0 + (n + 0.5) * dt;
    const glm::dvec3 x = glm::dvec3(o) + t * glm::dvec3(v);
    const double lambda = glm::dot(x - S, d);
    glm::dvec3 p[3];
    bool past = true;
    for (int k = 0; k < 3; ++k) {
      const double mu = (lambda - glm::dot(glm::dvec3(beam.x[k]) - S, d)) / glm::dot(glm::dvec3(beam.w[k]), d);
      past = past && mu >= 0.0;
      p[k] = glm::dvec3(beam.x[k]) + mu * glm::dvec3(beam.w[k]);
    }
    if (!past) continue;
    // Barycentric inside test in the plane (normal d).
    const double total = glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), d);
    const double b0 = glm::dot(glm::cross(p[1] - x, p[2] - x), d) / total, b1 = glm::dot(glm::cross(p[2] - x, p[0] - x), d) / total;
    if (b0 < 0.0 || b1 < 0.0 || 1.0 - b0 - b1 < 0.0) continue;
    const double fluence = 2.0 * double(beam.flux.x) / (std::fabs(ch.area2(lambda)) * glm::dot(wm, d));
    const double light = std::max(0.0, glm::dot(x - xm, wm));
    brute += scattering * phase * fluence * std::exp(-extinction * (t + light)) * dt;
  }
  return brute;
}
double bruteForceBeam(const WaveBeam& beam, const glm::vec3& o, const glm::vec3& v, float t1, const Medium& medium, int steps) {
  return bruteForceBeam(beam, o, v, 0.0, double(t1), medium, steps);
}

// The beam of the two tests below: converging towards a focus 2 units past its exit.
WaveBeam convergingBeam() {
  WaveBeam beam;
  const glm::vec3 focus(0.0f, 0.0f, -2.0f);
  const glm::vec3 corner[3] = {{0.1f, 0.0f, 0.0f}, {-0.05f, 0.09f, 0.0f}, {-0.05f, -0.08f, 0.0f}};
  for (int k = 0; k < 3; ++k) beam.x[k] = corner[k], beam.w[k] = glm::normalize(focus - corner[k]);
  beam.flux = glm::vec3(0.01f);
  return beam;
}

// The beam seen along a view ray that runs inside it: the integrated form (eq. 4) against brute
// force, and the one-sample form (eq. 5), which misses the 1/a growth along the ray by far more.
TEST(InscatterBeams, IntegratedFormIsExactAlongAConvergingBeam) {
  const WaveBeam beam = convergingBeam();
  const Medium medium = fog(0.1f, 0.05f, 0.3f);
  BeamInscatterSettings s;
  s.pieces = 64;  // T varies by exp(-0.15 * 1.7): the midpoint rule on ~50 parts is exact to ~1e-6
  // The view ray: from beside the beam's exit, slightly across its axis, stopping short of the focus.
  const glm::vec3 o(0.01f, 0.005f, 0.5f), v = glm::normalize(glm::vec3(0.005f, -0.004f, -1.0f));
  const float t1 = 2.2f;
  const glm::vec3 integrated = beamInscatter(beam, o, v, 0.0f, t1, 0.0f, medium, s);
  s.integral = BeamIntegral::OneSample;
  const glm::vec3 one = beamInscatter(beam, o, v, 0.0f, t1, 0.0f, medium, s);
  const double brute = bruteForceBeam(beam, o, v, t1, medium, 2000000);
  ASSERT_GT(brute, 0.0);
  std::printf("converging beam: integrated %.6g, one-sample %.6g, brute force %.6g\n", integrated.x, one.x, brute);
  EXPECT_NEAR(integrated.x / brute, 1.0, 1e-3);
  EXPECT_GT(std::fabs(one.x / brute - 1.0), 0.05);
}

// Eq. 4 takes as many parts as T needs (a part for each 0.01 of T's exponent over the interval,
// at most `pieces`, 4): the beam crossed sideways, ~0.2 units inside it, in thin fog (c_e 0.015:
// dE = 2 c_e 0.2 = 0.006, one part) and in a dense medium (c_e 0.9: dE 0.36, the most, four),
// against brute force over 4e6 steps. Tolerances: a part's midpoint T errs at second order where
// 1/|a| is nearly even over it, as across a beam away from its focus, (dE / parts)^2 / 24: 1.5e-6
// (one part) and 3.4e-4 (four); the brute force's steps meet the beam's sides to 2.5e-6 of the
// interval. Measured 1.8e-6 and 1.6e-5 relative; allowed 1e-5 and 1e-4.
TEST(InscatterBeams, PartsFollowTheAttenuation) {
  const WaveBeam beam = convergingBeam();
  const glm::vec3 o(-1.0f, 0.01f, -0.7f), v = glm::normalize(glm::vec3(1.0f, 0.0f, -0.05f));
  const float t1 = 2.0f;
  const Medium media[2] = {fog(0.01f, 0.005f, 0.3f), fog(0.5f, 0.4f, 0.3f)};
  const double allowed[2] = {1e-5, 1e-4};
  for (int m = 0; m < 2; ++m) {
    const Medium& medium = media[m];
    BeamInscatterSettings s;
    const glm::vec3 integrated = beamInscatter(beam, o, v, 0.0f, t1, 0.0f, medium, s);
    const double brute = bruteForceBeam(beam, o, v, t1, medium, 4000000);
    ASSERT_GT(brute, 0.0);
    std::printf("beam crossed sideways, c_e %.3f: integrated %.8g, brute force %.8g, relative %.2e\n",
                double(medium.extinction().x), double(integrated.x), brute, double(integrated.x) / brute - 1.0);
    EXPECT_NEAR(double(integrated.x) / brute, 1.0, allowed[m]);
  }
}

// A thin beam seen from far away, crossed sideways: the view ray is inside it for 1e-3 of a unit,
// 8 units from the eye. Where the view ray meets the beam's sides is found in float four rays
// at a time and then in double (beam_inscatter.cpp): a float root this far out is off by ~1e-6,
// which alone put this integral 2.4e-3 off. Against brute force over 4e6 steps of the 0.1
// around the beam (a step 2.5e-8, 2.5e-5 of the crossing, the midpoint sum's error at each side);
// measured 1.2e-7, allowed 1e-4.
TEST(InscatterBeams, AThinBeamFarAwayIsIntegratedInDouble) {
  WaveBeam beam;
  const glm::vec3 focus(0.0f, 0.0f, -40.0f);
  const glm::vec3 corner[3] = {{6e-4f, 0.0f, 0.0f}, {-3e-4f, 5e-4f, 0.0f}, {-3e-4f, -5e-4f, 0.0f}};
  for (int k = 0; k < 3; ++k) beam.x[k] = corner[k], beam.w[k] = glm::normalize(focus - corner[k]);
  beam.flux = glm::vec3(1e-6f);
  const Medium medium = fog(0.05f, 0.01f, 0.3f);
  const BeamInscatterSettings s;
  const glm::vec3 o(7.9f, 0.6f, -1.7f), target(0.0f, 1e-4f, -2.0f);
  const glm::vec3 v = glm::normalize(target - o);
  const double at = double(glm::length(target - o));
  const glm::vec3 integrated = beamInscatter(beam, o, v, float(at - 0.05), float(at + 0.05), 0.0f, medium, s);
  const double brute = bruteForceBeam(beam, o, v, at - 0.05, at + 0.05, medium, 4000000);
  ASSERT_GT(brute, 0.0);
  std::printf("thin beam 8 units away: integrated %.8g, brute force %.8g, relative %.2e\n", double(integrated.x), brute,
              double(integrated.x) / brute - 1.0);
  EXPECT_NEAR(double(integrated.x) / brute, 1.0, 1e-4);
}

// The live beam pass (paper 002's beams: the ray grid's triangles) against the closed form, at
// M = 64 with both integrals. Tolerance: the triangles that are no beam (2.7 % of the flux at
// M = 64, at the ball's silhouette) are dropped, and the piecewise-linear wavefront is off by
// O(delta^2); measured 0.57 % (eq. 4) and 0.60 % (eq. 5), allowed 1.5 %.
TEST(InscatterBeams, LiveMatchesTheClosedForm) {
  const Caster caster(testing::glassSphereScene().caster);
  const PinholeCamera camera = sideCamera();
  const Medium medium = fog();
  const std::vector<double> exact = closedFormRow(camera, medium);
  live::LiveSettings settings;
  settings.rays = 64;
  settings.fresnel = false;
  for (BeamIntegral integral : {BeamIntegral::Integrated, BeamIntegral::OneSample}) {
    live::BeamPassStats stats;
    const std::vector<glm::vec3> image = live::renderBeamsCpu(caster, kLight, camera, medium, settings, integral, 6.0f, &stats);
    std::vector<double> row(kRes);
    for (int i = 0; i < kRes; ++i) row[std::size_t(i)] = image[std::size_t(kRow) * kRes + std::size_t(i)].x;
    std::printf("live beams M = 64, %s: rel L1 %.4f, energy %.4f; %zu beams\n",
                integral == BeamIntegral::Integrated ? "eq. 4" : "eq. 5", relL1(row, exact), energyRatio(row, exact), stats.beams);
    EXPECT_LT(relL1(row, exact), 0.015);
    EXPECT_NEAR(energyRatio(row, exact), 1.0, 0.015);
  }
}

// A wavefront asset's beams are the live mode's (one evaluator): at its own light sample its
// in-scattering equals live's for the same M (live's triangles that are no beam dropped, as the
// asset's in-scattering drops them).
TEST(InscatterBeams, WavefrontAssetEqualsLiveAtItsSample) {
  SceneDesc scene = testing::glassSphereScene();
  scene.bake.volume.type = format::VolumeType::Wavefront;
  scene.bake.volume.rays = 64;
  scene.bake.volume.radius = 6.0f;
  scene.bake.symmetry = "sphere";
  const CausticAsset asset = testing::bakeRuntimeAsset(scene, "fog_wave.caustic");
  const CausticFrame frame = asset.prepare(kLight, glm::mat4(1.0f));
  ASSERT_TRUE(frame.valid);
  std::vector<WaveBeam> beams;
  ASSERT_TRUE(asset.frameBlendedBeams(frame, beams));
  const PinholeCamera camera = sideCamera();
  const Medium medium = fog();
  BeamInscatterSettings s;
  s.reach = 6.0f;
  std::vector<glm::vec3> baked(std::size_t(kRes) * kRes, glm::vec3(0.0f));
  (void)inscatterBeamsImage(beams.data(), beams.size(), camera, medium, s, baked.data(), 0, kRes);
  live::LiveSettings settings;
  settings.rays = 64;
  settings.fresnel = false;
  settings.non_beams = NonBeams::Dropped;
  const std::vector<glm::vec3> live_image = live::renderBeamsCpu(caster(scene), kLight, camera, medium, settings, BeamIntegral::Integrated, 6.0f);
  double diff = 0.0, sum = 0.0;
  for (std::size_t p = 0; p < baked.size(); ++p) diff += std::fabs(baked[p].x - live_image[p].x), sum += live_image[p].x;
  ASSERT_GT(sum, 0.0);
  // The asset stores rays in half floats: 1e-3 relative.
  EXPECT_LT(diff / sum, 2e-3);
}

// The ray-grid triangles that are no beam (their rays left on different paths: the ball's rim)
// carry light the beams alone miss; as photon segments (segment_splat.h, the reference's own
// estimator) the live frame keeps it. The ball in fog lit off-axis, seen from above and aside, at
// M = 64 against 1M reference photons: dropped, the beams are 4.9 % low in total; as photons
// 0.2 % high here. Allowed 3 %: the discretisation left at M = 64 (2.2 % on the view of
// `caustica view`'s demo, falling as 1/M), against the reference's own noise on a total of
// about 0.1 %; the dropped frame must be 3 % lower still.
TEST(InscatterBeams, TrianglesThatAreNoBeamGoDownAsPhotons) {
  const SceneDesc scene = testing::glassSphereScene();
  const Caster caster(scene.caster);
  const glm::vec3 light = glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
  PinholeCamera camera;
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(5.0f, 1.2f, -0.5f), glm::vec3(0.0f, -0.3f, -2.2f), 45.0f, 48, camera));
  const Medium medium = fog(0.05f, 0.01f, 0.3f);
  live::LiveSettings settings;
  settings.rays = 64;
  settings.fresnel = false;
  auto total = [](const std::vector<glm::vec3>& image) {
    double t = 0.0;
    for (const glm::vec3& v : image) t += v.x;
    return t;
  };
  const double reference =
      total(traceInscatterReference(caster, PathSettings{false, 8}, light, camera, medium, 1000000, 7, InscatterSettings{0.0f, 5.0f}).pixels);
  live::BeamPassStats stats;
  const double photons = total(live::renderBeamsCpu(caster, light, camera, medium, settings, BeamIntegral::Integrated, 5.0f, &stats));
  settings.non_beams = NonBeams::Dropped;
  const double dropped = total(live::renderBeamsCpu(caster, light, camera, medium, settings, BeamIntegral::Integrated, 5.0f));
  std::printf("beams against the reference's total: %.4f with the non-beams as photons (%zu points), %.4f dropped\n",
              photons / reference, stats.photon_points, dropped / reference);
  EXPECT_GT(stats.photon_points, 0u);
  EXPECT_NEAR(photons / reference, 1.0, 0.03);
  EXPECT_LT(dropped / reference, photons / reference - 0.03);
}

// The footprint (beam_footprint.h) only culls: every beam over every pixel ray gives the same image,
// for the side camera, for one looking up the axis into the beams (their footprints seen end-on)
// and for one among them (corners behind the eye: the bound clipped to the depth the camera can
// see it at, beam_footprint.h).
// The footprint is a provable bound with a 1/64-pixel margin, so a culled beam's integral is an
// exact zero and the sums are added in the same order: the images are equal to the bit. It also
// evaluates fewer beam-pixel pairs than the box of the same points (the GPU's test).
TEST(InscatterBeams, FootprintCullsNoLight) {
  const Caster caster(testing::glassSphereScene().caster);
  live::LiveSettings settings;
  settings.rays = 24;
  settings.fresnel = false;
  std::vector<WaveBeam> beams;
  rayGridBeams(live::traceRayGridCpu(caster, kLight, settings), beams);
  ASSERT_GT(beams.size(), 500u);
  const Medium medium = fog(0.05f, 0.02f, 0.4f);
  BeamInscatterSettings s;
  s.reach = 6.0f;
  PinholeCamera end_on, inside;
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(0.5f, 0.3f, -8.0f), glm::vec3(0.0f), 30.0f, 33, end_on));
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(0.3f, 0.2f, -2.0f), glm::vec3(0.0f, 0.0f, -4.0f), 70.0f, 17, inside));
  for (const PinholeCamera& camera : {sideCamera(), end_on, inside}) {
    const int res = camera.res;
    std::vector<glm::vec3> culled(std::size_t(res) * std::size_t(res), glm::vec3(0.0f)), all = culled;
    const std::size_t evaluated = inscatterBeamsImage(beams.data(), beams.size(), camera, medium, s, culled.data(), 0, res);
    std::size_t in_boxes = 0;
    for (const WaveBeam& beam : beams) {
      int rect[4];
      beamScreenRect(beam, camera, s, rect);
      in_boxes += std::size_t(std::max(0, rect[1] - rect[0] + 1)) * std::size_t(std::max(0, rect[3] - rect[2] + 1));
    }
    for (int j = 0; j < res; ++j)
      for (int i = 0; i < res; ++i) {
        const glm::vec3 v = camera.direction(float(i) + 0.5f, float(j) + 0.5f);
        float m0 = 0.0f, m1 = INFINITY, v0, v1;
        if (!medium.region.clip(camera.eye, v, m0, m1) || !raySphereInterval(camera.eye, v, s.centre, s.reach, v0, v1)) continue;
        for (const WaveBeam& beam : beams)
          all[std::size_t(j) * std::size_t(res) + std::size_t(i)] +=
              beamInscatter(beam, camera.eye, v, std::max(m0, v0), std::min(m1, v1), m0, medium, s);
      }
    double sum = 0.0;
    std::size_t differ = 0;
    for (std::size_t p = 0; p < all.size(); ++p) differ += culled[p] != all[p], sum += all[p].x;
    std::printf("footprint: %zu of %zu beam-pixel pairs evaluated (%zu in the boxes); %zu pixels differ\n", evaluated,
                beams.size() * all.size(), in_boxes, differ);
    EXPECT_GT(sum, 0.0);
    EXPECT_EQ(differ, 0u);
    EXPECT_LE(evaluated, in_boxes);
  }
}

// The fog of the demo's view (samples/glass_ball_fog.json: light off the axis, seen from beside
// and above the shaft) against the photon reference, 48^2 pixels, in the dim light around the
// cone (pixels where the reference is under 5 % of its peak). The ray-grid triangles at the
// ball's rim, whose rays leave on different paths or never leave, went down as photon segments:
// thin radial streaks above and left of the ball (fog_view.png's beams panel), light that is
// there in total (0.992 of the reference's) but on lines: per pixel 3.36 % off (rel. L1). As
// ghost beams (NonBeams::Ghosts) it spreads over the part of each triangle its path covers:
// 2.11 % per pixel, the total 1.0035 (the reference's noise there: 0.03 %). What remains is the
// one centre ray per pixel against the reference's pixel means and M = 128's sampling, on both.
// Held: the ghosts' per-pixel error at most 0.75 of the photons' (measured 0.63: a quarter less
// is what removing the streaks must give at least), their total within 1 % of the reference's
// (the centre rays' and M = 128's error on this dim light, which moved the photons' total by 0.8 %).
TEST(InscatterBeams, RimTrianglesDrawNoStreaks) {
  const Caster caster(testing::glassSphereScene().caster);
  const glm::vec3 light = glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
  PinholeCamera camera;
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(5.0f, 1.2f, -0.5f), glm::vec3(0.0f, -0.3f, -2.2f), 45.0f, 48, camera));
  const Medium medium = fog(0.05f, 0.01f, 0.3f);
  const InscatterImage ref = traceInscatterReference(caster, PathSettings{false, 8}, light, camera, medium, 1000000, 11);
  double peak = 0.0;
  for (const glm::vec3& v : ref.pixels) peak = std::max(peak, double(v.x));
  double error[2] = {0.0, 0.0}, total[2] = {0.0, 0.0};
  for (int m = 0; m < 2; ++m) {
    live::LiveSettings settings;
    settings.rays = 128;
    settings.fresnel = false;
    settings.non_beams = m == 0 ? NonBeams::Photons : NonBeams::Ghosts;
    const std::vector<glm::vec3> beams = live::renderBeamsCpu(caster, light, camera, medium, settings, BeamIntegral::Integrated, 6.0f);
    double dim_beams = 0.0, dim_ref = 0.0, dim_diff = 0.0;
    for (std::size_t p = 0; p < ref.pixels.size(); ++p)
      if (ref.pixels[p].x < 0.05 * peak)
        dim_beams += beams[p].x, dim_ref += ref.pixels[p].x, dim_diff += std::fabs(double(beams[p].x - ref.pixels[p].x));
    ASSERT_GT(dim_ref, 0.0);
    error[m] = dim_diff / dim_ref, total[m] = dim_beams / dim_ref;
    std::printf("%s: the dim light around the cone %.4f of the reference's there, per pixel rel L1 %.4f\n",
                m == 0 ? "photon segments" : "ghost beams", total[m], error[m]);
  }
  EXPECT_LT(error[1], 0.75 * error[0]);
  EXPECT_NEAR(total[1], 1.0, 0.01);
}

// The glass ball's beams along kLight at M = 64, no Fresnel: what the GPU beam-pass tests integrate.
std::vector<WaveBeam> ballBeams(const Caster& caster) {
  live::LiveSettings settings;
  settings.rays = 64;
  settings.fresnel = false;
  std::vector<WaveBeam> beams;
  rayGridBeams(live::traceRayGridCpu(caster, kLight, settings), beams);
  return beams;
}

// The Vulkan beam pass (live/shaders/inscatter_beams.comp, float) against the CPU's (double) on the
// same beams, both integrals, with and without absorption and anisotropy; and the whole live frame
// on the GPU (traced there too) against the closed form. Tolerance: float roundoff in the
// quadratics' coefficients (edges ~delta against positions ~1) and in the antiderivative (log1p of
// ratios): measured 3e-6 to 1.1e-5, allowed 1e-4 over the image.
TEST(InscatterBeams, VulkanMatchesTheCpu) {
  const Caster caster(testing::glassSphereScene().caster);
  live::VulkanLive gpu;
  const std::string why = testing::vulkanUnavailable([&] { gpu.init(caster); });
  if (!why.empty()) GTEST_SKIP() << "no Vulkan device: " << why;
  const PinholeCamera camera = sideCamera();
  const std::vector<WaveBeam> beams = ballBeams(caster);
  BeamInscatterSettings s;
  s.reach = 6.0f;
  for (const Medium& medium : {fog(), fog(0.1f, 0.2f, 0.6f)})
    for (BeamIntegral integral : {BeamIntegral::Integrated, BeamIntegral::OneSample}) {
      s.integral = integral;
      std::vector<glm::vec3> cpu(std::size_t(kRes) * kRes, glm::vec3(0.0f));
      (void)inscatterBeamsImage(beams.data(), beams.size(), camera, medium, s, cpu.data(), 0, kRes);
      const std::vector<glm::vec3> vk = gpu.inscatterBeams(beams, camera, medium, s);
      double diff = 0.0, sum = 0.0;
      for (std::size_t p = 0; p < cpu.size(); ++p)
        for (int c = 0; c < 3; ++c) diff += std::fabs(vk[p][c] - cpu[p][c]), sum += cpu[p][c];
      ASSERT_GT(sum, 0.0);
      std::printf("vulkan beams against the cpu's (%s): rel L1 %.2e\n", integral == BeamIntegral::Integrated ? "eq. 4" : "eq. 5", diff / sum);
      EXPECT_LT(diff / sum, 1e-4);
    }
  const std::vector<double> exact = closedFormRow(camera, fog());
  live::LiveSettings settings;
  settings.rays = 64;
  settings.fresnel = false;
  const std::vector<glm::vec3> frame = live::renderBeamsVulkan(gpu, caster, kLight, camera, fog(), settings, BeamIntegral::Integrated, 6.0f);
  std::vector<double> row(kRes);
  for (int i = 0; i < kRes; ++i) row[std::size_t(i)] = frame[std::size_t(kRow) * kRes + std::size_t(i)].x;
  std::printf("vulkan live frame, M = 64: rel L1 %.4f against the closed form\n", relL1(row, exact));
  EXPECT_LT(relL1(row, exact), 0.015);  // as the CPU's live frame (LiveMatchesTheClosedForm)
}

// The rasterised beam pass (inscatter_raster.vert / .frag: each beam's screen box drawn, each
// fragment integrating that beam) against the compute pass (inscatter_beams.comp) and the CPU on
// the same beams: the side view, a view along the shaft and one from inside it (beams whose
// footprint is the whole screen), each integral, with absorption and anisotropy. Both GPU passes
// run one function (inscatter_beam.glsl) per beam and pixel and sum in the beams' order (the
// compute pass in chunks of 1024): they differ by the float rounding of the sums and by the
// compilers' contractions (measured 8e-8 to 1.1e-7 rel. L1; held to 1e-5). Against the CPU's
// doubles the raster must be as close as the compute pass is (within 1e-5 of its error): float
// roundoff of the side view's quadratics is 1e-5 (VulkanMatchesTheCpu), of the end-on view's 5e-4
// for both passes (beams seen along their length: near-parallel edges).
TEST(InscatterBeams, RasterMatchesTheComputePass) {
  const Caster caster(testing::glassSphereScene().caster);
  live::VulkanLive gpu;
  const std::string why = testing::vulkanUnavailable([&] { gpu.init(caster); });
  if (!why.empty()) GTEST_SKIP() << "no Vulkan device: " << why;
  const std::vector<WaveBeam> beams = ballBeams(caster);
  BeamInscatterSettings s;
  s.reach = 6.0f;
  PinholeCamera end_on, inside;
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(0.5f, 0.3f, -8.0f), glm::vec3(0.0f), 30.0f, 33, end_on));
  ASSERT_TRUE(PinholeCamera::make(glm::vec3(0.3f, 0.2f, -2.0f), glm::vec3(0.0f, 0.0f, -4.0f), 70.0f, 17, inside));
  const struct {
    const char* name;
    PinholeCamera camera;
    BeamIntegral integral;
  } views[3] = {{"side", sideCamera(), BeamIntegral::Integrated}, {"end-on", end_on, BeamIntegral::OneSample}, {"inside", inside, BeamIntegral::Integrated}};
  const Medium medium = fog(0.1f, 0.2f, 0.6f);
  for (const auto& view : views) {
    s.integral = view.integral;
    const PinholeCamera& camera = view.camera;
    std::vector<glm::vec3> cpu(std::size_t(camera.res) * std::size_t(camera.res), glm::vec3(0.0f));
    (void)inscatterBeamsImage(beams.data(), beams.size(), camera, medium, s, cpu.data(), 0, camera.res);
    const std::vector<glm::vec3> compute = gpu.inscatterBeams(beams, camera, medium, s);
    const std::vector<glm::vec3> raster = gpu.rasterInscatterBeams(beams, camera, medium, s);
    ASSERT_EQ(raster.size(), cpu.size());
    double to_compute = 0.0, to_cpu = 0.0, compute_to_cpu = 0.0, sum = 0.0;
    for (std::size_t p = 0; p < cpu.size(); ++p)
      for (int c = 0; c < 3; ++c) {
        to_compute += std::fabs(raster[p][c] - compute[p][c]), to_cpu += std::fabs(raster[p][c] - cpu[p][c]);
        compute_to_cpu += std::fabs(compute[p][c] - cpu[p][c]), sum += cpu[p][c];
      }
    ASSERT_GT(sum, 0.0);
    std::printf("%s view, %s: raster against compute rel L1 %.2e; against the cpu raster %.2e, compute %.2e\n", view.name,
                view.integral == BeamIntegral::Integrated ? "eq. 4" : "eq. 5", to_compute / sum, to_cpu / sum, compute_to_cpu / sum);
    EXPECT_LT(to_compute / sum, 1e-5) << view.name;
    EXPECT_LT(to_cpu / sum, compute_to_cpu / sum + 1e-5) << view.name;
  }
  // No beams: a black image of the camera's size (the draw of none).
  const std::vector<glm::vec3> none = gpu.rasterInscatterBeams({}, sideCamera(), medium, s);
  ASSERT_EQ(none.size(), std::size_t(kRes) * kRes);
  for (const glm::vec3& v : none) ASSERT_EQ(v, glm::vec3(0.0f));
}

class InscatterCli : public testing::CliFixture {};

TEST_F(InscatterCli, BadRequestsAreOneLineErrors) {
  const std::string scene = std::string(CAUSTICA_SAMPLES) + "/glass_sphere.json";
  // A scene without a medium and no --medium.
  testing::CliResult r = run("reference " + scene + " --light 0,0,1 --inscatter --camera 4,0,-3,0,0,-3,30 --res 9 -o " + path("a.exr"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs a medium"), std::string::npos) << r.err;
  r = run("reference " + scene + " --light 0,0,1 --inscatter --res 9 --medium '{\"scattering\": 0.1}' -o " + path("a.exr"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--camera"), std::string::npos) << r.err;
  r = run("reference " + scene + " --light 0,0,1 --inscatter --camera 4,0,-3,0,0,-3,30 --res 9 --medium '{\"scattering\": -1}' -o " +
          path("a.exr"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("medium.scattering must be >= 0"), std::string::npos) << r.err;
  // An asset baked without the fluence channel.
  ASSERT_EQ(run("bake " + std::string(CAUSTICA_SOURCE_DIR) + "/tests/data/tiny_sphere.json -o " + path("t.caustic") + " --quiet").code, 0);
  r = run("render " + path("t.caustic") + " --light 0,0,1 --inscatter --camera 4,0,-3,0,0,-3,30 --res 9 --medium '{\"scattering\": 0.1}' -o " +
          path("b.exr"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no fluence channel"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("b.exr")));
}

// `caustica view` with a medium: its beams and reference layers are live's and reference's images
// (one code path: the same bits when nothing hides the medium), and a floor that hides part of
// the cone hides the same share of it from both. The share: the ratio of the in-scattered light
// with the floor cutting the cone (y = -0.25) to that without (y = -50), per method; the two ratios
// agree to 1 %: the reference's noise on an image total at 400000 photons is about 0.1 % (its
// points are many per photon), and the beams' dropped non-beam triangles (about 2 % of the flux at
// M = 64) cancel in the ratio, as they are dropped alike above and below the floor.
TEST_F(InscatterCli, ViewLayersAreLiveAndReferenceAndTheFloorHidesAlike) {
  const std::string scene = std::string(CAUSTICA_SAMPLES) + "/glass_ball_fog.json";
  const std::string cam = " --light 0,0,1 --camera 4,1.2,-2.75,0,-0.1,-2.75,30";
  const std::string common = scene + cam;
  auto view = [&](const std::string& floor, const std::string& dir) {
    std::filesystem::create_directories(path(dir));
    const testing::CliResult r = run("view " + common + " --rays 64 --photons 400000 --method beams,reference --width 33 --floor " + floor + " --layers " +
                                     path(dir) + " -o " + path(dir + ".png"));
    EXPECT_EQ(r.code, 0) << r.err;
    return r;
  };
  (void)view("-50", "open");
  const testing::CliResult cut = view("-0.25", "cut");
  EXPECT_NE(cut.out.find("\"method\":\"beams\""), std::string::npos) << cut.out;
  // 1. With nothing in the way, the layers are live's and reference's images, to the bit.
  ASSERT_EQ(run("live " + common + " --rays 64 --inscatter --res 33 -o " + path("live.exr")).code, 0);
  ASSERT_EQ(run("reference " + common + " --photons 400000 --inscatter --res 33 --quiet -o " + path("ref.exr")).code, 0);
  auto relL1 = [&](const std::string& a, const std::string& b) {
    const testing::CliResult r = run("compare " + path(a) + " " + path(b));
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out).value("rel_l1", -1.0) : -1.0;
  };
  EXPECT_EQ(relL1("open/beams_inscatter.exr", "live.exr"), 0.0);
  EXPECT_EQ(relL1("open/reference_inscatter.exr", "ref.exr"), 0.0);
  // 2. The floor hides the same share of the cone from both.
  auto energy = [&](const std::string& a, const std::string& b) {
    return nlohmann::json::parse(run("compare " + path(a) + " " + path(b)).out).value("energy_ratio", 0.0);
  };
  const double beams = energy("cut/beams_inscatter.exr", "open/beams_inscatter.exr"),
               reference = energy("cut/reference_inscatter.exr", "open/reference_inscatter.exr");
  std::printf("view: the floor leaves %.4f of the beams' in-scattering, %.4f of the reference's\n", beams, reference);
  EXPECT_LT(beams, 0.9);
  EXPECT_NEAR(beams / reference, 1.0, 0.01);
}

// The baked shafts that keep the cone: the fog ball's wavefront asset
// (samples/glass_ball_fog_wavefront.json: one light sample by symmetry, M = 256, 1.8 MB)
// integrates its stored beams along each view ray (eq. 4, each beam with its own direction for
// the phase function), where the 96^3 fluence grid of samples/glass_ball_fog.json (17.7 MB)
// averages the narrow cone over its cells and takes the phase function at a cell's mean
// direction. Along the demo's row through the axis against the closed form (exact per ray,
// ball_lens_inscatter.h): measured 0.26 % for the wavefront asset, 2.76 % for the grid. Held: the
// wavefront within 1 % (live's beams at M = 128 give 0.20 %; what is left is the sampling of M and
// the records' half floats) and under a third of the grid's.
TEST_F(InscatterCli, BakedBeamsKeepTheConeTheGridBlurs) {
  const std::string samples = std::string(CAUSTICA_SAMPLES);
  const std::string medium = " --medium '{\"scattering\": 0.05, \"absorption\": 0.01, \"g\": 0.3}'";
  const std::string row = " --light 0,0,1 --inscatter --camera 4,0,-2.75,0,0,-2.75,24 --res 65";
  ASSERT_EQ(run("reference " + samples + "/glass_ball_fog.json" + row + " --closed-form -o " + path("closed.exr")).code, 0);
  double error[2] = {0.0, 0.0};
  const char* recipe[2] = {"glass_ball_fog_wavefront", "glass_ball_fog"};
  for (int k = 0; k < 2; ++k) {
    const std::string asset = path(std::string(recipe[k]) + ".caustic"), image = path(std::string(recipe[k]) + ".exr");
    testing::CliResult r = run("bake " + samples + "/" + recipe[k] + ".json -o " + asset + " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    r = run("render " + asset + row + medium + " -o " + image);
    ASSERT_EQ(r.code, 0) << r.err;
    r = run("compare " + image + " " + path("closed.exr") + " --row 32");
    ASSERT_EQ(r.code, 0) << r.err;
    error[k] = nlohmann::json::parse(r.out).value("rel_l1", -1.0);
    std::printf("%s: the row through the cone %.4f rel. L1 off the closed form\n", recipe[k], error[k]);
  }
  EXPECT_GE(error[0], 0.0);
  EXPECT_LT(error[0], 0.01);
  EXPECT_LT(error[0], error[1] / 3.0);
}

// `live --inscatter --spp k^2` is the mean of a k x k grid of view rays in each pixel: the image
// at k times the resolution averaged in k x k blocks (to 1e-6 relative: the CSV's 9 digits and
// the order of a four-term float sum), not the one centre ray (which differs), and a count that
// is no square is refused rather than ignored.
TEST_F(InscatterCli, LiveSppAveragesAGridOfViewRaysInEachPixel) {
  const std::string common = std::string(CAUSTICA_SAMPLES) + "/glass_ball_fog.json --light 0,0,1 --camera 4,1.2,-2.75,0,-0.1,-2.75,30 --rays 48 --inscatter";
  ASSERT_EQ(run("live " + common + " --res 9 --spp 4 -o " + path("spp4.csv")).code, 0);
  ASSERT_EQ(run("live " + common + " --res 18 -o " + path("fine.csv")).code, 0);
  ASSERT_EQ(run("live " + common + " --res 9 -o " + path("spp1.csv")).code, 0);
  auto read = [&](const std::string& name) {
    std::vector<std::vector<double>> rows;
    std::ifstream in(path(name));
    for (std::string line; std::getline(in, line);) {
      std::vector<double> row;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
      rows.push_back(row);
    }
    return rows;
  };
  const auto spp4 = read("spp4.csv"), fine = read("fine.csv"), spp1 = read("spp1.csv");
  ASSERT_EQ(spp4.size(), 9u);
  ASSERT_EQ(fine.size(), 18u);
  double differs = 0.0, total = 0.0;
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9 * 3; ++x) {
      const int c = x % 3, px = x / 3;
      double mean = 0.0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) mean += fine[std::size_t(2 * y + dy)][std::size_t(3 * (2 * px + dx) + c)] / 4.0;
      ASSERT_NEAR(spp4[std::size_t(y)][std::size_t(x)], mean, 1e-6 * std::fabs(mean) + 1e-12) << "pixel " << px << ", " << y;
      differs += std::fabs(spp4[std::size_t(y)][std::size_t(x)] - spp1[std::size_t(y)][std::size_t(x)]);
      total += std::fabs(mean);
    }
  EXPECT_GT(total, 0.0);
  EXPECT_GT(differs, 1e-3 * total) << "the sub-pixel rays change the image";
  const testing::CliResult r = run("live " + common + " --res 9 --spp 3 -o " + path("bad.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("square number"), std::string::npos) << r.err;
}

// `live --inscatter --device vulkan` draws its beams by default and computes them with
// --gpu-beam-pass compute: the same image to float rounding (RasterMatchesTheComputePass: 1e-7
// measured, held to 1e-5 per pixel of the peak); the option is refused where it does nothing, as
// is --non-beams ghosts for the Vulkan receiver splat (photons only).
TEST_F(InscatterCli, LiveGpuBeamPassesGiveOneImage) {
  const std::string common = std::string(CAUSTICA_SAMPLES) + "/glass_ball_fog.json --light 0,0,1 --camera 4,1.2,-2.75,0,-0.1,-2.75,30 --rays 32 --res 16 --inscatter";
  testing::CliResult r = run("live " + common + " --gpu-beam-pass raster -o " + path("cpu.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--gpu-beam-pass chooses"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("cpu.csv")));
  // (and the Vulkan receiver splat takes no ghost beams: --non-beams ghosts there is refused)
  r = run("live " + std::string(CAUSTICA_SAMPLES) + "/glass_ball_fog.json --light 0,0,1 --plane 0,0,-3,0,0,1 --up 0,1,0 --extent 2 "
          "--res 8 --device vulkan --non-beams ghosts -o " + path("splat.exr"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is the CPU's splat"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("splat.exr")));
  r = run("live " + common + " --device vulkan -o " + path("raster.csv"));
  if (r.code != 0 && r.err.find("ulkan") != std::string::npos) GTEST_SKIP() << "no Vulkan device: " << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run("live " + common + " --device vulkan --gpu-beam-pass compute -o " + path("compute.csv")).code, 0);
  auto read = [&](const std::string& name) {
    std::vector<double> values;
    std::ifstream in(path(name));
    for (std::string line; std::getline(in, line);) {
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) values.push_back(std::stod(cell));
    }
    return values;
  };
  const std::vector<double> raster = read("raster.csv"), compute = read("compute.csv");
  ASSERT_EQ(raster.size(), 16u * 16u * 3u);
  ASSERT_EQ(compute.size(), raster.size());
  const double peak = *std::max_element(compute.begin(), compute.end());
  ASSERT_GT(peak, 0.0);
  for (std::size_t i = 0; i < raster.size(); ++i) EXPECT_NEAR(raster[i], compute[i], 1e-5 * peak) << "value " << i;
}

// The options that choose how the live mode takes its beams are refused, with one line and no
// file, where nothing would take them: --non-beams for point evaluations and for a view without
// the beams method, --gpu-pass for a bench without Vulkan.
TEST_F(InscatterCli, BeamOptionsAreRefusedWhereTheyDoNothing) {
  const std::string fog = std::string(CAUSTICA_SAMPLES) + "/glass_ball_fog.json";
  testing::CliResult r = run("live " + fog + " --light 0,0,1 --points --non-beams ghosts < /dev/null");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--points evaluates points"), std::string::npos) << r.err;
  r = run("view " + fog + " --method reference --photons 1000 --width 16 --non-beams photons -o " + path("v.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--non-beams is for --method beams"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("v.png")));
  r = run("bench inscatter " + fog + " --device cpu --gpu-pass raster --rays 8 --res 8");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--device has no vulkan"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// `bench inscatter` prints one JSON line per device (on Vulkan per beam pass), M and resolution, with the frame time and the
// coverage that explains it; a scene without a medium is refused.
TEST_F(InscatterCli, BenchInscatterPrintsOneLinePerFigure) {
  const std::string fog = std::string(CAUSTICA_SAMPLES) + "/glass_ball_fog.json";
  const testing::CliResult r = run("bench inscatter " + fog + " --device cpu --rays 16 24 --res 12 --repeats 1");
  ASSERT_EQ(r.code, 0) << r.err;
  std::stringstream lines(r.out);
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j["device"], "cpu");
    EXPECT_EQ(j["res"], 12);
    EXPECT_GT(j["frames_per_s"].get<double>(), 0.0);
    EXPECT_GT(j["beams"].get<int>(), 0);
    EXPECT_GT(j["beam_pixel_integrals"].get<int>(), 0);
  }
  EXPECT_EQ(count, 2);
  const testing::CliResult none = run("bench inscatter " + std::string(CAUSTICA_SAMPLES) + "/glass_sphere.json --device cpu --rays 16 --res 8");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("medium"), std::string::npos) << none.err;
  // On Vulkan a line per beam pass, the raster's with its time and image against the compute's.
  const testing::CliResult v = run("bench inscatter " + fog + " --device vulkan --rays 16 --res 12 --repeats 1");
  ASSERT_EQ(v.code, 0) << v.err;
  if (v.out.empty()) GTEST_SKIP() << "no Vulkan device: " << v.err;
  std::stringstream vk(v.out);
  std::vector<nlohmann::json> passes;
  for (std::string line; std::getline(vk, line);) passes.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(passes.size(), 2u);
  EXPECT_EQ(passes[0]["beam_pass"], "compute");
  EXPECT_EQ(passes[1]["beam_pass"], "raster");
  EXPECT_GT(passes[1]["beam_pass_ms"].get<double>(), 0.0);
  EXPECT_GT(passes[1]["raster_vs_compute"].get<double>(), 0.0);
  EXPECT_LT(passes[1]["raster_rel_l1"].get<double>(), 1e-5);  // as RasterMatchesTheComputePass
}

TEST_F(InscatterCli, ViewRefusesWhatItCannotShow) {
  const std::string fog = std::string(CAUSTICA_SAMPLES) + "/glass_ball_fog.json";
  testing::CliResult r = run("view " + fog + " --method baked -o " + path("a.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs the ASSET"), std::string::npos) << r.err;
  r = run("view " + fog + " --method beams,fog -o " + path("a.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'fog' is none of"), std::string::npos) << r.err;
  r = run("view " + fog + " --method beams --pose 0,0,0,0,30,0,1 -o " + path("a.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("take the scene as it is"), std::string::npos) << r.err;
  ASSERT_EQ(run("bake " + std::string(CAUSTICA_SOURCE_DIR) + "/tests/data/tiny_sphere.json -o " + path("t.caustic") + " --quiet").code, 0);
  r = run("view " + fog + " " + path("t.caustic") + " --width 16 -o " + path("b.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no fluence channel"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("a.png")) || std::filesystem::exists(path("b.png")));
}

// compare --row J measures one row; --block and --row reduce the --panel images as A and B.
TEST_F(InscatterCli, CompareRowAndPanelsReducedLikeTheImages) {
  auto image = [&](const std::string& name, float scale) {
    std::string text;
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 4; ++x) {
        const float v = scale * float(1 + x + 4 * y);
        text += (x ? "," : "") + std::to_string(v) + "," + std::to_string(v) + "," + std::to_string(v);
      }
      text += "\n";
    }
    return write(name, text);
  };
  const std::string a = image("a.csv", 1.0f), b = image("b.csv", 1.0f), c = image("c.csv", 2.0f);
  testing::CliResult r = run("compare " + c + " " + b + " --row 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out).value("energy_ratio", 0.0), 2.0) << r.out;
  r = run("compare " + a + " " + b + " --block 2 --panel " + c + " -o " + path("p.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).value("rel_l1", -1.0), 0.0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(path("p.png")));
  EXPECT_EQ(run("compare " + a + " " + b + " --row 4").code, 2);
}

}  // namespace
}  // namespace caustica
