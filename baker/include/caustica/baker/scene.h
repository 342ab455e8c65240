#pragma once
// Scene files (JSON): the caster, its material and the bake settings. Schema in README.md,
// "Scene files"; the parser is strict (every key known, every value checked).
#include <cstdint>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "caustica/baker/free_form.h"
#include "caustica/baker/mesh_part.h"
#include "caustica/format/asset.h"
#include "caustica/format/wavefront_compact.h"
#include "caustica/medium.h"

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
  // Or any affine map instead (a glTF node's world transform: non-uniform scale, shear or a
  // mirror); the fields above are then unused.
  bool has_matrix = false;
  glm::mat4 world_from_mesh{1.0f};
  // worldFromMesh: scale, then rotate, then translate (or the matrix given).
  [[nodiscard]] glm::mat4 matrix() const;
};

// Shading normals of a mesh caster (scene key caster.normals, mesh_topology.h states the rules).
enum class NormalsMode : std::uint32_t {
  Auto = 0,    // the file's normals when it has per-vertex ones, else Smooth at crease_deg
  File = 1,    // the file's normals as they are (faceted where it has one normal per face)
  Smooth = 2,  // angle-weighted face normals, not across edges sharper than crease_deg
  Flat = 3,    // one normal per triangle
};

// How a mesh file is imported (mesh_import.h): in a separate importer process with a memory and
// a wall-clock limit, or (asked for) in this process.
struct ImportLimits {
  std::uint64_t memory_bytes = 4ull << 30;  // address space of the importer process
  double seconds = 60.0;                    // wall clock
  bool in_process = false;                  // no isolation: an assimp abort ends this process
};

struct CasterDesc {
  enum class Shape { Sphere, Mesh, FreeForm };
  Shape shape = Shape::Sphere;
  float sphere_radius = 1.0f;
  FreeFormDesc free_form;  // Shape::FreeForm (free_form.h), in scene coordinates
  std::string mesh_path;  // resolved against the scene file's folder
  MeshPart mesh_part;     // the whole file, or a glTF node's primitives (mesh_import.h)
  std::string gltf_node;  // a glTF node's caster: the node's name (or "#N"), for messages
  NormalsMode normals = NormalsMode::Auto;
  float crease_deg = 30.0f;
  bool strict_mesh = false;  // caster.mesh_check "strict": any mesh problem is an error
  ImportLimits import;
  TransformDesc transform;
  MaterialDesc material;
};

struct VolumeDesc {
  format::VolumeType type = format::VolumeType::Grid;
  std::uint32_t resolution = 96;  // grid cells per axis
  std::uint32_t shells = 48;      // shells
  std::uint32_t level = 5;        // geodesic level of each shell
  float radius = 3.0f;            // in units of the caster's bounding radius
  bool radius_auto = false;       // "radius": "auto": sized by the pilot pass (pilot.h)
  float auto_tolerance = 0.1f;    // pilot pass: E/E0 below which a beam's light is negligible
  float prune = 1e-3f;            // vdb: voxels below this E/E0 are not stored
  float voxel = 0.05f;            // vdb: finest voxel, in units of the caster's bounding radius
  float coarsen = 0.05f;          // vdb: relative L1 error allowed for a coarser level (0: never)
  std::uint32_t levels = 3;       // vdb: voxel sizes voxel * {1, 2, 4, 8}[0, levels)
  std::uint32_t rays = 256;       // wavefront: rays per side M of the ray grid
  std::uint32_t sheets = 0;       // wavefront: paths stored (0: with fresnel 3, the transmitted one and
                                  //   the two that reflect once first; without 1)
  bool derivatives = true;        // wavefront: store first-order light-direction derivatives (they win at
                                  //   every level measured: README "Wavefront light samples")
  float derivative_step_deg = 2.0f;  // wavefront: the finite-difference step of the derivatives
  format::Encoding encoding = format::Encoding::HalfRgbOct16;  // "half" (default), "float", "rgb9e5", "compact" (wavefront)
  format::CompactPrecision compact = format::kDefaultCompactPrecision;  // "compact_precision" (wavefront, compact)
  std::uint32_t harmonic_order = 0;  // "sh_order" (grid, shells with "encoding": "sh"; default 4): bands fitted over
                                     //   light directions (harmonic_fit.h)
  // Grid, shells, vdb: also store the fluence channel (format/asset.h kChannelFluence), what a
  // medium scatters. Default: on when the scene has a medium, else off (it doubles the payload).
  bool fluence = false;
};

// Adaptive light samples (scene key bake.lights.adaptive; docs/DESIGN.md "Adaptive light
// samples"): from level 1, a geodesic triangle is split where the caustic at an edge midpoint,
// traced, differs from the blend of the edge's two samples there by more than `tolerance` (rel.
// L1 on the probe receivers), down to light_level.
struct AdaptiveDesc {
  bool on = false;
  float tolerance = 0.05f;
  double budget_mb = 0.0;  // > 0: stop splitting (least error first) once the asset would pass it
};

struct BakeDesc {
  std::uint32_t light_level = 2;
  AdaptiveDesc adaptive;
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
  bool has_medium = false;  // scene key "medium" (runtime/include/caustica/medium.h)
  Medium medium;            // per scene unit (the metre)
};

// The scene key "medium" as a JSON text (the CLI's --medium): scattering, absorption (a number or
// [r, g, b], per metre, >= 0), g in (-1, 1), region {"type": "everywhere" | "box" (min, max) |
// "below" (point, normal)}. Throws Error naming the key.
[[nodiscard]] Medium parseMedium(const std::string& json_text);

// What `caustica bake MODEL.glb` bakes a glTF file's casters with when no scene file is given: the
// scene key "bake" as JSON (printed by the command, so that a scene file can start from it). The
// sharp asset at a bounded size: wavefront beams (M = 256, derivatives) in the compact encoding at
// its "coarse" steps (the bunny's error between samples as "exact", in 43 % of the bytes: README
// "Compact wavefront samples"), 162 light samples (level 2) laid out uniformly, so that shards
// and bake-all split the bake (an adaptive bake cannot be sharded).
inline constexpr const char* kGltfBakeDefaults =
    R"({"lights": {"level": 2}, "volume": {"type": "wavefront", "rays": 256, "encoding": "compact", "compact_precision": "coarse"}})";

// The scene key "bake" as a JSON text. Throws Error naming the key.
[[nodiscard]] BakeDesc parseBakeSettings(const std::string& json_text);

// Parse a scene file; throws Error with a one-line message naming the problem.
[[nodiscard]] SceneDesc loadScene(const std::string& path);
[[nodiscard]] SceneDesc parseScene(const std::string& json_text, const std::string& base_dir);

}  // namespace caustica
