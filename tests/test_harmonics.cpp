// Spherical-harmonic volumes (paper 003 §4's compression over light directions; encoding sh_half):
// the basis against its closed forms, orthonormality and the addition theorem; the fit recovering
// any field of its order exactly; a baked asset's coefficients equal to the fit of the per-sample
// bake's cells; lookups evaluating that fit at the light, invariant under the pose; and the
// scenes, bakes and files that cannot be one refused. README "Spherical-harmonic volumes" measures
// the blur on the ball and the bunny.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/harmonic_fit.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/geodesic_sphere.h"
#include "caustica/octahedral.h"
#include "caustica/runtime.h"
#include "caustica/spherical_harmonics.h"
#include "support/bake_fixture.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<glm::dvec3> geodesicDirections(int level) {
  std::vector<glm::dvec3> out;
  const caustica::GeodesicSphere sphere(static_cast<std::uint32_t>(level));
  for (const glm::vec3& v : sphere.vertices()) out.push_back(glm::normalize(glm::dvec3(v)));
  return out;
}

double legendre(int l, double x) {
  double p0 = 1, p1 = x;
  if (l == 0) return p0;
  for (int k = 2; k <= l; ++k) {
    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1, p1 = p2;
  }
  return p1;
}

}  // namespace

// Bands 0-2 against their closed forms (to 1e-12 in double, rounding of a few products), the
// addition theorem sum_m Y_lm(a) Y_lm(b) = (2l + 1) / (4 pi) P_l(a . b) for every band to order 8
// (1e-12: it fixes every normalisation and the relative signs within a band), and orthonormality
// on 200 000 Fibonacci points with equal weights (2e-3: that rule's error for polynomials of
// degree 14 on the sphere; the Gram matrix's largest deviation here is 3e-4).
TEST(SphericalHarmonics, BasisHasItsClosedFormsAndIsOrthonormal) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  double Y[64], Yb[64];
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dvec3 a = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng))), b = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    caustica::harmonicBasis(8, a, Y);
    caustica::harmonicBasis(8, b, Yb);
    const double x = a.x, y = a.y, z = a.z;
    EXPECT_NEAR(Y[0], 0.5 / std::sqrt(kPi), 1e-12);
    EXPECT_NEAR(Y[1], std::sqrt(3 / (4 * kPi)) * y, 1e-12);
    EXPECT_NEAR(Y[2], std::sqrt(3 / (4 * kPi)) * z, 1e-12);
    EXPECT_NEAR(Y[3], std::sqrt(3 / (4 * kPi)) * x, 1e-12);
    EXPECT_NEAR(Y[4], std::sqrt(15 / (4 * kPi)) * x * y, 1e-12);
    EXPECT_NEAR(Y[6], std::sqrt(5 / (16 * kPi)) * (3 * z * z - 1), 1e-12);
    EXPECT_NEAR(Y[8], std::sqrt(15 / (16 * kPi)) * (x * x - y * y), 1e-12);
    for (int l = 0; l < 8; ++l) {
      double sum = 0;
      for (int m = -l; m <= l; ++m) sum += Y[l * l + l + m] * Yb[l * l + l + m];
      EXPECT_NEAR(sum, (2 * l + 1) / (4 * kPi) * legendre(l, glm::dot(a, b)), 1e-12) << "band " << l;
    }
  }
  // The float basis is the double one rounded.
  float Yf[64];
  caustica::harmonicBasis(8, glm::vec3(0.6f, 0.0f, 0.8f), Yf);
  caustica::harmonicBasis(8, glm::dvec3(0.6f, 0.0f, 0.8f), Y);
  for (int k = 0; k < 64; ++k) EXPECT_NEAR(Yf[k], Y[k], 2e-6) << k;
  // Orthonormality.
  const int N = 200000;
  std::vector<double> gram(64 * 64, 0.0);
  for (int i = 0; i < N; ++i) {
    const double z = 1 - (2 * i + 1.0) / N, r = std::sqrt(1 - z * z), phi = i * kPi * (3 - std::sqrt(5.0));
    caustica::harmonicBasis(8, glm::dvec3(r * std::cos(phi), r * std::sin(phi), z), Y);
    for (int p = 0; p < 64; ++p)
      for (int q = 0; q < 64; ++q) gram[std::size_t(p * 64 + q)] += Y[p] * Y[q] * 4 * kPi / N;
  }
  double worst = 0;
  for (int p = 0; p < 64; ++p)
    for (int q = 0; q < 64; ++q) worst = std::max(worst, std::fabs(gram[std::size_t(p * 64 + q)] - (p == q ? 1.0 : 0.0)));
  EXPECT_LT(worst, 2e-3);
}

