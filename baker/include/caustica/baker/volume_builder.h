#pragma once
// Where the photons of one light sample are stored: one VolumeBuilder per volume type, each in a
// file of its own (grid_deposit.cpp, shell_deposit.cpp, vdb_deposit.cpp). A new representation is
// one new file and one line in makeVolumeBuilder().
//
// The baker gives every thread a builder of its own (emptyCopy()), hands each post-event photon
// segment to segment(), merges the threads' builders with add() and asks the total for the
// sample's payload. Sums are 64-bit fixed point (fixed_point.h): integer addition in any order
// gives the same bits, so assets do not depend on the thread count.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/baker/light_path_medium.h"
#include "caustica/baker/scene.h"
#include "caustica/format/asset.h"

namespace caustica {

// What a payload holds (printed in the bake summary).
struct VolumeStats {
  std::uint64_t cell_updates = 0;
  std::array<std::uint64_t, 4> bricks{0, 0, 0, 0};  // vdb: bricks stored, by level (voxel, 2, 4, 8 voxels)
  std::uint64_t active_voxels = 0;               // vdb: finest voxels at or above the prune threshold
  VolumeStats& operator+=(const VolumeStats& o) {
    cell_updates += o.cell_updates, active_voxels += o.active_voxels;
    for (std::size_t l = 0; l < bricks.size(); ++l) bricks[l] += o.bricks[l];
    return *this;
  }
};

// The bake's frame: the caster's bounding sphere (O, r_b) and the photons of one light sample,
// each carrying Phi/E0 = pi r_b^2 / photons.
struct VolumeFrame {
  glm::vec3 centre{0.0f};
  float bound_radius = 1.0f;
  std::uint64_t photons = 1;
};

class VolumeBuilder {
 public:
  virtual ~VolumeBuilder() = default;
  // A builder of the same volume with nothing deposited (one per thread).
  [[nodiscard]] virtual std::unique_ptr<VolumeBuilder> emptyCopy() const = 0;
  virtual void clear() = 0;
  // One straight segment of caustic light: unit `dir`, `length` (+inf: to infinity), per-channel
  // photon weight; `medium` (may be null) the light's transmittance along it, which the fluence
  // channel carries (light_path_medium.h; g, a surface's irradiance, does not).
  virtual void segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight,
                       const SegmentMedium* medium = nullptr) = 0;
  // Adds the sums of a builder of the same volume.
  virtual void add(const VolumeBuilder& other) = 0;
  // Whether its memory grows with the cells the photons cross (a vdb tree), rather than being
  // its whole lattice from the start: the baker then merges the threads' builders often.
  [[nodiscard]] virtual bool sparse() const { return false; }
  // The light sample's payload in the header's encoding (formats/SPEC.md).
  virtual void payload(std::vector<std::uint8_t>& out, VolumeStats& stats) const = 0;
  // Dense volumes: the float cells in the asset's order (tests and tools read them); false for
  // a sparse volume, which has none.
  [[nodiscard]] virtual bool cells(std::vector<format::Cell>& out) const {
    (void)out;
    return false;
  }
  [[nodiscard]] std::uint64_t cellUpdates() const noexcept { return updates_; }

 protected:
  std::uint64_t updates_ = 0;
};

// A dense volume (grid, shells): its payload is its float cells in the header's encoding.
class DenseVolumeBuilder : public VolumeBuilder {
 public:
  explicit DenseVolumeBuilder(format::Encoding encoding) : encoding_(encoding) {}
  void payload(std::vector<std::uint8_t>& out, VolumeStats& stats) const final;

 protected:
  format::Encoding encoding_;
};

// The builder of `desc` in `frame`; fills the header's volume fields (type, encoding, volume
// radius, resolution, shells, levels) and `shell_radii`. Throws Error for a volume the format
// cannot hold.
[[nodiscard]] std::unique_ptr<VolumeBuilder> makeVolumeBuilder(const VolumeDesc& desc, const VolumeFrame& frame,
                                                               format::AssetHeader& header, std::vector<float>& shell_radii);

// The three of them (grid_deposit.cpp, shell_deposit.cpp, vdb_deposit.cpp), each the same contract.
[[nodiscard]] std::unique_ptr<VolumeBuilder> makeGridBuilder(const VolumeDesc& desc, const VolumeFrame& frame,
                                                             format::AssetHeader& header);
[[nodiscard]] std::unique_ptr<VolumeBuilder> makeShellBuilder(const VolumeDesc& desc, const VolumeFrame& frame,
                                                              format::AssetHeader& header, std::vector<float>& shell_radii);
[[nodiscard]] std::unique_ptr<VolumeBuilder> makeVdbBuilder(const VolumeDesc& desc, const VolumeFrame& frame,
                                                            format::AssetHeader& header);

}  // namespace caustica
