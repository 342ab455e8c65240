#pragma once
// In-scattering of caustic beams (papers 001 and 002; docs/DESIGN.md "Volume caustics"): the live
// mode's ray-grid triangles and a wavefront asset's beams (WaveBeam), each a warped prism of three
// rays, integrated along view rays. Standard library and GLM only; serial (callers parallelise
// over image rows).
//
// A beam (x_k, w_k), k = 0..2, flux Phi (Phi/E0): in the frame of ray 0 (origin x_0, z along
// w_0) the three rays cut the plane z = lambda in a triangle of twice-signed area a(lambda), the
// characteristic polynomial of [000] (characteristic.h). A point is inside the beam when it lies
// in the triangle of its own plane, past the three exit points. Along a view ray o + t v, lambda
// and the triangle's corners are linear in t, so the three edge functions and a are quadratics in
// t: the view ray's intervals inside the beam lie between their roots, exactly (paper 001's warped
// volume, bounded by its three bilinear sides; paper 002's prism is its planar approximation).
// Inside, the beam's fluence is F = Phi / (|a| / 2 cos), cos = w_mean . w_0 (the light crosses
// the plane at that angle), varying along the ray as the characteristic equation says; it is
// scattered towards the eye with the phase function of w_mean . -v and attenuated by
// exp(-c_e (l1 + l2)), l1 the light's path in the medium from the beam's mean exit point, l2 the
// view ray's from its origin.
//   Integrated (eq. 4): int F c_s f_p T dt over each inside interval, 1/|a| integrated exactly
//     (its antiderivative: the integral stays finite and right where a view ray passes near a
//     focus; where 1/a is smooth over a part, two-point Gauss-Legendre, within 1e-9 of it), T at
//     the midpoint of each of up to `pieces` parts: one for each 0.01 by which the exponent of T
//     can change over the interval (2 c_e a unit of the view ray at most), so that a short
//     interval, a beam crossed sideways, takes one.
// The roots and the inside test run in float on four view rays at once (SSE2 where the target
// has it); each inside interval's ends are then refined in double (a Newton step on its edge
// function), tested again in double and integrated in double, so the result is the double
// computation's to ~1e-7 (the demo's fog and pool images: 1.5e-7 and 4e-8 rel. L1).
//   OneSample (eq. 5): delta_l F(t_mid) c_s f_p T(t_mid), delta_l the interval's length.
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/beam_footprint.h"
#include "caustica/medium.h"
#include "caustica/pinhole_camera.h"
#include "caustica/ray_grid.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {

enum class BeamIntegral : unsigned { OneSample = 0, Integrated = 1 };

struct BeamInscatterSettings {
  BeamIntegral integral = BeamIntegral::Integrated;
  int pieces = 4;              // Integrated: the most parts of an inside interval, each with its own T
  glm::vec3 centre{0.0f};      // beams are gathered within `reach` of this point (the caster's O)
  float reach = 1e30f;
};

// L / E0 of one beam along o + t v (v unit), t in [t0, t1]; `medium_start` the t where the view
// ray enters the medium (l2 = t - medium_start). The caller clips [t0, t1] to the medium and the reach.
[[nodiscard]] glm::vec3 beamInscatter(const WaveBeam& beam, const glm::vec3& o, const glm::vec3& v, float t0, float t1,
                                      float medium_start, const Medium& medium, const BeamInscatterSettings& s) noexcept;

// The pixels (columns rect[0]..rect[1], rows rect[2]..rect[3], inclusive; empty when rect[0] >
// rect[1] or rect[2] > rect[3]) whose centre ray can meet the beam: the box of its footprint
// (beam_footprint.h), every pixel when a corner lies behind the eye. The GPU pass's test.
void beamScreenRect(const WaveBeam& beam, const PinholeCamera& camera, const BeamInscatterSettings& s, int rect[4]) noexcept;

// Every beam's footprint in the camera (computed once when several calls cut the image in bands).
// May throw bad_alloc.
void beamFootprints(const WaveBeam* beams, std::size_t count, const PinholeCamera& camera, const BeamInscatterSettings& s,
                    std::vector<BeamFootprint>& out);

// The rows of the image one inscatterBeamsImage() call should take when callers cut it in bands
// for threads: each call sets every beam up again and walks every footprint, so bands of 4 rows
// (the first choice) spent a tenth of the fog's frame on that; 16 rows leave 16 bands at 256^2.
constexpr int kInscatterBandRows = 16;

// Every beam's in-scattering into the pixel rows [row_begin, row_end) of `image` (res x res of
// the camera, added to), one ray through each pixel centre: each beam only along the rays whose
// centre lies in its footprint (`footprints`, one per beam, or computed here when null). `depth`
// (res x res, may be null): each pixel ray gathered only to that distance from the eye (an
// opaque surface). Returns the beam-pixel pairs evaluated.
std::size_t inscatterBeamsImage(const WaveBeam* beams, std::size_t count, const PinholeCamera& camera, const Medium& medium,
                                const BeamInscatterSettings& s, glm::vec3* image, int row_begin, int row_end,
                                const BeamFootprint* footprints = nullptr, const float* depth = nullptr) noexcept;

// A ray of a ray-grid triangle that is no beam, to go down as a photon: its exit point, direction
// and a third of the triangle's flux times its own transmittance (the splat's rule, wavefront_splat.h).
struct LooseRay {
  glm::vec3 origin, direction, flux;
};

// The beams of a live ray grid (the splat's triangles, wavefront_splat.h): each triangle whose three
// rays share a signature, flux delta^2 / 2 times their mean transmittance. Triangles that are no
// beam: with `ghosts`, each path among their rays is a ghost beam of its share (ray_grid_ghosts.h:
// its vertices / 3 of the flux, the members' mean transmittance), appended to `out` too; the
// rest (every path without `ghosts`, else the paths with a vertex where no ghost extrapolates):
// its flux added up in `dropped` (may be null), its rays that left the caster appended to `loose`
// (may be null). May throw bad_alloc.
void rayGridBeams(const RayGrid& grid, std::vector<WaveBeam>& out, glm::vec3* dropped = nullptr, std::vector<LooseRay>* loose = nullptr,
                  bool ghosts = false);

}  // namespace caustica
