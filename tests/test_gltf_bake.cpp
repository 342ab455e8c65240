// Baking glTF scenes (gltf_scene.h's gltfCaster, the scene key caster.gltf, `caustica bake
// MODEL.gltf|.glb`, `bake-all MODEL.glb`): a node's own primitives placed by its world transform,
// the same light-sample payloads as the JSON scene of the same mesh, every odd material and
// transform either baked or refused in one line, and material overrides from a scene file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/error.h"
#include "caustica/baker/gltf_scene.h"
#include "caustica/baker/mesh_import.h"
#include "caustica/baker/scene.h"
#include "caustica/format/asset_reader.h"
#include "support/cli_fixture.h"
#include "support/assimp_models.h"
#include "support/gltf_writer.h"

namespace fs = std::filesystem;
using caustica::testing::GltfWriter;
using nlohmann::json;

namespace {

class GltfBake : public caustica::testing::CliFixture {
 protected:
  // The light-sample payloads of an asset, byte for byte.
  static std::vector<std::string> payloads(const std::string& asset) {
    caustica::format::AssetFile f;
    const caustica::format::Status s = caustica::format::AssetFile::open(asset, f);
    EXPECT_TRUE(s.ok()) << asset << ": " << s.message;
    std::vector<std::string> out;
    if (!s.ok()) return out;
    for (std::size_t i = 0; i < f.view().sampleCount(); ++i)
      out.emplace_back(reinterpret_cast<const char*>(f.view().payloadBytes(i)), std::size_t(f.view().payloadSize(i)));
    return out;
  }
  std::string scene(const std::string& name, const json& caster, const json& bake) {
    return write(name, json{{"caster", caster}, {"bake", bake}}.dump());
  }
};

// Small bakes of each kind the payload comparison runs on: photons into a grid, and wavefront beams.
const json kGridBake = json::parse(R"({"lights": {"level": 0}, "photons": 20000, "volume": {"type": "grid", "resolution": 16}})");
const json kBeamBake = json::parse(R"({"lights": {"level": 0}, "volume": {"type": "wavefront", "rays": 32, "encoding": "compact"}})");

// A glass ball of IOR 1.5 (a level-2 geodesic ball, 320 triangles) at (0.5, 0, 0), an opaque cube
// beside it, and a gold ring (a flattened ball) placed by a parent node.
GltfWriter ballScene() {
  GltfWriter w;
  w.doc["materials"].push_back(caustica::testing::glassMaterial(1.5f, 2.0f));
  w.doc["materials"].push_back({{"name", "floor"}, {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}}});
  w.doc["materials"].push_back({{"name", "gold"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1.0, 0.8, 0.3, 1.0}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.0}}}});
  const int ball = w.addMesh(caustica::testing::geodesicBall(2), 0);
  const int cube = w.addMesh(caustica::testing::unitCube(), 1);
  const int ring = w.addMesh(caustica::testing::geodesicBall(1), 2);
  w.addNode({{"name", "Ball"}, {"mesh", ball}, {"translation", {0.5, 0.0, 0.0}}});
  w.addNode({{"name", "Floor"}, {"mesh", cube}, {"translation", {0.0, -3.0, 0.0}}, {"scale", {10.0, 1.0, 10.0}}});
  const int holder = w.addNode({{"name", "Holder"}, {"translation", {4.0, 0.0, 0.0}}});
  w.addNode({{"name", "Ring"}, {"mesh", ring}, {"scale", {1.0, 0.25, 1.0}}}, holder);
  return w;
}

}  // namespace

