#pragma once
// The truth of the in-scattered caustic by brute force (`caustica reference --inscatter`): the
// baker's photons through the caster, each post-event segment a beam of single-scattering light
// in the medium, gathered by a pinhole camera (docs/DESIGN.md "Volume caustics", "The reference").
//
// Estimator. A pixel's value is the mean in-scattered radiance over its solid angle Omega_j, per
// unit E0: L_j = (1/Omega_j) int_{V_j} c_s f_p(w . (e - x)/|e - x|) F(x) T(x) / |x - e|^2 dV, V_j
// the pixel's cone and e the eye (radiance integrated along each ray, dV = t^2 dt dw). Fluence
// integrated over a volume is the photons' flux times their track length in it, so each segment
// contributes Phi_k int c_s f_p T / |x - e|^2 ds over its length inside the medium: estimated at
// points stratified in the angle the segment subtends at the eye (s = s0 + h tan(theta), so that
// ds / |x - e|^2 = dtheta / h: no heavy tail from photons passing next to the eye), one per half
// pixel of angle and at least one per `step`, each jittered, every point splatted into the pixel
// it projects to. Unbiased for any step; T = exp(-c_e (l1 + l2)), l1 the photon's path
// in the medium since it left the caster (over all its segments), l2 the eye's to x. Segments are
// followed to `reach` from O (light beyond it is not gathered). The caster does not hide points
// behind it from the eye (as for every in-scattering method here: the caustic alone), unless a
// depth buffer says how far each pixel sees (`caustica view`: points beyond it are not splatted).
// Variance per pixel from the photons' per-pixel sums (the photons are stratified, so this
// overestimates the estimator's variance: a conservative error bar).
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/observer.h"
#include "caustica/baker/photon_path.h"
#include "caustica/medium.h"
#include "caustica/pinhole_camera.h"

namespace caustica {

struct InscatterImage {
  std::vector<glm::vec3> pixels;    // res x res, row by row from the top: L / E0 per channel
  std::vector<glm::vec3> variance;  // of each pixel's estimate
  PhotonStats stats;
  std::uint64_t points = 0;         // points splatted into the image
};

struct InscatterSettings {
  float step = 0.0f;   // spacing of the points along a segment (object units); 0: r_b / 32
  float reach = 0.0f;  // segments followed to this distance from O; 0: 6 r_b
  const float* depth = nullptr;  // res x res, or null: a pixel gathers points to this distance from the eye
};

// Everything in the caster's object space; `light_object` towards the light (directional).
// Deterministic for any thread count. Throws Error (Kind::Cancelled) when the observer cancels.
[[nodiscard]] InscatterImage traceInscatterReference(const Caster& caster, const PathSettings& path,
                                                     const glm::vec3& light_object, const PinholeCamera& camera,
                                                     const Medium& medium, std::uint64_t photons, std::uint64_t seed,
                                                     const InscatterSettings& settings = {}, int threads = 0,
                                                     BakeObserver* observer = nullptr);

}  // namespace caustica
