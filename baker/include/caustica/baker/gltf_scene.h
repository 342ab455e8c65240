#pragma once
// A glTF 2.0 file's scene as an artist authored it (.gltf or .glb): its nodes with their world
// transforms, and each mesh node's material as the file gives it (core PBR, and the extensions
// KHR_materials_transmission, _ior, _volume and _dispersion), read from the file's JSON with
// nlohmann::json: no geometry and no assimp, so a broken or hostile file is one Error, never an
// abort. What each node becomes (gltfCasterOf) follows the field's convention (Blender, three.js,
// Bevy, Babylon): a solid dielectric (transmission > 0 and a volume thickness > 0) or a smooth
// metal is a caster; docs/DESIGN.md "glTF scenes" gives every rule and default.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "caustica/baker/scene.h"

namespace caustica {

// A material as read, with the glTF defaults where the file is silent.
struct GltfMaterial {
  int index = -1;  // -1: a primitive without one (glTF's default material)
  std::string name;
  glm::vec4 base_colour{1.0f};
  float metallic = 1.0f, roughness = 1.0f;          // pbrMetallicRoughness (defaults 1 and 1)
  float transmission = 0.0f;                         // KHR_materials_transmission
  float ior = 1.5f;                                  // KHR_materials_ior
  float thickness = 0.0f;                            // KHR_materials_volume (mesh units; 0: thin-walled)
  float attenuation_distance = std::numeric_limits<float>::infinity();  // world units (metres)
  glm::vec3 attenuation_colour{1.0f};
  float dispersion = 0.0f;                           // KHR_materials_dispersion: 20 / Abbe number
  bool textured = false;  // a transmission, thickness or base colour texture (the factors alone are used)
};

struct GltfNode {
  int index = 0;
  std::string name;
  int mesh = -1;                 // -1: no mesh
  glm::mat4 world{1.0f};         // world from the node (its ancestors' transforms applied)
  glm::vec3 scale{1.0f};         // the world transform's axis lengths
  bool skinned = false;          // a skin: its shape follows a pose
  bool animated = false;         // an animation channel targets it or an ancestor
  std::vector<GltfMaterial> materials;  // of its mesh's primitives, in order (one each)
  std::uint32_t first_primitive = 0;    // its mesh's first primitive in assimp's list of meshes (gltf_scene.cpp)
  std::vector<std::uint64_t> primitive_vertices;  // per primitive: its POSITION accessor's count (0: none)
};

struct GltfScene {
  std::string path;
  int scene = -1;  // the scene shown (the file's "scene", else 0, else -1: every root node)
  std::vector<GltfNode> nodes;  // those of that scene, depth first
  std::uint32_t primitives = 0;  // of the meshes assimp loads (those the scene, skins and animations reach)
  std::vector<std::string> buffer_files;  // the buffers' external files (not data: URIs), resolved
};

// Whether a path names a glTF file (.gltf or .glb, any case).
[[nodiscard]] bool isGltfPath(const std::string& path);

// Reads the file's JSON (a .glb's JSON chunk). Throws Error (Kind::Input), one line naming the
// file: not JSON, not glTF 2, an index out of range, a node its own ancestor.
[[nodiscard]] GltfScene readGltfScene(const std::string& path);
// The same from a file's bytes (a .glb's may end after its JSON chunk); `path` names it in errors.
[[nodiscard]] GltfScene parseGltfScene(const std::string& bytes, const std::string& path);

// What a node becomes, and why.
struct GltfCasterChoice {
  enum class Kind { Dielectric, Metal, NotACaster, Refused } kind = Kind::NotACaster;
  std::string why;        // one line: what was read and the rule that decided
  MaterialDesc material;  // Dielectric, Metal: the caster's material
};
[[nodiscard]] GltfCasterChoice gltfCasterOf(const GltfNode& node);

// A node's label: its name, or "#N" (node N) when it has none.
[[nodiscard]] std::string gltfNodeLabel(const GltfNode& node);

// The node a label names in the shown scene: its name, or "#N" for node N. Throws Error (one
// line, listing the file's casters) when no node is so named or two are.
[[nodiscard]] const GltfNode& findGltfNode(const GltfScene& scene, const std::string& label);

// The caster a node makes: its mesh's primitives in the file (a MeshPart), placed by the node's
// world transform, with the material gltfCasterOf gives. `material_given`: the scene file states
// the material (its type), so a node refused for its material alone (thin-walled, rough,
// opaque) is baked as stated. Throws Error (one line: the node and why) when it makes none.
[[nodiscard]] CasterDesc gltfCaster(const GltfScene& scene, const GltfNode& node, bool material_given = false);

// KHR_materials_dispersion: the IOR at wavelength `nm` of a glass with IOR n_d (at 587.6 nm) and
// dispersion D = 20 / V: n(l) = max(1, n_d + (n_d - 1) / V (523655 / l^2 - 1.5168)), the
// extension's formula. The baker's channels are taken at 611, 549 and 464 nm (the sRGB primaries'
// dominant wavelengths).
[[nodiscard]] float dispersedIor(float n_d, float dispersion, float nm) noexcept;
inline constexpr float kGltfChannelNm[3] = {611.0f, 549.0f, 464.0f};

}  // namespace caustica
