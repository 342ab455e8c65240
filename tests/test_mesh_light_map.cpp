// The light map of a UV-mapped receiver mesh (WavefrontMeshLightMap) against the plane's
// (WavefrontLightMap, itself held to the mean of lookup() over each pixel in test_wavefront.cpp):
// a mesh laid on a plane, texel (i, j) on pixel (i, j), gives the plane's map however finely it is
// cut into triangles; each face of a two-face atlas, turned and scaled in texture space, gives
// the map of its own plane in its own block; and the steps give the same bits in any order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_light_map.h"
#include "caustica/wavefront_mesh_light_map.h"
#include "support/light_map_steps.h"
#include "support/bake_fixture.h"
#include "support/sphere_assets.h"

namespace caustica {
namespace {

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec2> uvs;
  std::vector<std::uint32_t> indices;
  [[nodiscard]] ReceiverMesh view() const {
    return ReceiverMesh{positions.data(), uvs.data(), positions.size(), indices.data(), indices.size() / 3};
  }
  // The square of `plane` cut into cuts x cuts quads of two triangles, counter-clockwise seen
  // from the plane's front; texture square [uv0, uv0 + size]^2, turned a quarter clockwise when
  // `turned` (the plane's right then runs down the texture).
  void addSquare(const ReceiverPlane& plane, int cuts, glm::vec2 uv0, float size, bool turned) {
    const std::uint32_t first = std::uint32_t(positions.size());
    for (int j = 0; j <= cuts; ++j)
      for (int i = 0; i <= cuts; ++i) {
        const float s = float(i) / float(cuts), t = float(j) / float(cuts);  // s right, t down the plane's image
        positions.push_back(plane.centre + plane.extent * ((2.0f * s - 1.0f) * plane.right + (1.0f - 2.0f * t) * plane.up));
        uvs.push_back(uv0 + size * (turned ? glm::vec2(1.0f - t, s) : glm::vec2(s, t)));
      }
    auto at = [&](int i, int j) { return first + std::uint32_t(j * (cuts + 1) + i); };
    for (int j = 0; j < cuts; ++j)
      for (int i = 0; i < cuts; ++i) {
        // (i, j) top-left: top-left, bottom-left, bottom-right and top-left, bottom-right, top-right.
        indices.insert(indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)});
      }
  }
};

std::vector<glm::vec3> planeMap(const CausticAsset& asset, const CausticFrame& frame, const ReceiverPlane& plane) {
  WavefrontLightMap map;
  std::vector<glm::vec3> image(std::size_t(plane.res) * std::size_t(plane.res));
  EXPECT_TRUE(map.begin(asset, frame, plane));
  for (int k = 0; k < map.sampleSteps(); ++k) EXPECT_TRUE(map.addSample(k));
  EXPECT_TRUE(map.bin());
  for (int b = 0; b < map.bands(); ++b) map.splatBand(b, image.data());
  return image;
}

// The mesh's map, its steps in reverse order from threads of their own when `threads`.
std::vector<glm::vec3> meshMap(WavefrontMeshLightMap& map, const CausticAsset& asset, const CausticFrame& frame, const Mesh& mesh,
                               int res, bool threads) {
  EXPECT_EQ(map.begin(asset, frame, mesh.view(), res), WavefrontMeshLightMap::Begin::Ok);
  return testing::lightMapStepsInReverse(map, res, threads);
}

// Texel by texel within `tolerance` of the largest value, and the totals within 1e-5 relative.
void expectSameMap(const std::vector<glm::vec3>& mesh, const std::vector<glm::vec3>& plane, float tolerance, const char* what) {
  ASSERT_EQ(mesh.size(), plane.size());
  float peak = 0.0f;
  double sum_mesh = 0.0, sum_plane = 0.0;
  for (const glm::vec3& v : plane) peak = std::max(peak, v.x);
  ASSERT_GT(peak, 0.0f) << what;
  float worst = 0.0f;
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    worst = std::max(worst, std::fabs(mesh[i].x - plane[i].x));
    sum_mesh += mesh[i].x, sum_plane += plane[i].x;
  }
  EXPECT_LE(worst, tolerance * peak) << what << ": largest texel difference over the peak";
  EXPECT_NEAR(sum_mesh, sum_plane, 1e-5 * sum_plane) << what;
  std::printf("%s: largest texel difference %.2e of the peak %.3g; totals %.9g / %.9g\n", what, double(worst / peak), double(peak),
              sum_mesh, sum_plane);
}

class MeshLightMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    asset_ = new CausticAsset(testing::bakeRuntimeAsset(testing::wavefrontMeshScene("bunny.obj", 1, 48), "mesh_map_bunny.caustic"));
  }
  static void TearDownTestSuite() { delete asset_; }
  static CausticAsset* asset_;
  // A light between level-1 samples: three samples blended, each moved by its derivatives.
  const glm::vec3 light_ = glm::normalize(glm::vec3(-0.55f, 0.62f, -0.41f));
};
CausticAsset* MeshLightMap::asset_ = nullptr;

// Tolerance: the mesh cuts footprints at its triangles' edges and splats the pieces, whose areas
// (float, relative to each footprint) and coverage sums round differently from the whole
// footprint's: measured 3e-6 to 7e-6 of the peak here, 7.7e-5 on the demo bunny's 256^2 square cut
// into 2048 triangles; held to 1e-4. A beam culled wrongly or met twice is off by its whole flux.
TEST_F(MeshLightMap, AMeshOnAPlaneIsThePlanesMapHoweverItIsCut) {
  const CausticAsset& asset = *asset_;
  const format::AssetHeader& h = asset.header();
  const glm::vec3 O(h.centre[0], h.centre[1], h.centre[2]);
  const float r_b = h.bounding_radius;
  const CausticFrame frame = asset.prepare(light_, glm::mat4(1.0f));
  ASSERT_TRUE(frame.valid);
  // Behind the caster, tilted off the light (its corners within the reach: no texel zeroed).
  const glm::vec3 n = glm::normalize(light_ + 0.35f * glm::normalize(glm::cross(light_, glm::vec3(0, 1, 0))));
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(O - 1.5f * r_b * light_, n, glm::vec3(0, 1, 0), 1.2f * r_b, 64, plane));
  const std::vector<glm::vec3> reference = planeMap(asset, frame, plane);
  for (int cuts : {1, 7}) {
    Mesh mesh;
    mesh.addSquare(plane, cuts, glm::vec2(0.0f), 1.0f, false);
    WavefrontMeshLightMap map;
    const std::vector<glm::vec3> image = meshMap(map, asset, frame, mesh, plane.res, cuts == 7);
    EXPECT_EQ(map.triangleCount(), std::size_t(2 * cuts * cuts));
    expectSameMap(image, reference, 1e-4f, cuts == 1 ? "two triangles" : "98 triangles");
  }
}

