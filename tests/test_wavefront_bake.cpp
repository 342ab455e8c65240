// Wavefront bakes behave as volume bakes do (issue: "light domains, --resume ... work as for
// volumes"): an interrupted bake resumes to the same bytes as one never interrupted, and a light
// domain bakes only the samples it needs, each the same as in the full asset, so lookups inside
// the domain agree bit for bit and lights outside it are clamped to its edge.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/observer.h"
#include "caustica/runtime.h"
#include "support/sphere_assets.h"

namespace caustica::testing {
namespace {

// The prism (several paths, ghost beams) at level 1, 32 rays a side, with derivatives.
SceneDesc prismWavefront() { return wavefrontMeshScene("prism.obj", 1, 32); }

std::vector<char> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Cancels the bake once `after` samples are done.
struct CancelAfter : BakeObserver {
  std::uint32_t after;
  explicit CancelAfter(std::uint32_t n) : after(n) {}
  bool progress(std::uint64_t, std::uint64_t, std::uint32_t samples_done, std::uint32_t) override { return samples_done < after; }
};

TEST(WavefrontBake, ResumesToTheSameBytes) {
  const SceneDesc scene = prismWavefront();
  const std::string whole = tempPath("wave_whole.caustic"), resumed = tempPath("wave_resumed.caustic");
  (void)Baker(scene, BakeOptions{2, 0}).bakeToFile(whole, nullptr);
  // Cancelled after 15 of 42 samples, keeping the partial file; then resumed.
  BakeOptions keep{2, 0};
  keep.keep_partial = true;
  CancelAfter cancel(15);
  EXPECT_THROW((void)Baker(scene, keep).bakeToFile(resumed, &cancel), Error);
  const BakeSummary s = Baker(scene, keep).bakeToFile(resumed, nullptr, nullptr, /*resume=*/true);
  EXPECT_GE(s.resumed, 15u) << "the partial file's finished samples are kept";
  EXPECT_LT(s.resumed, 42u);
  const std::vector<char> a = readAll(whole), b = readAll(resumed);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "a resumed wavefront bake differs from one never interrupted";
  for (const std::string& p : {whole, resumed, resumed + ".partial", resumed + ".partial.journal"}) std::remove(p.c_str());
}

TEST(WavefrontBake, LightDomainBakesOnlyWhatItNeeds) {
  SceneDesc full = prismWavefront(), hemi = full;
  hemi.bake.domain.type = format::DomainType::Cone;
  hemi.bake.domain.axis = {0, 0, 1};
  hemi.bake.domain.cos_angle = 0.0f;  // the upper hemisphere
  const CausticAsset a_full = bakeRuntimeAsset(full, "wave_domain_full.caustic");
  const CausticAsset a_hemi = bakeRuntimeAsset(hemi, "wave_domain_hemi.caustic");
  EXPECT_EQ(a_full.sampleCount(), 42u);
  EXPECT_LT(a_hemi.sampleCount(), 42u);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const float reach = a_full.header().volume_radius;
  const glm::vec3 O(a_full.header().centre[0], a_full.header().centre[1], a_full.header().centre[2]);
  int lit = 0;
  for (const glm::vec3& L : {glm::normalize(glm::vec3(0.3f, -0.2f, 0.9f)), glm::normalize(glm::vec3(0.9f, 0.1f, 0.05f))}) {
    const CausticFrame f_full = a_full.prepare(L, glm::mat4(1.0f)), f_hemi = a_hemi.prepare(L, glm::mat4(1.0f));
    ASSERT_TRUE(f_full.valid && f_hemi.valid);
    EXPECT_FALSE(f_hemi.clamped);
    // Points behind the prism along the light (where its caustic is), random normals facing it.
    for (int i = 0; i < 400; ++i) {
      const glm::vec3 p = O - (0.5f + 0.5f * (u(rng) + 1.0f)) * L * (0.5f * reach) + 0.4f * reach * glm::vec3(u(rng), u(rng), u(rng));
      const glm::vec3 n = glm::normalize(L + 0.5f * glm::vec3(u(rng), u(rng), u(rng)));
      const glm::vec3 a = a_full.lookup(f_full, p, n), b = a_hemi.lookup(f_hemi, p, n);
      EXPECT_EQ(a, b) << "point " << i;
      if (a.x > 0.0f) ++lit;
    }
  }
  EXPECT_GT(lit, 50) << "too few lit points for the comparison to mean anything";
  // Below the horizon: clamped to the domain's edge.
  EXPECT_TRUE(a_hemi.prepare(glm::normalize(glm::vec3(0.5f, 0.0f, -0.7f)), glm::mat4(1.0f)).clamped);
}

}  // namespace
}  // namespace caustica::testing