// A field that is a combination of the fitted functions comes back exactly (least squares with
// as many or more samples than coefficients), at levels 2 and 3, to 1e-8: the ridge (1e-9 of the
// normal matrix's mean eigenvalue) biases a coefficient by that times the ratio of the mean to the
// smallest eigenvalue, at most 1.14 for these sets (numpy), and double rounding adds far less;
// too few samples are an error, never an underdetermined fit.
TEST(SphericalHarmonics, FitRecoversAnyFieldOfItsOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& [order, level] : {std::pair{2, 0}, std::pair{4, 2}, std::pair{8, 2}, std::pair{8, 3}}) {
    SCOPED_TRACE("order " + std::to_string(order) + " level " + std::to_string(level));
    const std::vector<glm::dvec3> dirs = geodesicDirections(level);
    const caustica::HarmonicFit fit(order, dirs);
    const int K = order * order;
    std::vector<double> c(static_cast<std::size_t>(K)), Y(static_cast<std::size_t>(K));
    for (double& v : c) v = u(rng);
    std::vector<double> f(dirs.size());
    for (std::size_t s = 0; s < dirs.size(); ++s) {
      caustica::harmonicBasis(order, dirs[s], Y.data());
      f[s] = 0;
      for (int k = 0; k < K; ++k) f[s] += c[std::size_t(k)] * Y[std::size_t(k)];
    }
    for (int k = 0; k < K; ++k) {
      double fitted = 0;
      for (std::size_t s = 0; s < dirs.size(); ++s) fitted += fit.weight(k, s) * f[s];
      EXPECT_NEAR(fitted, c[std::size_t(k)], 1e-8) << "coefficient " << k;
    }
  }
  EXPECT_THROW(caustica::HarmonicFit(8, geodesicDirections(1)), caustica::Error);  // 42 samples, 64 coefficients
  EXPECT_THROW(caustica::HarmonicFit(9, geodesicDirections(3)), caustica::Error);
}

namespace {

// The glass ball without symmetry (162 real samples of a caustic that turns with the light) in a
// small grid or shells, per sample (float) or fitted with spherical harmonics of `order`.
caustica::SceneDesc ballScene(caustica::format::VolumeType type, std::uint32_t order) {
  caustica::SceneDesc s = caustica::testing::glassSphereScene(1.5f, 12, 3.0f);
  s.bake.light_level = 2;
  s.bake.photons = 20000;
  s.bake.volume.type = type;
  s.bake.volume.shells = 6, s.bake.volume.level = 2;
  s.bake.volume.encoding = order > 0 ? caustica::format::Encoding::HarmonicHalf : caustica::format::Encoding::Float32RgbOct16;
  s.bake.volume.harmonic_order = order;
  return s;
}

}  // namespace

