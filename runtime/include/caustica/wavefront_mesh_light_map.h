#pragma once
// The exact light map of a wavefront frame on a UV-mapped receiver mesh (a floor, a rock, a
// character's texture atlas): texel (i, j) of a res x res map holds the mean of lookup() over the
// part of the mesh's surface its UV square covers, from the frame's beams, as WavefrontLightMap
// does on a plane. Each beam's footprint on each receiver triangle's plane (its three rays'
// crossings, lit from the triangle's front), clipped to the triangle and carried into texture
// space by the triangle's affine UV map, is splatted exactly (footprint_bands.h); the flux in each
// texel over the world area of surface it covers (the same coverage accumulation of the
// triangles) is the mean. Texels no triangle covers are zero, as are texels whose centre maps to
// a point beyond the asset's reach. As the plane's map drops a beam whose ray crosses the plane
// beyond the plane's width outside it, this one drops a beam crossing a triangle's plane beyond
// the map's width outside the texture square. Triangles are flat: the light map of a smooth-shaded mesh is
// that of its facets (lookup() with the facet's normal).
//
// Steps, as WavefrontLightMap: begin(), addSample(k) from any threads, bin() on one, splatBand(b)
// from any threads; the same bits for any thread count and order. The cost is beams x the
// triangles each beam's box within the reach meets (a uniform grid of the triangles culls the
// rest): meshes of up to a few thousand triangles in the reach.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "caustica/footprint_bands.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {

// A receiver mesh in world space. UV (0, 0) is the map's top-left corner and (1, 1) its
// bottom-right (glTF's convention): texel (i, j), column i and row j from the top, covers
// [i / res, (i + 1) / res] x [j / res, (j + 1) / res]. A triangle's front is the side its corners
// turn counter-clockwise around (right-handed). UVs must not overlap (a texel's surface is the
// sum of what each triangle maps there); parts outside [0, 1]^2 are clipped.
struct ReceiverMesh {
  const glm::vec3* positions = nullptr;
  const glm::vec2* uvs = nullptr;  // one a position
  std::size_t vertex_count = 0;
  const std::uint32_t* indices = nullptr;  // three a triangle
  std::size_t triangle_count = 0;
};

class WavefrontMeshLightMap {
 public:
  enum class Begin : std::uint32_t {
    Ok = 0,
    NotAWavefrontFrame = 1,  // the asset holds no beams, or the frame is not valid for it
    BadMesh = 2,             // null arrays, an index out of range, a position or UV not finite, res < 1
    OutOfMemory = 3,
  };
  // Starts the map of `frame` (of `asset`, which must outlive the steps) on `mesh` (copied: it
  // may go after begin() returns): its triangles within the reach, their texel coverage; `bands`
  // as WavefrontLightMap's (0: one per 16 rows).
  [[nodiscard]] Begin begin(const CausticAsset& asset, const CausticFrame& frame, const ReceiverMesh& mesh, int res, int bands = 0) noexcept;
  [[nodiscard]] int sampleSteps() const noexcept { return steps_; }
  // Step 1: the beams of sample step k and their pieces on the triangles. False when out of memory.
  [[nodiscard]] bool addSample(int k) noexcept;
  // Step 2, after every addSample(): the pieces binned by bands of rows. False when out of memory.
  [[nodiscard]] bool bin() noexcept;
  // Step 3: rows of band b of `image` (res x res, row by row from the top), overwritten: E/E0.
  void splatBand(int b, glm::vec3* image) noexcept;
  [[nodiscard]] int bands() const noexcept { return splat_.bands(); }
  void bandRows(int b, int& row_begin, int& row_end) const noexcept { splat_.bandRows(b, row_begin, row_end); }
  // The triangles kept (non-degenerate, meeting the reach), the pieces splatted, the bytes held.
  [[nodiscard]] std::size_t triangleCount() const noexcept { return tris_.size(); }
  [[nodiscard]] std::size_t pieceCount() const noexcept { return splat_.count(); }
  [[nodiscard]] std::size_t bytes() const noexcept;

 private:
  struct Triangle {
    glm::vec3 P[3], normal;        // the corners (world) and the unit front normal
    glm::vec3 to_u, to_v;          // texel coordinates of a point q of the plane: uv[0] + (to_u, to_v) . (q - P[0])
    glm::vec2 uv[3];               // the corners in texel coordinates (x right, y down), counter-clockwise there
    glm::vec2 lo, hi;              // their box
    glm::vec3 box_lo, box_hi;      // world box
  };
  const CausticAsset* asset_ = nullptr;
  CausticFrame frame_;
  int res_ = 1, steps_ = 0;
  glm::vec3 centre_{0.0f};
  float reach_ = 0.0f;
  std::vector<Triangle> tris_;
  std::vector<std::uint32_t> cell_first_, cell_tris_;   // the triangle grid (kCells^3 over the reach's cube)
  std::vector<float> area_;                             // world area of surface a texel covers
  std::vector<WaveBeam> beams_[CausticFrame::kMaxSamples];
  std::vector<std::uint32_t> seen_[CausticFrame::kMaxSamples];  // per step: the beam that last met each triangle
  FootprintBands splat_;
};

}  // namespace caustica
