#pragma once
// The live mode (paper 000): per frame, an M x M grid of light rays over the caster's bounding
// disk is traced through the caster; neighbouring ray triplets give the caustic intensity on the
// receiver through the ray characteristic equation, with no photon noise.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/receiver_plane.h"

namespace caustica::live {

enum class Splat : std::uint32_t {
  Vertex = 0,  // per-ray intensity E/E0 = T C_in |d.N| / (|a(lambda_R)| + eps), interpolated over
               // the ray grid's triangles at pixel centres (papers 000, 001)
  Flux = 1,    // each ray-grid triangle's flux spread exactly over its footprint: conserves energy
};

struct LiveSettings {
  int rays = 256;          // M: rays per side of the grid over [-r_b, r_b]^2
  Splat splat = Splat::Flux;
  float epsilon = 1e-3f;   // eps of the vertex splat, relative to C_in = delta^2
  std::uint32_t max_bounces = 8;
  bool fresnel = true;     // transmittance includes (1 - F) at each refraction
};

// One traced light ray after the caster: where and in which direction it leaves, what fraction
// of its light it keeps, and which surfaces and events it met (rays of one beam share it).
struct ExitRay {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f};
  glm::vec3 transmittance{0.0f};
  std::uint32_t signature = 0;  // 0: the ray met nothing or never left (no caustic light)
};

// The M x M exit rays of one frame in the caster's object space, row by row (j along v).
struct RayGrid {
  int m = 0;
  float spacing = 0.0f;  // delta, object units
  std::vector<ExitRay> rays;
  [[nodiscard]] const ExitRay& at(int i, int j) const { return rays[std::size_t(j) * m + i]; }
};

// Turns exit rays into the receiver map (E/E0 per pixel, row by row from the top): the CPU
// implementation of the characteristic-equation splat, the reference for the Vulkan one.
[[nodiscard]] std::vector<glm::vec3> splatRayGrid(const RayGrid& grid, const ReceiverPlane& plane,
                                                  const LiveSettings& settings);

// E/E0 at arbitrary receiver points (unit normals n, lit from the side n faces), as the splats
// define it on a plane through each point with its normal: the flux splat's flux density of
// every beam whose footprint holds the point, or the vertex splat's interpolated intensity.
// Beams only (no photon fallback: a point has no area to collect photons on). O(M^2) a point.
[[nodiscard]] std::vector<glm::vec3> evaluatePoints(const RayGrid& grid, const std::vector<glm::vec3>& points,
                                                    const std::vector<glm::vec3>& normals, const LiveSettings& settings);

// E/E0 that the vertex splat assigns to ray (i, j): the average over its four triplets.
[[nodiscard]] glm::vec3 rayIntensity(const RayGrid& grid, int i, int j, const ReceiverPlane& plane, float epsilon);

}  // namespace caustica::live
