#pragma once
// The live mode ([000]: X. Yu, F. Li, J. Yu, "Image-space Caustics and Curvatures", Pacific
// Graphics 2007): per frame, an M x M grid of light rays over the caster's bounding disk is traced
// through the caster; neighbouring ray triplets give the caustic intensity on the receiver through
// the ray characteristic equation, with no photon noise.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/exit_rays.h"
#include "caustica/receiver_plane.h"
#include "caustica/wavefront_splat.h"

namespace caustica::live {

using caustica::NonBeams;
using caustica::Splat;  // runtime/include/caustica/wavefront_splat.h

struct LiveSettings {
  int rays = 256;          // M: rays per side of the grid over [-r_b, r_b]^2
  Splat splat = Splat::Flux;
  float epsilon = 1e-3f;   // eps of the vertex splat, relative to C_in = delta^2
  std::uint32_t max_bounces = 8;
  bool fresnel = true;     // transmittance includes (1 - F) at each refraction
  NonBeams non_beams = NonBeams::Photons;  // what the splat does with triangles that are no beam
  // A true point light (ExitRaySettings): the light direction given to render() must then be
  // (S - O) / |S - O|, the light plane facing it; results are E / I. The flux splat only.
  bool point_light = false;
  glm::vec3 light_position{0.0f};  // object space
  [[nodiscard]] ExitRaySettings exitRays() const {
    ExitRaySettings e{rays, max_bounces, fresnel};
    e.point_light = point_light;
    e.light_position = light_position;
    return e;
  }
};

// Turns exit rays into the receiver map (E/E0 per pixel, row by row from the top): the runtime's
// characteristic-equation splat (wavefront_splat.h) in parallel, the reference for the Vulkan one.
[[nodiscard]] std::vector<glm::vec3> splatRayGrid(const RayGrid& grid, const ReceiverPlane& plane,
                                                  const LiveSettings& settings);

// E/E0 at arbitrary receiver points (unit normals n, lit from the side n faces), as the splats
// define it on a plane through each point with its normal: the flux splat's flux density of
// every beam whose footprint holds the point, or the vertex splat's interpolated intensity.
// Beams only (no photon fallback: a point has no area to collect photons on). O(M^2) a point.
[[nodiscard]] std::vector<glm::vec3> evaluatePoints(const RayGrid& grid, const std::vector<glm::vec3>& points,
                                                    const std::vector<glm::vec3>& normals, const LiveSettings& settings);

}  // namespace caustica::live
