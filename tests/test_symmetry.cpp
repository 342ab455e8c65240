// Symmetry: detection rules (baker/include/caustica/baker/symmetry.h), one sample for a sphere,
// polar samples for an axially symmetric caster, and lookups exact under the symmetry.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/constants.h"
#include "caustica/baker/receiver_reference.h"
#include "caustica/baker/error.h"
#include "caustica/baker/symmetry.h"
#include "caustica/format/asset_reader.h"
#include "support/ball_lens.h"
#include "support/sphere_assets.h"

namespace caustica::testing {
namespace {

// An ellipsoid of revolution (semi-axes 1, 1, c; the oblate spheroid: c = 0.6), a UV mesh of
// 96 x 48: axially symmetric about z, a sphere for c = 1.
std::string spheroidObj(double c = 0.6, const std::string& name = "spheroid.obj") {
  const std::string path = tempPath(name);
  std::ofstream f(path);
  const int nu = 96, nv = 48;
  f << "v 0 0 " << c << "\n";
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double v = kPi * j / nv, u = 2 * kPi * i / nu;
      f << "v " << std::sin(v) * std::cos(u) << " " << std::sin(v) * std::sin(u) << " " << c * std::cos(v) << "\n";
    }
  f << "v 0 0 " << -c << "\n";
  auto id = [&](int j, int i) { return 2 + (j - 1) * nu + (i % nu); };
  for (int i = 0; i < nu; ++i) f << "f 1 " << id(1, i) << " " << id(1, i + 1) << "\n";
  for (int j = 1; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i)
      f << "f " << id(j, i) << " " << id(j + 1, i) << " " << id(j + 1, i + 1) << " " << id(j, i + 1) << "\n";
  const int last = 2 + (nv - 1) * nu;
  for (int i = 0; i < nu; ++i) f << "f " << last << " " << id(nv - 1, i + 1) << " " << id(nv - 1, i) << "\n";
  return path;
}

CasterGeometry meshCaster(const std::string& path, glm::vec3 rotate_deg = glm::vec3(0.0f)) {
  CasterDesc d;
  d.shape = CasterDesc::Shape::Mesh;
  d.mesh_path = path;
  d.transform.rotate_deg = rotate_deg;
  return buildCaster(d);
}

TEST(Symmetry, Detection) {
  CasterDesc sphere;
  EXPECT_EQ(detectSymmetry(buildCaster(sphere)).type, format::Symmetry::Sphere);
  const std::string samples = CAUSTICA_SAMPLES;
  EXPECT_EQ(detectSymmetry(meshCaster(samples + "/meshes/cube.obj")).type, format::Symmetry::None);
  EXPECT_EQ(detectSymmetry(meshCaster(samples + "/meshes/prism.obj")).type, format::Symmetry::None);
  EXPECT_EQ(detectSymmetry(meshCaster(samples + "/meshes/bunny.obj")).type, format::Symmetry::None);
  // The ring band, also tilted: axial, about its own axis.
  const DetectedSymmetry ring = detectSymmetry(meshCaster(samples + "/meshes/ring.obj", glm::vec3(30, 0, 20)));
  ASSERT_EQ(ring.type, format::Symmetry::Axial);
  const glm::vec3 z = glm::vec3(glm::rotate(glm::rotate(glm::mat4(1.0f), glm::radians(20.0f), glm::vec3(0, 0, 1)),
                                            glm::radians(30.0f), glm::vec3(1, 0, 0)) * glm::vec4(0, 0, 1, 0));
  EXPECT_GT(std::fabs(glm::dot(ring.axis, z)), 1.0f - 1e-5f);
  const std::string spheroid = spheroidObj();
  const DetectedSymmetry s = detectSymmetry(meshCaster(spheroid));
  EXPECT_EQ(s.type, format::Symmetry::Axial);
  EXPECT_GT(std::fabs(s.axis.z), 1.0f - 1e-5f);
  std::remove(spheroid.c_str());
}

TEST(Symmetry, SphereNeedsOneSampleAndIsExactEverywhere) {
  SceneDesc scene = sphereAssetScene(format::VolumeType::Grid);
  scene.bake.symmetry = "auto";
  const CausticAsset asset = bakeRuntimeAsset(scene, "sym_sphere.caustic");
  ASSERT_EQ(asset.sampleCount(), 1u);
  EXPECT_EQ(asset.header().symmetry, format::Symmetry::Sphere);
  // Any light direction: the one sample rotated onto it, for every method (the closed form of
  // test_runtime's plane behind the ball).
  for (const glm::vec3& L : {glm::normalize(glm::vec3(0.3f, -0.7f, 0.2f)), glm::vec3(0, 0, -1)}) {
    ReceiverPlane plane;
    ASSERT_TRUE(ReceiverPlane::make(-2.5f * L, L, std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), 0.6f, 32, plane));
    for (LookupMethod m : {LookupMethod::Nearest, LookupMethod::Blend, LookupMethod::Rotated}) {
      LookupOptions opt;
      opt.method = m;
      const CausticFrame frame = asset.prepare(L, glm::mat4(1.0f), opt);
      // As the rotated lookup of twelve samples (0.6 %), for every method now: bound 1.5 %.
      EXPECT_LT(ballLensLookupError(asset, frame, plane).rel_l1, 0.015) << "method " << int(m);
    }
  }
}

