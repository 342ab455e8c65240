// The runtime lookup ([003] §5) against truth: exactness at sample directions, pose
// invariance, and the analytic glass ball between light samples against the closed form and the
// brute-force reference, for grid and shells and both receiver-normal modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/constants.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/octahedral.h"
#include "caustica/baker/receiver_reference.h"
#include "caustica/receiver_plane.h"
#include "support/ball_lens.h"
#include "support/sphere_assets.h"

namespace caustica::testing {
namespace {

// A glass cube seen askew: no symmetry, so every light sample differs.
SceneDesc cubeScene() {
  SceneDesc s;
  s.caster.shape = CasterDesc::Shape::Mesh;
  s.caster.mesh_path = std::string(CAUSTICA_SAMPLES) + "/meshes/cube.obj";
  s.caster.transform.rotate_deg = glm::vec3(20, 35, 10);
  s.bake.light_level = 1;
  s.bake.photons = 20000;
  s.bake.volume.resolution = 24;
  s.bake.fresnel = true;
  return s;
}

const CausticAsset& cubeAsset() {
  static const CausticAsset asset = bakeRuntimeAsset(cubeScene(), "runtime_cube.caustic");
  return asset;
}

std::vector<glm::vec3> randomPoints(std::mt19937& rng, int count, float radius) {
  std::uniform_real_distribution<float> u(-radius, radius);
  std::vector<glm::vec3> p(static_cast<std::size_t>(count));
  for (auto& q : p) q = glm::vec3(u(rng), u(rng), u(rng));
  return p;
}

glm::vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  return glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
}

// Light sample s of a dense grid asset at object point p with normal n, decoded here from the
// payload's bytes without the runtime's lookup code: the cell centres' trilinear interpolation
// (indices clamped at the border, zero outside the lattice) times the receiver-normal factor of
// docs/DESIGN.md "Conventions".
glm::vec3 decodedGridValue(const CausticAsset& asset, std::uint32_t s, const glm::vec3& p, const glm::vec3& n, const LookupOptions& o) {
  const format::AssetHeader& h = asset.header();
  const int res = int(h.grid_resolution);
  const glm::vec3 O(h.centre[0], h.centre[1], h.centre[2]);
  const double cell = 2.0 * h.volume_radius / res;
  const glm::dvec3 v = (glm::dvec3(p) - (glm::dvec3(O) - double(h.volume_radius))) / cell - 0.5;
  for (int a = 0; a < 3; ++a)
    if (v[a] < -0.5 || v[a] > res - 0.5) return glm::vec3(0.0f);
  glm::dvec3 rgb(0.0), dir(0.0);
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1.0;
    std::size_t index = 0, stride = 1;
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      const double f = v[a] - std::floor(v[a]);
      w *= bit ? f : 1.0 - f;
      index += std::size_t(std::clamp(int(std::floor(v[a])) + bit, 0, res - 1)) * stride;
      stride *= std::size_t(res);
    }
    const format::Cell c = format::decodeCell(h.encoding, assetView(asset).payloadBytes(s), index);
    rgb += w * glm::dvec3(c.rgb[0], c.rgb[1], c.rgb[2]);
    dir += w * (c.rgb[0] + c.rgb[1] + c.rgb[2]) / 3.0 * glm::dvec3(decodeOctahedral(c.dir[0], c.dir[1]));
  }
  const glm::dvec3 rel = glm::dvec3(p) - glm::dvec3(O);
  const glm::dvec3 n_fixed = -glm::normalize(rel);
  double factor;
  if (o.normal == NormalMode::Cosine) {
    factor = std::max(0.0, glm::dot(glm::dvec3(n), n_fixed));
  } else {
    if (!(glm::length(dir) > 0.0)) return glm::vec3(0.0f);
    const glm::dvec3 w = glm::normalize(dir);
    factor = std::max(0.0, -glm::dot(w, glm::dvec3(n))) / std::max(double(o.delta), -glm::dot(w, n_fixed));
  }
  return glm::vec3(rgb * factor);
}

