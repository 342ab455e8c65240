// glTF scenes as artists author them (baker/include/caustica/baker/gltf_scene.h, `caustica inspect
// MODEL.gltf`): every material extension the baker reads, each odd value the issue names (no IOR,
// thickness 0, attenuation colour 0 or 1, a non-uniform scale, a skinned or animated mesh), node
// hierarchies, the same file as .gltf and .glb, broken files, and every glTF 2 file of Debian's
// assimp-testmodels inspected without a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/gltf_scene.h"
#include "support/assimp_models.h"
#include "support/cli_fixture.h"

namespace fs = std::filesystem;
using caustica::GltfCasterChoice;

namespace {

// One node per case, each with its own mesh and material (a mesh needs no geometry to inspect).
const char* kArtistScene = R"({
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12]}],
  "nodes": [
    {"name": "vase", "mesh": 0, "translation": [1, 2, 3]},
    {"name": "ring", "mesh": 1},
    {"name": "thin", "mesh": 2},
    {"name": "frosted", "mesh": 3},
    {"name": "dark", "mesh": 4},
    {"name": "clear", "mesh": 5},
    {"name": "no ior", "mesh": 6},
    {"name": "stretched", "mesh": 0, "scale": [1, 2, 1]},
    {"name": "skinned", "mesh": 0, "skin": 0},
    {"name": "spinning", "mesh": 0},
    {"name": "prism", "mesh": 7, "translation": [10, 0, 0], "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476],
     "children": [11]},
    {"name": "child", "mesh": 0, "translation": [1, 0, 0], "scale": [2, 2, 2]},
    {"name": "plastic", "mesh": 8}
  ],
  "skins": [{"joints": [1]}],
  "animations": [{"channels": [{"sampler": 0, "target": {"node": 9, "path": "rotation"}}], "samplers": [{"input": 0, "output": 0}]}],
  "meshes": [
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 1}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 2}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 3}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 4}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 5}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 6}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 7}]},
    {"primitives": [{"attributes": {"POSITION": 0}, "material": 8}]}
  ],
  "materials": [
    {"name": "glass", "pbrMetallicRoughness": {"roughnessFactor": 0, "metallicFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_ior": {"ior": 1.33},
                    "KHR_materials_volume": {"thicknessFactor": 0.4, "attenuationDistance": 2, "attenuationColor": [0.5, 0.8, 1.0]}}},
    {"name": "gold", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.8, 0.3, 1], "metallicFactor": 1, "roughnessFactor": 0}},
    {"name": "window", "pbrMetallicRoughness": {"roughnessFactor": 0, "metallicFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}}},
    {"name": "frosted", "pbrMetallicRoughness": {"roughnessFactor": 0.5, "metallicFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_volume": {"thicknessFactor": 1}}},
    {"name": "ink", "pbrMetallicRoughness": {"roughnessFactor": 0, "metallicFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1},
                    "KHR_materials_volume": {"thicknessFactor": 1, "attenuationDistance": 1, "attenuationColor": [0, 1, 1]}}},
    {"name": "clear", "pbrMetallicRoughness": {"roughnessFactor": 0, "metallicFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 0.6},
                    "KHR_materials_volume": {"thicknessFactor": 1, "attenuationDistance": 1, "attenuationColor": [1, 1, 1]}}},
    {"name": "plain glass", "pbrMetallicRoughness": {"roughnessFactor": 0, "metallicFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_volume": {"thicknessFactor": 2}}},
    {"name": "flint", "pbrMetallicRoughness": {"roughnessFactor": 0, "metallicFactor": 0},
     "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_ior": {"ior": 1.62},
                    "KHR_materials_volume": {"thicknessFactor": 1}, "KHR_materials_dispersion": {"dispersion": 0.5}}},
    {"name": "plastic", "pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0.4}}
  ]
})";

// The same JSON as a .glb: the 12-byte header and one JSON chunk padded with spaces to 4 bytes.
std::string glbOf(std::string json) {
  while (json.size() % 4 != 0) json += ' ';
  std::string out;
  auto u32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out += char((v >> (8 * k)) & 0xFFu);
  };
  u32(0x46546C67u), u32(2), u32(std::uint32_t(12 + 8 + json.size()));
  u32(std::uint32_t(json.size())), u32(0x4E4F534Au);
  return out + json;
}

class GltfScene : public caustica::testing::CliFixture {};

const caustica::GltfNode& named(const caustica::GltfScene& s, const std::string& name) {
  for (const caustica::GltfNode& n : s.nodes)
    if (n.name == name) return n;
  throw std::runtime_error("no node " + name);
}

}  // namespace

