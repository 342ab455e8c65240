#include "caustica/live/cpu_tracer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "caustica/baker/optics.h"
#include "caustica/baker/sampling.h"

namespace caustica::live {
namespace {

// Follows one light ray's transmitted path: refraction where possible (keeping 1 - F of the
// light when Fresnel is on), reflection on total internal reflection and on metal.
ExitRay traceExit(const CasterScene& scene, const PathSettings& path, const LiveSettings& s, glm::vec3 origin,
                  glm::vec3 dir, int channel) {
  const bool metal = path.material.type == format::MaterialType::Metal;
  const float ior = path.material.ior[channel < 3 ? channel : 0];
  ExitRay out;
  glm::vec3 T(1.0f);
  std::uint32_t signature = 0x811C9DC5u;  // FNV-1a over (event, patch)
  auto mix = [&](std::uint32_t v) {
    for (int b = 0; b < 4; ++b) signature = (signature ^ ((v >> (8 * b)) & 0xFFu)) * 0x01000193u;
  };
  bool inside = false;
  for (std::uint32_t events = 0;; ++events) {
    SurfaceHit hit;
    if (!scene.intersect(origin, dir, hit)) {
      if (events == 0 || inside) return out;  // missed the caster, or lost from an open mesh
      out.origin = origin;
      out.direction = dir;
      out.transmittance = T;
      out.signature = signature == 0 ? 1u : signature;
      return out;
    }
    if (events == s.max_bounces) return out;
    const glm::vec3 p = origin + hit.t * dir;
    const glm::vec3& ng = hit.geometric_normal;
    const bool entering = glm::dot(dir, ng) < 0.0f;
    if (!entering && !metal) T *= glm::exp(-path.material.absorption * hit.t);
    const glm::vec3 n = entering ? hit.shading_normal : -hit.shading_normal;
    glm::vec3 next;
    std::uint32_t event;
    if (metal) {
      next = reflect(dir, n);
      T *= path.material.reflectance;
      event = 3;
    } else {
      const float eta = entering ? 1.0f / ior : ior;
      glm::vec3 refracted;
      if (refract(dir, n, eta, refracted) && glm::dot(refracted, ng) * (entering ? -1.0f : 1.0f) > 0.0f) {
        if (s.fresnel) T *= 1.0f - fresnelDielectric(-glm::dot(dir, n), eta);
        next = refracted;
        event = entering ? 0 : 1;
      } else {
        next = reflect(dir, n);
        if (glm::dot(next, ng) * (entering ? 1.0f : -1.0f) <= 0.0f) next = reflect(dir, entering ? ng : -ng);
        event = 2;
      }
    }
    mix(event | (hit.patch << 2));
    dir = glm::normalize(next);
    inside = !metal && glm::dot(dir, ng) < 0.0f;
    origin = p + (glm::dot(dir, ng) > 0.0f ? path.ray_offset : -path.ray_offset) * ng;
  }
}

}  // namespace

RayGrid traceRayGridCpu(const Baker& baker, const glm::vec3& light_object, const LiveSettings& settings, int channel) {
  const CasterGeometry& g = baker.caster();
  const glm::vec3 L = glm::normalize(light_object);
  glm::vec3 u, v;
  orthonormalBasis(L, u, v);
  RayGrid grid;
  grid.m = settings.rays;
  grid.spacing = 2.0f * g.bound_radius / float(grid.m);
  grid.rays.resize(std::size_t(grid.m) * grid.m);
  tbb::task_arena arena(baker.threads());
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, grid.m), [&](const tbb::blocked_range<int>& rows) {
      for (int j = rows.begin(); j != rows.end(); ++j)
        for (int i = 0; i < grid.m; ++i) {
          const float x = -g.bound_radius + (float(i) + 0.5f) * grid.spacing;
          const float y = -g.bound_radius + (float(j) + 0.5f) * grid.spacing;
          const glm::vec3 origin = g.bound_centre + x * u + y * v + 1.01f * g.bound_radius * L;
          grid.rays[std::size_t(j) * grid.m + i] = traceExit(baker.scene(), baker.pathSettings(), settings, origin, -L, channel);
        }
    });
  });
  return grid;
}

std::vector<glm::vec3> renderLiveCpu(const Baker& baker, const glm::vec3& light_object, const ReceiverPlane& plane,
                                     const LiveSettings& settings) {
  if (!baker.pathSettings().material.dispersive())
    return splatRayGrid(traceRayGridCpu(baker, light_object, settings, 3), plane, settings);
  // Dispersion: one ray grid per channel, each keeping its own channel.
  std::vector<glm::vec3> sum(std::size_t(plane.res) * plane.res, glm::vec3(0.0f));
  for (int c = 0; c < 3; ++c) {
    const std::vector<glm::vec3> one = splatRayGrid(traceRayGridCpu(baker, light_object, settings, c), plane, settings);
    for (std::size_t p = 0; p < sum.size(); ++p) sum[p][c] = one[p][c];
  }
  return sum;
}

}  // namespace caustica::live
