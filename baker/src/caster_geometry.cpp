#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/input_error.h"

namespace caustica {

double signedVolume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

namespace {

// Vertex normals, area-weighted from the faces, for vertices that have none (or a zero one).
void fillMissingNormals(TriangleMesh& mesh) {
  std::vector<glm::vec3> accum(mesh.positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
    for (int k = 0; k < 3; ++k) accum[t[k]] += n;
  }
  for (std::size_t v = 0; v < mesh.normals.size(); ++v) {
    const float len = glm::length(mesh.normals[v]);
    if (std::isfinite(len) && len > 1e-12f) {
      mesh.normals[v] /= len;
    } else {
      const float la = glm::length(accum[v]);
      mesh.normals[v] = la > 0 ? accum[v] / la : glm::vec3(0, 0, 1);
    }
  }
}

}  // namespace

CasterGeometry buildCaster(const CasterDesc& desc) {
  CasterGeometry g;
  const glm::mat4 world_from_mesh = desc.transform.matrix();
  if (desc.shape == CasterDesc::Shape::Sphere) {
    g.analytic_sphere = true;
    g.sphere_centre = glm::vec3(world_from_mesh * glm::vec4(0, 0, 0, 1));
    g.sphere_radius = desc.sphere_radius * desc.transform.scale;
    g.bound_centre = g.sphere_centre;
    g.bound_radius = g.sphere_radius;
    return g;
  }

  g.mesh = loadMesh(desc.mesh_path);
  TriangleMesh& m = g.mesh;
  // 1. Place the mesh: points by the transform, normals by its rotation (uniform scale).
  const glm::mat3 rotation = glm::mat3(world_from_mesh) / desc.transform.scale;
  for (glm::vec3& p : m.positions) p = glm::vec3(world_from_mesh * glm::vec4(p, 1.0f));
  for (glm::vec3& n : m.normals) n = rotation * n;
  fillMissingNormals(m);

  // 2. Drop degenerate triangles (zero area): they have no normal and no effect on light.
  std::vector<glm::uvec3> kept;
  kept.reserve(m.triangles.size());
  for (const glm::uvec3& t : m.triangles) {
    const glm::vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
    if (glm::dot(n, n) > 0.0f) kept.push_back(t);
  }
  if (kept.empty()) throw InputError("mesh '" + desc.mesh_path + "' has only degenerate triangles");
  m.triangles = std::move(kept);

  // 3. Orient outwards: a closed mesh wound clockwise has negative volume; flip it so that
  //    geometric normals point out of the material.
  if (signedVolume(m) < 0.0) {
    for (glm::uvec3& t : m.triangles) std::swap(t.y, t.z);
  }

  // 4. Smooth patches: connected components of triangles over shared vertices (union-find).
  std::vector<std::uint32_t> parent(m.positions.size());
  for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
  auto root = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const glm::uvec3& t : m.triangles) {
    parent[root(t.y)] = root(t.x);
    parent[root(t.z)] = root(t.x);
  }
  m.patch.resize(m.triangles.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.patch[i] = root(m.triangles[i].x);

  // 5. Bounding sphere: centre of the bounding box, radius to the farthest vertex.
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) lo = glm::min(lo, m.positions[t[k]]), hi = glm::max(hi, m.positions[t[k]]);
  g.bound_centre = 0.5f * (lo + hi);
  float r2 = 0.0f;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 d = m.positions[t[k]] - g.bound_centre;
      r2 = std::max(r2, glm::dot(d, d));
    }
  g.bound_radius = std::sqrt(r2);
  if (!(g.bound_radius > 0.0f) || !std::isfinite(g.bound_radius))
    throw InputError("mesh '" + desc.mesh_path + "' has zero extent");
  return g;
}

}  // namespace caustica