// "symmetry": "sphere" forced on a sphere mesh away from the origin rotates about the mesh's own
// centre, as the detected symmetry does: the same frame (O, r_b) and the same lookups, to the bit.
// (The forced mode once kept the default centre (0, 0, 0): O 3.7 away from the ball.)
TEST(Symmetry, ForcedSphereSymmetryRotatesAboutTheMeshsCentre) {
  const std::string obj = spheroidObj(1.0, "sym_ball.obj");
  SceneDesc scene;
  scene.caster.shape = CasterDesc::Shape::Mesh;
  scene.caster.mesh_path = obj;
  scene.caster.transform.translate = glm::vec3(3.0f, 1.5f, -1.0f);
  scene.caster.material.ior = glm::vec3(1.5f);
  scene.bake.photons = 20000;
  scene.bake.fresnel = false;
  scene.bake.volume.resolution = 24;
  SceneDesc forced = scene;
  scene.bake.symmetry = "auto";
  forced.bake.symmetry = "sphere";
  const CausticAsset detected = bakeRuntimeAsset(scene, "sym_ball_auto.caustic");
  const CausticAsset asserted = bakeRuntimeAsset(forced, "sym_ball_forced.caustic");
  std::remove(obj.c_str());
  const format::AssetHeader &a = detected.header(), &b = asserted.header();
  ASSERT_EQ(a.symmetry, format::Symmetry::Sphere);
  ASSERT_EQ(b.symmetry, format::Symmetry::Sphere);
  EXPECT_NEAR(a.centre[0], 3.0f, 1e-3f);  // the ball's centre, not the origin
  EXPECT_NEAR(a.bounding_radius, 1.0f, 1e-3f);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(a.centre[std::size_t(k)], b.centre[std::size_t(k)]) << k;
  EXPECT_EQ(a.bounding_radius, b.bounding_radius);
  const glm::vec3 L = glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f));
  const CausticFrame fa = detected.prepare(L, glm::mat4(1.0f)), fb = asserted.prepare(L, glm::mat4(1.0f));
  int lit = 0;
  for (int k = 0; k < 400; ++k) {
    const glm::vec3 p = glm::vec3(3.0f, 1.5f, -1.0f) - (1.4f + 0.004f * float(k)) * L +
                        0.3f * glm::vec3(std::sin(0.37f * float(k)), std::cos(0.53f * float(k)), std::sin(0.71f * float(k)));
    const glm::vec3 va = detected.lookup(fa, p, L), vb = asserted.lookup(fb, p, L);
    EXPECT_EQ(va, vb) << k;
    lit += va.x > 0.0f;
  }
  EXPECT_GT(lit, 100);  // the points sample the caustic, not empty space
}

