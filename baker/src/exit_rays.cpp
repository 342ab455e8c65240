#include "caustica/baker/exit_rays.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "caustica/baker/light_plane.h"

namespace caustica {

ExitRay traceExitRay(const Caster& caster, const ExitRaySettings& s, glm::vec3 origin, glm::vec3 dir, int channel) {
  const FresnelMode fresnel = s.fresnel ? FresnelMode::Transmit : FresnelMode::Off;
  const std::uint32_t reflect_at = s.fresnel ? s.sheet : 0;  // the partial event that reflects (1-based)
  std::uint32_t partials = 0;
  ExitRay out;
  glm::vec3 T(1.0f);
  std::uint32_t signature = kSignatureSeed;
  bool inside = false;
  std::uint32_t specular = 0;  // events that are no free-form clip face
  // Where the exit ray starts: after the last event, or (an open interior) the last specular one,
  // so that the light below a water surface leaves from the surface, not from the patch's floor.
  const bool open = caster.openInterior();
  glm::vec3 exit_origin = origin;
  for (std::uint32_t events = 0;; ++events) {
    SurfaceHit hit;
    if (!caster.intersect(origin, dir, hit)) {
      if (specular == 0 || inside) return out;  // missed the caster, or lost from an open mesh
      if (partials < reflect_at) return out;  // never reached the event its sheet reflects at
      out.origin = open ? exit_origin : origin;
      out.direction = dir;
      out.transmittance = T;
      out.signature = signature == 0 ? 1u : signature;
      return out;
    }
    if (events == s.max_bounces) return out;
    const FresnelMode mode = partials + 1 == reflect_at ? FresnelMode::Reflect : fresnel;
    const SurfaceEvent e = caster.scatter(origin, dir, hit, channel, mode, [] { return 0.0f; });
    partials += e.partial ? 1u : 0u;
    specular += e.passthrough ? 0u : 1u;
    T *= e.weight;
    mixSignature(signature, std::uint32_t(e.kind) | (hit.patch << 2));
    // A geometric-normal fallback turns the ray by the flat normal of the triangle it hit: rays on
    // neighbouring triangles then leave discontinuously, so the triangle joins the signature.
    if (e.geometric) mixSignature(signature, 0x80000000u | hit.triangle);
    origin = e.origin;
    dir = e.direction;
    inside = e.inside;
    if (!e.passthrough) exit_origin = origin;
  }
}

RayGrid traceRayGrid(const Caster& caster, const glm::vec3& light, const ExitRaySettings& s, int channel, int threads) {
  const CasterGeometry& g = caster.geometry();
  return traceRayGrid(caster, LightPlane(light, g.bound_centre, g.bound_radius), s, channel, threads);
}

RayGrid traceRayGrid(const Caster& caster, const LightPlane& plane, const ExitRaySettings& s, int channel, int threads) {
  RayGrid grid;
  grid.m = s.rays;
  grid.spacing = 2.0f * plane.half_width / float(grid.m);
  grid.rays.resize(std::size_t(grid.m) * std::size_t(grid.m));
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, grid.m), [&](const tbb::blocked_range<int>& rows) {
      for (int j = rows.begin(); j != rows.end(); ++j)
        for (int i = 0; i < grid.m; ++i) {
          const glm::vec3 x = plane.gridPoint(i, j, grid.m);
          ExitRay& out = grid.rays[std::size_t(j) * std::size_t(grid.m) + std::size_t(i)];
          if (!s.point_light) {
            out = traceExitRay(caster, s, x, plane.direction, channel);
            continue;
          }
          const glm::vec3 from_light = x - s.light_position;
          const glm::vec3 dir = glm::normalize(from_light);
          out = traceExitRay(caster, s, x, dir, channel);
          out.transmittance *= glm::dot(dir, plane.direction) / glm::dot(from_light, from_light);
        }
    });
  });
  return grid;
}

}  // namespace caustica
