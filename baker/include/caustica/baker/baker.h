#pragma once
// The baker (paper 003 §4): for each light direction on the geodesic sphere, shoot photons
// through the caster and store the light it focuses into a grid or shell volume around it.
// Multithreaded with TBB over photons; deterministic for any thread count (fixed-point sums,
// per-photon random streams seeded from (seed, geodesic index, photon index)).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "caustica/baker/caster_geometry.h"
#include "caustica/baker/caster_scene.h"
#include "caustica/baker/photon_path.h"
#include "caustica/baker/scene.h"
#include "caustica/format/asset.h"
#include "caustica/format/asset_reader.h"

namespace caustica {

// Progress and cancellation (the OpenVDB interrupter idea). Called from worker threads, at most
// once per block of photons; return false to cancel the bake.
class BakeObserver {
 public:
  virtual ~BakeObserver() = default;
  virtual bool progress(std::uint64_t photons_done, std::uint64_t photons_total, std::uint32_t samples_done,
                        std::uint32_t samples_total) = 0;
};

class BakeCancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "bake cancelled"; }
};

struct BakeOptions {
  int threads = 0;                 // 0: all cores
  std::uint64_t photons = 0;       // 0: the scene's count
  bool roulette = true;            // Russian roulette on negligible throughput
  bool keep_partial = false;       // an interrupted bake leaves <path>.partial and its journal,
                                   // for bakeToFile(..., resume = true) to continue
};

struct BakeSummary {
  std::uint32_t samples = 0;
  std::uint32_t reused = 0;  // samples copied from a previous asset (--reuse)
  std::uint32_t resumed = 0; // samples found finished in an interrupted bake's partial file
  std::uint64_t photons_per_sample = 0;
  PhotonStats stats;
  double seconds = 0.0;
  std::uint64_t bytes = 0;
  std::uint64_t cell_updates = 0;
  std::uint64_t bricks[3] = {0, 0, 0};  // vdb: bricks stored, by level (voxel, 2 voxel, 4 voxel)
  std::uint64_t active_voxels = 0;      // vdb: finest voxels at or above the tolerance
};

class Baker {
 public:
  // Loads and checks the caster and builds the Embree scene. Throws InputError.
  Baker(const SceneDesc& scene, const BakeOptions& options);
  ~Baker();

  [[nodiscard]] const format::AssetHeader& header() const noexcept { return header_; }
  [[nodiscard]] const std::vector<format::LightSample>& lights() const noexcept { return lights_; }
  [[nodiscard]] const std::vector<float>& shellRadii() const noexcept { return radii_; }
  [[nodiscard]] const format::SymmetryAxis& symmetryAxis() const noexcept { return axis_; }
  [[nodiscard]] const CasterGeometry& caster() const noexcept { return caster_; }
  [[nodiscard]] const CasterScene& scene() const noexcept { return *scene_; }
  [[nodiscard]] const PathSettings& pathSettings() const noexcept { return path_; }
  [[nodiscard]] int threads() const noexcept { return threads_; }

  // Bakes every light sample into an asset at `path` (written atomically). Throws InputError on
  // I/O errors and BakeCancelled when the observer cancels; no file is left under `path` then.
  // With `reuse`, light samples that asset already holds are copied instead of traced, when its
  // scene hash (everything that affects one sample's payload) equals this bake's; otherwise
  // InputError. The result is byte-identical to a bake from scratch. With `resume`, the light
  // samples an interrupted bake of the same scene left finished in `<path>.partial` are kept
  // (asset_writer.h) and the bake continues after them, again to the same bytes.
  BakeSummary bakeToFile(const std::string& path, BakeObserver* observer = nullptr,
                         const format::AssetView* reuse = nullptr, bool resume = false);

  // Bakes light sample `index` (into lights()) into its payload: dense volumes as float cells,
  // any volume as the encoded payload bytes (a vdb volume cooked into bricks).
  void bakeSamplePayload(std::uint32_t index, std::vector<std::uint8_t>& payload, BakeSummary& summary,
                         BakeObserver* observer = nullptr);
  void bakeSample(std::uint32_t index, std::vector<format::Cell>& cells, PhotonStats& stats,
                  std::uint64_t& cell_updates, BakeObserver* observer = nullptr);

  // Benchmark hooks: trace photons [0, count) of sample `index` with deposition off, optionally
  // recording every ray queried, and deposit a list of recorded segments alone.
  PhotonStats traceOnly(std::uint32_t index, std::uint64_t count, std::vector<RayRecord>* rays,
                        std::vector<RayRecord>* deposit_segments, std::vector<float>* deposit_lengths);
  std::uint64_t depositOnly(const std::vector<RayRecord>& segments, const std::vector<float>& lengths);

 private:
  struct Accumulators;
  void ensureAccumulators();
  template <class Deposit>
  void traceSample(std::uint32_t index, std::uint64_t count, Deposit& total, PhotonStats& stats,
                   BakeObserver* observer, std::uint32_t samples_done);

  SceneDesc desc_;
  int threads_;
  std::uint64_t photons_;
  bool keep_partial_;
  CasterGeometry caster_;
  std::unique_ptr<CasterScene> scene_;
  PathSettings path_;
  format::AssetHeader header_;
  std::vector<format::LightSample> lights_;
  std::vector<float> radii_;
  format::SymmetryAxis axis_;
  std::unique_ptr<Accumulators> acc_;
  std::atomic<bool> cancelled_{false};
};

// FNV-1a 64 over everything that affects one light sample's payload (caster, material, volume,
// photons, seed, bounces, Fresnel, roulette); stored in the header for incremental bakes.
[[nodiscard]] std::uint64_t sceneHash(const CasterGeometry& caster, const SceneDesc& scene, std::uint64_t photons,
                                      float roulette);

}  // namespace caustica
