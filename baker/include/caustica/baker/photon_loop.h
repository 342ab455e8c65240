#pragma once
// The brute-force references' photon loop (receiver_reference.h, inscatter_reference.h): every
// photon of a source traced on `threads` workers (0: all cores), each worker with a Local state of
// its own, progress and cancellation through the observer once per block of 4096 photons.
// Photon i's random numbers depend on (seed, i) alone, so results do not depend on the threads.
#include <atomic>
#include <cstdint>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "caustica/baker/caster.h"
#include "caustica/baker/error.h"
#include "caustica/baker/observer.h"
#include "caustica/baker/photon_path.h"

namespace caustica {

// trace(local, i, origin, dir, rng, traceOne) for each photon i, where traceOne(sink, weight,
// channel) follows the photon's path once (tracePhotonPath) into `sink`; a dispersive material's
// photon is traced once per channel (weight the unit vector of that channel).
template <class Local, class Source, class PerPhoton>
void forEachPhoton(const Caster& caster, const PathSettings& path, const Source& source, std::uint64_t photons,
                   std::uint64_t seed, int threads, BakeObserver* observer, tbb::enumerable_thread_specific<Local>& locals,
                   PerPhoton&& per_photon) {
  std::atomic<std::uint64_t> done{0};
  std::atomic<bool> cancelled{false};
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, photons, 4096), [&](const auto& r) {
      if (cancelled) return;
      Local& local = locals.local();
      for (std::uint64_t i = r.begin(); i != r.end(); ++i) {
        glm::vec3 origin, dir;
        source.photon(i, origin, dir);
        Pcg32 rng(hashIds(seed, 0xFFFFFFFFull, i));
        auto trace = [&](auto& sink) {
          if (caster.material().dispersive()) {
            for (int c = 0; c < 3; ++c) {
              glm::vec3 w(0.0f);
              w[c] = 1.0f;
              tracePhotonPath(caster, path, origin, dir, w, c, rng, sink, local.stats);
            }
          } else {
            tracePhotonPath(caster, path, origin, dir, glm::vec3(1.0f), 3, rng, sink, local.stats);
          }
        };
        per_photon(local, i, trace);
      }
      const std::uint64_t now = done.fetch_add(r.size()) + r.size();
      if (observer != nullptr && !observer->progress(now, photons, 0, 1)) cancelled = true;
    });
  });
  if (cancelled) throw Error("reference cancelled", Error::Kind::Cancelled);
}

}  // namespace caustica
