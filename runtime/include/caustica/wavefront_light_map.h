#pragma once
// The exact light map of a wavefront frame on a receiver plane: the mean of lookup() over every
// pixel, from the frame's beams (each sample's own, moved by its derivatives and posed, as
// CausticAsset::frameBeams gives them), their flux clipped to the pixels (splatBeamFlux, large
// footprints by coverage accumulation). What an engine makes once a frame for its floors and walls
// instead of a point lookup per texel.
//
// It runs in three steps so that the engine's own job system threads it (the runtime starts no
// thread): addSample(k) for each of the frame's samples, from any threads at once; bin(), on one;
// splatBand(b) for each band of rows, from any threads at once. The result has the same bits for
// any number of threads and any order of the calls. The map keeps its buffers from one frame to
// the next (allocating only when a frame needs more); one map serves one frame at a time.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "caustica/footprint_bands.h"
#include "caustica/receiver_plane.h"
#include "caustica/runtime.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {

class WavefrontLightMap {
 public:
  // Starts the map of `frame` (prepared by `asset`, which must outlive the steps) on `plane` (world
  // space), its rows in `bands` bands (at most the plane's rows; 0: FootprintBands::defaultBands,
  // one per 16 rows). False when the asset
  // holds no beams or the frame is not valid for it.
  [[nodiscard]] bool begin(const CausticAsset& asset, const CausticFrame& frame, const ReceiverPlane& plane, int bands = 0) noexcept;
  // How many addSample() calls the frame takes: its samples, or one when it blends them per ray
  // (WaveBlend::PerRay: the blend needs them all at once).
  [[nodiscard]] int sampleSteps() const noexcept { return steps_; }
  // Step 1: the beams of sample step k and their footprints on the plane. False when a sample's
  // payload could not be decoded (out of memory); then the map is not to be used.
  [[nodiscard]] bool addSample(int k) noexcept;
  // Step 2, after every addSample(): each beam listed in the bands of rows it reaches, in the
  // order of the samples (a counting sort). False when out of memory.
  [[nodiscard]] bool bin() noexcept;
  // Step 3: rows of band b (bandRows()) of `image` (res x res, row by row from the top), which it
  // overwrites: E/E0, zero where the pixel's centre lies beyond the asset's reach.
  void splatBand(int b, glm::vec3* image) noexcept;
  [[nodiscard]] int bands() const noexcept { return splat_.bands(); }
  void bandRows(int b, int& row_begin, int& row_end) const noexcept { splat_.bandRows(b, row_begin, row_end); }
  // With WaveBlend::PerRay, the share of the flux the blend cross-faded (frameBlendedBeams).
  [[nodiscard]] double crossFaded() const noexcept { return fell_back_; }
  // The beams the last frame splatted, and the bytes the map holds.
  [[nodiscard]] std::size_t beamCount() const noexcept { return splat_.count(); }
  [[nodiscard]] std::size_t bytes() const noexcept;

 private:
  const CausticAsset* asset_ = nullptr;
  CausticFrame frame_;
  ReceiverPlane plane_;
  int steps_ = 0;
  double fell_back_ = 0.0;
  std::vector<WaveBeam> beams_[CausticFrame::kMaxSamples];  // per sample step, reused
  FootprintBands splat_;                                    // their footprints on the plane, a list a step
};

}  // namespace caustica
