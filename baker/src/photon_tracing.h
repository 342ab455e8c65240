#pragma once
// Photons of one light sample traced into a sink (photon_path.h does one path): what the photon
// sample baker (photon_sample_baker.cpp) and the bake's benchmark hooks (bake_benchmarks.cpp)
// share. Internal to the baker.
#include <cstdint>
#include <vector>

#include "caustica/baker/caster.h"
#include "caustica/baker/light_path_medium.h"
#include "caustica/baker/photon_path.h"
#include "caustica/baker/sampling.h"
#include "caustica/baker/volume_builder.h"

namespace caustica {
namespace photon_tracing {

inline constexpr std::uint64_t kPhotonBlock = 2048;  // photons per task: the unit of progress
inline constexpr std::uint64_t kSparsePasses = 16;    // a sparse volume's photons in this many passes (traceSample)

struct NullSink {
  void beginPath() {}
  void segment(const glm::vec3&, const glm::vec3&, float, const glm::vec3&) {}
};

// Records the segments that would be deposited (for the deposition-only benchmark).
struct RecordingSink {
  std::vector<RayRecord>* segments;
  std::vector<float>* lengths;
  void beginPath() {}
  void segment(const glm::vec3& o, const glm::vec3& d, float len, const glm::vec3&) {
    segments->push_back(RayRecord{o, d});
    lengths->push_back(len);
  }
};

// Traces photon `i` of `source` (three single-channel paths when the IOR is dispersive).
template <class Sink>
inline void tracePhoton(const Caster& caster, const PathSettings& path, const PhotonSource& source, std::uint64_t seed,
                 std::uint32_t geodesic_index, std::uint64_t i, Sink& sink, PhotonStats& stats,
                 std::vector<RayRecord>* rays = nullptr) {
  glm::vec3 origin, dir;
  source.photon(i, origin, dir);
  Pcg32 rng(hashIds(seed, geodesic_index, i));
  if (caster.material().dispersive()) {
    for (int c = 0; c < 3; ++c) {
      glm::vec3 w(0.0f);
      w[c] = 1.0f;
      sink.beginPath();
      tracePhotonPath(caster, path, origin, dir, w, c, rng, sink, stats, rays);
    }
  } else {
    sink.beginPath();
    tracePhotonPath(caster, path, origin, dir, glm::vec3(1.0f), 3, rng, sink, stats, rays);
  }
}

// A builder as a photon sink (the virtual call per segment costs nothing beside its cell walk),
// with the scene medium's attenuation of the light along its path for the fluence channel.
struct BuilderSink {
  VolumeBuilder& builder;
  LightPathMedium medium;
  void beginPath() { medium.beginPath(); }
  void segment(const glm::vec3& o, const glm::vec3& d, float len, const glm::vec3& w) {
    if (!medium.on()) return builder.segment(o, d, len, w);
    const SegmentMedium s = medium.segment(o, d, len);
    builder.segment(o, d, len, w, &s);
  }
};

}  // namespace photon_tracing
}  // namespace caustica