// The asset's coefficients are the fit of the per-sample bake's cells (the same photons): per cell
// and channel, a_k = sum_s P[k][s] f_s with f = (r, g, b, lum w), computed here in double from the
// float asset. Tolerance: half rounding of the stored coefficient (2^-11 relative) plus float
// accumulation over 162 samples, 2e-3 of the cell's largest coefficient + 1e-6. Then lookups at
// cell centres equal the fit evaluated at the light by hand (1e-4 relative: float sums of 16
// terms), and a posed frame gives what the unposed one does (rotation, translation, scale: 1e-4).
TEST(HarmonicAsset, StoresTheFitOfTheSamplesAndEvaluatesItAtTheLight) {
  for (const auto type : {caustica::format::VolumeType::Grid, caustica::format::VolumeType::Shells}) {
    SCOPED_TRACE(type == caustica::format::VolumeType::Grid ? "grid" : "shells");
    const caustica::format::AssetFile samples =
        caustica::testing::bakeToAsset(ballScene(type, 0), caustica::BakeOptions{}, "sh_samples.caustic");
    const std::string sh_path = caustica::testing::tempPath("sh_fit.caustic");
    {
      caustica::Baker baker(ballScene(type, 4), caustica::BakeOptions{});
      (void)baker.bakeToFile(sh_path);
    }
    caustica::format::AssetFile sh;
    ASSERT_TRUE(caustica::format::AssetFile::open(sh_path, sh).ok());
    const caustica::format::AssetView &a = samples.view(), &b = sh.view();
    ASSERT_EQ(b.sampleCount(), 1u);
    ASSERT_EQ(caustica::format::harmonicOrder(b.header()), 4u);
    ASSERT_EQ(a.sampleCount(), 162u);
    std::vector<glm::dvec3> dirs;
    for (const auto& l : a.lights()) dirs.emplace_back(l.direction[0], l.direction[1], l.direction[2]);
    const caustica::HarmonicFit fit(4, dirs);
    const std::uint64_t cells = a.cellsPerSample();
    ASSERT_EQ(b.payloadSize(0), cells * 16 * 6 * 2);
    std::size_t lit = 0;
    for (std::uint64_t c = 0; c < cells; ++c) {
      double expected[16][6] = {};
      for (std::size_t s = 0; s < a.sampleCount(); ++s) {
        const caustica::format::Cell cell = a.cell(s, c);
        const float lum = (cell.rgb[0] + cell.rgb[1] + cell.rgb[2]) / 3.0f;
        if (!(lum > 0.0f)) continue;
        const glm::vec3 w = caustica::decodeOctahedral(cell.dir[0], cell.dir[1]) * lum;
        const double f[6] = {cell.rgb[0], cell.rgb[1], cell.rgb[2], w.x, w.y, w.z};
        for (int k = 0; k < 16; ++k)
          for (int ch = 0; ch < 6; ++ch) expected[k][ch] += fit.weight(k, s) * f[ch];
      }
      double largest = 0;
      for (auto& row : expected)
        for (double v : row) largest = std::max(largest, std::fabs(v));
      lit += largest > 0;
      const std::uint8_t* p = b.payloadBytes(0) + c * 16 * 6 * 2;
      for (int k = 0; k < 16; ++k)
        for (int ch = 0; ch < 6; ++ch) {
          std::uint16_t h;
          std::memcpy(&h, p + 2 * (k * 6 + ch), 2);
          ASSERT_NEAR(caustica::format::halfToFloat(h), expected[k][ch], 2e-3 * largest + 1e-6) << "cell " << c << " k " << k << " ch " << ch;
        }
    }
    EXPECT_GT(lit, cells / 4);
    // Lookups: at points where the interpolation takes one cell alone, the fit at the light.
    caustica::CausticAsset asset;
    ASSERT_TRUE(asset.openFile(sh_path).ok());
    caustica::LookupOptions cosine;
    cosine.normal = caustica::NormalMode::Cosine;
    const glm::vec3 L = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
    const caustica::CausticFrame frame = asset.prepare(L, glm::mat4(1.0f), cosine);
    ASSERT_TRUE(frame.valid);
    float Y[16];
    caustica::harmonicBasis(4, L, Y);
    const glm::mat4 pose = glm::scale(glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(3, -1, 2)), 0.7f, glm::vec3(1, 2, 3)), glm::vec3(1.5f));
    const caustica::CausticFrame posed = asset.prepare(glm::mat3(pose) * L, pose, cosine);
    int compared = 0;
    for (std::uint64_t c = 0; c < cells; c += 7) {
      glm::vec3 p;
      std::uint64_t cell = c;
      if (type == caustica::format::VolumeType::Grid) {
        const int n = 12;
        const float h = 6.0f / n;
        p = glm::vec3(-3.0f) + (glm::vec3(float(c % n), float(c / n % n), float(c / (n * n))) + 0.5f) * h;
      } else {
        // A shell vertex, on its shell (a hair inside, so that the outermost stays in the volume):
        // the radial and barycentric weights are one there, to 1e-6.
        const caustica::GeodesicSphere sphere(2);
        const std::size_t V = sphere.vertices().size();
        p = glm::normalize(sphere.vertices()[c % V]) * b.shellRadii()[c / V] * (1.0f - 1e-6f);
      }
      const glm::vec3 n = glm::normalize(-p);  // facing O: the cosine factor is 1
      const glm::vec3 got = asset.lookup(frame, p, n);
      const std::uint8_t* q = b.payloadBytes(0) + cell * 16 * 6 * 2;
      glm::vec3 want(0.0f);
      for (int k = 0; k < 16; ++k)
        for (int ch = 0; ch < 3; ++ch) {
          std::uint16_t h;
          std::memcpy(&h, q + 2 * (k * 6 + ch), 2);
          want[ch] += Y[k] * caustica::format::halfToFloat(h);
        }
      want = glm::max(want, glm::vec3(0.0f));
      if (!(want.x > 0.0f)) continue;
      ++compared;
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(got[ch], want[ch], 1e-4f * want[ch] + 1e-6f) << "cell " << c;
      const glm::vec3 moved = asset.lookup(posed, glm::vec3(pose * glm::vec4(p, 1.0f)), glm::mat3(pose) * n / 1.5f);
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(moved[ch], got[ch], 1e-4f * got[ch] + 1e-6f) << "cell " << c;
    }
    EXPECT_GT(compared, 20);
  }
}