// An atlas of two faces that meet at an edge (a floor behind the caster and a wall beside it),
// the wall's block turned a quarter, and at other texture scales: each block is the plane map of
// its face's plane over the whole texture square (the plane whose pixels are the texels, so that
// the two drop the same grazing beams), the rest of the texture zero.
TEST_F(MeshLightMap, EachFaceOfAnAtlasIsItsOwnPlanesMap) {
  const CausticAsset& asset = *asset_;
  const format::AssetHeader& h = asset.header();
  const glm::vec3 O(h.centre[0], h.centre[1], h.centre[2]);
  const float r_b = h.bounding_radius;
  const CausticFrame frame = asset.prepare(light_, glm::mat4(1.0f));
  const int res = 96, half = res / 2;
  const glm::vec3 side = glm::normalize(glm::cross(light_, glm::vec3(0, 1, 0)));
  ReceiverPlane floor, wall;
  ASSERT_TRUE(ReceiverPlane::make(O - 1.4f * r_b * light_, light_, glm::vec3(0, 1, 0), 1.0f * r_b, half, floor));
  ASSERT_TRUE(ReceiverPlane::make(O - 0.4f * r_b * light_ + 1.0f * r_b * side, glm::normalize(light_ - side), glm::vec3(0, 1, 0),
                                  0.8f * r_b, half, wall));
  Mesh mesh;
  mesh.addSquare(floor, 3, glm::vec2(0.0f), 0.5f, false);  // texture [0, 1/2]^2
  mesh.addSquare(wall, 2, glm::vec2(0.5f), 0.5f, true);    // texture [1/2, 1]^2, the wall's right down the texture
  WavefrontMeshLightMap map;
  const std::vector<glm::vec3> atlas = meshMap(map, asset, frame, mesh, res, true);
  // The texture square on each face's plane: the floor's top-left quarter of it, the wall's
  // bottom-right quarter with the texture's right along the wall's up.
  ReceiverPlane floor_texture, wall_texture;
  ASSERT_TRUE(ReceiverPlane::make(floor.centre + floor.extent * (floor.right - floor.up), floor.normal, floor.up, 2.0f * floor.extent, res,
                                  floor_texture));
  ASSERT_TRUE(ReceiverPlane::make(wall.centre - wall.extent * (wall.up + wall.right), wall.normal, -wall.right, 2.0f * wall.extent, res,
                                  wall_texture));
  ASSERT_NEAR(glm::distance(wall_texture.right, wall.up), 0.0f, 1e-6f);
  const std::vector<glm::vec3> floor_map = planeMap(asset, frame, floor_texture), wall_map = planeMap(asset, frame, wall_texture);
  std::vector<glm::vec3> floor_block, floor_ref, wall_block, wall_ref;
  double elsewhere = 0.0;
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x) {
      const std::size_t i = std::size_t(y) * res + std::size_t(x);
      if (x < half && y < half) floor_block.push_back(atlas[i]), floor_ref.push_back(floor_map[i]);
      else if (x >= half && y >= half) wall_block.push_back(atlas[i]), wall_ref.push_back(wall_map[i]);
      else elsewhere += double(atlas[i].x + atlas[i].y + atlas[i].z);
    }
  EXPECT_EQ(elsewhere, 0.0);
  expectSameMap(floor_block, floor_ref, 1e-4f, "floor block");
  expectSameMap(wall_block, wall_ref, 1e-4f, "turned wall block");
  // The same steps on one thread, in order: the same bits.
  WavefrontMeshLightMap serial;
  EXPECT_EQ(meshMap(serial, asset, frame, mesh, res, false), atlas);
}

TEST_F(MeshLightMap, RefusesWhatItCannotMap) {
  const CausticAsset& asset = *asset_;
  const CausticFrame frame = asset.prepare(light_, glm::mat4(1.0f));
  Mesh mesh;
  ReceiverPlane plane;
  ASSERT_TRUE(ReceiverPlane::make(glm::vec3(0.0f), light_, glm::vec3(0, 1, 0), 1.0f, 8, plane));
  mesh.addSquare(plane, 1, glm::vec2(0.0f), 1.0f, false);
  WavefrontMeshLightMap map;
  using B = WavefrontMeshLightMap::Begin;
  EXPECT_EQ(map.begin(asset, frame, mesh.view(), 0), B::BadMesh);
  Mesh bad = mesh;
  bad.indices[4] = 99;
  EXPECT_EQ(map.begin(asset, frame, bad.view(), 16), B::BadMesh);
  bad = mesh;
  bad.uvs[2].x = NAN;
  EXPECT_EQ(map.begin(asset, frame, bad.view(), 16), B::BadMesh);
  bad = mesh;
  bad.positions[1].z = INFINITY;
  EXPECT_EQ(map.begin(asset, frame, bad.view(), 16), B::BadMesh);
  EXPECT_EQ(map.begin(asset, CausticFrame{}, mesh.view(), 16), B::NotAWavefrontFrame);
  // Degenerate triangles (no area in the world, or none in the texture) are left out, not refused.
  bad = mesh;
  bad.positions[3] = bad.positions[0];
  bad.uvs[1] = bad.uvs[0];
  EXPECT_EQ(map.begin(asset, frame, bad.view(), 16), B::Ok);
  EXPECT_EQ(map.triangleCount(), 0u);
  EXPECT_FALSE(map.addSample(5));
  // A grid asset has no beams.
  const CausticAsset grid = testing::bakeRuntimeAsset(testing::glassSphereScene(1.5f, 16), "mesh_map_grid.caustic");
  EXPECT_EQ(map.begin(grid, grid.prepare(light_, glm::mat4(1.0f)), mesh.view(), 16), B::NotAWavefrontFrame);
}

}  // namespace
}  // namespace caustica
