// The exact light map of a wavefront frame (wavefront_light_map.h).
#include "caustica/wavefront_light_map.h"

#include <algorithm>
#include <cmath>
#include <new>

#include <glm/geometric.hpp>

#include "caustica/wavefront_splat.h"

namespace caustica {

bool WavefrontLightMap::begin(const CausticAsset& asset, const CausticFrame& frame, const ReceiverPlane& plane, int bands) noexcept {
  asset_ = nullptr;
  if (!asset.hasBeams() || !frame.valid || frame.asset != asset.id() || plane.res < 1) return false;
  asset_ = &asset;
  frame_ = frame;
  plane_ = plane;
  steps_ = frame.options.wave_blend == WaveBlend::PerRay ? 1 : frame.count;
  for (std::vector<WaveBeam>& b : beams_) b.clear();
  fell_back_ = 0.0;
  if (!splat_.begin(plane.res, bands, steps_)) asset_ = nullptr;
  return asset_ != nullptr;
}

bool WavefrontLightMap::addSample(int k) noexcept {
  if (asset_ == nullptr || k < 0 || k >= steps_) return false;
  std::vector<WaveBeam>& beams = beams_[k];
  std::vector<FootprintBands::Footprint>& own = splat_.list(k);
  beams.clear(), own.clear();
  const bool made = frame_.options.wave_blend == WaveBlend::PerRay ? asset_->frameBlendedBeams(frame_, beams, &fell_back_)
                                                                    : asset_->frameBeams(frame_, k, beams);
  if (!made) return false;
  try {
    own.reserve(beams.size());
  } catch (const std::bad_alloc&) {
    return false;
  }
  // waveBeamFootprint: all three rays on the plane's front, none grazing it far outside.
  for (const WaveBeam& b : beams) {
    FootprintBands::Footprint f;
    if (waveBeamFootprint(b, plane_, f.p)) f.flux = b.flux, own.push_back(f);
  }
  return true;
}

bool WavefrontLightMap::bin() noexcept { return asset_ != nullptr && splat_.bin(); }

void WavefrontLightMap::splatBand(int b, glm::vec3* image) noexcept {
  if (asset_ == nullptr || b < 0 || b >= splat_.bands()) return;
  splat_.splatBand(b, plane_, image);
  // Beyond the asset's reach lookups are zero, and so are the pixels there.
  int r0, r1;
  splat_.bandRows(b, r0, r1);
  plane_.zeroBeyond(frame_.centre_world, asset_->frameReach(frame_), image, r0, r1);
}

std::size_t WavefrontLightMap::bytes() const noexcept {
  std::size_t n = splat_.bytes();
  for (const std::vector<WaveBeam>& b : beams_) n += b.capacity() * sizeof(WaveBeam);
  return n;
}

}  // namespace caustica
