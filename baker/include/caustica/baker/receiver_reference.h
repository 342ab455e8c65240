#pragma once
// The ground truth by brute force (`caustica reference`): photons from the light through the
// caster, with the baker's physics, binned on an explicit opaque receiver square. Each pixel
// holds its area-averaged E_spec/E0: the flux of the photons that cross the plane from its front
// side after at least one specular event, over the pixel's area.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/observer.h"
#include "caustica/baker/photon_path.h"
#include "caustica/receiver_plane.h"

namespace caustica {

struct ReferenceImage {
  std::vector<glm::vec3> pixels;  // res x res, row by row from the top
  PhotonStats stats;
  std::uint64_t photons_on_receiver = 0;
};

// `light_object` (towards the light) and `plane_object` in the caster's object space. Photons
// cover the caster's bounding disk; deterministic for any thread count.
// `threads` 0: all cores. Throws Error (Kind::Cancelled) when the observer cancels.
[[nodiscard]] ReferenceImage traceReference(const Caster& caster, const PathSettings& path, const glm::vec3& light_object,
                                            const ReceiverPlane& plane_object, std::uint64_t photons,
                                            std::uint64_t seed, int threads = 0, BakeObserver* observer = nullptr);

// The same lit by a true point light at `light_position_object` (outside the bounding sphere)
// instead of a directional one: each pixel holds E / I, I the light's intensity (PointPhotonSource).
[[nodiscard]] ReferenceImage traceReferencePoint(const Caster& caster, const PathSettings& path, const glm::vec3& light_position_object,
                                                 const ReceiverPlane& plane_object, std::uint64_t photons, std::uint64_t seed,
                                                 int threads = 0, BakeObserver* observer = nullptr);

}  // namespace caustica