TEST(Runtime, ExactAtSampleDirections) {
  // With L on a sample, every method returns that sample's own value (weight 1, no rotation),
  // against the payload decoded independently of the runtime (decodedGridValue).
  const CausticAsset& asset = cubeAsset();
  ASSERT_EQ(asset.header().volume_type, format::VolumeType::Grid);
  float largest_cell = 0.0f;
  for (std::uint32_t s = 0; s < asset.sampleCount(); ++s)
    for (std::uint64_t i = 0; i < assetView(asset).cellsPerSample(); ++i)
      for (float x : format::decodeCell(asset.header().encoding, assetView(asset).payloadBytes(s), i).rgb)
        largest_cell = std::max(largest_cell, x);
  std::mt19937 rng(5);
  const auto points = randomPoints(rng, 300, 2.0f);
  int nonzero = 0;
  for (std::uint32_t s = 0; s < asset.sampleCount(); s += 5) {
    const auto& d = assetView(asset).lights()[s].direction;
    for (LookupMethod m : {LookupMethod::Nearest, LookupMethod::Blend, LookupMethod::Rotated})
      for (NormalMode mode : {NormalMode::Direction, NormalMode::Cosine}) {
        LookupOptions opt;
        opt.method = m;
        opt.normal = mode;
        const CausticFrame frame = asset.prepare(glm::vec3(d[0], d[1], d[2]), glm::mat4(1.0f), opt);
        ASSERT_TRUE(frame.valid);
        // The sample itself, with all but a float rounding of the weight (the barycentric weights
        // of a vertex's direction leave ~1e-7 on its neighbours).
        float others = 1.0f;
        for (int k = 0; k < frame.count; ++k)
          if (frame.sample[k] == s) others = 1.0f - frame.weight[k];
        ASSERT_LT(others, 1e-5f);
        for (const glm::vec3& p : points) {
          const glm::vec3 n = randomUnit(rng);
          const glm::vec3 got = asset.lookup(frame, p, n), want = decodedGridValue(asset, s, p, n, opt);
          // float rounding of the composed transform moves the trilinear coordinate by ~1e-6
          // cells, and the runtime sums in float where this sums in double: 1e-4 relative; the
          // neighbours' weights add at most `others` times the largest value (the normal factor
          // is at most 1 / delta = 20 times a cell's).
          const float spill = others * 20.0f * largest_cell;
          for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(got[c], want[c], 1e-4f * (1.0f + std::fabs(want[c])) + spill) << p.x << " " << p.y << " " << p.z;
          nonzero += want.x > 0.0f;
        }
      }
  }
  EXPECT_GT(nonzero, 100) << "the test must look at lit points";
}

TEST(Runtime, PoseInvariance) {
  // Rotating, moving and scaling object, light and receiver together changes nothing.
  const CausticAsset& asset = cubeAsset();
  std::mt19937 rng(11);
  const auto points = randomPoints(rng, 2000, 2.5f);
  for (int trial = 0; trial < 4; ++trial) {
    const glm::vec3 L = randomUnit(rng);
    glm::mat4 pose = glm::translate(glm::mat4(1.0f), 5.0f * randomUnit(rng));
    pose = glm::rotate(pose, 2.0f * float(trial) + 0.3f, randomUnit(rng));
    pose = glm::scale(pose, glm::vec3(trial == 3 ? 1e3f : 0.37f + float(trial)));
    const glm::mat3 rot = glm::mat3(pose) / std::cbrt(glm::determinant(glm::mat3(pose)));
    for (LookupMethod m : {LookupMethod::Nearest, LookupMethod::Blend, LookupMethod::Rotated}) {
      LookupOptions opt;
      opt.method = m;
      const CausticFrame base = asset.prepare(L, glm::mat4(1.0f), opt);
      const CausticFrame moved = asset.prepare(rot * L, pose, opt);
      double diff = 0, sum = 0;
      for (const glm::vec3& p : points) {
        const glm::vec3 n = randomUnit(rng);
        const glm::vec3 a = asset.lookup(base, p, n);
        const glm::vec3 b = asset.lookup(moved, glm::vec3(pose * glm::vec4(p, 1.0f)), rot * n);
        diff += std::fabs(a.x - b.x), sum += a.x;
      }
      ASSERT_GT(sum, 0.0);
      // Only float rounding differs (trilinear coordinates to ~1e-5 cells at scale 1e3).
      EXPECT_LT(diff / sum, 1e-4) << "trial " << trial << " method " << int(m);
    }
  }
}

