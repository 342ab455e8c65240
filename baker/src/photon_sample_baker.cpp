// The photon volumes' sample baker (sample_baker.h): grid, shells and vdb. Each light sample's
// photons start on the light plane's disk (photon_path.h), are traced with TBB through the caster,
// and every segment after the first specular event goes to the volume's builder
// (volume_builder.h: one per worker slot, merged in fixed point, so the bytes do not depend on the
// thread count).
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>

#include "caustica/baker/baker.h"
#include "caustica/baker/error.h"
#include "caustica/baker/sample_baker.h"
#include "photon_tracing.h"

namespace caustica {
namespace {

using photon_tracing::BuilderSink;
using photon_tracing::kPhotonBlock;
using photon_tracing::kSparsePasses;

class PhotonSampleBaker final : public SampleBaker {
 public:
  PhotonSampleBaker(BakePlan& plan, const Caster& caster)
      : plan_(plan),
        caster_(caster),
        total_(makeVolumeBuilder(plan.scene.bake.volume, VolumeFrame{plan.centre(), plan.radius(), plan.photons}, plan.header,
                                 plan.shell_radii)) {}

  void bake(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary, BakeObserver* observer) override {
    traceSample(index, summary.stats, observer);
    total_->payload(payload, summary.volume);
  }

  bool bakeCells(std::uint32_t index, std::vector<format::Cell>& cells, PhotonStats& stats, BakeObserver* observer) override {
    traceSample(index, stats, observer);
    return total_->cells(cells);
  }

  [[nodiscard]] std::uint64_t workPerSample() const noexcept override { return plan_.photons; }

 private:
  // Traces sample `index` into the total builder (the threads' builders merged).
  void traceSample(std::uint32_t index, PhotonStats& stats, BakeObserver* observer) {
    const format::LightSample& light = plan_.lights[index];
    const std::uint64_t photons = plan_.photons, seed = plan_.scene.bake.seed;
    const PhotonSource source(glm::vec3(light.direction[0], light.direction[1], light.direction[2]), plan_.centre(),
                              plan_.radius(), photons, seed, light.geodesic_index);
    tbb::task_arena arena(plan_.threads);
    locals_.resize(std::size_t(arena.max_concurrency()));
    for (auto& l : locals_)
      if (l) l->clear();

    tbb::enumerable_thread_specific<PhotonStats> local_stats;
    std::atomic<std::uint64_t> done{0};
    std::atomic<bool> cancelled{false};
    const std::uint32_t samples = std::uint32_t(plan_.lights.size());
    auto tracePass = [&](std::uint64_t first, std::uint64_t last) {
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::uint64_t>(first, last, kPhotonBlock), [&](const auto& r) {
          if (cancelled.load(std::memory_order_relaxed)) return;
          // Each worker slot of the arena has a builder of its own, made on its first block.
          std::unique_ptr<VolumeBuilder>& mine = locals_[std::size_t(tbb::this_task_arena::current_thread_index())];
          if (!mine) mine = total_->emptyCopy();
          BuilderSink sink{*mine, plan_.light_medium};
          PhotonStats& st = local_stats.local();
          for (std::uint64_t i = r.begin(); i != r.end(); ++i)
            photon_tracing::tracePhoton(caster_, plan_.path, source, seed, light.geodesic_index, i, sink, st);
          const std::uint64_t now = done.fetch_add(r.size()) + r.size();
          if (observer != nullptr && !observer->progress(std::uint64_t(index) * photons + now, std::uint64_t(samples) * photons, index, samples))
            cancelled = true;
        });
      });
    };
    // A sparse builder grows with the voxels its photons cross: the photons go in passes, and
    // after each the threads' builders are merged into the total and emptied, so that a thread
    // holds one pass's voxels (consecutive photons start in one strip of the disk: their paths
    // make a sheet, not the volume). A dense builder is its whole lattice anyway: one pass.
    // Integer sums: neither the passes nor the order of the merges change a bit.
    const bool sparse = total_->sparse();
    const std::uint64_t per_pass = sparse ? (photons + kSparsePasses - 1) / kSparsePasses : photons;
    total_->clear();
    for (std::uint64_t first = 0; first < photons && !cancelled; first += per_pass) {
      tracePass(first, std::min(photons, first + per_pass));
      for (const auto& l : locals_)
        if (l) {
          total_->add(*l);
          if (sparse) l->clear();
        }
    }
    if (cancelled) throw Error("bake cancelled", Error::Kind::Cancelled);
    for (const PhotonStats& s : local_stats) stats += s;
  }

  const BakePlan& plan_;
  const Caster& caster_;
  std::unique_ptr<VolumeBuilder> total_;
  std::vector<std::unique_ptr<VolumeBuilder>> locals_;  // one per worker slot (tbb::this_task_arena)
};

}  // namespace

std::unique_ptr<SampleBaker> makePhotonSampleBaker(BakePlan& plan, const Caster& caster) {
  return std::make_unique<PhotonSampleBaker>(plan, caster);
}

}  // namespace caustica
