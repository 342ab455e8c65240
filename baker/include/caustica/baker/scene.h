#pragma once
// Scene files (JSON): the caster, its material and the bake settings. Schema in README.md.
#include <cstdint>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/asset.h"

namespace caustica {

struct MaterialDesc {
  format::MaterialType type = format::MaterialType::Dielectric;
  glm::vec3 ior{1.5f};          // dielectric; per channel for dispersion
  glm::vec3 absorption{0.0f};   // dielectric, Beer-Lambert coefficient per metre
  glm::vec3 reflectance{0.9f};  // metal
  [[nodiscard]] bool dispersive() const { return ior.x != ior.y || ior.y != ior.z; }
};

struct TransformDesc {
  glm::vec3 translate{0.0f};
  glm::vec3 rotate_deg{0.0f};  // applied X, then Y, then Z
  float scale = 1.0f;
  // worldFromMesh: scale, then rotate, then translate.
  [[nodiscard]] glm::mat4 matrix() const;
};

struct CasterDesc {
  enum class Shape { Sphere, Mesh };
  Shape shape = Shape::Sphere;
  float sphere_radius = 1.0f;
  std::string mesh_path;  // resolved against the scene file's folder
  TransformDesc transform;
  MaterialDesc material;
};

struct VolumeDesc {
  format::VolumeType type = format::VolumeType::Grid;
  std::uint32_t resolution = 96;  // grid cells per axis
  std::uint32_t shells = 48;      // shells
  std::uint32_t level = 5;        // geodesic level of each shell
  float radius = 3.0f;            // in units of the caster's bounding radius
  bool radius_auto = false;       // "radius": "auto": sized by the pilot pass (live/pilot.h)
  float tolerance = 0.1f;         // E/E0 below which caustic light is negligible (pilot pass;
                                  // vdb: voxels below it are pruned, default 1e-3)
  float voxel = 0.05f;            // vdb: finest voxel, in units of the caster's bounding radius
  float coarsen = 0.05f;          // vdb: relative L1 error allowed for a coarser level (0: never)
  std::uint32_t levels = 3;       // vdb: voxel sizes voxel * {1, 2, 4}[0, levels)
  format::Encoding encoding = format::Encoding::Float32RgbOct16;  // "float", "half" or "rgb9e5"
};

struct BakeDesc {
  std::uint32_t light_level = 2;
  format::LightDomain domain;  // which light directions to bake
  VolumeDesc volume;
  std::uint64_t photons = 1000000;  // per light sample
  std::uint32_t max_bounces = 8;    // specular events followed
  bool fresnel = true;
  std::uint64_t seed = 1;
  std::string symmetry = "auto";
};

struct SceneDesc {
  CasterDesc caster;
  BakeDesc bake;
};

// Parse a scene file; throws InputError with a one-line message naming the problem.
[[nodiscard]] SceneDesc loadScene(const std::string& path);
[[nodiscard]] SceneDesc parseScene(const std::string& json_text, const std::string& base_dir);

}  // namespace caustica
