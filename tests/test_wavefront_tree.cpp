// The beam tree of a wavefront light sample culls no beam (format/wavefront_layout.h "WaveNode"):
// at random points and normals the tree's lookup (wavefrontValue) equals the sum over every beam
// of the sample (wavefrontBeams, no tree at all), for cone and frustum nodes, at the sample's own
// light and with the rays moved by derivative angles as large as a level-1 blend gives. A bound
// that is too tight anywhere, or grown too little for the moves, drops a beam there, and the
// tree's sum falls short of the brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "caustica/runtime.h"
#include "caustica/wavefront_lookup.h"
#include "caustica/wavefront_point_index.h"
#include "caustica/wavefront_splat.h"
#include "support/bake_fixture.h"
#include "support/sphere_assets.h"

namespace caustica {
namespace {

// Every beam's flux density at (p, n), as wavefront_lookup.cpp's leaves compute it, but over the
// whole list of beams.
glm::vec3 everyBeam(const std::vector<WaveBeam>& beams, const glm::vec3& p, const glm::vec3& n) {
  PointReceiver at;
  if (!PointReceiver::make(p, n, at)) return glm::vec3(0.0f);
  glm::vec3 sum(0.0f);
  for (const WaveBeam& b : beams) {
    glm::vec2 q[3];
    bool all = true;
    for (int c = 0; c < 3 && all; ++c) all = at.crossing(b.x[c], b.w[c], q[c]);
    float bary[3], area2;
    if (all && footprintHoldsOrigin(q, bary, area2)) sum += b.flux / (0.5f * std::fabs(area2));
  }
  return sum;
}

// The bound tests' query points: even i a random point of the ball of radius 3 r_b around
// `centre` with a random normal (most unlit: the culling); odd i a point near a random beam's
// axis, `t0` to `t0 + dt` along its mean direction, the normal against it (lit: the bounds at
// their tightest).
struct QueryPoints {
  std::mt19937 rng;
  std::uniform_real_distribution<float> u{-1.0f, 1.0f};
  explicit QueryPoints(unsigned seed) : rng(seed) {}
  glm::vec3 unit() {
    glm::vec3 d;
    do d = glm::vec3(u(rng), u(rng), u(rng));
    while (glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-4f);
    return glm::normalize(d);
  }
  void make(int i, const std::vector<WaveBeam>& beams, const glm::vec3& centre, float r_b, float t0, float dt, glm::vec3& p,
            glm::vec3& n) {
    if (i % 2 == 0) {
      glm::vec3 v;
      do v = glm::vec3(u(rng), u(rng), u(rng));
      while (glm::dot(v, v) > 1.0f);
      p = centre + 3.0f * r_b * v, n = unit();
      return;
    }
    const WaveBeam& b = beams[std::size_t(rng()) % beams.size()];
    const float t = t0 * r_b + dt * r_b * (0.5f + 0.5f * u(rng));
    const glm::vec3 w_mean = glm::normalize(b.w[0] + b.w[1] + b.w[2]);
    p = (b.x[0] + b.x[1] + b.x[2]) / 3.0f + t * w_mean;
    n = glm::normalize(-w_mean + 0.3f * unit());
  }
};

struct TreeCase {
  const char* name;
  std::string mesh;
  std::uint32_t rays;
};

void PrintTo(const TreeCase& c, std::ostream* os) { *os << c.name; }

class WavefrontTree : public ::testing::TestWithParam<TreeCase> {};

// Two casters: the prism (three faces: several paths per block, ghost beams) and the bunny (folds,
// total internal reflection, rays of one block spread past 78 degrees: cone nodes beside
// frustum nodes). Half the points are random in the asset's reach (most unlit: the culling), half
// on beams, near a random beam's axis at a random depth with the normal against it (lit: the
// bounds at their tightest). The tolerance, 1e-4 of the brute-force value plus 1e-6 of the
// largest, is float summation order (the same terms are added in another order); a culled beam
// costs a whole beam's density, at least 1e-3 of the value on these grids.
TEST_P(WavefrontTree, CullsNoBeam) {
  const TreeCase& c = GetParam();
  const SceneDesc s = testing::wavefrontMeshScene(c.mesh, 0, c.rays);
  const format::AssetFile f = testing::bakeToAsset(s, BakeOptions{2, 0}, std::string("tree_") + c.name + ".caustic");
  const format::AssetHeader& h = f.view().header();
  const float r_b = h.bounding_radius, spacing = 2.0f * r_b / float(h.grid_resolution);
  QueryPoints points_at(7);
  int frusta = 0, cones = 0, lit = 0, points = 0;
  for (std::size_t sample = 0; sample < f.view().sampleCount(); sample += 4) {
    const format::WavefrontPayload& w = f.view().wavefront(sample);
    for (std::uint32_t k = 0; k < w.sheet[0].node_count; ++k) (w.node(0, k).frustum ? frusta : cones)++;
    // At the sample's light, and moved by angles up to 0.2 rad (a level-1 triangle's corners are
    // up to 0.37 rad from its centre, so a blend moves its samples by up to that much).
    for (const glm::vec2 a : {glm::vec2(0.0f), glm::vec2(0.12f, -0.05f), glm::vec2(-0.03f, 0.19f)}) {
      std::vector<WaveBeam> beams;
      wavefrontBeams(w, 0, spacing, a, beams);
      ASSERT_FALSE(beams.empty());
      for (int i = 0; i < 300; ++i) {
        WavefrontQuery q;
        q.a = a;
        q.spacing = spacing;
        q.max_sheets = 1;
        points_at.make(i, beams, glm::vec3(0.0f), r_b, 0.2f, 2.5f, q.p, q.n);  // relative to O
        const glm::vec3 tree = wavefrontValue(w, q), brute = everyBeam(beams, q.p, q.n);
        const float scale = std::max({brute.x, brute.y, brute.z});
        ++points;
        if (scale > 0.0f) ++lit;
        for (int ch = 0; ch < 3; ++ch)
          ASSERT_NEAR(tree[ch], brute[ch], 1e-4f * brute[ch] + 1e-6f * scale + 1e-12f)
              << c.name << " sample " << sample << " a (" << a.x << ", " << a.y << ") point " << i;
      }
    }
  }
  std::printf("%s: %d frustum and %d cone nodes, %d of %d points lit\n", c.name, frusta, cones, lit, points);
  EXPECT_GT(frusta, 0);
  EXPECT_GT(lit, points / 4) << "too few lit points to test the bounds where they matter";
  if (std::string(c.name) == "bunny") {
    EXPECT_GT(cones, 0) << "the bunny should need cone nodes too";
  }
}

// The frame's point index (WavefrontPointIndex: the samples' beams moved once, under bounds fitted
// to the moved rays) gives CausticAsset::lookup's values on both casters, at lights between
// level-1 samples (three samples blended, each moved by its derivatives), at random points and at
// points on the frame's beams, with the same tolerance as above (the same terms in another order).
// A second prepare() of the same frame, or of the same light under another pose, rebuilds nothing.
TEST_P(WavefrontTree, PointIndexEqualsTheAssetsLookup) {
  const TreeCase& c = GetParam();
  const SceneDesc s = testing::wavefrontMeshScene(c.mesh, 1, c.rays);
  const CausticAsset asset = testing::bakeRuntimeAsset(s, std::string("index_") + c.name + ".caustic");
  const format::AssetHeader& h = asset.header();
  const glm::vec3 O(h.centre[0], h.centre[1], h.centre[2]);
  const float r_b = h.bounding_radius;
  QueryPoints points_at(11);
  auto& u = points_at.u;
  auto& rng = points_at.rng;
  WavefrontPointIndex index;
  int lit = 0, points = 0;
  for (int light = 0; light < 4; ++light) {
    const glm::vec3 L = points_at.unit();
    const CausticFrame frame = asset.prepare(L, glm::mat4(1.0f));
    ASSERT_TRUE(frame.valid);
    ASSERT_EQ(frame.count, 3);
    if (light % 2 == 0) {
      ASSERT_TRUE(index.prepare(asset, frame));
    } else {  // its steps from threads of their own, as an engine's job system runs them
      const int steps = index.begin(asset, frame);
      ASSERT_GE(steps, 1);
      EXPECT_EQ(index.lookup(O, L), glm::vec3(0.0f));  // not live before finish()
      std::vector<std::thread> builders;
      ASSERT_LE(steps, WavefrontPointIndex::kMaxSteps);
      bool built[WavefrontPointIndex::kMaxSteps] = {};
      for (int i = 0; i < steps; ++i) builders.emplace_back([&, i] { built[i] = index.buildStep(i); });
      for (std::thread& th : builders) th.join();
      for (int i = 0; i < steps; ++i) EXPECT_TRUE(built[i]);
      ASSERT_TRUE(index.finish());
    }
    EXPECT_GE(index.rebuilt(), 1);
    std::vector<WaveBeam> beams;
    ASSERT_TRUE(asset.frameBlendedBeams(frame, beams));
    for (int i = 0; i < 400; ++i) {
      glm::vec3 p, n;
      points_at.make(i, beams, O, r_b, 0.2f, 1.2f, p, n);
      const glm::vec3 fast = index.lookup(p, n), slow = asset.lookup(frame, p, n);
      const float scale = std::max({slow.x, slow.y, slow.z});
      ++points, lit += scale > 0.0f;
      for (int ch = 0; ch < 3; ++ch)
        ASSERT_NEAR(fast[ch], slow[ch], 1e-4f * slow[ch] + 1e-6f * scale + 1e-12f) << c.name << " light " << light << " point " << i;
    }
    // lookup() is const: four threads at once give the one thread's values.
    std::vector<glm::vec3> pts(256), serial(256);
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = O + 2.0f * r_b * glm::vec3(u(rng), u(rng), u(rng)), serial[i] = index.lookup(pts[i], L);
    std::vector<std::vector<glm::vec3>> par(4, std::vector<glm::vec3>(pts.size()));
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t)
      pool.emplace_back([&, t] {
        for (std::size_t i = 0; i < pts.size(); ++i) par[std::size_t(t)][i] = index.lookup(pts[i], L);
      });
    for (std::thread& th : pool) th.join();
    for (int t = 0; t < 4; ++t) EXPECT_EQ(par[std::size_t(t)], serial);
    // The same frame again, then the same light under another pose: nothing rebuilt, the pose's lookups.
    ASSERT_TRUE(index.prepare(asset, frame));
    EXPECT_EQ(index.rebuilt(), 0);
    const glm::mat4 pose = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, -1.0f, 2.0f));
    const CausticFrame moved = asset.prepare(L, pose);
    ASSERT_TRUE(index.prepare(asset, moved));
    EXPECT_EQ(index.rebuilt(), 0);
    const glm::vec3 p = glm::vec3(pose * glm::vec4(O - 1.5f * r_b * L, 1.0f));
    const glm::vec3 fast = index.lookup(p, L), slow = asset.lookup(moved, p, L);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(fast[ch], slow[ch], 1e-4f * slow[ch] + 1e-9f);
  }
  std::printf("%s: %d of %d points lit, %zu beams in the index (%.1f MB)\n", c.name, lit, points, index.beamCount(), index.bytes() / 1e6);
  EXPECT_GT(lit, points / 4);
}

INSTANTIATE_TEST_SUITE_P(Casters, WavefrontTree,
                         ::testing::Values(TreeCase{"prism", "prism.obj", 32}, TreeCase{"bunny", "bunny.obj", 48}),
                         [](const ::testing::TestParamInfo<TreeCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace caustica
