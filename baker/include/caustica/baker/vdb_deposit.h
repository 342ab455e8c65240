#pragma once
// Sparse grid volume (scene type "vdb"): the grid's track-length estimator accumulated into
// OpenVDB trees, so that memory follows the light rather than the cube, then cooked into the
// runtime's flat brick layout (formats/brick_layout.h). OpenVDB stays in src/vdb_deposit.cpp.
//
// Cooking, per light sample (SPEC.md "Sparse payload" states the result):
//  1. g per voxel from the fixed-point sums; voxels whose luminance is below `prune` are
//     made inactive and OpenVDB prunes the leaves left without active voxels.
//  2. Multiresolution: the volume is cut into tiles of 2^(levels-1) leaves a side (levels 1..4).
//     A block of 2^l leaves a side (level l, voxel 2^l h) is stored as one 8^3 brick of box
//     averages when the detail it drops is small: trilinear interpolation of that brick at the
//     centres of the block's level l-1 cells (the fine voxels for l = 1) reproduces their box
//     averages within `coarsen` in relative L1 of luminance, plus a quarter of what photon noise
//     explains (vdb_deposit.cpp kStratifiedNoiseShare), plus the prune threshold per fine voxel:
//       sum |g_(l-1) - g_l| <= coarsen * sum g_fine + 1/4 sum sqrt(2/pi) sqrt(g_(l-1) photon_g) / 2^(l-1)
//                              + prune * (fine voxels of the block),
//     each sum's term counted for the fine voxels it holds, photon_g = Phi/E0 / h^2 what one photon
//     adds to a voxel it crosses. (Detail below `prune` per voxel is what pruning discards anyway;
//     in dim light the pruned voxels' own edges are such detail: on the glass ball at radius 3 a
//     sheet of grazing rays beside it, 0.02 % of the light, kept 3541 fine slots without this.)
//     Otherwise its eight sub-blocks are tried at level l-1, down to the
//     leaves themselves. So the bricks refine where the light concentrates (a caustic sharper than
//     the brick's cells keeps its detail at every level) and coarsen where it is smooth, and a
//     dim, noisy region no longer keeps its finest voxels for the noise's sake. Box averages keep
//     every block's energy; coarsen = 0 keeps the finest voxels everywhere. Near a focus: a fine
//     voxel of 0.0125 r_b with four levels holds the glass ball's plane 1.3 behind (fold ring of
//     radius 0.038) to 0.75 % in 1.3 MB over radius 1.5 (tests/test_sparse.cpp), 3.3 MB over 3.
//  3. Bricks in tile order (z, y, x), then depth first, encoded as the header says.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/grid_walk.h"
#include "caustica/baker/volume_builder.h"
#include "caustica/format/asset.h"

namespace caustica {

struct SparseCookSettings {
  float prune = 1e-3f;      // E/E0 below which a voxel is pruned
  float coarsen = 0.05f;    // relative L1 error allowed for a coarser level
  std::uint32_t levels = 3; // voxel sizes h * {1, 2, 4, 8}[0, levels)
  format::Encoding encoding = format::Encoding::HalfRgbOct16;
  bool fluence = false;     // the fluence channel (format/asset.h kChannelFluence)
};

class VdbDeposit final : public VolumeBuilder {
 public:
  // An n^3 lattice of voxels of size h with corner lo around the caster centre; n is a multiple
  // of 8 * 2^(levels-1). `flux_per_photon` = Phi/E0.
  VdbDeposit(const glm::vec3& lo, float h, std::uint32_t n, const glm::vec3& centre, double flux_per_photon,
             const SparseCookSettings& cook);
  VdbDeposit(const VdbDeposit&) = delete;
  VdbDeposit& operator=(const VdbDeposit&) = delete;
  ~VdbDeposit() override;

  [[nodiscard]] std::unique_ptr<VolumeBuilder> emptyCopy() const override;
  void segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight,
               const SegmentMedium* medium = nullptr) override;
  void clear() override;
  void add(const VolumeBuilder& other) override;  // integer sums: any order gives the same bits
  [[nodiscard]] bool sparse() const override { return true; }
  // The payload bytes of brick_layout.h for this accumulation, cooked as above.
  void payload(std::vector<std::uint8_t>& out, VolumeStats& stats) const override;

 private:
  struct Trees;
  std::unique_ptr<Trees> trees_;
  GridLattice lattice_;
  double flux_per_photon_;
  double deposit_scale_;
  SparseCookSettings cook_;
};

}  // namespace caustica
