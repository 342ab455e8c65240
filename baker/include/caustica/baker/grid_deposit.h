#pragma once
// Grid volume: track-length estimator (docs/DESIGN.md "Grid cells"),
//   g_c += (Phi/E0) * l_c * max(0, -omega . n_c) / V_c,   n_c = normalize(O - centre_c),
// with l_c the length of the segment inside cell c, walked by grid_walk.h; with the fluence channel
// (format/asset.h kChannelFluence) also F_c += (Phi/E0) * l_c / V_c for light in any direction.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/grid_walk.h"
#include "caustica/baker/volume_builder.h"
#include "caustica/format/asset.h"

namespace caustica {

class GridDeposit final : public DenseVolumeBuilder {
 public:
  // Cube of half-width `half_width` around `centre`, n^3 cells; `flux_per_photon` = Phi/E0.
  GridDeposit(const glm::vec3& centre, float half_width, std::uint32_t n, double flux_per_photon, format::Encoding encoding,
              bool fluence = false);

  [[nodiscard]] std::unique_ptr<VolumeBuilder> emptyCopy() const override;
  void segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight,
               const SegmentMedium* medium = nullptr) override;
  void clear() override;
  void add(const VolumeBuilder& other) override;
  // g per cell and the mean propagation direction, in the asset's cell order (x fastest); with the
  // fluence channel the fluence cells follow.
  bool cells(std::vector<format::Cell>& out) const override;

 private:
  GridLattice lattice_;
  std::uint32_t n_;
  float half_width_;
  double flux_per_photon_;
  double deposit_scale_;  // (Phi/E0) / V_c
  static constexpr int kBrick = 4;
  [[nodiscard]] std::size_t slot(int x, int y, int z) const noexcept;
  bool fluence_;
  int stride_;                     // sums per cell: 6, or 12 with the fluence channel
  std::uint32_t bricks_;           // bricks per axis
  std::vector<std::int64_t> acc_;  // per cell, brick-major: r, g, b, the direction sum x, y, z (then
                                   //   the same six for the fluence)
};

}  // namespace caustica
