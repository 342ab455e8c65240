// The exact light map of a wavefront frame (wavefront_light_map.h).
#include "caustica/wavefront_light_map.h"

#include <algorithm>
#include <cmath>
#include <new>

#include <glm/geometric.hpp>

#include "caustica/coverage_accumulation.h"
#include "caustica/wavefront_splat.h"

namespace caustica {
namespace {

// Band b holds rows [res b / bands, res (b + 1) / bands): row r is in band ((r + 1) bands - 1) / res.
// (splatBeamFlux chooses its path by the row limits it is given, so the partition is part of the
// result's bits; it is the same for any thread count.)
int bandOfRow(int row, int res, int bands) noexcept { return std::clamp(((row + 1) * bands - 1) / res, 0, bands - 1); }

// The bands of rows footprint p reaches; false when it reaches no row of the image.
bool bandRange(const glm::vec2 p[3], int res, int bands, int& b0, int& b1) noexcept {
  const float y0 = std::min({p[0].y, p[1].y, p[2].y}), y1 = std::max({p[0].y, p[1].y, p[2].y});
  if (!(y1 >= 0.0f && y0 < float(res))) return false;
  b0 = bandOfRow(int(std::floor(std::max(y0, 0.0f))), res, bands);
  b1 = bandOfRow(int(std::floor(std::min(y1, float(res) - 0.5f))), res, bands);
  return true;
}

}  // namespace

bool WavefrontLightMap::begin(const CausticAsset& asset, const CausticFrame& frame, const ReceiverPlane& plane, int bands) noexcept {
  asset_ = nullptr;
  if (!asset.hasBeams() || !frame.valid || frame.asset != asset.id() || plane.res < 1) return false;
  asset_ = &asset;
  frame_ = frame;
  plane_ = plane;
  bands_ = std::clamp(bands, 1, plane.res);
  steps_ = frame.options.wave_blend == WaveBlend::PerRay ? 1 : frame.count;
  for (int k = 0; k < CausticFrame::kMaxSamples; ++k) beams_[k].clear(), own_[k].clear();
  fell_back_ = 0.0;
  return true;
}

bool WavefrontLightMap::addSample(int k) noexcept {
  if (asset_ == nullptr || k < 0 || k >= steps_) return false;
  std::vector<WaveBeam>& beams = beams_[k];
  std::vector<Footprint>& own = own_[k];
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
    Footprint f;
    if (waveBeamFootprint(b, plane_, f.p)) f.flux = b.flux, own.push_back(f);
  }
  return true;
}

bool WavefrontLightMap::bin() noexcept {
  if (asset_ == nullptr) return false;
  const int res = plane_.res;
  try {
    std::size_t total = 0;
    for (int k = 0; k < steps_; ++k) total += own_[k].size();
    footprints_.clear();
    footprints_.reserve(total);
    for (int k = 0; k < steps_; ++k) footprints_.insert(footprints_.end(), own_[k].begin(), own_[k].end());
    // Counting sort: how many beams each band holds, where its list starts, then the lists.
    start_.assign(std::size_t(bands_) + 1, 0);
    for (const Footprint& f : footprints_) {
      int b0, b1;
      if (bandRange(f.p, res, bands_, b0, b1))
        for (int b = b0; b <= b1; ++b) ++start_[std::size_t(b) + 1];
    }
    for (int b = 0; b < bands_; ++b) start_[std::size_t(b) + 1] += start_[std::size_t(b)];
    listed_.resize(start_[std::size_t(bands_)]);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < footprints_.size(); ++i) {
      int b0, b1;
      if (bandRange(footprints_[i].p, res, bands_, b0, b1))
        for (int b = b0; b <= b1; ++b) listed_[fill_[std::size_t(b)]++] = std::uint32_t(i);
    }
    coverage_.resize(coverageBufferSize(res));  // each band zeroes its own rows before it splats
  } catch (const std::bad_alloc&) {
    return false;
  }
  return true;
}

void WavefrontLightMap::bandRows(int b, int& row_begin, int& row_end) const noexcept {
  row_begin = plane_.res * b / bands_, row_end = plane_.res * (b + 1) / bands_;
}

void WavefrontLightMap::splatBand(int b, glm::vec3* image) noexcept {
  if (asset_ == nullptr || b < 0 || b >= bands_ || start_.size() != std::size_t(bands_) + 1) return;
  const int res = plane_.res;
  int r0, r1;
  bandRows(b, r0, r1);
  const std::size_t first = std::size_t(r0) * std::size_t(res), last = std::size_t(r1) * std::size_t(res);
  std::fill(image + first, image + last, glm::vec3(0.0f));
  // 1. Every beam of the band into its rows, in order: small footprints into the buffer's pixel
  //    steps, large ones by their edges (coverage_accumulation.h).
  glm::dvec3* coverage = coverage_.data();
  std::fill(coverage + std::size_t(r0) * std::size_t(res + 2), coverage + std::size_t(r1) * std::size_t(res + 2), glm::dvec3(0.0));
  for (std::uint32_t i = start_[std::size_t(b)]; i < start_[std::size_t(b) + 1]; ++i) {
    const Footprint& f = footprints_[listed_[i]];
    splatBeamFlux(f.p, f.flux, plane_, image, r0, r1, coverage);
  }
  // 2. The rows' prefix sums.
  resolveCoverage(coverage, res, r0, r1, image);
  // 3. Beyond the asset's reach lookups are zero, and so are the pixels there.
  const float reach = asset_->header().volume_radius * frame_.world_per_object;
  for (int y = r0; y < r1; ++y)
    for (int x = 0; x < res; ++x)
      if (glm::length(plane_.pixelCentre(x, y) - frame_.centre_world) > reach) image[std::size_t(y) * std::size_t(res) + std::size_t(x)] = glm::vec3(0.0f);
}

std::size_t WavefrontLightMap::bytes() const noexcept {
  std::size_t n = footprints_.capacity() * sizeof(Footprint) + (start_.capacity() + listed_.capacity() + fill_.capacity()) * 4 +
                  coverage_.capacity() * sizeof(glm::dvec3);
  for (int k = 0; k < CausticFrame::kMaxSamples; ++k) n += beams_[k].capacity() * sizeof(WaveBeam) + own_[k].capacity() * sizeof(Footprint);
  return n;
}

}  // namespace caustica
