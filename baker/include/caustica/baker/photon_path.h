#pragma once
// One photon's path through the caster (docs/DESIGN.md "Baking one light sample"): stratified
// start on the disk of radius r_b of the light plane (light_plane.h), then one surface event
// (surface_event.h) per hit. After its first specular event the photon hands every straight
// segment it travels outside the caster to a deposit sink.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/baker/caster.h"
#include "caustica/baker/light_plane.h"
#include "caustica/baker/sampling.h"
#include "caustica/baker/scene.h"
#include "caustica/basis.h"
#include "caustica/constants.h"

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

// How paths are followed (the material and the surface offset belong to the Caster).
struct PathSettings {
  bool fresnel = true;
  std::uint32_t max_bounces = 8;
  // Russian roulette below this throughput (largest channel): survive with probability
  // weight / threshold and carry weight / p, so the estimate stays unbiased. 0 disables it.
  float roulette_threshold = 0.01f;
};

// Phi / E0 of one of `count` photons over the bounding disk of radius r_b: its area over the count.
[[nodiscard]] inline double fluxPerPhoton(float bound_radius, std::uint64_t count) noexcept {
  return kPi * double(bound_radius) * double(bound_radius) / double(count);
}

// The photons of one light sample: point i of n of a shifted Hammersley set on the disk.
class PhotonSource {
 public:
  PhotonSource(const glm::vec3& light_dir, const glm::vec3& centre, float bound_radius, std::uint64_t count,
               std::uint64_t seed, std::uint64_t sample_id)
      : plane_(light_dir, centre, bound_radius), count_(count) {
    Pcg32 rng(hashIds(seed, sample_id, 0x5EED));
    shift_ = glm::dvec2(rng.uniform(), rng.uniform());
  }
  // Origin on the light plane's disk, outside the bounding sphere; direction -L.
  void photon(std::uint64_t i, glm::vec3& origin, glm::vec3& direction) const {
    const glm::dvec2 d = concentricDisk(hammersley(i, count_, shift_));
    origin = plane_.at(float(d.x), float(d.y));
    direction = plane_.direction;
  }
  [[nodiscard]] double fluxPerPhoton() const { return caustica::fluxPerPhoton(plane_.half_width, count_); }
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  LightPlane plane_;
  std::uint64_t count_;
  glm::dvec2 shift_;
};

// The photons of a point light at `position` (outside the bounding sphere): directions uniform in
// the cone from it that subtends the sphere (solid angle Omega = 2 pi (1 - cos alpha), sin alpha
// = r_b / d), a shifted Hammersley set mapped to the cone's cap; each carries Omega / count of a
// unit intensity, so a receiver accumulates E / I (I the light's intensity, W/sr).
class PointPhotonSource {
 public:
  PointPhotonSource(const glm::vec3& position, const glm::vec3& centre, float bound_radius, std::uint64_t count,
                    std::uint64_t seed, std::uint64_t sample_id)
      : position_(position), count_(count) {
    const glm::dvec3 to_centre = glm::dvec3(centre) - glm::dvec3(position);
    const double d = glm::length(to_centre), s = double(bound_radius) / d;
    axis_ = to_centre / d;
    // Photons start where they come within 2 r_b of O (|S + t w - O| >= d - t for every w): the
    // same rays, but a far light's origin would cost the intersection its precision (the
    // sphere's b^2 - c in float loses ~d^2 ulp).
    advance_ = std::max(0.0, d - 2.0 * double(bound_radius));
    orthonormalBasis(axis_, u_, v_);
    one_minus_cos_ = s * s / (1.0 + std::sqrt(std::max(0.0, 1.0 - s * s)));  // 1 - cos alpha, without cancellation
    Pcg32 rng(hashIds(seed, sample_id, 0x5EED));
    shift_ = glm::dvec2(rng.uniform(), rng.uniform());
  }
  void photon(std::uint64_t i, glm::vec3& origin, glm::vec3& direction) const {
    const glm::dvec2 h = hammersley(i, count_, shift_);
    const double one_minus_c = h.x * one_minus_cos_, c = 1.0 - one_minus_c;
    const double sin_t = std::sqrt(std::max(0.0, one_minus_c * (2.0 - one_minus_c))), phi = 2.0 * kPi * h.y;
    const glm::dvec3 w = glm::normalize(c * axis_ + sin_t * (std::cos(phi) * u_ + std::sin(phi) * v_));
    origin = glm::vec3(glm::dvec3(position_) + advance_ * w);
    direction = glm::vec3(w);
  }
  [[nodiscard]] double fluxPerPhoton() const { return 2.0 * kPi * one_minus_cos_ / double(count_); }
  [[nodiscard]] std::uint64_t count() const { return count_; }

 private:
  glm::vec3 position_;
  glm::dvec3 axis_, u_, v_;
  double one_minus_cos_ = 0.0, advance_ = 0.0;
  std::uint64_t count_;
  glm::dvec2 shift_;
};

// Traces one path. `weight` is the per-channel throughput (1,1,1 or one channel for dispersion);
// `channel` < 3 selects that channel's IOR, 3 uses channel 0's for all. Sink must provide
//   void segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight)
// (or return bool: false absorbs the photon), with length = +inf for a segment that leaves to
// infinity.
template <class Sink>
void tracePhotonPath(const Caster& caster, const PathSettings& s, glm::vec3 origin, glm::vec3 dir, glm::vec3 weight,
                     int channel, Pcg32& rng, Sink& sink, PhotonStats& stats, std::vector<RayRecord>* record = nullptr) {
  const FresnelMode fresnel = s.fresnel ? FresnelMode::Sample : FresnelMode::Off;
  ++stats.photons;
  bool inside = false;
  const bool open = caster.openInterior();
  std::uint32_t events = 0;
  for (;;) {
    // 1. Next surface along the ray.
    SurfaceHit hit;
    if (record != nullptr) record->push_back(RayRecord{origin, dir});
    ++stats.rays;
    const bool found = caster.intersect(origin, dir, hit);
    if (events == 0 && found) ++stats.entered;
    // 2. A segment outside the caster after the first event carries caustic light (inside too
    //    for an open interior: water below a free-form surface).
    if (events > 0 && (!inside || open)) {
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
    // 3. The specular event (surface_event.h); a free-form patch's clip face is none.
    const SurfaceEvent e = caster.scatter(origin, dir, hit, channel, fresnel, [&] { return rng.uniform(); });
    if (!e.passthrough) ++events;
    weight *= e.weight;
    // 4. Russian roulette on a negligible throughput (absorbed, or a dim metal's many bounces).
    const float w_max = std::max(weight.x, std::max(weight.y, weight.z));
    if (w_max < s.roulette_threshold) {
      const float survive = w_max / s.roulette_threshold;
      if (!(rng.uniform() < survive)) {
        ++stats.roulette;
        return;
      }
      weight /= survive;
    }
    origin = e.origin;
    dir = e.direction;
    inside = e.inside;
  }
}

}  // namespace caustica
