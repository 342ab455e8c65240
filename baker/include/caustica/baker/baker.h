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

#include "caustica/baker/caster.h"
#include "caustica/baker/observer.h"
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

struct BakeOptions {
  int threads = 0;                 // 0: all cores
  std::uint64_t photons = 0;       // 0: the scene's count
  bool roulette = true;            // Russian roulette on negligible throughput
  bool keep_partial = false;       // an interrupted bake leaves <path>.partial and its journal,
                                   // for bakeToFile(..., resume = true) to continue
};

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

class Baker {
 public:
  // Builds the caster (one mesh import), picks the light samples, runs the pilot pass when the
  // volume's radius is "auto", and sets up the volume. Throws Error.
  Baker(const SceneDesc& scene, const BakeOptions& options);
  ~Baker();

  [[nodiscard]] const format::AssetHeader& header() const noexcept { return header_; }
  [[nodiscard]] const std::vector<format::LightSample>& lights() const noexcept { return lights_; }
  [[nodiscard]] const std::vector<float>& shellRadii() const noexcept { return radii_; }
  [[nodiscard]] const format::SymmetryAxis& symmetryAxis() const noexcept { return axis_; }
  [[nodiscard]] const Caster& caster() const noexcept { return *caster_; }
  [[nodiscard]] const PathSettings& pathSettings() const noexcept { return path_; }
  [[nodiscard]] int threads() const noexcept { return threads_; }
  // The bake's frame: the caster's bounding sphere, centred on its symmetry centre when it has one.
  [[nodiscard]] glm::vec3 frameCentre() const noexcept { return {header_.centre[0], header_.centre[1], header_.centre[2]}; }
  [[nodiscard]] float frameRadius() const noexcept { return header_.bounding_radius; }
  // The pilot pass's findings when the radius was "auto" (null otherwise).
  [[nodiscard]] const PilotResult* pilot() const noexcept { return radius_auto_ ? &pilot_ : nullptr; }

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

  // Benchmark hooks: trace photons [0, count) of sample `index` with deposition off, optionally
  // recording every ray queried, and deposit a list of recorded segments alone.
  PhotonStats traceOnly(std::uint32_t index, std::uint64_t count, std::vector<RayRecord>* rays,
                        std::vector<RayRecord>* deposit_segments, std::vector<float>* deposit_lengths);
  std::uint64_t depositOnly(const std::vector<RayRecord>& segments, const std::vector<float>& lengths);

 private:
  // Traces sample `index` into the total builder (the threads' builders merged).
  void traceSample(std::uint32_t index, PhotonStats& stats, BakeObserver* observer);
  // bakeToFile() for adaptive light samples (adaptive_lights.cpp): lights_ holds every vertex of
  // the finest level, of which it bakes the subset that the refinement keeps.
  BakeSummary bakeAdaptive(const std::string& path, BakeObserver* observer);
  [[nodiscard]] format::AssetMetadata metadata(const std::vector<format::LightSample>& lights) const;

  SceneDesc desc_;
  int threads_;
  std::uint64_t photons_;
  bool keep_partial_;
  std::unique_ptr<Caster> caster_;
  PathSettings path_;
  bool radius_auto_ = false;
  PilotResult pilot_;
  format::AssetHeader header_;
  LightPathMedium light_medium_;  // the scene's medium, attenuating the fluence channel's light (off without one)
  std::vector<format::LightSample> lights_;
  std::vector<float> radii_;
  format::SymmetryAxis axis_;
  std::unique_ptr<VolumeBuilder> total_;  // photon volumes
  bool wavefront_ = false;                 // a wavefront volume: no photons (wavefront_sampler.h)
  bool adaptive_ = false;                  // adaptive light samples (AdaptiveDesc)
  WavefrontSettings wave_;
  std::vector<std::unique_ptr<VolumeBuilder>> locals_;  // one per worker slot (tbb::this_task_arena)
  std::atomic<bool> cancelled_{false};
};

// FNV-1a 64 over everything that affects one light sample's payload, stored in the header for
// incremental bakes (--reuse): the resolved header `resolved` as the asset stores it (the frame
// O, r_b that the symmetry chose, the symmetry, material, volume, photons, seed, bounces, Fresnel,
// channels; not its geodesic level, which moves no sample, nor its own hash field), the symmetry
// axis, the shell radii, the caster's geometry, and what the header does not hold (roulette, the
// vdb cook's prune and coarsen, the wavefront's derivatives, the medium of the fluence channel).
[[nodiscard]] std::uint64_t sceneHash(const CasterGeometry& caster, const SceneDesc& scene, const format::AssetHeader& resolved,
                                      const format::SymmetryAxis& axis, const std::vector<float>& shell_radii, float roulette);

}  // namespace caustica
