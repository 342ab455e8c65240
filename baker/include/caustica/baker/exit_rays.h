#pragma once
// The wavefront that leaves the caster: an M x M grid of light rays over the light plane
// (light_plane.h), each followed along its transmitted path (surface_event.h, FresnelMode::
// Transmit or Off: one path per ray, keeping 1 - F at each refraction) until it leaves the caster.
// The live mode splats these each frame ([000]); the pilot pass sizes volumes from them.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/light_plane.h"
#include "caustica/ray_grid.h"

namespace caustica {

struct ExitRaySettings {
  int rays = 256;                // M
  std::uint32_t max_bounces = 8;
  bool fresnel = true;           // keep 1 - F at each refraction
  std::uint32_t sheet = 0;       // with fresnel: 0 the transmitted path; k >= 1 the path that
                                 // reflects (keeping F) at its k-th event where refraction was
                                 // possible and transmits at the others (no ray if it has fewer)
  // A point light at `light_position` (object space, beyond the light plane) instead of the
  // directional one: ray (i, j) leaves the light plane's grid point x towards x - S, and its
  // transmittance carries the flux of a unit intensity through its cell over a unit irradiance's,
  // cos(theta) / |x - S|^2 (theta from the plane's normal), so that the splat gives E / I.
  bool point_light = false;
  glm::vec3 light_position{0.0f};
};

// FNV-1a over (event kind | patch << 2) of each event, and over the triangle index of an event
// redone about the geometric normal (surface_event.h step 4): the path signature of an exit ray.
// Rays of one signature leave the caster through one smooth map, so their triplets are beams.
inline void mixSignature(std::uint32_t& signature, std::uint32_t value) noexcept {
  for (int b = 0; b < 4; ++b) signature = (signature ^ ((value >> (8 * b)) & 0xFFu)) * 0x01000193u;
}
inline constexpr std::uint32_t kSignatureSeed = 0x811C9DC5u;

// One ray from `origin` along `dir`. `channel` picks the IOR of one channel (0-2) for dispersive
// materials; 3 uses channel 0 for all.
[[nodiscard]] ExitRay traceExitRay(const Caster& caster, const ExitRaySettings& s, glm::vec3 origin, glm::vec3 dir,
                                   int channel);

// The grid for light direction `light` (unit, towards the light, object space), on `threads`
// threads (0: all cores), over the light plane of the caster's bounding sphere.
[[nodiscard]] RayGrid traceRayGrid(const Caster& caster, const glm::vec3& light, const ExitRaySettings& s,
                                   int channel = 3, int threads = 0);
// The same over a given light plane (a wavefront sample's, light_plane.h).
[[nodiscard]] RayGrid traceRayGrid(const Caster& caster, const LightPlane& plane, const ExitRaySettings& s,
                                   int channel = 3, int threads = 0);

}  // namespace caustica
