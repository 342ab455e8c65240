#pragma once
// Builds scenes in code and bakes single light samples in-process for the physics tests.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "caustica/baker/baker.h"
#include "caustica/baker/scene.h"
#include "caustica/format/asset_reader.h"

namespace caustica::testing {

// R = 1 analytic glass sphere at the origin, IOR n, no Fresnel loss, grid volume.
inline SceneDesc glassSphereScene(float ior = 1.5f, std::uint32_t resolution = 96, float radius = 3.0f) {
  SceneDesc s;
  s.caster.shape = CasterDesc::Shape::Sphere;
  s.caster.sphere_radius = 1.0f;
  s.caster.material.ior = glm::vec3(ior);
  s.bake.light_level = 0;
  s.bake.volume.type = format::VolumeType::Grid;
  s.bake.volume.resolution = resolution;
  s.bake.volume.radius = radius;
  s.bake.fresnel = false;
  s.bake.photons = 1000000;
  s.bake.symmetry = "none";  // twelve real samples: the tests measure the interpolation between them
  return s;
}

// A mesh of samples/meshes, turned (10, 20, 30) deg so that no face is axis-aligned, as glass
// (n = 1.5, no Fresnel loss) baked into wavefront samples with derivatives: M = `rays`, geodesic
// `light_level`, no symmetry.
inline SceneDesc wavefrontMeshScene(const std::string& mesh, std::uint32_t light_level, std::uint32_t rays) {
  SceneDesc s;
  s.caster.shape = CasterDesc::Shape::Mesh;
  s.caster.mesh_path = std::string(CAUSTICA_SAMPLES) + "/meshes/" + mesh;
  s.caster.transform.rotate_deg = glm::vec3(10, 20, 30);
  s.bake.light_level = light_level;
  s.bake.fresnel = false;
  s.bake.symmetry = "none";
  s.bake.volume.type = format::VolumeType::Wavefront;
  s.bake.volume.rays = rays;
  s.bake.volume.derivatives = true;
  return s;
}

inline std::string tempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/caustica_test_" + std::to_string(::getpid()) + "_" + name;
}

// Bakes light sample 0 alone: its payload, its light direction and (shells) the radii.
struct FirstSample {
  std::vector<format::Cell> cells;
  glm::dvec3 light{0.0};
  std::vector<float> radii;
};
inline FirstSample bakeFirstSample(const SceneDesc& scene, std::uint64_t photons) {
  Baker baker(scene, BakeOptions{0, photons});
  FirstSample out;
  PhotonStats stats;
  baker.bakeSample(0, out.cells, stats);
  const auto& d = baker.lights()[0].direction;
  out.light = glm::dvec3(d[0], d[1], d[2]);
  out.radii = baker.shellRadii();
  return out;
}

// Bakes the whole scene to a file and reads it back.
inline format::AssetFile bakeToAsset(const SceneDesc& scene, const BakeOptions& options, const std::string& name,
                                     BakeSummary* summary = nullptr) {
  Baker baker(scene, options);
  const std::string path = tempPath(name);
  BakeSummary s = baker.bakeToFile(path, nullptr);
  if (summary) *summary = s;
  format::AssetFile file;
  const format::Status st = format::AssetFile::open(path, file);
  std::remove(path.c_str());
  if (!st.ok()) throw std::runtime_error(st.message);
  return file;
}

}  // namespace caustica::testing
