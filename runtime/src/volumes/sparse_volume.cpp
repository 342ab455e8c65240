// The sparse volume (volume type sparse, the `vdb` bake): the grid's lattice stored as 8^3 bricks
// at up to four voxel sizes (brick_volume.h reads them), with the grid's receiver-normal factor.
#include "caustica/brick_volume.h"
#include "volumes/lattice.h"
#include "volumes/sample_volume.h"

namespace caustica {
namespace {

class SparseVolume final : public BlendOfSamples<SparseVolume> {
 public:
  explicit SparseVolume(const format::AssetView& view) : view_(view), lattice_(view.header()) {}

  void volumeFromRelative(glm::mat3& M, glm::vec3& b) const noexcept override { lattice_.cellsFromRelative(M, b); }

  [[nodiscard]] glm::vec3 value(std::uint32_t s, const glm::vec3& v, const glm::vec3& n_s, const LookupOptions& o,
                                const float* angle) const noexcept {
    (void)angle;
    const glm::vec3 rel = lattice_.relative(v);
    if (o.normal == NormalMode::Cosine && !(glm::dot(n_s, rel) < 0.0f)) return glm::vec3(0.0f);  // faces away: no fetch
    const BrickValue b = sampleBricks(view_.bricks(s), v);
    return b.rgb * normalFactor(rel, n_s, b.dir, o);
  }

  [[nodiscard]] glm::vec3 sampleValue(std::uint32_t s, const glm::vec3& p_object, const glm::vec3& n_object,
                                      const LookupOptions& options) const noexcept override {
    return value(s, lattice_.cellsOfObjectPoint(p_object), n_object, options, nullptr);
  }

  [[nodiscard]] glm::vec3 fluence(std::uint32_t s, const glm::vec3& v, glm::vec3& dir) const noexcept override {
    format::BrickPayload b = view_.bricks(s);
    b.bricks = b.fluence;  // the same bricks, their fluence cells
    const BrickValue value = sampleBricks(b, v);
    dir = value.dir;
    return value.rgb;
  }
  [[nodiscard]] float cellLength(float r) const noexcept override {
    (void)r;
    return lattice_.cell;
  }
  [[nodiscard]] float reach() const noexcept override { return Lattice::reach(view_.header()); }
  [[nodiscard]] GpuLattice gpuLattice() const noexcept override { return Lattice::gpu(view_.header()); }
  // The finest voxels: a cell's own value, or the trilinear value of a coarser brick there.
  [[nodiscard]] int fieldResolution() const noexcept override { return lattice_.n; }
  void fieldVoxel(std::uint32_t s, int i, int j, int k, const glm::vec3&, glm::vec3& rgb, glm::vec3& dir) const noexcept override {
    const BrickValue b = sampleBricks(view_.bricks(s), glm::vec3(float(i), float(j), float(k)));
    rgb = b.rgb;
    dir = glm::length(b.dir) > 0.0f ? glm::normalize(b.dir) : glm::vec3(0.0f, 0.0f, 1.0f);
  }

 private:
  const format::AssetView& view_;
  Lattice lattice_;
};

}  // namespace

std::unique_ptr<SampleVolume> makeSparseVolume(const format::AssetView& view) { return std::make_unique<SparseVolume>(view); }

}  // namespace caustica
