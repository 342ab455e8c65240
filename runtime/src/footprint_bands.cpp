// Beam footprints splatted in bands of rows (footprint_bands.h).
#include "caustica/footprint_bands.h"

#include <algorithm>
#include <cmath>
#include <new>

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

bool FootprintBands::begin(int res, int bands, int lists) noexcept {
  lists_used_ = 0;
  if (res < 1 || lists < 1 || lists > kMaxLists) return false;
  res_ = res, bands_ = std::clamp(bands > 0 ? bands : defaultBands(res), 1, res), lists_used_ = lists;
  for (std::vector<Footprint>& l : lists_) l.clear();
  count_ = 0;
  start_.clear();
  return true;
}

bool FootprintBands::bin() noexcept {
  if (lists_used_ == 0) return false;
  try {
    // Counting sort, the lists taken in order (not copied: they stay as they are until begin()):
    // how many footprints each band holds, where its list starts, then the lists.
    count_ = 0;
    start_.assign(std::size_t(bands_) + 1, 0);
    for (int k = 0; k < lists_used_; ++k) {
      count_ += lists_[k].size();
      for (const Footprint& f : lists_[k]) {
        int b0, b1;
        if (bandRange(f.p, res_, bands_, b0, b1))
          for (int b = b0; b <= b1; ++b) ++start_[std::size_t(b) + 1];
      }
    }
    for (int b = 0; b < bands_; ++b) start_[std::size_t(b) + 1] += start_[std::size_t(b)];
    listed_.resize(start_[std::size_t(bands_)]);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (int k = 0; k < lists_used_; ++k)
      for (const Footprint& f : lists_[k]) {
        int b0, b1;
        if (bandRange(f.p, res_, bands_, b0, b1))
          for (int b = b0; b <= b1; ++b) listed_[fill_[std::size_t(b)]++] = &f;
      }
    coverage_.resize(coverageBufferSize(res_));  // each band zeroes its own rows before it splats
  } catch (const std::bad_alloc&) {
    start_.clear();
    return false;
  }
  return true;
}

void FootprintBands::splatBand(int b, const ReceiverPlane& grid, glm::vec3* image) noexcept {
  if (b < 0 || b >= bands_ || start_.size() != std::size_t(bands_) + 1 || grid.res != res_) return;
  int r0, r1;
  bandRows(b, r0, r1);
  const std::size_t first = std::size_t(r0) * std::size_t(res_), last = std::size_t(r1) * std::size_t(res_);
  std::fill(image + first, image + last, glm::vec3(0.0f));
  // 1. Every footprint of the band into its rows, in order: small ones into the buffer's pixel
  //    steps, large ones by their edges (coverage_accumulation.h).
  glm::dvec3* coverage = coverage_.data();
  std::fill(coverage + std::size_t(r0) * std::size_t(res_ + 2), coverage + std::size_t(r1) * std::size_t(res_ + 2), glm::dvec3(0.0));
  for (std::uint32_t i = start_[std::size_t(b)]; i < start_[std::size_t(b) + 1]; ++i) {
    const Footprint& f = *listed_[i];
    splatBeamFlux(f.p, f.flux, grid, image, r0, r1, coverage);
  }
  // 2. The rows' prefix sums.
  resolveCoverage(coverage, res_, r0, r1, image);
}

std::size_t FootprintBands::bytes() const noexcept {
  std::size_t n = listed_.capacity() * sizeof(const Footprint*) + (start_.capacity() + fill_.capacity()) * 4 +
                  coverage_.capacity() * sizeof(glm::dvec3);
  for (const std::vector<Footprint>& l : lists_) n += l.capacity() * sizeof(Footprint);
  return n;
}

}  // namespace caustica
