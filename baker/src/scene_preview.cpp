// The view's picture of a scene (scene_preview.h).
#include "caustica/baker/scene_preview.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "caustica/constants.h"

namespace caustica {

glm::vec3 ScenePreview::transmittance(const glm::vec3& a, const glm::vec3& b) const {
  return medium == nullptr ? glm::vec3(1.0f) : attenuation(*medium, medium->region.lengthInside(a, b));
}

// The first specular surface of the caster along the world ray o + t d (d unit), a free-form
// patch's clip faces crossed unchanged: the hit, the object-space ray it was found on (what the
// surface event takes) and the world distance in `t` (+inf: none).
bool ScenePreview::hitCaster(const glm::vec3& o, const glm::vec3& d, SurfaceHit& hit, glm::vec3& origin_object,
                             glm::vec3& dir_object, float& t) const {
  origin_object = glm::vec3(object_from_world * glm::vec4(o, 1.0f));
  const glm::vec3 dd = glm::mat3(object_from_world) * d;
  const float scale = glm::length(dd);
  dir_object = dd / scale;
  const float step = caster.rayOffset();
  float travelled = 0.0f;
  for (int face = 0; face < 8; ++face) {
    if (!caster.intersect(origin_object, dir_object, hit)) break;
    if (!hit.passthrough) {
      t = (travelled + hit.t) / scale;
      return true;
    }
    travelled += hit.t + step, origin_object += (hit.t + step) * dir_object;
  }
  t = INFINITY;
  return false;
}

glm::vec3 ScenePreview::floorMapValue(const glm::vec3& q) const {
  const ReceiverPlane& m = floor_map;
  if (floor_texels.size() != std::size_t(m.res) * std::size_t(m.res) || m.res <= 0) return glm::vec3(0.0f);
  const glm::vec3 d = q - m.centre;
  const float x = (glm::dot(d, m.right) / m.extent + 1.0f) * 0.5f * float(m.res) - 0.5f;
  const float y = (1.0f - glm::dot(d, m.up) / m.extent) * 0.5f * float(m.res) - 0.5f;
  if (!(x > -1.0f && y > -1.0f && x < float(m.res) && y < float(m.res))) return glm::vec3(0.0f);
  const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
  const float fx = x - float(x0), fy = y - float(y0);
  auto texel = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= m.res || j >= m.res) return glm::vec3(0.0f);
    return floor_texels[std::size_t(j) * std::size_t(m.res) + std::size_t(i)];
  };
  return glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), fx), glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), fx), fy);
}

glm::vec3 ScenePreview::sky(const glm::vec3& d) {
  const float t = 0.5f * (d.y + 1.0f);
  return glm::mix(glm::vec3(0.9f, 0.9f, 0.85f), glm::vec3(0.35f, 0.55f, 0.9f), t);
}

glm::vec3 ScenePreview::floorRadiance(const glm::vec3& q) const {
  const glm::vec3 up(0, 1, 0);
  const int cx = int(std::floor(q.x / checker)), cz = int(std::floor(q.z / checker));
  const glm::vec3 albedo = ((cx + cz) & 1) ? glm::vec3(0.75f) : glm::vec3(0.35f);
  SurfaceHit hit;
  glm::vec3 oo, dd;
  float t_hit;
  const float lift = caster.rayOffset() * glm::length(glm::vec3(world_from_object[0]));  // in world units
  const bool shadowed = hitCaster(q + lift * light, light, hit, oo, dd, t_hit);
  const float direct = shadowed ? 0.0f : std::max(0.0f, glm::dot(up, light));
  // The light's path through the medium to q, taken straight towards the light (the view's
  // approximation; the caustic layers themselves are not attenuated on the way to the floor).
  const glm::vec3 light_path = transmittance(q, q + far * light);
  return albedo / kPiF * (glm::vec3(direct) + floorMapValue(q)) * light_path * exposure + 0.08f * albedo;
}

glm::vec3 ScenePreview::radiance(const glm::vec3& o, const glm::vec3& d) const {
  if (!caster.material().dispersive()) return traceChannel(o, d, 0);
  glm::vec3 out(0.0f);
  for (int c = 0; c < 3; ++c) out[c] = traceChannel(o, d, c)[c];  // each channel with its own IOR
  return out;
}

glm::vec3 ScenePreview::traceChannel(glm::vec3 o, glm::vec3 d, int channel) const {
  const glm::mat3 world_dir(world_from_object);
  glm::vec3 throughput(1.0f), gathered(0.0f);
  bool inside = false;
  auto none = [] { return 0.0f; };  // the preview's events draw no random numbers
  for (int bounce = 0; bounce < 12; ++bounce) {
    // The caster is met in its object space; the floor is tested in world space.
    SurfaceHit hit;
    glm::vec3 oo, dd;
    float t_caster;
    const bool hit_caster = hitCaster(o, d, hit, oo, dd, t_caster);
    const float t_floor = d.y < 0.0f ? (floor_y - o.y) / d.y : INFINITY;
    // Inside a closed caster the floor cannot be seen; an open one's interior (water) holds it.
    if ((!inside || caster.openInterior()) && t_floor > 0.0f && t_floor < t_caster) {
      const glm::vec3 q = o + t_floor * d;
      return gathered + throughput * transmittance(o, q) * floorRadiance(q);
    }
    if (!hit_caster) return gathered + throughput * transmittance(o, o + far * d) * sky(d);
    throughput *= transmittance(o, o + t_caster * d);
    // The one surface event: the transmitted branch followed, the reflected one's sky added where
    // the ray enters (its light inside the caster is the path's business, not the preview's).
    const SurfaceEvent e = caster.scatter(oo, dd, hit, channel, FresnelMode::Transmit, none);
    const bool entering = glm::dot(dd, hit.geometric_normal) < 0.0f;
    if (entering && e.partial && caster.material().type == format::MaterialType::Dielectric) {
      const SurfaceEvent r = caster.scatter(oo, dd, hit, channel, FresnelMode::Reflect, none);
      gathered += throughput * r.weight * sky(glm::normalize(world_dir * r.direction));
    }
    throughput *= e.weight;
    inside = e.inside;
    o = glm::vec3(world_from_object * glm::vec4(e.origin, 1.0f));
    d = glm::normalize(world_dir * e.direction);
  }
  return gathered + throughput * sky(d);
}

float ScenePreview::firstSurface(const glm::vec3& o, const glm::vec3& d) const {
  SurfaceHit hit;
  glm::vec3 oo, dd;
  float t_caster;
  (void)hitCaster(o, d, hit, oo, dd, t_caster);
  const float t_floor = d.y < 0.0f ? (floor_y - o.y) / d.y : INFINITY;
  return std::min(t_caster, t_floor > 0.0f ? t_floor : INFINITY);
}

}  // namespace caustica
