#pragma once
// The geodesic sphere of light samples ([003] §4.1, docs/DESIGN.md "Geodesic light samples"):
// an icosahedron subdivided `level` times, vertices projected to the unit sphere.
// Vertices of level k are the first 10*4^k + 2 vertices of every finer level, so an asset of
// level k+1 contains every sample of level k.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/format/asset.h"

namespace caustica {

class GeodesicSphere {
 public:
  using Face = std::array<std::uint32_t, 3>;  // counter-clockwise seen from outside

  // The triangle of the finest level that holds a direction, and the barycentric weights of the
  // point where the ray from the origin along the direction meets the triangle's plane.
  struct Location {
    Face vertex{0, 0, 0};
    glm::vec3 weight{1, 0, 0};      // non-negative, sums to 1
  };

  explicit GeodesicSphere(std::uint32_t level);

  [[nodiscard]] std::uint32_t level() const noexcept { return level_; }
  [[nodiscard]] const std::vector<glm::vec3>& vertices() const noexcept { return vertices_; }
  // Faces of level k <= level(); the children of face f of level k are 4f..4f+3 of level k+1.
  [[nodiscard]] const std::vector<Face>& faces(std::uint32_t k) const noexcept { return faces_[k]; }
  [[nodiscard]] const std::vector<Face>& faces() const noexcept { return faces_[level_]; }

  // Hierarchical descent: the base face of the 20, then one of four children per level, picked
  // by three sign tests against the great circles of the central child. `dir` need not be unit.
  [[nodiscard]] Location locate(const glm::vec3& dir) const noexcept;
  // Its steps: the base face holding dir, and the child of face f of level k < level() that
  // holds it (an index of level k + 1).
  [[nodiscard]] std::uint32_t baseFace(const glm::vec3& dir) const noexcept;
  [[nodiscard]] std::uint32_t childHolding(std::uint32_t k, std::uint32_t face, const glm::vec3& dir) const noexcept;
  // The edge midpoints (ab, bc, ca) of face f of level k < level(): vertices of level k + 1.
  [[nodiscard]] const Face& midpoints(std::uint32_t k, std::uint32_t face) const noexcept { return faces_[k + 1][4 * face + 3]; }
  // Barycentric weights of the point where the ray along dir meets the plane of (a, b, c)
  // (Cramer's rule), clamped to be non-negative and normalised; (1, 0, 0) when degenerate.
  [[nodiscard]] static glm::vec3 barycentric(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& dir) noexcept;
  // The smallest weight before clamping (negative: dir is outside the triangle), for picking
  // among sub-triangles.
  [[nodiscard]] static float insideness(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& dir) noexcept;

  // Each vertex's dual area on the unit sphere: a third of the spherical areas of its triangles.
  // They sum to 4*pi.
  [[nodiscard]] std::vector<double> dualAreas() const;

 private:
  std::uint32_t level_;
  std::vector<glm::vec3> vertices_;
  std::vector<std::vector<Face>> faces_;
};

using format::geodesicVertexCount;

}  // namespace caustica