TEST(Runtime, OutsideTheVolumeIsZero) {
  const CausticAsset& asset = cubeAsset();
  const CausticFrame frame = asset.prepare(glm::vec3(0, 0, 1), glm::mat4(1.0f));
  const float R = asset.header().volume_radius;
  for (const glm::vec3& p : {glm::vec3(1.01f * R, 0, 0), glm::vec3(0, -1.2f * R, 0), glm::vec3(0, 0, -5 * R)})
    EXPECT_EQ(asset.lookup(frame, p, glm::vec3(0, 0, 1)), glm::vec3(0.0f));
  EXPECT_EQ(asset.lookup(CausticFrame{}, glm::vec3(0), glm::vec3(0, 0, 1)), glm::vec3(0.0f));  // invalid frame
}

// --- The analytic ball between light samples ------------------------------------------------

// The light direction farthest from every level-0 sample: a face centroid of the icosahedron.
glm::vec3 betweenSamples() {
  const GeodesicSphere g(0);
  const auto& f = g.faces()[0];
  return glm::normalize(g.vertices()[f[0]] + g.vertices()[f[1]] + g.vertices()[f[2]]);
}

constexpr double kPlaneDistance = 2.5;  // beyond the paraxial focus 1.5: no caustic singularity
constexpr float kExtent = 0.6f;
constexpr int kRes = 48;

