#pragma once
// The characteristic-equation evaluation of a wavefront ([000]: X. Yu, F. Li, J. Yu, "Image-space
// Caustics and Curvatures", Pacific Graphics 2007, §5, eq. 8-10; docs/DESIGN.md): onto a receiver
// plane (the live mode's splats) and at single points (the live mode's --points and a wavefront
// asset's lookup). One implementation, serial: callers parallelise over rows or points.
//
// A beam is a ray-grid triangle whose three rays share a signature; its flux is Phi/E0 = half a
// grid cell (delta^2 / 2) times the rays' mean transmittance. On a plane its footprint is the
// triangle of the three rays' crossings.
#include <cstddef>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "caustica/ray_grid.h"
#include "caustica/receiver_plane.h"

namespace caustica {

enum class Splat : std::uint32_t {
  Vertex = 0,  // per-ray intensity E/E0 = T C_in |d.N| / (|a(lambda_R)| + eps), interpolated over
               // the ray grid's triangles at pixel centres ([000], [001])
  Flux = 1,    // each beam's flux spread exactly over its footprint: conserves energy
};

// Where a ray meets the receiver: continuous pixel coordinates (x right, y down; pixel (i, j)
// spans [i, i+1) x [j, j+1)) and the distance lambda_R along the ray.
struct ReceiverHit {
  bool ok = false;
  float x = 0, y = 0, lambda = 0;
};
[[nodiscard]] ReceiverHit hitReceiver(const ExitRay& r, const ReceiverPlane& plane) noexcept;

// E/E0 that the vertex splat assigns to ray (i, j): the average over its four triplets.
[[nodiscard]] glm::vec3 rayIntensity(const RayGrid& grid, int i, int j, const ReceiverPlane& plane, float epsilon) noexcept;

// Adds the flux (Phi/E0) of one beam, footprint p[3] in continuous pixel coordinates, to the
// pixels it covers, each its share of the footprint's area (exact clipping): what the flux splat
// does for every beam. Only pixel rows [row_begin, row_end) are written (threads that own bands of
// rows splat every beam, each into its own rows: the same sums in the same order for any count).
// With `coverage` (a buffer of coverageBufferSize(res), coverage_accumulation.h) the flux goes
// there instead of into `image` (which may then be null): a footprint larger than 3 x 3 pixels
// by its edges alone, its interior at no cost; the caller adds it to an image with
// resolveCoverage() once every beam is in.
void splatBeamFlux(const glm::vec2 p[3], const glm::vec3& flux, const ReceiverPlane& plane, glm::vec3* image,
                   int row_begin = 0, int row_end = 1 << 30, glm::dvec3* coverage = nullptr) noexcept;

// Adds beams[0..count) (world space, CausticAsset::frameBeams) to `image` (res x res): each
// beam's footprint on the plane, all three rays on its front and none grazing it far outside,
// its flux clipped to the pixels. The exact mean of lookup() over each pixel, summed over the
// beams; serial (callers split the beams into fixed chunks for threads).
struct WaveBeam;
void splatWaveBeams(const WaveBeam* beams, std::size_t count, const ReceiverPlane& plane, glm::vec3* image) noexcept;
// Its first step for one beam: the footprint p[3] in continuous pixel coordinates; false when a
// ray misses the plane's front or grazes it far outside (more than a plane's width away).
[[nodiscard]] bool waveBeamFootprint(const WaveBeam& beam, const ReceiverPlane& plane, glm::vec2 p[3]) noexcept;

// What the splat does with a ray-grid triangle that is not one beam (its rays' signatures differ).
enum class NonBeams : std::uint32_t {
  Photons = 0,  // a third of its flux at each ray's hit (energy is conserved; a line of points
                // at the ray spacing along every silhouette)
  Dropped = 1,  // nothing, as a point evaluation sees it (a wavefront asset's exact pixel means)
  Ghosts = 2,   // each path among its rays its share as a ghost beam (ray_grid_ghosts.h), as a
                // wavefront asset stores it; photons where a ghost does not extrapolate or a
                // member misses the receiver (the flux splat; the vertex splat takes photons)
};

// Splats the beams of cell rows [j_begin, j_end) into `image` (res x res, row by row from the top,
// added to), given every ray's receiver hit and (vertex splat) intensity.
// `coverage` (may be null): the flux splat into a coverage buffer instead of `image`, as
// splatBeamFlux() takes it (the vertex splat always writes `image`).
void splatRows(const RayGrid& grid, const ReceiverPlane& plane, Splat splat, const ReceiverHit* hits,
               const glm::vec3* intensity, int j_begin, int j_end, glm::vec3* image,
               NonBeams non_beams = NonBeams::Photons, glm::dvec3* coverage = nullptr) noexcept;

// A point receiver: the plane through p facing along n, in a frame (right, up) of its own that
// every beam evaluated at p shares, so that the top-left rule sees an edge two beams share the
// same way from both sides. The point evaluation of live and of wavefront assets.
struct PointReceiver {
  glm::vec3 p{0.0f}, normal{0.0f, 0.0f, 1.0f}, right{1.0f, 0.0f, 0.0f}, up{0.0f, 1.0f, 0.0f};
  // False when n is zero or not finite.
  [[nodiscard]] static bool make(const glm::vec3& p, const glm::vec3& n, PointReceiver& out) noexcept;
  // Where the ray (origin, unit dir) crosses the plane ahead of it (lambda > 0), lit from the
  // front (dir . n < 0), in the plane's frame with p at the origin.
  [[nodiscard]] bool crossing(const glm::vec3& origin, const glm::vec3& dir, glm::vec2& q) const noexcept {
    const float den = glm::dot(dir, normal);
    if (!(den < 0.0f)) return false;
    const float lambda = glm::dot(p - origin, normal) / den;
    if (!(lambda > 0.0f)) return false;
    const glm::vec3 d = origin + lambda * dir - p;
    q = glm::vec2(glm::dot(d, right), glm::dot(d, up));
    return true;
  }
};

// True when the origin lies in the footprint triangle q (top-left rule: a point on an edge two
// footprints share belongs to one of them); area2 = twice its signed area, w the barycentric
// weights of the origin.
[[nodiscard]] bool footprintHoldsOrigin(const glm::vec2 q[3], float w[3], float& area2) noexcept;

// The flux density at p on a surface with normal n (lit from the side n faces) of the beam (a, b,
// c) carrying `flux` (Phi/E0): flux over the footprint's area where p is inside the footprint on
// the plane through p, zero elsewhere; a point on an edge two beams share counts once (top-left rule).
[[nodiscard]] glm::vec3 beamFluxDensity(const ExitRay& a, const ExitRay& b, const ExitRay& c, const glm::vec3& flux,
                                        const glm::vec3& p, const glm::vec3& n) noexcept;

// E/E0 at p (unit normal n) from every beam of the grid, as the splat defines it on a plane
// through p: the flux splat's flux density, or the vertex splat's interpolated intensity. O(M^2).
[[nodiscard]] glm::vec3 evaluatePoint(const RayGrid& grid, const glm::vec3& p, const glm::vec3& n, Splat splat,
                                      float epsilon) noexcept;

}  // namespace caustica