// The issue's check: a glTF glass ball with IOR 1.5 bakes to the same light-sample payloads, bit
// for bit, as the JSON scene of that ball's mesh (the file's ball alone, placed by the scene's
// transform), for photons into a grid and for wavefront beams; the .glb of the same file too.
TEST_F(GltfBake, BallBakesToTheSamePayloadsAsTheJsonSceneOfItsMesh) {
  GltfWriter w = ballScene();
  w.writeGltf(dir_.string(), "model");
  w.writeGlb(dir_.string(), "model");
  // The ball alone, unplaced, in a file of its own.
  GltfWriter alone;
  alone.doc["materials"].push_back(caustica::testing::glassMaterial(1.5f, 2.0f));
  alone.addNode({{"name", "Ball"}, {"mesh", alone.addMesh(caustica::testing::geodesicBall(2), 0)}});
  alone.writeGltf(dir_.string(), "ball_alone");
  const json mesh_caster{{"mesh", "ball_alone.gltf"}, {"transform", {{"translate", {0.5, 0.0, 0.0}}}},
                         {"material", {{"type", "dielectric"}, {"ior", 1.5}}}};
  for (const auto& [kind, bake] : {std::pair{"grid", kGridBake}, std::pair{"wavefront", kBeamBake}}) {
    SCOPED_TRACE(kind);
    const std::string k = kind;
    ASSERT_EQ(run("bake " + scene(k + "_mesh.json", mesh_caster, bake) + " -o " + path(k + "_mesh.caustic") + " --quiet").code, 0);
    for (const char* file : {"model.gltf", "model.glb"}) {
      SCOPED_TRACE(file);
      const caustica::testing::CliResult r =
          run("bake " + scene(k + "_node.json", {{"gltf", file}, {"node", "Ball"}}, bake) + " -o " + path(k + "_node.caustic") + " --quiet");
      ASSERT_EQ(r.code, 0) << r.err;
      const std::vector<std::string> a = payloads(path(k + "_mesh.caustic")), b = payloads(path(k + "_node.caustic"));
      ASSERT_EQ(a.size(), 12u);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i] == b[i]) << "light sample " << i;
    }
  }
  // The one-command bake is the scene of kGltfBakeDefaults (two of its 162 samples, as a shard).
  const caustica::testing::CliResult one = run("bake " + path("model.glb") + " --node Ball -o " + path("one.caustic") + " --shard 1/81");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_NE(one.out.find(caustica::kGltfBakeDefaults), std::string::npos) << one.out;
  const std::string defaults = scene("defaults.json", {{"gltf", "model.glb"}, {"node", "Ball"}}, json::parse(caustica::kGltfBakeDefaults));
  ASSERT_EQ(run("bake " + defaults + " -o " + path("defaults.caustic") + " --shard 1/81 --quiet").code, 0);
  const std::vector<std::string> a = payloads(path("one.caustic")), b = payloads(path("defaults.caustic"));
  ASSERT_EQ(a.size(), 2u);
  EXPECT_TRUE(a == b);
}

// A node's caster is its own mesh's primitives, placed by its world transform (parents, a
// non-uniform scale, a mirror), still wound outwards, with normals mapped by the inverse
// transpose. Tolerances: float rounding of one affine map (1e-5 of the unit ball's size).
TEST_F(GltfBake, ANodeIsItsOwnPrimitivesPlacedByItsWorldTransform) {
  GltfWriter w = ballScene();
  w.addNode({{"name", "Mirror"}, {"mesh", 0}, {"scale", {-1.0, 1.0, 1.0}}, {"translation", {0.0, 5.0, 0.0}}});
  w.addNode({{"name", "Stretched"}, {"mesh", 0}, {"scale", {2.0, 1.0, 1.0}}});
  w.writeGltf(dir_.string(), "model");
  const caustica::GltfScene file = caustica::readGltfScene(path("model.gltf"));
  auto caster = [&](const char* node) { return caustica::buildCaster(caustica::gltfCaster(file, caustica::findGltfNode(file, node))); };
  const double ball_volume = caustica::signedVolume(caster("Ball").mesh);
  // The ball's 320 triangles only (not the cube's or the ring's), centred where its node is.
  const caustica::CasterGeometry ball = caster("Ball");
  EXPECT_EQ(ball.mesh.triangles.size(), 320u);
  EXPECT_NEAR(ball.bound_centre.x, 0.5f, 1e-5f);
  EXPECT_NEAR(ball.bound_radius, 1.0f, 1e-5f);
  EXPECT_GT(ball_volume, 0.0);
  // The ring through its parent: at (4, 0, 0), a quarter as tall.
  const caustica::CasterGeometry ring = caster("Ring");
  EXPECT_EQ(ring.mesh.triangles.size(), 80u);
  EXPECT_NEAR(ring.bound_centre.x, 4.0f, 1e-5f);
  float top = -1.0f;
  for (const glm::vec3& p : ring.mesh.positions) top = std::max(top, p.y);
  EXPECT_NEAR(top, 0.25f, 1e-5f);
  // A mirror: the same volume, still positive (the winding turned back), at y = 5.
  const caustica::CasterGeometry mirror = caster("Mirror");
  EXPECT_NEAR(caustica::signedVolume(mirror.mesh), ball_volume, 1e-5 * ball_volume);
  EXPECT_NEAR(mirror.bound_centre.y, 5.0f, 1e-5f);
  // Stretched twice along x: twice the volume; each file normal the ellipsoid's, ~ (x / 4, y, z).
  const caustica::CasterGeometry stretched = caster("Stretched");
  EXPECT_NEAR(caustica::signedVolume(stretched.mesh), 2.0 * ball_volume, 1e-5 * ball_volume);
  ASSERT_EQ(stretched.mesh.normals.size(), stretched.mesh.positions.size());
  for (std::size_t v = 0; v < stretched.mesh.positions.size(); ++v) {
    const glm::vec3 p = stretched.mesh.positions[v];
    const glm::vec3 expected = glm::normalize(glm::vec3(p.x / 4.0f, p.y, p.z));
    ASSERT_GT(glm::dot(stretched.mesh.normals[v], expected), 1.0f - 1e-5f) << "vertex " << v;
  }
}

