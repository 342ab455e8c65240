// Scene-file parsing: the documented schema, and an error naming the key for anything else.
#include <gtest/gtest.h>

#include "caustica/baker/error.h"
#include "caustica/baker/scene.h"

namespace caustica {
namespace {

std::string errorOf(const std::string& json) {
  try {
    (void)parseScene(json, "/base");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, FullSchema) {
  const SceneDesc s = parseScene(R"({
    "caster": {"mesh": "m/bunny.obj",
               "transform": {"translate": [1, 2, 3], "rotate_deg": [0, 90, 0], "scale": 2},
               "material": {"type": "dielectric", "ior": [1.5, 1.52, 1.54], "absorption": [0.1, 0.2, 0.3]}},
    "bake": {"lights": {"level": 3, "domain": {"type": "sphere"}},
             "volume": {"type": "shells", "shells": 12, "level": 4, "radius": 2.5},
             "photons": 5000, "max_bounces": 6, "fresnel": false, "seed": 7, "symmetry": "none"}})",
                                 "/base");
  EXPECT_EQ(s.caster.shape, CasterDesc::Shape::Mesh);
  EXPECT_EQ(s.caster.mesh_path, "/base/m/bunny.obj");
  EXPECT_EQ(s.caster.transform.scale, 2.0f);
  EXPECT_TRUE(s.caster.material.dispersive());
  EXPECT_EQ(s.caster.material.absorption.z, 0.3f);
  EXPECT_EQ(s.bake.light_level, 3u);
  EXPECT_EQ(s.bake.volume.type, format::VolumeType::Shells);
  EXPECT_EQ(s.bake.volume.shells, 12u);
  EXPECT_EQ(s.bake.volume.radius, 2.5f);
  EXPECT_EQ(s.bake.photons, 5000u);
  EXPECT_EQ(s.bake.max_bounces, 6u);
  EXPECT_FALSE(s.bake.fresnel);
  EXPECT_EQ(s.bake.seed, 7u);
}

TEST(Scene, DefaultsAndSphere) {
  const SceneDesc s = parseScene(R"({"caster": {"shape": {"type": "sphere", "radius": 0.5},
                                     "material": {"type": "metal", "reflectance": [0.9, 0.8, 0.7]}}})", "");
  EXPECT_EQ(s.caster.shape, CasterDesc::Shape::Sphere);
  EXPECT_EQ(s.caster.sphere_radius, 0.5f);
  EXPECT_EQ(s.caster.material.type, format::MaterialType::Metal);
  EXPECT_EQ(s.bake.volume.type, format::VolumeType::Grid);
  EXPECT_EQ(s.bake.volume.resolution, 96u);
  EXPECT_EQ(s.bake.photons, 1000000u);
}

// Adaptive light samples over the whole sphere's "domain" restrict nothing and parse (they were
// refused as "combined with a light domain"); a real restriction is still refused by name.
TEST(Scene, AdaptiveLightsTakeTheWholeSphereDomain) {
  const std::string sphere = R"("caster": {"shape": {"type": "sphere"}})";
  const SceneDesc s = parseScene("{" + sphere + R"(, "bake": {"lights": {"level": 2, "domain": {"type": "sphere"},
                                   "adaptive": {"tolerance": 0.2}}}})", "");
  EXPECT_TRUE(s.bake.adaptive.on);
  EXPECT_EQ(s.bake.domain.type, format::DomainType::Sphere);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"lights": {"level": 2, "adaptive": {},
              "domain": {"type": "cone", "axis": [0, 1, 0], "angle_deg": 60}}}})").find("cannot be combined with a light domain"),
            std::string::npos);
}

