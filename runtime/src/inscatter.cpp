// In-scattering of a baked caustic along a view ray (paper 002 eq. 4; docs/DESIGN.md "Volume
// caustics"): the fluence channel marched through a homogeneous single-scattering medium.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/medium.h"
#include "caustica/ray_sphere.h"
#include "caustica/internal/asset_view.h"
#include "caustica/runtime.h"

namespace caustica {
namespace {

// l1 of eq. 4: the path in the medium of light at x travelling along unit w since it left the
// caster's bounding sphere (c, r): back along -w to where that ray meets the sphere. Inside the
// sphere, zero; where the backward ray misses it (a mean direction of light from several
// directions), the radial distance to the sphere.
float lightPathInMedium(const Medium& m, const glm::vec3& x, const glm::vec3& w, const glm::vec3& c, float r) {
  const float from_centre = glm::length(x - c);
  if (!(from_centre > r)) return 0.0f;
  float s0, s1;
  glm::vec3 exit = c + (x - c) * (r / from_centre);
  if (glm::dot(w, w) > 0.0f && raySphereInterval(x, -w, c, r, s0, s1) && s0 > 0.0f) exit = x - s0 * w;
  return m.region.lengthInside(exit, x);
}

}  // namespace

glm::vec3 CausticAsset::inscatter(const CausticFrame& frame, const glm::vec3& origin, const glm::vec3& dir, float t_max,
                                  const Medium& medium, const InscatterOptions& options) const noexcept {
  if (!frame.valid || !isOpen() || frame.asset != id() || !view().hasFluence() || medium.empty()) return glm::vec3(0.0f);
  const float dir_len = glm::length(dir);
  if (!(dir_len > 0.0f) || !std::isfinite(dir_len) || !(t_max > 0.0f)) return glm::vec3(0.0f);
  const glm::vec3 d = dir / dir_len;
  const float t_end = t_max * dir_len;  // world distance (inf stays inf)

  // 1. The ray inside the medium (where l2 starts) and, within it, inside the baked volume.
  float m0 = 0.0f, m1 = t_end;
  if (!medium.region.clip(origin, d, m0, m1)) return glm::vec3(0.0f);
  float v0, v1;
  const float reach = volumeReach() * frame.world_per_object;
  if (!raySphereInterval(origin, d, frame.centre_world, reach, v0, v1)) return glm::vec3(0.0f);
  const float a = std::max(m0, v0), b = std::min(m1, v1);
  if (!(a < b)) return glm::vec3(0.0f);

  // 2. March: midpoint rule on steps of options.step cells, with the cell size where the step
  //    starts (shells widen outwards); never more than max_steps steps.
  const float r_b = view().header().bounding_radius * frame.world_per_object;
  // The bake attenuated the light along its path already (AssetHeader::light_extinction): then l1
  // is not applied again.
  const auto& baked = view().header().light_extinction;
  const bool light_baked = baked[0] > 0.0f || baked[1] > 0.0f || baked[2] > 0.0f;
  const float min_step = (b - a) / float(std::max(options.max_steps, 1));
  const float phase_iso = 1.0f / (4.0f * kPiF);
  glm::vec3 sum(0.0f);
  for (float t = a; t < b;) {
    const float step = std::max(options.step * fluenceStep(frame, origin + t * d), min_step);
    const float dt = std::min(step, b - t);
    const float tm = t + 0.5f * dt;
    const glm::vec3 x = origin + tm * d;
    FluenceSample f[CausticFrame::kMaxSamples];
    const int count = fluenceAt(frame, x, f);
    for (int k = 0; k < count; ++k) {
      if (!(f[k].rgb.x > 0.0f || f[k].rgb.y > 0.0f || f[k].rgb.z > 0.0f)) continue;
      // The phase function of the angle between the light's direction and the way to the eye.
      const bool has_dir = glm::dot(f[k].dir, f[k].dir) > 0.0f;
      const float phase = has_dir ? henyeyGreenstein(glm::dot(f[k].dir, -d), medium.g) : phase_iso;
      const float l1 = light_baked ? 0.0f : lightPathInMedium(medium, x, f[k].dir, frame.centre_world, r_b);
      sum += (phase * dt) * medium.scattering * f[k].rgb * attenuation(medium, (tm - m0) + l1);
    }
    if (!(dt > 0.0f)) break;
    t += dt;
  }
  return sum;
}

}  // namespace caustica