// What cannot be a spherical-harmonic asset is refused in one line: a symmetric caster (its one
// sample needs no fit), a vdb or wavefront volume, an order past 8 or without the encoding, the
// fluence channel, shards; and the runtime's GPU frame for one (no shader evaluates the fit).
TEST(HarmonicAsset, WhatCannotBeFittedIsRefused) {
  using caustica::Error;
  caustica::SceneDesc symmetric = ballScene(caustica::format::VolumeType::Grid, 4);
  symmetric.bake.symmetry = "auto";
  EXPECT_THROW(caustica::Baker(symmetric, caustica::BakeOptions{}), Error);
  caustica::SceneDesc coarse = ballScene(caustica::format::VolumeType::Grid, 8);
  coarse.bake.light_level = 1;  // 42 samples for 64 coefficients
  {
    caustica::Baker baker(coarse, caustica::BakeOptions{});
    EXPECT_THROW((void)baker.bakeToFile(caustica::testing::tempPath("coarse.caustic")), Error);
    const caustica::ShardSpec shard{0, 2};
    EXPECT_THROW((void)baker.bakeToFile(caustica::testing::tempPath("shard.caustic"), nullptr, nullptr, false, &shard), Error);
  }
  const char* bad[] = {
      R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "vdb", "encoding": "sh"}}})",
      R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "wavefront", "encoding": "sh"}}})",
      R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "grid", "sh_order": 4}}})",
      R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "grid", "encoding": "sh", "sh_order": 9}}})",
      R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "shells", "encoding": "sh", "fluence": true}}})",
  };
  for (const char* text : bad) EXPECT_THROW((void)caustica::parseScene(text, "."), Error) << text;
  const caustica::SceneDesc ok = caustica::parseScene(
      R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "shells", "encoding": "sh"}}, "medium": {"scattering": 0.1}})", ".");
  EXPECT_EQ(ok.bake.volume.harmonic_order, 4u);  // the default order
  EXPECT_FALSE(ok.bake.volume.fluence);          // a medium does not turn the channel on for a fit
}
