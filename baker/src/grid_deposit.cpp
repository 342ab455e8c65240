#include "caustica/baker/grid_deposit.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/baker/fixed_point.h"
#include "caustica/baker/grid_walk.h"
#include "caustica/baker/lattice_deposit.h"
#include "caustica/baker/photon_path.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/octahedral.h"

namespace caustica {

std::unique_ptr<VolumeBuilder> makeGridBuilder(const VolumeDesc& desc, const VolumeFrame& frame, format::AssetHeader& header) {
  header.grid_resolution = desc.resolution;
  header.volume_radius = desc.radius * frame.bound_radius;
  return std::make_unique<GridDeposit>(frame.centre, header.volume_radius, header.grid_resolution,
                                       fluxPerPhoton(frame.bound_radius, frame.photons), header.encoding,
                                       format::cellSets(header) > 1);
}

GridDeposit::GridDeposit(const glm::vec3& centre, float half_width, std::uint32_t n, double flux_per_photon,
                         format::Encoding encoding, bool fluence)
    : DenseVolumeBuilder(encoding),
      lattice_{centre - glm::vec3(half_width), centre, 2.0f * half_width / float(n), float(n) / (2.0f * half_width), int(n)},
      n_(n),
      half_width_(half_width),
      flux_per_photon_(flux_per_photon),
      deposit_scale_(flux_per_photon / (double(lattice_.h) * lattice_.h * lattice_.h)),
      fluence_(fluence),
      stride_(fluence ? 12 : 6),
      bricks_((n + kBrick - 1) / kBrick),
      acc_(std::size_t(bricks_) * bricks_ * bricks_ * kBrick * kBrick * kBrick * std::size_t(stride_), 0) {}

// Accumulators are stored in 4^3-cell bricks: the cells a ray walks through in a row mostly
// share a brick (3 KB), so the walk touches far fewer cache lines than in x-fastest order.
std::size_t GridDeposit::slot(int x, int y, int z) const noexcept {
  const std::size_t brick = (std::size_t(z / kBrick) * bricks_ + std::size_t(y / kBrick)) * bricks_ + std::size_t(x / kBrick);
  return brick * (kBrick * kBrick * kBrick) + std::size_t(((z % kBrick) * kBrick + (y % kBrick)) * kBrick + (x % kBrick));
}

void GridDeposit::clear() {
  std::fill(acc_.begin(), acc_.end(), 0);
  updates_ = 0;
}

std::unique_ptr<VolumeBuilder> GridDeposit::emptyCopy() const {
  return std::make_unique<GridDeposit>(lattice_.centre, half_width_, n_, flux_per_photon_, encoding_, fluence_);
}

void GridDeposit::add(const VolumeBuilder& other_builder) {
  const auto& other = static_cast<const GridDeposit&>(other_builder);
  for (std::size_t i = 0; i < acc_.size(); ++i) acc_[i] += other.acc_[i];
  updates_ += other.updates_;
}

void GridDeposit::segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight,
                          const SegmentMedium* medium) {
  const glm::vec3 w = weight * float(deposit_scale_);
  const float lum_w = (w.x + w.y + w.z) * (1.0f / 3.0f);
  // The same six sums (lattice_deposit.h) for g (track length times the cosine to n_c) and the
  // fluence (track length).
  auto add = [&](std::int64_t* sums, float k, const glm::vec3& t = glm::vec3(1.0f)) {
    const LatticeDeposit d = latticeDeposit(w, lum_w, k, t, dir);
    for (int c = 0; c < 3; ++c) sums[c] += d.value[std::size_t(c)], sums[3 + c] += d.direction[std::size_t(c)];
  };
  walkGridSegment(lattice_, origin, dir, length, fluence_, [&](int x, int y, int z, float k, float len, float t) {
    std::int64_t* cell = &acc_[std::size_t(stride_) * slot(x, y, z)];
    if (k > 0.0f) add(cell, k);
    if (fluence_) add(cell + 6, len, medium != nullptr ? medium->mean(t, t + len) : glm::vec3(1.0f));
    ++updates_;
  });
}

bool GridDeposit::cells(std::vector<format::Cell>& cells) const {
  const std::size_t count = std::size_t(n_) * n_ * n_;
  cells.resize(count * (fluence_ ? 2 : 1));
  std::size_t i = 0;
  for (int set = 0; set < (fluence_ ? 2 : 1); ++set)
  for (int z = 0; z < int(n_); ++z)
    for (int y = 0; y < int(n_); ++y)
      for (int x = 0; x < int(n_); ++x, ++i) {
        const std::int64_t* a = &acc_[std::size_t(stride_) * slot(x, y, z) + std::size_t(6 * set)];
        format::Cell& c = cells[i];
        for (int k = 0; k < 3; ++k) c.rgb[k] = float(fromFixed(a[k]));
        const glm::u16vec2 e =
            encodeOctahedral(glm::vec3(float(fromFixed(a[3])), float(fromFixed(a[4])), float(fromFixed(a[5]))));
        c.dir[0] = e.x;
        c.dir[1] = e.y;
      }
  return true;
}

}  // namespace caustica
