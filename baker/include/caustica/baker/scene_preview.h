#pragma once
// What a player sees of a scene (caustica view): the caster traced with the one surface event
// (surface_event.h), a checkered floor lit by the light with the caster's shadow and the caustic
// from a light map, a sky, and the medium's attenuation along every segment. A preview, not a
// light transport solution: at a dielectric event it follows the transmitted branch
// (FresnelMode::Transmit, total internal reflection where there is none) and, where a ray enters
// the caster, adds the sky seen along the reflected branch (FresnelMode::Reflect) once; a
// dispersive material is traced once per channel, each with its own index of refraction.
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/medium.h"
#include "caustica/receiver_plane.h"

namespace caustica {

struct ScenePreview {
  explicit ScenePreview(const Caster& c) : caster(c) {}

  const Caster& caster;
  glm::mat4 world_from_object{1.0f}, object_from_world{1.0f};
  glm::vec3 light{0.0f, 1.0f, 0.0f};  // world, towards the light (y up)
  float floor_y = 0.0f;               // the floor plane y = floor_y
  float checker = 1.0f;               // the floor's checker squares
  float exposure = 1.0f;              // picture value per unit of radiance / E0 (the floor's is albedo / pi E / E0)
  float far = 1e3f;                   // a distance beyond the scene: the medium's length along rays that leave it
  const Medium* medium = nullptr;     // null: clear air
  // The floor's caustic as a light map (E / E0 per texel, as an engine would hold it), read with
  // bilinear filtering; empty: none.
  ReceiverPlane floor_map;
  std::vector<glm::vec3> floor_texels;

  // The radiance (per unit E0, times the exposure) arriving at world point o from unit direction -d.
  [[nodiscard]] glm::vec3 radiance(const glm::vec3& o, const glm::vec3& d) const;
  // The distance along the world ray o + t d (d unit) to the first surface it meets, the caster or
  // the floor (+inf: none).
  [[nodiscard]] float firstSurface(const glm::vec3& o, const glm::vec3& d) const;
  // The floor's radiance at world point q: albedo / pi times the direct light (shadowed by the
  // caster) and the caustic, attenuated on the straight way to the light, plus an ambient 0.08 albedo.
  [[nodiscard]] glm::vec3 floorRadiance(const glm::vec3& q) const;
  [[nodiscard]] static glm::vec3 sky(const glm::vec3& d);

 private:
  [[nodiscard]] glm::vec3 traceChannel(glm::vec3 o, glm::vec3 d, int channel) const;
  [[nodiscard]] bool hitCaster(const glm::vec3& o, const glm::vec3& d, SurfaceHit& hit, glm::vec3& origin_object,
                               glm::vec3& dir_object, float& t) const;
  [[nodiscard]] glm::vec3 transmittance(const glm::vec3& a, const glm::vec3& b) const;
  [[nodiscard]] glm::vec3 floorMapValue(const glm::vec3& q) const;
};

}  // namespace caustica