// Every case's material as read and what it becomes; tolerances are float rounding of one
// expression (1e-6 relative), the hierarchy's to 1e-5 (a rotation by a unit quaternion).
TEST_F(GltfScene, MaterialsAndNodesBecomeWhatTheFieldsSay) {
  const caustica::GltfScene s = caustica::readGltfScene(write("artist.gltf", kArtistScene));
  ASSERT_EQ(s.nodes.size(), 13u);  // the scene's 12 roots and the prism's child
  // Solid glass: IOR from KHR_materials_ior, Beer-Lambert sigma = -ln(colour) / distance per metre.
  const GltfCasterChoice vase = caustica::gltfCasterOf(named(s, "vase"));
  ASSERT_EQ(vase.kind, GltfCasterChoice::Kind::Dielectric) << vase.why;
  EXPECT_EQ(vase.material.ior, glm::vec3(1.33f));
  EXPECT_NEAR(vase.material.absorption.x, -std::log(0.5) / 2.0, 1e-6);
  EXPECT_NEAR(vase.material.absorption.y, -std::log(0.8) / 2.0, 1e-6);
  EXPECT_EQ(vase.material.absorption.z, 0.0f);
  EXPECT_EQ(glm::vec3(named(s, "vase").world[3]), glm::vec3(1, 2, 3));
  // A smooth metal: its base colour is its reflectance.
  const GltfCasterChoice ring = caustica::gltfCasterOf(named(s, "ring"));
  ASSERT_EQ(ring.kind, GltfCasterChoice::Kind::Metal) << ring.why;
  EXPECT_EQ(ring.material.reflectance, glm::vec3(1.0f, 0.8f, 0.3f));
  // Refused, each with its reason: thin-walled, rough, a channel absorbed whole, skinned.
  EXPECT_EQ(caustica::gltfCasterOf(named(s, "thin")).kind, GltfCasterChoice::Kind::Refused);
  EXPECT_NE(caustica::gltfCasterOf(named(s, "thin")).why.find("thin-walled"), std::string::npos);
  EXPECT_NE(caustica::gltfCasterOf(named(s, "frosted")).why.find("rough transmission"), std::string::npos);
  EXPECT_EQ(caustica::gltfCasterOf(named(s, "frosted")).kind, GltfCasterChoice::Kind::Refused);
  EXPECT_EQ(caustica::gltfCasterOf(named(s, "dark")).kind, GltfCasterChoice::Kind::Refused);
  EXPECT_NE(caustica::gltfCasterOf(named(s, "dark")).why.find("attenuation colour of 0"), std::string::npos);
  EXPECT_EQ(caustica::gltfCasterOf(named(s, "skinned")).kind, GltfCasterChoice::Kind::Refused);
  EXPECT_NE(caustica::gltfCasterOf(named(s, "skinned")).why.find("skinned"), std::string::npos);
  // Colour 1 absorbs nothing; transmission below 1 is baked as 1, and says so.
  const GltfCasterChoice clear = caustica::gltfCasterOf(named(s, "clear"));
  ASSERT_EQ(clear.kind, GltfCasterChoice::Kind::Dielectric) << clear.why;
  EXPECT_EQ(clear.material.absorption, glm::vec3(0.0f));
  EXPECT_NE(clear.why.find("baked as 1"), std::string::npos) << clear.why;
  // No KHR_materials_ior: glTF's 1.5. No attenuation: no absorption.
  const GltfCasterChoice plain = caustica::gltfCasterOf(named(s, "no ior"));
  ASSERT_EQ(plain.kind, GltfCasterChoice::Kind::Dielectric);
  EXPECT_EQ(plain.material.ior, glm::vec3(1.5f));
  EXPECT_EQ(plain.material.absorption, glm::vec3(0.0f));
  // A non-uniform scale is read (the caster is baked in world space); an animated node is baked
  // at its rest transform and says so.
  EXPECT_EQ(named(s, "stretched").scale, glm::vec3(1, 2, 1));
  EXPECT_EQ(caustica::gltfCasterOf(named(s, "stretched")).kind, GltfCasterChoice::Kind::Dielectric);
  EXPECT_TRUE(named(s, "spinning").animated);
  EXPECT_NE(caustica::gltfCasterOf(named(s, "spinning")).why.find("animated"), std::string::npos);
  // Dispersion: KHR_materials_dispersion's formula at the channels' wavelengths, red below blue.
  const GltfCasterChoice prism = caustica::gltfCasterOf(named(s, "prism"));
  ASSERT_EQ(prism.kind, GltfCasterChoice::Kind::Dielectric);
  const float V = 20.0f / 0.5f;
  for (int k = 0; k < 3; ++k) {
    const double nm = caustica::kGltfChannelNm[k];
    EXPECT_NEAR(prism.material.ior[k], 1.62 + 0.62 / V * (523655.0 / (nm * nm) - 1.5168), 1e-6) << k;
  }
  EXPECT_LT(prism.material.ior.x, 1.62f);
  EXPECT_GT(prism.material.ior.z, 1.62f);
  // n_d where the formula's bracket vanishes: 587.57 nm, its constants' d line.
  EXPECT_NEAR(caustica::dispersedIor(1.62f, 0.5f, std::sqrt(523655.0f / 1.5168f)), 1.62f, 1e-6f);
  // The hierarchy: the child's world is the prism's (translated, turned 90 degrees about z) times its own.
  const caustica::GltfNode& child = named(s, "child");
  EXPECT_NEAR(child.world[3].x, 10.0f, 1e-5f);
  EXPECT_NEAR(child.world[3].y, 1.0f, 1e-5f);
  EXPECT_NEAR(child.scale.x, 2.0f, 1e-5f);
  // Opaque: not a caster.
  EXPECT_EQ(caustica::gltfCasterOf(named(s, "plastic")).kind, GltfCasterChoice::Kind::NotACaster);
}