// A part that is not what the caller read from the file is refused, not imported as another mesh.
TEST_F(GltfBake, APartThatDoesNotMatchTheFileIsRefused) {
  ballScene().writeGltf(dir_.string(), "model");
  caustica::MeshPart part;
  part.first = 0, part.count = 1, part.file_meshes = 3, part.vertices = {162};
  EXPECT_EQ(caustica::importMesh(path("model.gltf"), {}, part).positions.size(), 162u);
  for (const auto& [first, meshes, vertices] : {std::tuple{0u, 3u, 163ull}, std::tuple{0u, 4u, 162ull}, std::tuple{3u, 3u, 0ull}}) {
    part.first = first, part.file_meshes = meshes, part.vertices = {vertices};
    try {
      (void)caustica::importMesh(path("model.gltf"), {}, part);
      ADD_FAILURE() << "part " << first << " of " << meshes << " imported";
    } catch (const caustica::Error& e) {
      EXPECT_NE(std::string(e.what()).find("do not match"), std::string::npos) << e.what();
    }
  }
}

// Each odd value the issue names, on real geometry, through `caustica bake SCENE` of the node:
// baked (exit 0) or refused in one line naming why (exit 2), never anything else.
TEST_F(GltfBake, EveryOddMaterialAndTransformBakesOrIsRefusedInOneLine) {
  GltfWriter w;
  const caustica::testing::TestMesh ball = caustica::testing::geodesicBall(1);
  auto material = [&](json m) {
    w.doc["materials"].push_back(std::move(m));
    return w.addMesh(ball, int(w.doc["materials"].size()) - 1);
  };
  json glass = caustica::testing::glassMaterial(1.5f);
  json no_ior = glass, thin = caustica::testing::glassMaterial(1.5f, 0.0f), black = glass, clear = glass, rough = glass;
  no_ior["extensions"].erase("KHR_materials_ior");
  black["extensions"]["KHR_materials_volume"]["attenuationDistance"] = 1.0;
  black["extensions"]["KHR_materials_volume"]["attenuationColor"] = {0.0, 0.5, 0.5};
  clear["extensions"]["KHR_materials_volume"]["attenuationDistance"] = 1.0;
  clear["extensions"]["KHR_materials_volume"]["attenuationColor"] = {1.0, 1.0, 1.0};
  rough["pbrMetallicRoughness"]["roughnessFactor"] = 0.5;
  json flint = glass;
  flint["extensions"]["KHR_materials_dispersion"] = {{"dispersion", 0.5}};
  const std::pair<const char*, bool> cases[] = {{"no ior", true}, {"thin", false}, {"black", false}, {"clear", true},
                                                {"rough", false}, {"flint", true}, {"stretched", true}, {"skinned", false},
                                                {"spinning", true}, {"default material", false}};
  w.addNode({{"name", "no ior"}, {"mesh", material(no_ior)}});
  w.addNode({{"name", "thin"}, {"mesh", material(thin)}});
  w.addNode({{"name", "black"}, {"mesh", material(black)}});
  w.addNode({{"name", "clear"}, {"mesh", material(clear)}});
  w.addNode({{"name", "rough"}, {"mesh", material(rough)}});
  w.addNode({{"name", "flint"}, {"mesh", material(flint)}});
  w.addNode({{"name", "stretched"}, {"mesh", 0}, {"scale", {1.0, 3.0, 0.5}}});
  // A skin as exporters write it: joints and weights per vertex, a joint node and its inverse
  // bind matrix. (Without the optional inverseBindMatrices, assimp 5.2.5 crashes on a file that
  // also has an animation: the isolated importer turns that into one line, but no node of such a
  // file can be baked.)
  const int skinned_mesh = w.addMesh(ball, 0);
  const std::vector<std::uint8_t> joints(4 * ball.positions.size(), 0);
  std::vector<float> weights(4 * ball.positions.size(), 0.0f);
  for (std::size_t v = 0; v < ball.positions.size(); ++v) weights[4 * v] = 1.0f;
  json& attributes = w.doc["meshes"][std::size_t(skinned_mesh)]["primitives"][0]["attributes"];
  attributes["JOINTS_0"] = w.accessor(joints.data(), joints.size(), 5121, ball.positions.size(), "VEC4", {});
  attributes["WEIGHTS_0"] = w.accessor(weights.data(), weights.size() * 4, 5126, ball.positions.size(), "VEC4", {});
  const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const int joint = w.addNode({{"name", "joint"}});
  w.addNode({{"name", "skinned"}, {"mesh", skinned_mesh}, {"skin", 0}});
  w.doc["skins"] = json::array({{{"joints", {joint}}, {"inverseBindMatrices", w.accessor(identity, sizeof identity, 5126, 1, "MAT4", {})}}});
  const int spinning = w.addNode({{"name", "spinning"}, {"mesh", 0}});
  const float times[2] = {0.0f, 1.0f}, turns[8] = {0, 0, 0, 1, 0, 0.7071068f, 0, 0.7071068f};
  const int input = w.accessor(times, sizeof times, 5126, 2, "SCALAR", {{"min", {0.0}}, {"max", {1.0}}});
  const int output = w.accessor(turns, sizeof turns, 5126, 2, "VEC4", {});
  w.doc["animations"] = json::array({{{"channels", {{{"sampler", 0}, {"target", {{"node", spinning}, {"path", "rotation"}}}}}},
                                      {"samplers", {{{"input", input}, {"output", output}}}}}});
  w.addNode({{"name", "default material"}, {"mesh", w.addMesh(ball, -1)}});
  w.writeGltf(dir_.string(), "cases");
  w.writeGlb(dir_.string(), "cases");
  const json bake = json::parse(R"({"lights": {"level": 0}, "photons": 2000, "volume": {"type": "grid", "resolution": 8}})");
  for (const char* file : {"cases.gltf", "cases.glb"}) {
    for (const auto& [node, bakes] : cases) {
      SCOPED_TRACE(std::string(file) + " node " + node);
      const caustica::testing::CliResult r =
          run("bake " + scene("s.json", {{"gltf", file}, {"node", node}}, bake) + " -o " + path("s.caustic") + " --quiet");
      EXPECT_EQ(r.code, bakes ? 0 : 2) << r.err;
      if (!bakes) {
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      }
    }
  }
  // What each became, as read back from the assets' material and the parsed scene.
  auto caster = [&](const char* node) { return caustica::loadScene(scene("c.json", {{"gltf", "cases.gltf"}, {"node", node}}, bake)).caster; };
  EXPECT_EQ(caster("no ior").material.ior, glm::vec3(1.5f));  // KHR_materials_ior's default
  EXPECT_EQ(caster("clear").material.absorption, glm::vec3(0.0f));  // colour 1: -ln 1 = 0
  const glm::vec3 n = caster("flint").material.ior;  // dispersed: red < green < blue, green at 549 nm
  EXPECT_LT(n.x, n.y);
  EXPECT_LT(n.y, n.z);
  EXPECT_FLOAT_EQ(n.y, caustica::dispersedIor(1.5f, 0.5f, 549.0f));
  const glm::mat4 stretched = caster("stretched").transform.matrix();  // the node's scale (1, 3, 0.5), exactly
  EXPECT_EQ(glm::vec3(glm::length(glm::vec3(stretched[0])), glm::length(glm::vec3(stretched[1])), glm::length(glm::vec3(stretched[2]))),
            glm::vec3(1.0f, 3.0f, 0.5f));
}

