// The bake's benchmark hooks (bake_benchmarks.h).
#include "caustica/baker/bake_benchmarks.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "caustica/baker/error.h"
#include "caustica/format/volume_kind.h"
#include "photon_tracing.h"

namespace caustica {

PhotonStats traceOnly(const Caster& caster, const BakePlan& plan, std::uint32_t index, std::uint64_t count,
                      std::vector<RayRecord>* rays, std::vector<RayRecord>* deposit_segments, std::vector<float>* deposit_lengths) {
  const format::LightSample& light = plan.lights[index];
  const PhotonSource source(glm::vec3(light.direction[0], light.direction[1], light.direction[2]), plan.centre(),
                            plan.radius(), plan.photons, plan.scene.bake.seed, light.geodesic_index);
  if (rays != nullptr || deposit_segments != nullptr) {  // recording: one thread, in photon order
    PhotonStats stats;
    photon_tracing::RecordingSink rec{deposit_segments, deposit_lengths};
    photon_tracing::NullSink null;
    for (std::uint64_t i = 0; i < count; ++i) {
      if (deposit_segments != nullptr)
        photon_tracing::tracePhoton(caster, plan.path, source, plan.scene.bake.seed, light.geodesic_index, i, rec, stats, rays);
      else
        photon_tracing::tracePhoton(caster, plan.path, source, plan.scene.bake.seed, light.geodesic_index, i, null, stats, rays);
    }
    return stats;
  }
  tbb::enumerable_thread_specific<PhotonStats> local_stats;
  tbb::task_arena arena(plan.threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, count, photon_tracing::kPhotonBlock), [&](const auto& r) {
      photon_tracing::NullSink null;
      PhotonStats& st = local_stats.local();
      for (std::uint64_t i = r.begin(); i != r.end(); ++i)
        photon_tracing::tracePhoton(caster, plan.path, source, plan.scene.bake.seed, light.geodesic_index, i, null, st);
    });
  });
  PhotonStats stats;
  for (const PhotonStats& s : local_stats) stats += s;
  return stats;
}

SegmentDeposit::SegmentDeposit(const BakePlan& plan) : plan_(plan) {
  if (format::volumeHoldsBeams(plan.header.volume_type)) throw Error("a wavefront volume has no deposits (its samples are beams)");
  // (makeVolumeBuilder writes the volume's header fields and radii, which the plan has already.)
  format::AssetHeader header = plan.header;
  std::vector<float> radii;
  total_ = makeVolumeBuilder(plan.scene.bake.volume, VolumeFrame{plan.centre(), plan.radius(), plan.photons}, header, radii);
}

SegmentDeposit::~SegmentDeposit() = default;

std::uint64_t SegmentDeposit::run(const std::vector<RayRecord>& segments, const std::vector<float>& lengths) {
  tbb::task_arena arena(plan_.threads);
  locals_.resize(std::size_t(arena.max_concurrency()));
  for (auto& l : locals_)
    if (l) l->clear();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segments.size(), 4096), [&](const auto& r) {
      std::unique_ptr<VolumeBuilder>& mine = locals_[std::size_t(tbb::this_task_arena::current_thread_index())];
      if (!mine) mine = total_->emptyCopy();
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        mine->segment(segments[i].origin, segments[i].direction, lengths[i], glm::vec3(1.0f));
    });
  });
  std::uint64_t updates = 0;
  for (const auto& l : locals_)
    if (l) updates += l->cellUpdates();
  return updates;
}

}  // namespace caustica
