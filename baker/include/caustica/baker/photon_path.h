#pragma once
// One photon's path through the caster (DESIGN.md "Baking one light sample"): stratified start on
// the disk of radius r_b facing the light, then per surface event Fresnel reflection or Snell
// refraction (total internal reflection included), Beer-Lambert absorption inside dielectrics,
// per-channel reflectance for metals. After its first specular event the photon hands every
// straight segment it travels outside the caster to a deposit sink.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/baker/caster_scene.h"
#include "caustica/baker/optics.h"
#include "caustica/baker/sampling.h"
#include "caustica/baker/scene.h"

namespace caustica {

struct PhotonStats {
  std::uint64_t photons = 0;        // photon paths traced (3 per sample point when dispersive)
  std::uint64_t entered = 0;        // paths whose first ray met the caster
  std::uint64_t rays = 0;           // ray queries (segments traced)
  std::uint64_t deposited = 0;      // segments handed to the sink
  std::uint64_t truncated = 0;      // paths stopped by max_bounces
  std::uint64_t escaped_inside = 0; // paths that left an open mesh from the inside (lost)
  std::uint64_t roulette = 0;       // paths ended by Russian roulette on a negligible weight

  PhotonStats& operator+=(const PhotonStats& o) {
    photons += o.photons, entered += o.entered, rays += o.rays, deposited += o.deposited;
    truncated += o.truncated, escaped_inside += o.escaped_inside, roulette += o.roulette;
    return *this;
  }
};

struct PathSettings {
  MaterialDesc material;
  bool fresnel = true;
  std::uint32_t max_bounces = 8;
  float ray_offset = 1e-5f;  // origin offset along the normal after an event, object units
  // Russian roulette below this throughput (largest channel): survive with probability
  // weight / threshold and carry weight / p, so the estimate stays unbiased. 0 disables it.
  float roulette_threshold = 0.01f;
};

// The photons of one light sample: point i of n of a shifted Hammersley set on the disk.
class PhotonSource {
 public:
  PhotonSource(const glm::vec3& light_dir, const glm::vec3& centre, float bound_radius, std::uint64_t count,
               std::uint64_t seed, std::uint64_t sample_id)
      : light_(glm::normalize(light_dir)), centre_(centre), radius_(bound_radius), count_(count) {
    orthonormalBasis(light_, u_, v_);
    Pcg32 rng(hashIds(seed, sample_id, 0x5EED));
    shift_ = glm::dvec2(rng.uniform(), rng.uniform());
  }
  // Origin outside the bounding sphere, on the disk's plane; direction -L.
  void photon(std::uint64_t i, glm::vec3& origin, glm::vec3& direction) const {
    const glm::dvec2 d = concentricDisk(hammersley(i, count_, shift_));
    origin = centre_ + radius_ * (float(d.x) * u_ + float(d.y) * v_ + 1.01f * light_);
    direction = -light_;
  }
  // Phi / E0 of one photon: the disk's area over the photon count.
  [[nodiscard]] double fluxPerPhoton() const { return 3.14159265358979323846 * double(radius_) * radius_ / double(count_); }
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  glm::vec3 light_, centre_, u_, v_;
  float radius_;
  std::uint64_t count_;
  glm::dvec2 shift_;
};

// Traces one path. `weight` is the per-channel throughput (1,1,1 or one channel for dispersion);
// `channel` < 3 selects that channel's IOR, 3 uses channel 0's for all. Sink must provide
//   void segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight)
// (or return bool: false absorbs the photon), with length = +inf for a segment that leaves to
// infinity.
template <class Sink>
void tracePhotonPath(const CasterScene& scene, const PathSettings& s, glm::vec3 origin, glm::vec3 dir,
                     glm::vec3 weight, int channel, Pcg32& rng, Sink& sink, PhotonStats& stats,
                     std::vector<RayRecord>* record = nullptr) {
  const bool metal = s.material.type == format::MaterialType::Metal;
  const float ior = s.material.ior[channel < 3 ? channel : 0];
  ++stats.photons;
  bool inside = false;
  std::uint32_t events = 0;
  for (;;) {
    // 1. Next surface along the ray.
    SurfaceHit hit;
    if (record != nullptr) record->push_back(RayRecord{origin, dir});
    ++stats.rays;
    const bool found = scene.intersect(origin, dir, hit);
    if (events == 0 && found) ++stats.entered;
    // 2. A segment outside the caster after the first event carries caustic light.
    if (events > 0 && !inside) {
      ++stats.deposited;
      const float length = found ? hit.t : std::numeric_limits<float>::infinity();
      // A sink returning bool may absorb the photon (an opaque receiver); false ends the path.
      if constexpr (std::is_same_v<decltype(sink.segment(origin, dir, length, weight)), bool>) {
        if (!sink.segment(origin, dir, length, weight)) return;
      } else {
        sink.segment(origin, dir, length, weight);
      }
    }
    if (!found) {
      stats.escaped_inside += inside;
      return;
    }
    if (events == s.max_bounces) {
      ++stats.truncated;
      return;
    }
    ++events;
    const glm::vec3 p = origin + hit.t * dir;
    const glm::vec3& ng = hit.geometric_normal;
    const bool entering = glm::dot(dir, ng) < 0.0f;

    // 3. Beer-Lambert absorption over the segment just travelled inside the material.
    if (!entering && !metal) {
      weight *= glm::exp(-s.material.absorption * hit.t);
    }

    // 4. The specular event, with the shading normal turned to face the incoming ray.
    const glm::vec3 n = entering ? hit.shading_normal : -hit.shading_normal;
    glm::vec3 next;
    bool transmitted = false;
    if (metal) {
      next = reflect(dir, n);
      weight *= s.material.reflectance;
    } else {
      const float eta = entering ? 1.0f / ior : ior;
      glm::vec3 refracted;
      const bool can_refract = refract(dir, n, eta, refracted);
      if (!can_refract) {
        next = reflect(dir, n);  // total internal reflection
      } else if (s.fresnel && rng.uniform() < fresnelDielectric(-glm::dot(dir, n), eta)) {
        next = reflect(dir, n);  // Fresnel split by Russian roulette: unbiased, weight unchanged
      } else {
        next = refracted;
        transmitted = true;
      }
    }
    // 5. Interpolated normals can send the new ray to the wrong side of the true surface; then
    //    the event is redone with the geometric normal. Reflection keeps the incoming side of
    //    ng, transmission crosses it.
    const float want = entering != transmitted ? 1.0f : -1.0f;  // required sign of dot(next, ng)
    if (glm::dot(next, ng) * want <= 0.0f) {
      const glm::vec3 gn = entering ? ng : -ng;
      glm::vec3 refracted;
      if (transmitted && refract(dir, gn, entering ? 1.0f / ior : ior, refracted)) {
        next = refracted;
      } else {
        next = reflect(dir, gn);
        transmitted = false;
      }
    }
    // 6. Russian roulette on a negligible throughput (absorbed, or a dim metal's many bounces).
    const float w_max = std::max(weight.x, std::max(weight.y, weight.z));
    if (w_max < s.roulette_threshold) {
      const float survive = w_max / s.roulette_threshold;
      if (!(rng.uniform() < survive)) {
        ++stats.roulette;
        return;
      }
      weight /= survive;
    }
    dir = glm::normalize(next);
    // A metal is opaque: its photons are always outside. In a dielectric the photon is inside
    // when it leaves the surface on the inner side of ng.
    inside = !metal && glm::dot(dir, ng) < 0.0f;
    origin = p + (glm::dot(dir, ng) > 0.0f ? s.ray_offset : -s.ray_offset) * ng;
  }
}

}  // namespace caustica
