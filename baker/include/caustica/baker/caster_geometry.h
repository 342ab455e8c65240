#pragma once
// The caster in object space: an exact analytic sphere, a free-form patch (free_form.h) or a
// triangle mesh with vertex normals,
// and the bounding sphere (O, r_b) that frames the bake.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/mesh_topology.h"
#include "caustica/baker/scene.h"

namespace caustica {

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // per vertex, unit (shading_normals.h)
  std::vector<glm::uvec3> triangles;
  // Smooth patch of each triangle: triangles sharing a vertex share a patch, so a cube with
  // split normals has six and a smooth bunny one. The live mode keeps beams within a patch.
  std::vector<std::uint32_t> patch;
};

struct CasterGeometry {
  bool analytic_sphere = false;
  bool free_form = false;          // a free-form patch (free_form.h): free_form_desc
  FreeFormDesc free_form_desc;
  glm::vec3 sphere_centre{0.0f};
  float sphere_radius = 1.0f;
  TriangleMesh mesh;
  MeshReport report;             // mesh casters: what the file was and what was repaired
  glm::vec3 bound_centre{0.0f};  // O
  float bound_radius = 1.0f;     // r_b
  [[nodiscard]] bool isMesh() const noexcept { return !analytic_sphere && !free_form; }
};

// Builds the caster of a scene: imports its mesh (mesh_import.h), welds, checks and orients it
// (mesh_topology.h), places it by the transform, gives it shading normals (shading_normals.h)
// and computes the bounding sphere; or sets up the analytic sphere. Throws Error, also for any
// mesh problem of the material when desc.strict_mesh is set.
[[nodiscard]] CasterGeometry buildCaster(const CasterDesc& desc);

// The same steps on a mesh file (or its part) alone, placed by `transform` (`caustica inspect`, tests).
[[nodiscard]] CasterGeometry buildMeshCaster(const std::string& path, const TransformDesc& transform, NormalsMode normals,
                                             float crease_deg, const ImportLimits& limits = {}, const MeshPart& part = {});

// Signed volume of a closed mesh (positive when its triangles wind counter-clockwise outside).
[[nodiscard]] double signedVolume(const TriangleMesh& mesh);

}  // namespace caustica
