#pragma once
// Ray queries against the caster, backed by Embree 3 (the only file that includes Embree is
// src/caster_scene.cpp). The analytic sphere and free-form patches are Embree user geometry with
// exact intersectors; meshes are Embree triangle geometry with interpolated vertex normals.
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/caster_geometry.h"

namespace caustica {

struct SurfaceHit {
  float t = 0.0f;
  glm::vec3 geometric_normal{0.0f};  // unit, pointing out of the material
  glm::vec3 shading_normal{0.0f};    // unit, interpolated, on the same side as geometric_normal
  std::uint32_t patch = 0;           // smooth patch of the surface hit (TriangleMesh::patch)
  std::uint32_t triangle = 0;        // the mesh's triangle index (0 for the analytic sphere)
  bool passthrough = false;          // a free-form patch's clip face: light crosses it unchanged
};

struct RayRecord {
  glm::vec3 origin;
  glm::vec3 direction;
};

class CasterScene {
 public:
  // Throws Error when Embree rejects the geometry.
  explicit CasterScene(const CasterGeometry& geometry);
  ~CasterScene();
  CasterScene(const CasterScene&) = delete;
  CasterScene& operator=(const CasterScene&) = delete;

  // Nearest hit with t in (0, inf) of the ray (origin, unit direction); false when it escapes.
  [[nodiscard]] bool intersect(const glm::vec3& origin, const glm::vec3& direction, SurfaceHit& hit) const;

  // The Embree baseline: plain rtcIntersect1 on each ray, nothing else, on `threads` threads.
  // Returns the number of rays that hit (so the work cannot be optimised away).
  [[nodiscard]] std::uint64_t intersectRaw(const std::vector<RayRecord>& rays, int threads) const;

  [[nodiscard]] const CasterGeometry& geometry() const noexcept { return geometry_; }

 private:
  struct Impl;
  const CasterGeometry& geometry_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caustica
