// Same scene and seed: byte-identical assets for any thread count.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "support/bake_fixture.h"

namespace caustica::testing {
namespace {

std::vector<char> bakeBytes(const SceneDesc& scene, int threads, const std::string& name) {
  Baker baker(scene, BakeOptions{threads, 0});
  const std::string path = tempPath(name);
  (void)baker.bakeToFile(path, nullptr);
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes(std::istreambuf_iterator<char>(in), {});
  std::remove(path.c_str());
  return bytes;
}

SceneDesc prismScene(format::VolumeType type) {
  // Dispersive glass prism with Fresnel splitting: every random decision of the baker is used.
  SceneDesc s;
  s.caster.shape = CasterDesc::Shape::Mesh;
  s.caster.mesh_path = std::string(CAUSTICA_SAMPLES) + "/meshes/prism.obj";
  s.caster.transform.rotate_deg = glm::vec3(10, 20, 30);
  s.caster.material.ior = glm::vec3(1.51f, 1.52f, 1.54f);
  s.caster.material.absorption = glm::vec3(0.1f, 0.2f, 0.3f);
  s.bake.light_level = 0;
  s.bake.fresnel = true;
  s.bake.photons = 30000;
  s.bake.volume.type = type;
  s.bake.volume.resolution = 24;
  s.bake.volume.shells = 6;
  s.bake.volume.level = 3;
  return s;
}

TEST(Determinism, GridBytesIndependentOfThreadCount) {
  const SceneDesc s = prismScene(format::VolumeType::Grid);
  const auto one = bakeBytes(s, 1, "det_g1.caustic");
  const auto two = bakeBytes(s, 2, "det_g2.caustic");
  ASSERT_GT(one.size(), 1000u);
  EXPECT_TRUE(one == two);
}

TEST(Determinism, ShellBytesIndependentOfThreadCount) {
  const SceneDesc s = prismScene(format::VolumeType::Shells);
  EXPECT_TRUE(bakeBytes(s, 1, "det_s1.caustic") == bakeBytes(s, 2, "det_s2.caustic"));
}

TEST(Determinism, SeedChangesTheBake) {
  SceneDesc s = prismScene(format::VolumeType::Grid);
  const auto a = bakeBytes(s, 2, "det_a.caustic");
  s.bake.seed = 2;
  const auto b = bakeBytes(s, 2, "det_b.caustic");
  EXPECT_FALSE(a == b);
}

}  // namespace
}  // namespace caustica::testing
