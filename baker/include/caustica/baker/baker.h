#pragma once
// The baker ([003]: C. Wyman, C. Hansen, P. Shirley, "Interactive Caustics Using Local Precomputed
// Irradiance", Pacific Graphics 2004, §4): for each light direction on the geodesic sphere, shoot
// photons through the caster and store the light it focuses into a volume around it
// (volume_builder.h). Multithreaded with TBB over photons; deterministic for any thread count
// (fixed-point sums, per-photon random streams seeded from (seed, geodesic index, photon)).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "caustica/baker/bake_plan.h"
#include "caustica/baker/caster.h"
#include "caustica/baker/observer.h"
#include "caustica/baker/sample_baker.h"
#include "caustica/baker/photon_path.h"
#include "caustica/baker/pilot.h"
#include "caustica/baker/light_path_medium.h"
#include "caustica/baker/scene.h"
#include "caustica/baker/volume_builder.h"
#include "caustica/baker/wavefront_sampler.h"
#include "caustica/format/asset.h"
#include "caustica/format/asset_writer.h"
#include "caustica/format/asset_reader.h"

namespace caustica {

// What the adaptive light sampling did (baker/src/adaptive_lights.cpp), per geodesic level.
struct AdaptiveStats {
  bool on = false;
  std::uint32_t traced = 0;               // light samples traced, kept or not
  std::vector<std::uint32_t> samples;     // samples kept whose vertex first appears at level k
  std::vector<std::uint32_t> tested;      // edge midpoints of level k traced and compared
  std::vector<std::uint32_t> split;       // faces of level k - 1 split (their midpoints kept)
  std::vector<std::uint32_t> balance;     // of those, split only to keep neighbours within a level
  std::vector<double> median_error;       // median rel. L1 of the tested midpoints of level k
  bool budget_reached = false;            // budget_mb stopped a split
};

// A shard of a bake (`caustica bake --shard I/N`, docs/DESIGN.md "Sharded bakes"): the light
// samples i with i mod N = I, in order. Interleaving spreads every region of the sphere (and so
// every cost: a light direction's paths are longer where it meets more of the mesh) over all
// shards alike; the whole bake's metadata goes into every shard, so that `caustica merge` can write
// the asset without the scene.
struct ShardSpec {
  std::uint32_t index = 0, count = 1;
};

// The whole-asset indices of shard `spec`'s samples out of `total`.
[[nodiscard]] std::vector<std::uint32_t> shardSamples(std::uint32_t total, const ShardSpec& spec);

struct BakeSummary {
  std::uint32_t samples = 0;
  std::uint32_t reused = 0;  // samples copied from a previous asset (--reuse)
  std::uint32_t resumed = 0; // samples found finished in an interrupted bake's partial file
  std::uint64_t photons_per_sample = 0;
  PhotonStats stats;
  VolumeStats volume;
  WavefrontStats wave;  // wavefront samples
  AdaptiveStats adaptive;
  double seconds = 0.0;
  std::uint64_t bytes = 0;
};

// Error unless a spherical-harmonic bake (encoding sh_half) can fit the plan's light samples: no
// symmetry, uniform samples of the whole sphere (harmonic_bake.cpp). Nothing for other encodings.
void checkHarmonicPlan(const BakePlan& plan);

// A bake: the caster (one mesh import), its plan (bake_plan.h: symmetry, frame, light samples,
// pilot, header, hash), the sample baker of its volume (sample_baker.h), and the writing of the
// asset with --reuse, --resume and --shard.
class Baker {
 public:
  // Builds the caster, plans the bake (the pilot pass runs when the volume's radius is "auto") and
  // sets up the sample baker. Throws Error.
  Baker(const SceneDesc& scene, const BakeOptions& options);
  ~Baker();

  [[nodiscard]] const BakePlan& plan() const noexcept { return plan_; }
  [[nodiscard]] const format::AssetHeader& header() const noexcept { return plan_.header; }
  [[nodiscard]] const std::vector<format::LightSample>& lights() const noexcept { return plan_.lights; }
  [[nodiscard]] const std::vector<float>& shellRadii() const noexcept { return plan_.shell_radii; }
  [[nodiscard]] const format::SymmetryAxis& symmetryAxis() const noexcept { return plan_.axis; }
  [[nodiscard]] const Caster& caster() const noexcept { return *caster_; }
  [[nodiscard]] const PathSettings& pathSettings() const noexcept { return plan_.path; }
  [[nodiscard]] int threads() const noexcept { return plan_.threads; }
  // The bake's frame: the caster's bounding sphere, centred on its symmetry centre when it has one.
  [[nodiscard]] glm::vec3 frameCentre() const noexcept { return plan_.centre(); }
  [[nodiscard]] float frameRadius() const noexcept { return plan_.radius(); }
  // The pilot pass's findings when the radius was "auto" (null otherwise).
  [[nodiscard]] const PilotResult* pilot() const noexcept { return plan_.radius_auto ? &plan_.pilot : nullptr; }

  // Bakes every light sample into an asset at `path` (written atomically). Throws Error on I/O
  // errors and when the observer cancels (Kind::Cancelled); no file is left under `path` then.
  // With `reuse`, light samples that asset already holds are copied instead of traced, when its
  // scene hash (everything that affects one sample's payload) equals this bake's; otherwise
  // Error. The result is byte-identical to a bake from scratch. With `resume`, the light samples
  // an interrupted bake of the same scene left finished in `<path>.partial` are kept
  // (asset_writer.h) and the bake continues after them, again to the same bytes.
  // With `shard`, only that shard's samples, into a shard file (format::ShardRecord); Error for
  // adaptive light samples (which samples a bake keeps depends on all of them) and for a shard
  // that would hold no sample.
  BakeSummary bakeToFile(const std::string& path, BakeObserver* observer = nullptr,
                         const format::AssetView* reuse = nullptr, bool resume = false, const ShardSpec* shard = nullptr);

  // Bakes light sample `index` (into lights()) into its payload bytes.
  void bakeSamplePayload(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary,
                         BakeObserver* observer = nullptr);
  // The same as float cells, for dense volumes (grid, shells); Error for a vdb or wavefront volume.
  void bakeSample(std::uint32_t index, std::vector<format::Cell>& cells, PhotonStats& stats, BakeObserver* observer = nullptr);

 private:
  // bakeToFile() for adaptive light samples (adaptive_lights.cpp): the plan's lights hold every
  // vertex of the finest level, of which it bakes the subset that the refinement keeps.
  BakeSummary bakeAdaptive(const std::string& path, BakeObserver* observer);
  // bakeToFile() for the spherical-harmonic encoding (harmonic_bake.cpp): every sample into one
  // fitted payload.
  BakeSummary bakeHarmonics(const std::string& path, BakeObserver* observer);
  [[nodiscard]] format::AssetMetadata metadata(const std::vector<format::LightSample>& lights) const {
    return plan_.metadata(lights, *caster_);
  }

  std::unique_ptr<Caster> caster_;
  BakePlan plan_;
  bool keep_partial_;
  std::unique_ptr<SampleBaker> samples_;  // the volume's (sample_baker.h)
};

}  // namespace caustica
