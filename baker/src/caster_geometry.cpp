// The caster's geometry: the analytic sphere, or a mesh imported, checked, placed and shaded.
#include "caustica/baker/caster_geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "caustica/baker/error.h"
#include "caustica/baker/mesh_import.h"
#include "caustica/baker/shading_normals.h"

namespace caustica {

double signedVolume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

CasterGeometry buildMeshCaster(const std::string& path, const TransformDesc& transform, NormalsMode normals,
                               float crease_deg, const ImportLimits& limits, const MeshPart& part) {
  // 1. The file (or its part) as it is, then welded, checked and oriented (in its own
  //    coordinates: the weld tolerance is relative to its size).
  const RawMesh raw = importMesh(path, limits, part);
  WeldedMesh welded = weldAndCheck(raw);
  if (welded.triangles.empty())
    throw Error("mesh '" + path + "' has only degenerate triangles (" + std::to_string(welded.report.degenerate_triangles) + ")");
  welded.report.file_normals = classifyFileNormals(raw, welded);

  // 2. Placed by the transform: points by the whole map, normals by its rotation (uniform scale)
  //    or, for a general map, by its inverse transpose (shading_normals.h normalises them). A
  //    mirror turns the outward orientation inside out: the triangles are turned back.
  const glm::mat4 world_from_mesh = transform.matrix();
  const glm::mat3 normal_map =
      transform.has_matrix ? glm::inverse(glm::transpose(glm::mat3(world_from_mesh))) : glm::mat3(world_from_mesh) / transform.scale;
  for (glm::vec3& p : welded.positions) p = glm::vec3(world_from_mesh * glm::vec4(p, 1.0f));
  std::vector<glm::vec3> file_normals = raw.normals;
  for (glm::vec3& n : file_normals) n = normal_map * n;
  if (transform.has_matrix && glm::determinant(glm::mat3(world_from_mesh)) < 0.0f)
    for (std::size_t t = 0; t < welded.triangles.size(); ++t)
      std::swap(welded.triangles[t].y, welded.triangles[t].z), std::swap(welded.file_corners[t].y, welded.file_corners[t].z);

  // 3. Shading normals and smooth patches.
  CasterGeometry g;
  g.report = welded.report;
  g.mesh = shadeMesh(welded, file_normals, normals, crease_deg, g.report);

  // 4. Bounding sphere: centre of the bounding box, radius to the farthest vertex.
  const TriangleMesh& m = g.mesh;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  g.bound_centre = 0.5f * (lo + hi);
  float r2 = 0.0f;
  for (const glm::vec3& p : m.positions) r2 = std::max(r2, glm::dot(p - g.bound_centre, p - g.bound_centre));
  g.bound_radius = std::sqrt(r2);
  if (!(g.bound_radius > 0.0f) || !std::isfinite(g.bound_radius)) throw Error("mesh '" + path + "' has zero or infinite extent");
  return g;
}

CasterGeometry buildCaster(const CasterDesc& desc) {
  if (desc.shape == CasterDesc::Shape::Sphere) {
    CasterGeometry g;
    g.analytic_sphere = true;
    g.sphere_centre = glm::vec3(desc.transform.matrix() * glm::vec4(0, 0, 0, 1));
    g.sphere_radius = desc.sphere_radius * desc.transform.scale;
    g.bound_centre = g.sphere_centre;
    g.bound_radius = g.sphere_radius;
    return g;
  }
  if (desc.shape == CasterDesc::Shape::FreeForm) {
    // The patch's box frames the bake: O its centre, r_b its half-diagonal.
    CasterGeometry g;
    g.free_form = true;
    g.free_form_desc = desc.free_form;
    g.bound_centre = 0.5f * (desc.free_form.bounds_min + desc.free_form.bounds_max);
    g.bound_radius = 0.5f * glm::length(desc.free_form.bounds_max - desc.free_form.bounds_min);
    if (desc.free_form.bound_radius > 0.0f && desc.free_form.bound_radius < g.bound_radius)
      g.bound_centre = desc.free_form.bound_centre, g.bound_radius = desc.free_form.bound_radius;
    return g;
  }
  CasterGeometry g = buildMeshCaster(desc.mesh_path, desc.transform, desc.normals, desc.crease_deg, desc.import, desc.mesh_part);
  if (desc.strict_mesh) {
    const std::vector<std::string> problems = meshProblems(g.report, desc.material.type);
    if (!problems.empty())
      throw Error("mesh '" + desc.mesh_path + "' fails caster.mesh_check \"strict\": " + describeProblems(problems));
  }
  return g;
}

}  // namespace caustica