ReceiverPlane planeBehind(const glm::vec3& L) {
  ReceiverPlane plane;
  const glm::vec3 up = std::fabs(L.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  EXPECT_TRUE(ReceiverPlane::make(-float(kPlaneDistance) * L, L, up, kExtent, kRes, plane));
  return plane;
}

using Errors = PlaneError;

Errors renderError(const CausticAsset& asset, const glm::vec3& L, LookupMethod m, NormalMode nm) {
  const ReceiverPlane plane = planeBehind(L);
  LookupOptions opt;
  opt.method = m;
  opt.normal = nm;
  return ballLensLookupError(asset, asset.prepare(L, glm::mat4(1.0f), opt), plane, kPlaneDistance);
}

TEST(RuntimeSphere, RotatedMatchesClosedFormBetweenSamplesAndBlendGhosts) {
  const glm::vec3 L = betweenSamples();
  for (format::VolumeType type : {format::VolumeType::Grid, format::VolumeType::Shells}) {
    const CausticAsset asset = bakeRuntimeAsset(sphereAssetScene(type), "runtime_sphere.caustic");
    const char* name = type == format::VolumeType::Grid ? "grid" : "shells";
    const Errors rot_dir = renderError(asset, L, LookupMethod::Rotated, NormalMode::Direction);
    const Errors rot_cos = renderError(asset, L, LookupMethod::Rotated, NormalMode::Cosine);
    const Errors blend = renderError(asset, L, LookupMethod::Blend, NormalMode::Direction);
    const Errors nearest = renderError(asset, L, LookupMethod::Nearest, NormalMode::Direction);
    std::printf("%s: rel L1 vs closed form: rotated+direction %.4f, rotated+cosine %.4f, blend %.4f (peak %.2f), "
                "nearest %.4f\n", name, rot_dir.rel_l1, rot_cos.rel_l1, blend.rel_l1, blend.peak_ratio, nearest.rel_l1);
    // Rotated + direction: the interpolation of the volume and photon noise only. Measured
    // 0.63 % (grid 64^3) and 0.48 % (24 shells of level 5) at 3e5 photons per sample; bound
    // 1.5 % (the noise of 3e5 independent photons over this plane would be ~1 %; a sample
    // misaligned by one cell gives > 10 %).
    EXPECT_LT(rot_dir.rel_l1, 0.015) << name;
    // Cosine rule ([003]): biased where light does not arrive radially; measured 3.3 % on
    // this plane for both volumes. Bound 5 %, and it
    // must be clearly worse than the stored direction.
    EXPECT_LT(rot_cos.rel_l1, 0.05) << name;
    EXPECT_GT(rot_cos.rel_l1, 2.0 * rot_dir.rel_l1) << name;
    // Blend: three faint offset copies of the caustic ([003] Figure 7): the peak falls
    // below half and the error is many times the rotated one.
    EXPECT_LT(blend.peak_ratio, 0.5) << name;
    EXPECT_GT(blend.rel_l1, 10.0 * rot_dir.rel_l1) << name;
    EXPECT_GT(nearest.rel_l1, 10.0 * rot_dir.rel_l1) << name;
  }
}

TEST(RuntimeSphere, RenderMatchesBruteForceReference) {
  const glm::vec3 L = betweenSamples();
  const CausticAsset asset = bakeRuntimeAsset(sphereAssetScene(format::VolumeType::Grid), "runtime_sphere_ref.caustic");
  const ReceiverPlane plane = planeBehind(L);
  Baker baker(glassSphereScene(), BakeOptions{0, 1});
  const ReferenceImage ref = traceReference(baker.caster(), baker.pathSettings(), L, plane, 2000000, 1);
  const double e = lookupRelL1(asset, asset.prepare(L, glm::mat4(1.0f)), plane, ref.pixels);
  std::printf("render vs reference (2e6 photons): rel L1 %.4f\n", e);
  // Measured 0.9 %: the render's own 0.6 % against the closed form plus the reference's noise
  // (2e6 stratified photons, ~0.3 %). Bound 2 %.
  EXPECT_LT(e, 0.02);
}

TEST(Reference, ConvergesToClosedFormAtMonteCarloRate) {
  const glm::vec3 L(0.0f, 0.0f, 1.0f);
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0, 0, -float(kPlaneDistance)), L, glm::vec3(0, 1, 0), kExtent, 24, plane));
  const BallLensProfile profile(kPlaneDistance, 1.0);
  // Exact pixel averages (8 x 8 sub-samples of the exact profile).
  std::vector<double> exact(std::size_t(plane.res) * plane.res);
  for (int j = 0; j < plane.res; ++j)
    for (int i = 0; i < plane.res; ++i) {
      double s = 0;
      for (int b = 0; b < 64; ++b) {
        const float du = ((b % 8) + 0.5f) / 8.0f - 0.5f, dv = ((b / 8) + 0.5f) / 8.0f - 0.5f;
        const glm::vec3 q = plane.pixelCentre(i, j) + (2.0f * kExtent / plane.res) * (du * plane.right + dv * plane.up);
        s += profile.at(glm::length(q - plane.centre));
      }
      exact[std::size_t(j) * plane.res + i] = s / 64.0;
    }
  Baker baker(glassSphereScene(), BakeOptions{0, 1});
  auto error = [&](std::uint64_t photons, std::uint64_t seed, double& predicted) {
    const ReferenceImage ref = traceReference(baker.caster(), baker.pathSettings(), L, plane, photons, seed);
    double l1 = 0, sum = 0, poisson = 0;
    const double photons_per_unit = double(photons) / kPi * plane.pixelArea();  // per pixel at E/E0 = 1
    for (std::size_t p = 0; p < exact.size(); ++p) {
      l1 += std::fabs(ref.pixels[p].x - exact[p]), sum += exact[p];
      const double lambda = exact[p] * photons_per_unit;            // expected photons in the pixel
      poisson += std::sqrt(2.0 * lambda / kPi) / photons_per_unit;  // E|X - lambda| for Poisson X
    }
    predicted = poisson / sum;
    return l1 / sum;
  };
  double pred1, pred4;
  const double e1 = error(100000, 3, pred1), e4 = error(400000, 3, pred4);
  std::printf("reference rel L1: %.5f at 1e5 photons (Poisson %.5f), %.5f at 4e5 (Poisson %.5f), ratio %.3f\n", e1,
              pred1, e4, pred4, e4 / e1);
  // Four times the photons: independent photons halve the error (Poisson prediction printed).
  // The stratified (Hammersley) photons do better: measured 0.0165 -> 0.0062, ratio 0.38, and
  // 5-7 times below the Poisson error. The test holds the ratio to the Monte-Carlo rate or
  // faster (0.5 + 20 % slack for the noise of the error estimate itself) and the error below
  // the Poisson prediction; a bias would show as a ratio near 1.
  EXPECT_LT(e4 / e1, 0.6);
  EXPECT_LT(e1, 1.2 * pred1);
  EXPECT_LT(e4, 1.2 * pred4);
}

}  // namespace
}  // namespace caustica::testing