// A scene file names a glTF node and overrides its material field by field; a type given bakes
// a node refused for its material alone; keys that do not apply are one-line errors.
TEST_F(GltfBake, SceneFilesOverrideTheNodesMaterial) {
  GltfWriter w = ballScene();
  json dark = caustica::testing::glassMaterial(1.4f);
  dark["extensions"]["KHR_materials_volume"]["attenuationDistance"] = 2.0;
  dark["extensions"]["KHR_materials_volume"]["attenuationColor"] = {0.5, 1.0, 1.0};
  w.doc["materials"].push_back(dark);
  w.doc["materials"].push_back(caustica::testing::glassMaterial(1.5f, 0.0f));
  w.addNode({{"name", "Dark"}, {"mesh", w.addMesh(caustica::testing::geodesicBall(1), 3)}});
  w.addNode({{"name", "Window"}, {"mesh", w.addMesh(caustica::testing::geodesicBall(1), 4)}});
  w.addNode({{"name", "Ball"}, {"mesh", 0}});  // a second "Ball": named by index
  w.writeGltf(dir_.string(), "model");
  auto load = [&](const json& caster) { return caustica::parseScene(json{{"caster", caster}}.dump(), dir_.string()).caster; };
  // The node's own material, then one field changed: the rest stays the node's.
  const caustica::CasterDesc own = load({{"gltf", "model.gltf"}, {"node", "Dark"}});
  EXPECT_EQ(own.material.ior, glm::vec3(1.4f));
  EXPECT_NEAR(own.material.absorption.x, std::log(2.0f) / 2.0f, 1e-6f);  // sigma = -ln(0.5) / 2 m
  const caustica::CasterDesc ior = load({{"gltf", "model.gltf"}, {"node", "Dark"}, {"material", {{"ior", 1.33}}}});
  EXPECT_EQ(ior.material.ior, glm::vec3(1.33f));
  EXPECT_EQ(ior.material.absorption, own.material.absorption);
  const caustica::CasterDesc metal = load({{"gltf", "model.gltf"}, {"node", "Dark"}, {"material", {{"type", "metal"}}}});
  EXPECT_EQ(metal.material.type, caustica::format::MaterialType::Metal);
  // Thin-walled glass is refused, unless the scene states the material.
  EXPECT_THROW((void)load({{"gltf", "model.gltf"}, {"node", "Window"}}), caustica::Error);
  EXPECT_EQ(load({{"gltf", "model.gltf"}, {"node", "Window"}, {"material", {{"type", "dielectric"}}}}).material.ior, glm::vec3(1.5f));
  // Two nodes named "Ball": by index; "#0" is the first.
  EXPECT_THROW((void)load({{"gltf", "model.gltf"}, {"node", "Ball"}}), caustica::Error);
  EXPECT_EQ(load({{"gltf", "model.gltf"}, {"node", "#0"}}).transform.world_from_mesh[3].x, 0.5f);
  // One line each, exit 2, through the command line.
  const json refused[] = {
      {{"gltf", "model.gltf"}, {"node", "Window"}},                                          // thin-walled
      {{"gltf", "model.gltf"}, {"node", "Floor"}},                                           // opaque
      {{"gltf", "model.gltf"}, {"node", "Nowhere"}},                                         // no such node
      {{"gltf", "model.gltf"}},                                                              // no node
      {{"gltf", "model.gltf"}, {"node", "Dark"}, {"transform", {{"scale", 2.0}}}},           // placed by the file
      {{"mesh", "model.gltf"}, {"node", "Dark"}},                                            // node without gltf
      {{"gltf", "model.gltf"}, {"node", "Dark"}, {"material", {{"reflectance", 0.5}}}},      // a metal's key on glass
      {{"gltf", "missing.gltf"}, {"node", "Dark"}},                                          // no file
  };
  for (const json& c : refused) {
    SCOPED_TRACE(c.dump());
    const caustica::testing::CliResult r = run("bake " + scene("bad.json", c, kGridBake) + " -o " + path("bad.caustic"));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(path("bad.caustic")));
  }
}

