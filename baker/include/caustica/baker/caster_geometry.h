#pragma once
// The caster in object space: an exact analytic sphere or a triangle mesh with vertex normals,
// and the bounding sphere (O, r_b) that frames the bake.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/scene.h"

namespace caustica {

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // per vertex, unit
  std::vector<glm::uvec3> triangles;
  // Smooth patch of each triangle: triangles sharing a vertex share a patch, so a cube with
  // split normals has six and a smooth bunny one. The live mode keeps beams within a patch.
  std::vector<std::uint32_t> patch;
};

struct CasterGeometry {
  bool analytic_sphere = false;
  glm::vec3 sphere_centre{0.0f};
  float sphere_radius = 1.0f;
  TriangleMesh mesh;
  glm::vec3 bound_centre{0.0f};  // O
  float bound_radius = 1.0f;     // r_b
};

// Loads a mesh with assimp (OBJ, PLY, glTF/GLB, ...), triangulated, with smooth vertex normals
// (generated where the file has none). Throws InputError on a missing, empty or invalid mesh.
[[nodiscard]] TriangleMesh loadMesh(const std::string& path);

// Builds the caster of a scene: loads its mesh or sets up the sphere, applies the transform,
// orients the mesh outwards and computes the bounding sphere. Throws InputError.
[[nodiscard]] CasterGeometry buildCaster(const CasterDesc& desc);

// Signed volume of a closed mesh (positive when its triangles wind counter-clockwise outside).
[[nodiscard]] double signedVolume(const TriangleMesh& mesh);

}  // namespace caustica