namespace caustica::testing {
namespace {

TEST(LightDomain, BakesOnlyWhatTheDomainNeedsAndClampsOutside) {
  SceneDesc full = cubeScene();
  SceneDesc hemi = full;
  hemi.bake.domain.type = format::DomainType::Cone;
  hemi.bake.domain.axis = {0, 0, 1};
  hemi.bake.domain.cos_angle = 0.0f;  // the upper hemisphere
  SceneDesc list = full;
  list.bake.domain.type = format::DomainType::List;
  list.bake.domain.directions = {{0.0f, 0.6f, 0.8f}};
  const CausticAsset& a_full = cubeAsset();
  const CausticAsset a_hemi = bakeRuntimeAsset(hemi, "domain_hemi.caustic");
  const CausticAsset a_list = bakeRuntimeAsset(list, "domain_list.caustic");
  EXPECT_EQ(a_full.sampleCount(), 42u);
  EXPECT_LT(a_hemi.sampleCount(), 42u);
  EXPECT_EQ(a_list.sampleCount(), 3u);  // the three vertices of the triangle holding it
  // Inside the domain the subset asset holds exactly the same samples (a sample's photons
  // depend only on its geodesic index), so lookups agree bit for bit.
  std::mt19937 rng(2);
  const auto points = randomPoints(rng, 500, 2.0f);
  for (const glm::vec3& L : {glm::normalize(glm::vec3(0.3f, -0.2f, 0.9f)), glm::normalize(glm::vec3(0.9f, 0.1f, 0.05f))}) {
    const CausticFrame f_full = a_full.prepare(L, glm::mat4(1.0f)), f_hemi = a_hemi.prepare(L, glm::mat4(1.0f));
    EXPECT_FALSE(f_hemi.clamped);
    for (const glm::vec3& p : points) {
      const glm::vec3 n = randomUnit(rng);
      EXPECT_EQ(a_full.lookup(f_full, p, n), a_hemi.lookup(f_hemi, p, n));
    }
  }
  // Below the horizon: clamped to the edge, i.e. to the lowest direction of the domain.
  const glm::vec3 below = glm::normalize(glm::vec3(0.5f, 0.0f, -0.7f));
  const CausticFrame clamped = a_hemi.prepare(below, glm::mat4(1.0f));
  EXPECT_TRUE(clamped.clamped);
  const CausticFrame edge = a_full.prepare(glm::vec3(1.0f, 0.0f, 0.0f), glm::mat4(1.0f));
  for (const glm::vec3& p : points) EXPECT_EQ(a_hemi.lookup(clamped, p, glm::vec3(0, 0, 1)), a_full.lookup(edge, p, glm::vec3(0, 0, 1)));
  const CausticFrame l = a_list.prepare(glm::vec3(0.0f, 0.6f, 0.8f), glm::mat4(1.0f));
  EXPECT_FALSE(l.clamped);
  EXPECT_TRUE(a_list.prepare(glm::vec3(1.0f, 0.0f, 0.0f), glm::mat4(1.0f)).clamped);
}

}  // namespace
}  // namespace caustica::testing

