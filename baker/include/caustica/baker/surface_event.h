#pragma once
// The one specular surface event of the project: what light does where a ray meets the caster.
// The baker's photons, the brute-force reference and the live mode's exit rays on the CPU all call
// scatterAtSurface(); live/shaders/surface_event.glsl is its GLSL mirror, and
// Optics.GlslSurfaceEventMatchesTheCpu runs both on the same hits.
//
// At a hit, for a ray travelling along unit `dir`:
//  1. entering = dir . n_g < 0 (n_g the geometric normal, out of the material); a ray leaving a
//     dielectric has crossed it: Beer-Lambert exp(-K_a t) over the segment just travelled;
//  2. the shading normal n, turned to face the incoming ray;
//  3. metal: mirror reflection about n, times the reflectance. Dielectric: Snell refraction with
//     eta = n_i / n_t about n; total internal reflection where it cannot refract; otherwise the
//     unpolarised Fresnel reflectance F decides by the FresnelMode: Sample reflects with
//     probability F (Russian roulette, weight unchanged: unbiased), Transmit always refracts and
//     keeps 1 - F of the light (the live mode's transmitted path), Reflect always reflects and
//     keeps F (a wavefront sample's reflected sheet), Off always refracts;
//  4. interpolated normals can send the new ray to the wrong side of the true surface: the event
//     is then redone about n_g (refraction kept where it still exists, else reflection);
//  5. the next ray starts `offset` off the surface on the side it leaves to, and is inside the
//     material when a dielectric's ray leaves on the inner side of n_g.
#include <cstdint>

#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/baker/caster_scene.h"
#include "caustica/baker/optics.h"
#include "caustica/baker/scene.h"

namespace caustica {

enum class FresnelMode : std::uint32_t {
  Off = 0,       // ideal transmission (scene key bake.fresnel = false)
  Sample = 1,    // reflect with probability F (photons)
  Transmit = 2,  // refract, weight 1 - F (the live mode's one path per ray)
  Reflect = 3,   // reflect, weight F, where refraction is possible (a wavefront's reflected sheet)
};

// Which event happened, for the live mode's path signatures (mixed with the patch id).
enum class SurfaceEventKind : std::uint32_t { Enter = 0, Exit = 1, Reflect = 2, Metal = 3 };

struct SurfaceEvent {
  glm::vec3 origin{0.0f};     // where the next ray starts (off the surface)
  glm::vec3 direction{0.0f};  // unit
  glm::vec3 weight{1.0f};     // throughput factor of this event (absorption, reflectance, 1 - F)
  SurfaceEventKind kind = SurfaceEventKind::Enter;
  bool inside = false;        // the next ray travels inside the dielectric
  bool geometric = false;     // step 4 redid the event about n_g (the ray's direction then
                              // jumps from one triangle to the next: exit_rays.h splits beams)
  bool partial = false;       // a dielectric event where refraction was possible: Fresnel splits it
  bool passthrough = false;   // a free-form patch's clip face: crossed unchanged, no specular event
};

// `ior` is the channel's index of refraction; `uniform()` returns a number in [0, 1) and is
// called only in FresnelMode::Sample where refraction is possible (so that photon random
// streams consume exactly one number per such event).
template <class Uniform>
[[nodiscard]] inline SurfaceEvent scatterAtSurface(const glm::vec3& origin, const glm::vec3& dir, const SurfaceHit& hit,
                                                   const MaterialDesc& material, float ior, FresnelMode mode,
                                                   float offset, Uniform&& uniform) {
  SurfaceEvent e;
  const bool metal = material.type == format::MaterialType::Metal;
  const glm::vec3 p = origin + hit.t * dir;
  const glm::vec3& ng = hit.geometric_normal;
  const bool entering = glm::dot(dir, ng) < 0.0f;

  // 0. A clip face: the ray goes on unchanged (Beer-Lambert when it leaves the material).
  if (hit.passthrough) {
    e.passthrough = true;
    if (!entering && !metal) e.weight = glm::exp(-material.absorption * hit.t);
    e.direction = dir;
    e.kind = entering ? SurfaceEventKind::Enter : SurfaceEventKind::Exit;
    e.inside = entering && !metal;
    e.origin = p + offset * dir;
    return e;
  }

  // 1. Beer-Lambert over the segment inside the material (exp(-0) = 1 exactly: a clear material
  //    skips the three exponentials).
  const bool absorbs = material.absorption.x != 0.0f || material.absorption.y != 0.0f || material.absorption.z != 0.0f;
  if (!entering && !metal && absorbs) e.weight = glm::exp(-material.absorption * hit.t);

  // 2-3. The event about the shading normal facing the incoming ray.
  const glm::vec3 n = entering ? hit.shading_normal : -hit.shading_normal;
  glm::vec3 next;
  bool transmitted = false;
  float kept = 1.0f;  // Transmit: 1 - F, applied if the ray does refract in the end
  if (metal) {
    next = reflect(dir, n);
    e.weight *= material.reflectance;
  } else {
    const float eta = entering ? 1.0f / ior : ior;
    glm::vec3 refracted;
    if (!refract(dir, n, eta, refracted)) {
      next = reflect(dir, n);  // total internal reflection
    } else {
      e.partial = true;
      if (mode == FresnelMode::Sample && uniform() < fresnelDielectric(-glm::dot(dir, n), eta)) {
        next = reflect(dir, n);  // Fresnel reflection, chosen with probability F
      } else if (mode == FresnelMode::Reflect) {
        next = reflect(dir, n);  // the reflected branch, keeping F
        e.weight *= fresnelDielectric(-glm::dot(dir, n), eta);
      } else {
        if (mode == FresnelMode::Transmit) kept = 1.0f - fresnelDielectric(-glm::dot(dir, n), eta);
        next = refracted;
        transmitted = true;
      }
    }
  }

  // 4. Wrong side of the true surface: redo about n_g. Reflection keeps the incoming side of
  //    n_g, transmission crosses it.
  const float want = entering != transmitted ? 1.0f : -1.0f;  // required sign of next . n_g
  e.geometric = glm::dot(next, ng) * want <= 0.0f;
  if (e.geometric) {
    const glm::vec3 gn = entering ? ng : -ng;
    glm::vec3 refracted;
    if (transmitted && refract(dir, gn, entering ? 1.0f / ior : ior, refracted)) {
      next = refracted;
    } else {
      next = reflect(dir, gn);
      transmitted = false;
    }
  }

  // 5. The next ray.
  if (transmitted) e.weight *= kept;
  e.direction = glm::normalize(next);
  e.kind = metal ? SurfaceEventKind::Metal
                 : transmitted ? (entering ? SurfaceEventKind::Enter : SurfaceEventKind::Exit) : SurfaceEventKind::Reflect;
  e.inside = !metal && glm::dot(e.direction, ng) < 0.0f;
  e.origin = p + (glm::dot(e.direction, ng) > 0.0f ? offset : -offset) * ng;
  return e;
}

}  // namespace caustica