// The scene hash (what --reuse compares) covers the frame and the samples the symmetry chose: the
// ring under "auto" (axial) and "none" hash apart, so neither bake's samples can be copied into the
// other's (the hash once left the symmetry out); a coarser geodesic level hashes alike (its samples
// are the finer level's first). Every resolved header field that shapes a payload moves the hash.
TEST(Symmetry, TheSceneHashCoversTheFrameTheSymmetryChose) {
  SceneDesc none;
  none.caster.shape = CasterDesc::Shape::Mesh;
  none.caster.mesh_path = std::string(CAUSTICA_SAMPLES) + "/meshes/ring.obj";
  none.caster.material.type = format::MaterialType::Metal;
  none.bake.light_level = 1;
  none.bake.photons = 2000;
  none.bake.volume.resolution = 12;
  none.bake.symmetry = "none";
  SceneDesc axial = none, finer = none;
  axial.bake.symmetry = "auto";
  finer.bake.light_level = 2;
  const Baker a(axial, BakeOptions{1, 0}), b(none, BakeOptions{1, 0}), c(finer, BakeOptions{1, 0});
  ASSERT_EQ(a.header().symmetry, format::Symmetry::Axial);
  EXPECT_NE(a.header().scene_hash, b.header().scene_hash);
  EXPECT_EQ(b.header().scene_hash, c.header().scene_hash);

  const std::string path = tempPath("hash_none.caustic");
  (void)Baker(none, BakeOptions{1, 0}).bakeToFile(path, nullptr);
  format::AssetFile old;
  ASSERT_TRUE(format::AssetFile::open(path, old).ok());
  EXPECT_THROW((void)Baker(axial, BakeOptions{1, 0}).bakeToFile(tempPath("hash_axial.caustic"), nullptr, &old.view()), Error);
  std::remove(path.c_str());
  EXPECT_FALSE(std::ifstream(tempPath("hash_axial.caustic")).good());

  const CasterGeometry& g = b.caster().geometry();
  const format::AssetHeader& h0 = b.header();
  auto hash = [&](const format::AssetHeader& h) { return sceneHash(g, none, h, b.symmetryAxis(), b.shellRadii(), 0.01f); };
  const std::uint64_t base = hash(h0);
  const std::function<void(format::AssetHeader&)> changes[] = {
      [](auto& h) { h.centre[1] += 1e-3f; },          [](auto& h) { h.bounding_radius *= 1.001f; },
      [](auto& h) { h.symmetry = format::Symmetry::Sphere; }, [](auto& h) { h.volume_radius += 0.1f; },
      [](auto& h) { h.grid_resolution += 1; },        [](auto& h) { h.encoding = format::Encoding::Float32RgbOct16; },
      [](auto& h) { h.photons_per_sample += 1; },     [](auto& h) { h.seed += 1; },
      [](auto& h) { h.max_bounces += 1; },            [](auto& h) { h.fresnel ^= 1u; },
      [](auto& h) { h.ior[2] += 0.01f; },             [](auto& h) { h.channels ^= format::kChannelFluence; },
      [](auto& h) { h.light_extinction[0] += 0.1f; }, [](auto& h) { h.lod_levels += 1; }};
  for (std::size_t k = 0; k < std::size(changes); ++k) {
    format::AssetHeader h = h0;
    changes[k](h);
    EXPECT_NE(hash(h), base) << "header change " << k;
  }
  format::AssetHeader level = h0;
  level.geodesic_level += 2;
  EXPECT_EQ(hash(level), base);
}