// `caustica bake MODEL.gltf` with several casters: one asset each into a folder (never one file),
// what is not baked and why said, --shard only for one; bake-all lists one asset per caster.
TEST_F(GltfBake, OneCommandBakesEachCasterOrSaysWhyNot) {
  ballScene().writeGltf(dir_.string(), "model");
  const std::string model = path("model.gltf");
  caustica::testing::CliResult r = run("bake " + model + " -o " + path("one.caustic"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("2 casters ('Ball', 'Ring')"), std::string::npos) << r.err;
  r = run("bake " + model + " -o " + path("lib") + " --shard 1/81");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--node"), std::string::npos) << r.err;
  r = run("bake " + model + " --node Floor -o " + path("floor.caustic"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("opaque"), std::string::npos) << r.err;
  r = run("bake " + model + " --node Ring -o " + path("lib") + "/ --shard 1/81 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(path("lib/Ring.caustic")));
  EXPECT_NE(r.out.find("a smooth metal"), std::string::npos) << r.out;
  r = run("bake " + scene("plain.json", {{"mesh", "model.gltf"}}, kGridBake) + " --node Ring -o " + path("x.caustic"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--node names a node of a glTF file"), std::string::npos) << r.err;
  r = run("bake " + model + " --node Ring -o " + path("p.caustic") + " --photons 1000");  // the defaults trace rays
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--photons applies to photon volumes"), std::string::npos) << r.err;
  r = run("bake " + model + " -o " + path("lib") + " --reuse " + path("lib/Ring.caustic"));  // one old asset, two casters
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--reuse applies to one asset"), std::string::npos) << r.err;
  // bake-all on the file: one asset per caster, named by its node.
  r = run("bake-all " + model + " --out " + path("lib") + " --dry-run");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("lib/Ball.caustic (not built)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lib/Ring.caustic (no stamp)"), std::string::npos) << r.out;  // baked above as a shard
  write("library.json", R"({"assets": [{"scene": "model.gltf", "node": "Ball", "output": "ball.caustic", "shards": 4}]})");
  r = run("bake-all " + path("library.json") + " --dry-run");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ball.caustic"), std::string::npos) << r.out;
  write("bad_library.json", R"({"assets": [{"scene": "model.gltf", "output": "ball.caustic"}]})");
  EXPECT_EQ(run("bake-all " + path("bad_library.json") + " --dry-run").code, 2);
}

// Real files: every mesh node of every glTF 2 file in Debian's assimp-testmodels that assimp
// reads imports as its own primitives, assimp's list of meshes matching the file's order as
// gltf_scene.cpp predicts it (mesh_import.cpp checks each part's vertex counts).
TEST_F(GltfBake, EveryAssimpTestModelNodeImportsItsOwnPrimitives) {
  const std::vector<std::string> models = caustica::testing::assimpGltf2Models();
  if (models.empty()) GTEST_SKIP() << "assimp-testmodels NOT INSTALLED (./run.sh installs it)";
  int files = 0, parts = 0;
  for (const std::string& model : models) {
    caustica::GltfScene file;
    try {
      file = caustica::readGltfScene(model);
      (void)caustica::importMesh(model);  // the whole file: assimp reads it at all
    } catch (const caustica::Error&) {
      continue;  // broken files are the inspect and bake tests' concern
    }
    ++files;
    for (const caustica::GltfNode& n : file.nodes) {
      if (n.mesh < 0 || n.skinned) continue;
      const caustica::CasterDesc c = caustica::gltfCaster(file, n, /*material_given=*/true);
      try {
        const caustica::RawMesh m = caustica::importMesh(c.mesh_path, {}, c.mesh_part);
        std::uint64_t vertices = 0;
        for (std::uint64_t v : n.primitive_vertices) vertices += v;
        EXPECT_EQ(m.positions.size(), vertices) << model << " node " << n.index;
        ++parts;
      } catch (const caustica::Error& error) {
        // A part may have no triangles (points, lines); it must never be another mesh.
        EXPECT_EQ(std::string(error.what()).find("do not match"), std::string::npos) << model << ": " << error.what();
      }
    }
  }
  std::printf("%d files read by assimp, %d node parts imported\n", files, parts);
  EXPECT_GE(files, 20);
  EXPECT_GE(parts, 100) << "2CylinderEngine alone has 80 mesh nodes, its meshes reached out of the file's order";
}
