#pragma once
// A photon bake's two stages timed apart (caustica bench trace): the photons of one light sample
// traced with deposition off (optionally recording every ray queried and every segment that would
// be deposited, one thread in photon order), and recorded segments deposited alone into a fresh
// builder of the plan's volume. Not part of a bake.
#include <cstdint>
#include <memory>
#include <vector>

#include "caustica/baker/bake_plan.h"
#include "caustica/baker/caster.h"
#include "caustica/baker/photon_path.h"
#include "caustica/baker/volume_builder.h"

namespace caustica {

[[nodiscard]] PhotonStats traceOnly(const Caster& caster, const BakePlan& plan, std::uint32_t index, std::uint64_t count,
                                    std::vector<RayRecord>* rays, std::vector<RayRecord>* deposit_segments,
                                    std::vector<float>* deposit_lengths);
// Recorded segments deposited into builders of the plan's volume, kept from one run to the next
// (each run clears them, as a bake does between samples). Error for a wavefront volume.
class SegmentDeposit {
 public:
  explicit SegmentDeposit(const BakePlan& plan);
  ~SegmentDeposit();
  // The cell updates made.
  [[nodiscard]] std::uint64_t run(const std::vector<RayRecord>& segments, const std::vector<float>& lengths);

 private:
  const BakePlan& plan_;
  std::unique_ptr<VolumeBuilder> total_;
  std::vector<std::unique_ptr<VolumeBuilder>> locals_;  // one per worker slot
};

}  // namespace caustica
