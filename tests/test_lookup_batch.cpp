// CausticAsset::lookupBatch's eight-wide path (runtime/src/grid_lookup_simd.cpp) against the
// scalar lookup() it mirrors: the same IEEE operations in the same order, so the test asks for
// equality to the bit, in every encoding, both receiver-normal modes, all three methods, a posed
// caster lit between light samples, points inside, outside and on the edge of the lattice, and
// non-finite points. A count that is no multiple of eight exercises the scalar tail.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "support/sphere_assets.h"

namespace caustica::testing {
namespace {

struct Points {
  std::vector<glm::vec3> p, n;
};

// Random points of a cube 1.2 times the volume's (so some lie outside), random unit normals, and
// the awkward ones: the lattice's corner cells' centres and edges, NaN and infinite coordinates.
Points testPoints(const glm::mat4& world_from_object, float volume_radius, std::size_t count) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.2f * volume_radius, 1.2f * volume_radius);
  std::normal_distribution<float> g;
  Points out;
  for (std::size_t i = 0; i < count; ++i) {
    out.p.push_back(glm::vec3(world_from_object * glm::vec4(u(rng), u(rng), u(rng), 1.0f)));
    out.n.push_back(glm::normalize(glm::vec3(g(rng), g(rng), g(rng))));
  }
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const glm::vec3 odd[] = {glm::vec3(nan, 0, 0), glm::vec3(0, inf, 0), glm::vec3(-inf, 0, 1), glm::vec3(volume_radius),
                           glm::vec3(-volume_radius), glm::vec3(volume_radius, 0, -volume_radius), glm::vec3(0.0f)};
  for (std::size_t i = 0; i < std::size(odd); ++i) out.p[3 * i + 1] = glm::vec3(world_from_object * glm::vec4(odd[i], 1.0f));
  out.n[5] = glm::vec3(nan, 0, 0);
  return out;
}

TEST(LookupBatch, EqualsTheScalarLookupToTheBit) {
  if (!CausticAsset::lookupBatchIsSimd()) GTEST_SKIP() << "no AVX2 on this CPU: lookupBatch is the scalar loop itself";
  // A pose with rotation, translation and a uniform scale; the light between the twelve samples.
  glm::mat4 pose = glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, -1.1f, 2.0f));
  pose = glm::rotate(pose, 0.7f, glm::normalize(glm::vec3(0.3f, 1.0f, -0.4f)));
  pose = glm::scale(pose, glm::vec3(1.3f));
  const glm::vec3 light = glm::normalize(glm::vec3(0.3f, -0.8f, 0.45f));
  for (format::Encoding e : {format::Encoding::HalfRgbOct16, format::Encoding::Float32RgbOct16, format::Encoding::Rgb9e5Oct16}) {
    SceneDesc s = glassSphereScene(1.5f, 24, 3.0f);
    s.bake.photons = 100000;
    s.bake.volume.encoding = e;
    const CausticAsset asset = bakeRuntimeAsset(s, "lookup_batch.caustic");
    const Points pts = testPoints(pose, 3.0f, 20003);
    for (NormalMode mode : {NormalMode::Direction, NormalMode::Cosine})
      for (LookupMethod method : {LookupMethod::Rotated, LookupMethod::Blend, LookupMethod::Nearest}) {
        LookupOptions o;
        o.method = method;
        o.normal = mode;
        const CausticFrame frame = asset.prepare(light, pose, o);
        ASSERT_TRUE(frame.valid);
        std::vector<glm::vec3> batch(pts.p.size());
        asset.lookupBatch(frame, pts.p.data(), pts.n.data(), batch.data(), pts.p.size());
        int lit = 0;
        for (std::size_t i = 0; i < pts.p.size(); ++i) {
          const glm::vec3 one = asset.lookup(frame, pts.p[i], pts.n[i]);
          ASSERT_EQ(std::memcmp(&one, &batch[i], sizeof one), 0)
              << "encoding " << int(e) << " mode " << int(mode) << " method " << int(method) << " point " << i << ": lookup "
              << one.x << " " << one.y << " " << one.z << ", batch " << batch[i].x << " " << batch[i].y << " " << batch[i].z;
          lit += one.x > 0.0f;
        }
        // Not a comparison of zeros: the ball's caustic lights a good part of the volume. Measured
        // 2296-4223 of the 20003 points over the 18 cases (deterministic: fixed seeds, one bake per
        // encoding); bound 2000, a tenth of the points.
        EXPECT_GT(lit, 2000) << "encoding " << int(e) << " mode " << int(mode) << " method " << int(method);
      }
    // A frame prepared by another asset: zeros, as lookup() gives.
    const CausticAsset other = bakeRuntimeAsset(s, "lookup_batch_other.caustic");
    const CausticFrame foreign = other.prepare(light, pose);
    std::vector<glm::vec3> batch(64, glm::vec3(1.0f));
    asset.lookupBatch(foreign, pts.p.data(), pts.n.data(), batch.data(), batch.size());
    for (const glm::vec3& v : batch) EXPECT_EQ(v, glm::vec3(0.0f));
  }
}

}  // namespace
}  // namespace caustica::testing