TEST(Scene, ErrorsNameTheProblem) {
  const std::string sphere = R"("caster": {"shape": {"type": "sphere"}})";
  EXPECT_NE(errorOf("{ \"caster\": ").find("malformed JSON"), std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"photon": 5}})").find("'bake.photon'"), std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"shape": {"type": "sphere"}, "colour": 1}})").find("'caster.colour'"), std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"shape": {"type": "sphere"}, "material": {"type": "dielectric", "ior": -1.5}}})")
                .find("caster.material.ior must be > 0"), std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"photons": 0}})").find("bake.photons must be in"), std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"volume": {"type": "grid", "radius": 0}}})").find("bake.volume.radius must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"volume": {"type": "grid", "resolution": 0}}})").find("bake.volume.resolution"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"shape": {"type": "sphere", "radius": 0}}})").find("caster.shape.radius must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"mesh": ""}})").find("caster.mesh is empty"), std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {}})").find("exactly one of"), std::string::npos);
  EXPECT_NE(errorOf(R"({"bake": {}})").find("needs a 'caster'"), std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"fresnel": "yes"}})").find("bake.fresnel must be true or false"),
            std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"volume": {"type": "octree"}}})").find("bake.volume.type"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("must be an object"), std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"volume": {"type": "grid", "radius": "fast"}}})").find("number or 'auto'"),
            std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"volume": {"type": "grid", "encoding": "jpeg"}}})").find("encoding"),
            std::string::npos);
  EXPECT_NE(errorOf("{" + sphere + R"(, "bake": {"lights": {"domain": {"type": "cone", "axis": [0, 0, 1]}}}})").find("angle_deg"),
            std::string::npos);
}

TEST(Scene, VdbVolume) {
  const SceneDesc s = parseScene(R"({"caster": {"shape": {"type": "sphere"}},
    "bake": {"volume": {"type": "vdb", "voxel": 0.02, "radius": 3.0, "prune": 2e-3, "half": false,
                        "coarsen": 0.1, "levels": 2}}})", "/base");
  EXPECT_EQ(s.bake.volume.type, format::VolumeType::Sparse);
  EXPECT_FLOAT_EQ(s.bake.volume.voxel, 0.02f);
  EXPECT_FLOAT_EQ(s.bake.volume.prune, 2e-3f);
  EXPECT_FLOAT_EQ(s.bake.volume.coarsen, 0.1f);
  EXPECT_EQ(s.bake.volume.levels, 2u);
  EXPECT_EQ(s.bake.volume.encoding, format::Encoding::Float32RgbOct16);
  // Defaults: half floats, three levels, prune 1e-3, and the pilot's own 0.1.
  const SceneDesc d = parseScene(R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "vdb"}}})", "/base");
  EXPECT_EQ(d.bake.volume.encoding, format::Encoding::HalfRgbOct16);
  EXPECT_EQ(d.bake.volume.levels, 3u);
  EXPECT_FLOAT_EQ(d.bake.volume.prune, 1e-3f);
  EXPECT_FLOAT_EQ(d.bake.volume.auto_tolerance, 0.1f);
  const std::string sphere = R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": )";
  EXPECT_EQ(parseScene(sphere + R"({"type": "vdb", "levels": 4}}})", "/base").bake.volume.levels, 4u);  // voxel to 8 voxels
  EXPECT_NE(errorOf(sphere + R"({"type": "vdb", "levels": 5}}})").find("bake.volume.levels must be in"), std::string::npos);
  EXPECT_NE(errorOf(sphere + R"({"type": "vdb", "voxel": 1e-4}}})").find("bake.volume.voxel must be >= 0.001"), std::string::npos);
  EXPECT_NE(errorOf(sphere + R"({"type": "vdb", "coarsen": 2}}})").find("bake.volume.coarsen must be in [0, 1]"), std::string::npos);
  EXPECT_NE(errorOf(sphere + R"({"type": "vdb", "half": true, "encoding": "half"}}})").find("not both"), std::string::npos);
  EXPECT_NE(errorOf(sphere + R"({"type": "vdb", "resolution": 64}}})").find("'bake.volume.resolution'"), std::string::npos);
}

