#pragma once
// The cubic lattice of cells that the dense grid and the sparse brick volume share: n cells per
// axis over the cube of half-width volume_radius about O, cell centres on integer coordinates.
// Internal to the runtime.
#include <cmath>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/asset.h"
#include "volumes/sample_volume.h"

namespace caustica {

struct Lattice {
  int n = 0;              // cells per axis (sparse: of the finest voxels)
  float cell = 1.0f;      // a cell's edge
  glm::vec3 lo{0.0f};     // the lattice's corner
  glm::vec3 centre{0.0f}; // O

  explicit Lattice(const format::AssetHeader& h)
      : n(int(h.grid_resolution)),
        cell(2.0f * h.volume_radius / float(h.grid_resolution)),
        lo(glm::vec3(h.centre[0], h.centre[1], h.centre[2]) - glm::vec3(h.volume_radius)),
        centre(h.centre[0], h.centre[1], h.centre[2]) {}

  // rel = p' - O to cell coordinates: v = (O + rel - lo) / h - 1/2.
  void cellsFromRelative(glm::mat3& M, glm::vec3& b) const noexcept {
    M = M / cell;
    b = (b + centre - lo) / cell - 0.5f;
  }
  [[nodiscard]] glm::vec3 cellsOfObjectPoint(const glm::vec3& p_object) const noexcept { return (p_object - lo) / cell - 0.5f; }
  // p' - O of cell coordinates v.
  [[nodiscard]] glm::vec3 relative(const glm::vec3& v) const noexcept { return lo + (v + 0.5f) * cell - centre; }
  // Within the cell centres' cube, half a cell beyond the outermost ones (clamped to the border).
  [[nodiscard]] bool holds(const glm::vec3& v) const noexcept {
    const float hi = float(n) - 0.5f;
    return v.x >= -0.5f && v.y >= -0.5f && v.z >= -0.5f && v.x <= hi && v.y <= hi && v.z <= hi;
  }
  // The cube reaches its corners.
  [[nodiscard]] static float reach(const format::AssetHeader& h) noexcept { return h.volume_radius * std::sqrt(3.0f); }
  [[nodiscard]] static GpuLattice gpu(const format::AssetHeader& h) noexcept {
    const float res = float(h.grid_resolution);
    return GpuLattice{res, 2.0f * h.volume_radius / res, h.volume_radius};
  }
};

}  // namespace caustica
