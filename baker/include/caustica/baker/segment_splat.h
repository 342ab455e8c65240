#pragma once
// The single scattering of light along a straight segment, splatted into a pinhole camera's
// pixels: the estimator of the brute-force reference (inscatter_reference.h states it), shared with
// the live beam pass, whose ray-grid triangles that are no beam go down as such photon segments.
//
// For the segment o + s d, s in [0, length], of flux Phi (per unit E0, per channel `tint`) the
// medium scatters towards the eye e, per pixel j of solid angle Omega_j,
//   (1/Omega_j) int c_s f_p(d . (e - x)/|e - x|) T(x) Phi / |x - e|^2 ds   (x projecting into j),
// T = exp(-c_e (l1 + l2)), l1 the light's path in the medium along this segment, l2 the eye's
// to x. Estimated at points stratified in the angle the segment subtends at the eye
// (s = s0 + h tan(theta): ds / |x - e|^2 = dtheta / h, bounded next to the eye), one per half
// pixel of angle and at least one per `step`, each jittered: unbiased for any step.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/sampling.h"
#include "caustica/medium.h"
#include "caustica/pinhole_camera.h"

namespace caustica {

// A point's share of a pixel: (pixel, value) pairs, merged by the caller.
struct PixelValue {
  std::uint32_t pixel;
  glm::vec3 value;
};

class SegmentSplatter {
 public:
  // Light gathered within `reach` of `centre`; `depth` (res x res, may be null): a pixel gathers
  // points to that distance from the eye. The camera, medium and depth must outlive the splatter.
  SegmentSplatter(const PinholeCamera& camera, const Medium& medium, const glm::vec3& centre, float reach, float step,
                  const float* depth);

  // Splats the segment (d unit) into `out` (appended: its growth counts the points); returns its
  // length inside the medium (r1 - r0, the caller's attenuation of the light that goes on; +inf
  // for a segment without end in it, 0 outside). Thread-safe (const).
  float splat(const glm::vec3& o, const glm::vec3& d, float length, double flux, const glm::vec3& tint, Pcg32& rng,
              std::vector<PixelValue>& out) const;

  [[nodiscard]] const Medium& medium() const noexcept { return medium_; }

 private:
  const PinholeCamera& camera_;
  const Medium& medium_;
  std::vector<double> inv_omega_;  // per pixel
  glm::vec3 centre_;
  float reach_, step_, pixel_angle_;  // pixel_angle: half a pixel's angle at the image centre
  const float* depth_;
};

}  // namespace caustica