TEST(Scene, MeshKeys) {
  const SceneDesc s = parseScene(R"({"caster": {"mesh": "a.stl", "normals": "smooth", "crease_deg": 45,
    "mesh_check": "strict", "import": {"memory_gib": 8, "seconds": 120, "isolation": "in_process"}}})", "/base");
  EXPECT_EQ(s.caster.normals, NormalsMode::Smooth);
  EXPECT_FLOAT_EQ(s.caster.crease_deg, 45.0f);
  EXPECT_TRUE(s.caster.strict_mesh);
  EXPECT_EQ(s.caster.import.memory_bytes, 8ull << 30);
  EXPECT_DOUBLE_EQ(s.caster.import.seconds, 120.0);
  EXPECT_TRUE(s.caster.import.in_process);
  // Defaults: the file's normals where it has per-vertex ones, warnings only, isolated, 4 GiB, 60 s.
  const SceneDesc d = parseScene(R"({"caster": {"mesh": "a.stl"}})", "/base");
  EXPECT_EQ(d.caster.normals, NormalsMode::Auto);
  EXPECT_FLOAT_EQ(d.caster.crease_deg, 30.0f);
  EXPECT_FALSE(d.caster.strict_mesh);
  EXPECT_EQ(d.caster.import.memory_bytes, 4ull << 30);
  EXPECT_DOUBLE_EQ(d.caster.import.seconds, 60.0);
  EXPECT_FALSE(d.caster.import.in_process);
  // Grids and shells are half floats by default (10 bytes a cell instead of 16).
  EXPECT_EQ(d.bake.volume.encoding, format::Encoding::HalfRgbOct16);
  EXPECT_NE(errorOf(R"({"caster": {"mesh": "a.stl", "normals": "phong"}})").find("caster.normals must be"), std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"mesh": "a.stl", "crease_deg": 200}})").find("caster.crease_deg must be in [0, 180]"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"mesh": "a.stl", "mesh_check": "pedantic"}})").find("caster.mesh_check must be"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"mesh": "a.stl", "import": {"memory_gib": 0}}})").find("caster.import.memory_gib"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"shape": {"type": "sphere"}, "normals": "flat"}})").find("applies to a mesh caster only"),
            std::string::npos);
}

TEST(Scene, TheTwoTolerancesHaveTwoKeys) {
  // The pilot's sizing threshold and the vdb pruning threshold used to share one key, so a vdb
  // volume with "radius": "auto" was sized against 1e-3. The old key names the two new ones.
  const std::string e = errorOf(R"({"caster": {"shape": {"type": "sphere"}},
                                    "bake": {"volume": {"type": "vdb", "tolerance": 0.001}}})");
  EXPECT_NE(e.find("bake.volume.tolerance"), std::string::npos) << e;
  EXPECT_NE(e.find("auto_tolerance"), std::string::npos) << e;
  EXPECT_NE(e.find("prune"), std::string::npos) << e;
  const SceneDesc s = parseScene(R"({"caster": {"shape": {"type": "sphere"}},
    "bake": {"volume": {"type": "vdb", "radius": "auto", "auto_tolerance": 0.2, "prune": 0.004}}})", "/base");
  EXPECT_TRUE(s.bake.volume.radius_auto);
  EXPECT_FLOAT_EQ(s.bake.volume.auto_tolerance, 0.2f);
  EXPECT_FLOAT_EQ(s.bake.volume.prune, 0.004f);
  EXPECT_NE(errorOf(R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "grid", "auto_tolerance": 0.2}}})")
                .find("needs \"radius\": \"auto\""),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"caster": {"shape": {"type": "sphere"}}, "bake": {"volume": {"type": "grid", "prune": 0.2}}})")
                .find("unknown key 'bake.volume.prune'"),
            std::string::npos);
}

}  // namespace
}  // namespace caustica