// `caustica inspect` prints the same choices, and the .glb of the same JSON gives the same listing.
TEST_F(GltfScene, InspectListsEachNodeAndTheGlbEqualsTheGltf) {
  const caustica::testing::CliResult a = run("inspect " + write("artist.gltf", kArtistScene));
  ASSERT_EQ(a.code, 0) << a.err;
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["casters"], 8);  // vase, ring, clear, no ior, stretched, spinning, prism, child
  int dielectric = 0, metal = 0, refused = 0, none = 0;
  for (const auto& n : j["nodes"]) {
    const std::string b = n["becomes"];
    dielectric += b == "dielectric caster", metal += b == "metal caster", refused += b == "refused", none += b == "not a caster";
    EXPECT_FALSE(n["why"].get<std::string>().empty());
  }
  EXPECT_EQ(dielectric + metal, j["casters"].get<int>());
  EXPECT_EQ(refused, 4);  // thin, frosted, dark, skinned
  EXPECT_EQ(none, 1);     // plastic
  const std::string glb = path("artist.glb");
  std::ofstream(glb, std::ios::binary) << glbOf(kArtistScene);
  const caustica::testing::CliResult b = run("inspect " + glb);
  ASSERT_EQ(b.code, 0) << b.err;
  nlohmann::json jb = nlohmann::json::parse(b.out), ja = j;
  ja.erase("file"), jb.erase("file");
  EXPECT_EQ(ja, jb);
}

// Broken files: one line naming the file, exit 2.
TEST_F(GltfScene, BrokenFilesAreOneLineErrors) {
  const std::string cases[][2] = {
      {"notjson.gltf", "{ this is not json"},
      {"v1.gltf", R"({"asset": {"version": "1.0"}})"},
      {"cycle.gltf", R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"children": [1]}, {"children": [0]}]})"},
      {"range.gltf", R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 3}]})"},
      {"types.gltf", R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"translation": [1, "a", 2]}]})"},
      {"quat.gltf", R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"rotation": [0, 0, 0, 2]}]})"},
  };
  for (const auto& c : cases) {
    const caustica::testing::CliResult r = run("inspect " + write(c[0], c[1]));
    EXPECT_EQ(r.code, 2) << c[0] << ": " << r.out;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c[0]), std::string::npos) << r.err;
  }
  std::string truncated = glbOf(kArtistScene);
  truncated.resize(truncated.size() / 2);
  std::ofstream(path("half.glb"), std::ios::binary) << truncated;
  const caustica::testing::CliResult r = run("inspect " + path("half.glb"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("runs past the file"), std::string::npos) << r.err;
}

// Every glTF 2 file of Debian's assimp-testmodels, broken ones included: inspected or refused in one line.
TEST_F(GltfScene, EveryAssimpGltf2ModelIsInspectedWithoutACrash) {
  const std::vector<std::string> models = caustica::testing::assimpGltf2Models();
  if (models.empty()) GTEST_SKIP() << "assimp-testmodels NOT INSTALLED (./run.sh installs it)";
  int files = 0, listed = 0;
  for (const std::string& model : models) {
    ++files;
    const caustica::testing::CliResult r = run("inspect '" + model + "'");
    ASSERT_TRUE(r.code == 0 || r.code == 2) << model << " exit " << r.code;
    if (r.code == 2) {
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      continue;
    }
    ++listed;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["nodes"].is_array()) << model;
  }
  EXPECT_GE(files, 40);
  EXPECT_GE(listed, files - 8) << "most of the test models are valid glTF";
}
