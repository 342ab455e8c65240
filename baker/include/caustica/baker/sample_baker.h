#pragma once
// One light sample baked into its payload, per kind of volume (docs/DESIGN.md "Layout"): the
// photon volumes (grid, shells, vdb: photons traced into a VolumeBuilder, photon_sample_baker.cpp)
// and the wavefront (ray grids, wavefront_sampler.h; wavefront_sample_baker.cpp). The Baker holds
// the one makeSampleBaker() makes for its plan; sample_baker.cpp is the one registry that names
// the kinds, and sets the volume's header fields and shell radii in the plan.
#include <cstdint>
#include <memory>
#include <vector>

#include "caustica/baker/bake_plan.h"
#include "caustica/baker/observer.h"
#include "caustica/baker/volume_builder.h"
#include "caustica/baker/wavefront_sampler.h"

namespace caustica {

struct BakeSummary;

class SampleBaker {
 public:
  virtual ~SampleBaker() = default;
  // Light sample `index` of the plan's lights into its payload bytes, its statistics added to
  // `summary`. Throws Error (Kind::Cancelled when the observer says stop).
  virtual void bake(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary, BakeObserver* observer) = 0;
  // The same as float cells, for dense volumes (grid, shells); false for the others.
  [[nodiscard]] virtual bool bakeCells(std::uint32_t index, std::vector<format::Cell>& cells, PhotonStats& stats,
                                       BakeObserver* observer) = 0;
  // A sample's units of progress for BakeObserver: its photons, or the rays of its grid.
  [[nodiscard]] virtual std::uint64_t workPerSample() const noexcept = 0;
};

// The registry: the sample baker of the plan's volume type, its header fields and shell radii
// written into the plan. Throws Error for a volume the caster or the format cannot hold.
[[nodiscard]] std::unique_ptr<SampleBaker> makeSampleBaker(BakePlan& plan, const Caster& caster);

[[nodiscard]] std::unique_ptr<SampleBaker> makePhotonSampleBaker(BakePlan& plan, const Caster& caster);
[[nodiscard]] std::unique_ptr<SampleBaker> makeWavefrontSampleBaker(BakePlan& plan, const Caster& caster);

}  // namespace caustica