// --- Runtime safety: what a game linking this can get wrong -------------------------------------

namespace caustica::testing {
namespace {

// The cube's asset as bytes in a 16-byte aligned buffer the test owns (an engine's allocation).
struct OwnedBytes {
  std::vector<std::uint64_t> words;
  std::size_t size = 0;
  [[nodiscard]] std::uint8_t* data() { return reinterpret_cast<std::uint8_t*>(words.data()); }
};
OwnedBytes cubeBytes() {
  Baker baker(cubeScene(), BakeOptions{0, 0});
  const std::string path = tempPath("runtime_bytes.caustic");
  (void)baker.bakeToFile(path, nullptr);
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  OwnedBytes out;
  out.size = bytes.size();
  out.words.assign(bytes.size() / 8 + 2, 0);
  std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

TEST(RuntimeSafety, NothingOpenIsHarmless) {
  const CausticAsset none;
  EXPECT_FALSE(none.isOpen());
  EXPECT_EQ(none.sampleCount(), 0u);  // an empty view, not a null dereference
  EXPECT_EQ(none.id(), 0u);
  const CausticFrame f = none.prepare(glm::vec3(0, 0, 1), glm::mat4(1.0f));
  EXPECT_FALSE(f.valid);
  EXPECT_EQ(none.lookup(f, glm::vec3(0), glm::vec3(0, 0, 1)), glm::vec3(0.0f));
  EXPECT_FALSE(none.verifySample(0).ok());
  CausticAsset closed = bakeRuntimeAsset(cubeScene(), "runtime_closed.caustic");
  closed.close();
  EXPECT_EQ(closed.sampleCount(), 0u);
}

TEST(RuntimeSafety, AFrameWorksWithTheAssetThatPreparedItOnly) {
  // Two assets of the very same bytes: the frame's sample indices and maps would fit either, and
  // still the other asset refuses it (a frame of an asset with fewer samples would read outside).
  OwnedBytes bytes = cubeBytes();
  CausticAsset a, b;
  ASSERT_TRUE(a.openMemory(bytes.data(), bytes.size).ok());
  ASSERT_TRUE(b.openMemory(bytes.data(), bytes.size).ok());
  EXPECT_NE(a.id(), b.id());
  const glm::vec3 L = glm::normalize(glm::vec3(0.2f, 0.9f, 0.3f));
  const CausticFrame fa = a.prepare(L, glm::mat4(1.0f)), fb = b.prepare(L, glm::mat4(1.0f));
  std::mt19937 rng(4);
  int lit = 0;
  for (const glm::vec3& p : randomPoints(rng, 4000, 2.0f)) {
    const glm::vec3 n = randomUnit(rng);
    const glm::vec3 own = a.lookup(fa, p, n);
    EXPECT_EQ(own, b.lookup(fb, p, n));
    EXPECT_EQ(b.lookup(fa, p, n), glm::vec3(0.0f));
    EXPECT_EQ(a.lookup(fb, p, n), glm::vec3(0.0f));
    lit += own.x > 0.0f;
  }
  EXPECT_GT(lit, 100);  // the comparison above saw light
}

TEST(RuntimeSafety, NonUniformScaleAndShearAreRefused) {
  const CausticAsset& asset = cubeAsset();
  const glm::vec3 L(0.0f, 0.0f, 1.0f);
  const glm::mat4 rot = glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  // Rotation, translation, one scale factor and a mirror are rigid enough: valid.
  for (const glm::mat4& ok : {rot, glm::scale(glm::translate(rot, glm::vec3(3, 4, 5)), glm::vec3(2.5f)),
                              glm::scale(rot, glm::vec3(-1.0f, 1.0f, 1.0f)), glm::scale(rot, glm::vec3(1.0f, 1.0f, 1.0004f))})
    EXPECT_TRUE(asset.prepare(L, ok).valid);
  glm::mat4 shear(1.0f);
  shear[1][0] = 0.2f;  // x += 0.2 y
  for (const glm::mat4& bad : {glm::scale(rot, glm::vec3(1.0f, 2.0f, 1.0f)), rot * shear, glm::scale(rot, glm::vec3(1.0f, 1.0f, 1.01f))}) {
    const CausticFrame f = asset.prepare(L, bad);
    EXPECT_FALSE(f.valid);
    EXPECT_TRUE(f.non_uniform);
    EXPECT_EQ(asset.lookup(f, glm::vec3(0), glm::vec3(0, 0, 1)), glm::vec3(0.0f));
  }
}

TEST(RuntimeSafety, BorrowedBytesAreReadInPlaceAndGiveTheSameLight) {
  OwnedBytes bytes = cubeBytes();
  CausticAsset borrowed, copied;
  ASSERT_TRUE(borrowed.openBorrowed(bytes.data(), bytes.size).ok());
  ASSERT_TRUE(copied.openMemory(bytes.data(), bytes.size).ok());
  // Zero copy: the payloads are the caller's bytes.
  for (std::size_t s = 0; s < borrowed.sampleCount(); ++s) {
    const std::uint8_t* p = assetView(borrowed).payloadBytes(s);
    EXPECT_TRUE(p >= bytes.data() && p + assetView(borrowed).payloadSize(s) <= bytes.data() + bytes.size) << s;
    EXPECT_FALSE(assetView(copied).payloadBytes(s) >= bytes.data() && assetView(copied).payloadBytes(s) < bytes.data() + bytes.size);
  }
  const glm::vec3 L = glm::normalize(glm::vec3(-0.4f, 0.3f, 0.8f));
  const CausticFrame fb = borrowed.prepare(L, glm::mat4(1.0f)), fc = copied.prepare(L, glm::mat4(1.0f));
  std::mt19937 rng(5);
  for (const glm::vec3& p : randomPoints(rng, 2000, 2.0f)) {
    const glm::vec3 n = randomUnit(rng);
    EXPECT_EQ(borrowed.lookup(fb, p, n), copied.lookup(fc, p, n));
  }
}

TEST(RuntimeSafety, PayloadChecksumsUpFrontOrOnFirstUse) {
  OwnedBytes bytes = cubeBytes();
  CausticAsset probe;
  ASSERT_TRUE(probe.openBorrowed(bytes.data(), bytes.size).ok());
  // Corrupt one byte in the middle of light sample k's payload.
  const std::uint32_t k = 5;
  const std::size_t at = std::size_t(assetView(probe).payloadBytes(k) - bytes.data()) + assetView(probe).payloadSize(k) / 2;
  const glm::vec3 Lk(assetView(probe).lights()[k].direction[0], assetView(probe).lights()[k].direction[1],
                     assetView(probe).lights()[k].direction[2]);
  probe.close();
  bytes.data()[at] ^= 0x40;
  // Up front (the default): the open fails and names the sample.
  CausticAsset strict;
  const Status s = strict.openBorrowed(bytes.data(), bytes.size);
  EXPECT_EQ(s.code, format::ErrorCode::Corrupted);
  EXPECT_NE(s.message.find("checksum"), std::string::npos) << s.message;
  // On first use: the open succeeds; a frame that needs sample k is invalid and says why, one
  // that does not is fine.
  OpenOptions lazy;
  lazy.verify = PayloadVerification::OnFirstUse;
  CausticAsset asset;
  ASSERT_TRUE(asset.openBorrowed(bytes.data(), bytes.size, lazy).ok());
  LookupOptions nearest;
  nearest.method = LookupMethod::Nearest;
  const CausticFrame bad = asset.prepare(Lk, glm::mat4(1.0f), nearest);
  EXPECT_FALSE(bad.valid);
  EXPECT_TRUE(bad.corrupted);
  EXPECT_FALSE(asset.verifySample(k).ok());
  const CausticFrame good = asset.prepare(-Lk, glm::mat4(1.0f), nearest);  // the opposite sample
  EXPECT_TRUE(good.valid);
  EXPECT_TRUE(asset.verifySample(good.sample[0]).ok());
}

}  // namespace
}  // namespace caustica::testing