TEST(Symmetry, AxialCasterBakesPolarSamplesAndRotatesAboutTheAxis) {
  const std::string obj = spheroidObj();
  SceneDesc scene;
  scene.caster.shape = CasterDesc::Shape::Mesh;
  scene.caster.mesh_path = obj;
  scene.bake.light_level = 2;  // K = 21 polar samples, 9 degrees apart
  scene.bake.photons = 400000;
  scene.bake.fresnel = false;
  scene.bake.volume.resolution = 64;
  scene.bake.symmetry = "auto";
  const CausticAsset asset = bakeRuntimeAsset(scene, "sym_axial.caustic");
  ASSERT_EQ(asset.header().symmetry, format::Symmetry::Axial);
  ASSERT_EQ(asset.sampleCount(), axialSampleCount(2));
  Baker baker(scene, BakeOptions{0, 1});
  // A light at a sample's polar angle (k = 4: 36 degrees) but another azimuth: the lookup is
  // that sample rotated about the axis, exact by symmetry; a wrong rotation would mirror or
  // turn the caustic. Measured against brute force on a plane behind the spheroid.
  const double theta = kPi * 4 / 20;
  double errors[2];
  for (int which = 0; which < 2; ++which) {
    const double phi = which == 0 ? 0.0 : 1.1;  // azimuth 0 is the samples' own half-plane
    const format::SymmetryAxis& ax = assetView(asset).symmetryAxis();
    const glm::vec3 a(ax.axis[0], ax.axis[1], ax.axis[2]), e(ax.reference[0], ax.reference[1], ax.reference[2]);
    const glm::vec3 f = glm::cross(a, e);
    const glm::vec3 L = glm::normalize(float(std::cos(theta)) * a +
                                       float(std::sin(theta)) * (float(std::cos(phi)) * e + float(std::sin(phi)) * f));
    ReceiverPlane plane;
    ASSERT_TRUE(ReceiverPlane::make(-2.2f * L, L, std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), 0.8f, 32, plane));
    const ReferenceImage ref = traceReference(baker.caster(), baker.pathSettings(), L, plane, 2000000, 5);
    errors[which] = lookupRelL1(asset, asset.prepare(L, glm::mat4(1.0f)), plane, ref.pixels);
  }
  std::printf("axial spheroid against brute force: rel L1 %.4f in the samples' half-plane, %.4f at azimuth 63 deg\n",
              errors[0], errors[1]);
  // The rotated azimuth must be as good as the samples' own half-plane: measured 9.4 % there and
  // 8.8 % at 63 degrees (the 64^3 grid, cells 0.09 wide, smooths the spheroid's caustic; a
  // mirrored or mis-turned lookup is off by > 50 %). Bounds 15 % and that + 1 %.
  EXPECT_LT(errors[0], 0.15);
  EXPECT_LT(errors[1], errors[0] + 0.01);
  std::remove(obj.c_str());
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

TEST(Symmetry, AxialAssetHonoursALightDomain) {
  // The ring band (axial about z) lit only from above: the polar samples up to the horizon and
  // one below it are baked; inside the domain lookups equal the full axial asset's bit for bit.
  SceneDesc scene;
  scene.caster.shape = CasterDesc::Shape::Mesh;
  scene.caster.mesh_path = std::string(CAUSTICA_SAMPLES) + "/meshes/ring.obj";
  scene.caster.material.type = format::MaterialType::Metal;
  scene.bake.light_level = 1;  // K = 11 polar samples, 18 degrees apart
  scene.bake.photons = 20000;
  scene.bake.volume.resolution = 24;
  SceneDesc upper = scene;
  upper.bake.domain.type = format::DomainType::Cone;
  upper.bake.domain.axis = {0, 0, 1};
  upper.bake.domain.cos_angle = 0.0f;
  const CausticAsset full = bakeRuntimeAsset(scene, "axial_full.caustic");
  const CausticAsset part = bakeRuntimeAsset(upper, "axial_upper.caustic");
  ASSERT_EQ(full.header().symmetry, format::Symmetry::Axial);
  EXPECT_EQ(full.sampleCount(), 11u);
  EXPECT_EQ(part.sampleCount(), 7u);  // theta = 0 ... 108 degrees
  const glm::vec3 L = glm::normalize(glm::vec3(0.6f, 0.3f, 0.5f));
  const CausticFrame ff = full.prepare(L, glm::mat4(1.0f)), fp = part.prepare(L, glm::mat4(1.0f));
  EXPECT_FALSE(fp.clamped);
  for (int k = 0; k < 200; ++k) {
    const glm::vec3 p(0.9f * std::sin(0.37f * k), 0.9f * std::cos(0.53f * k), -0.2f + 0.002f * k);
    EXPECT_EQ(full.lookup(ff, p, glm::vec3(0, 0, 1)), part.lookup(fp, p, glm::vec3(0, 0, 1)));
  }
  EXPECT_TRUE(part.prepare(glm::vec3(0.0f, 0.6f, -0.8f), glm::mat4(1.0f)).clamped);
}

}  // namespace
}  // namespace caustica::testing
