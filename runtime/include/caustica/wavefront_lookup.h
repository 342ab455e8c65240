#pragma once
// The value of one wavefront light sample at a point: the flux density of every beam (ray-grid
// triangle of one path signature) whose footprint on the plane through p holds p, exactly as
// evaluatePoint() (wavefront_splat.h) defines it for the live mode's ray grid ([000]: X. Yu, F. Li,
// J. Yu, "Image-space Caustics and Curvatures", PG 2007, eq. 8-10, as a flux splat). The sample's
// bounding tree of frusta and cones (format/wavefront_layout.h) leaves tens of beams to test instead of M^2.
//
// With derivatives, the rays are first moved to the current light: x + sum_k a_k Dx_k and
// normalize(w + sum_k a_k Dw_k), a the angle (radians) from the sample's light to the current one
// along the disk frame's axes u, v (docs/DESIGN.md "Wavefront samples"); the tree's bounds grow by
// |a| dx_max and |a| dw_max to stay bounds.
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/wavefront_layout.h"
#include "caustica/wavefront_rays.h"

namespace caustica {

// Lines x + t w (t >= 0) bounded by a node: within `radius` of the cone (apex, unit axis, half-angle
// with cosine cos_theta and sine sin_theta, theta in [0, pi]). The distance of p from that cone.
[[nodiscard]] float distanceToCone(const glm::vec3& p, const glm::vec3& apex, const glm::vec3& axis, float cos_theta,
                                   float sin_theta) noexcept;

// A record decoded and, with `predict`, moved by the derivatives that record `moves_with` holds
// (a ghost moves with a ray of its path) by the angles `a`, each move clamped to 1.5 times the
// rigid rotation's; in the sample's frame relative to O.
[[nodiscard]] WaveRay moveWaveRay(const format::WavefrontPayload& w, const std::uint8_t* record, const std::uint8_t* moves_with,
                                         const glm::vec2& a, bool predict) noexcept;

struct WavefrontQuery {
  glm::vec3 p{0.0f};  // the point relative to O, in the sample's frame (object units)
  glm::vec3 n{0.0f};  // unit normal of the receiver there
  glm::vec2 a{0.0f};  // derivative angles (ignored without derivatives)
  float spacing = 0;  // the ray grid's spacing delta = 2 r_b / M (object units)
  std::uint32_t max_sheets = format::kMaxSheets;
};

// E/E0 of sample `w` at the query point, all its sheets summed. Reads nothing outside the
// validated payload; never allocates.
[[nodiscard]] glm::vec3 wavefrontValue(const format::WavefrontPayload& w, const WavefrontQuery& q) noexcept;

// One beam explicitly: its three rays (exit point relative to O, unit direction, the sample's
// frame) and its flux Phi/E0 (object units squared: share x delta^2 / 2 x mean transmittance).
struct WaveBeam {
  glm::vec3 x[3], w[3];
  glm::vec3 flux;
  float grid[2] = {0.0f, 0.0f};  // its triangle's centroid in continuous ray-grid coordinates (ray (i, j) at (i, j))
};

// A ray of a sample carried to the world of a frame (CausticFrame: world = point^-1): its exit
// point to world (x - offset), its direction turned and renormalised.
inline void poseWaveRay(glm::vec3& x, glm::vec3& w, const glm::mat3& world, const glm::vec3& offset) noexcept {
  x = world * (x - offset), w = glm::normalize(world * w);
}
// A beam the same way, each of its rays, the flux times `flux_scale` (the sample's weight times the
// pose's area scale).
inline void poseWaveBeam(WaveBeam& beam, const glm::mat3& world, const glm::vec3& offset, float flux_scale) noexcept {
  for (int c = 0; c < 3; ++c) poseWaveRay(beam.x[c], beam.w[c], world, offset);
  beam.flux *= flux_scale;
}
// Where a frame puts a sample's beams: poseWaveBeam()'s arguments.
struct WaveBeamPose {
  glm::mat3 world{1.0f};
  glm::vec3 offset{0.0f};
  float flux_scale = 1.0f;
};
// Appends every beam of sheet `sheet` (ghost beams included), its rays moved by the angles `a`:
// what wavefrontValue() evaluates, for splatting (CausticAsset::frameBeams); with `pose` (may be
// null) each beam posed as poseWaveBeam() would, each ray once (a ray is a vertex of up to six
// beams). May throw bad_alloc.
void wavefrontBeams(const format::WavefrontPayload& w, std::uint32_t sheet, float spacing, const glm::vec2& a,
                    std::vector<WaveBeam>& out, const WaveBeamPose* pose = nullptr);
// The same for the cells of block (bx, by) alone (format::kWavefrontBlockEdge^2 cells, a leaf of
// the sample's tree), in the order wavefrontBeams() gives them.
void wavefrontBlockBeams(const format::WavefrontPayload& w, std::uint32_t sheet, std::uint32_t bx, std::uint32_t by, float spacing,
                         const glm::vec2& a, std::vector<WaveBeam>& out, const WaveBeamPose* pose = nullptr);

}  // namespace caustica
