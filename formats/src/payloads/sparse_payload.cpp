// The sparse (vdb) kind in the format: a light sample's occupied bricks and their levels of
// detail (brick_layout.h), 16-byte aligned.
#include <string>

#include "caustica/format/brick_layout.h"
#include "caustica/format/cell_encoding.h"
#include "payload_codec.h"

namespace caustica::format::detail {
namespace {

class SparsePayloadCodec final : public PayloadCodec {
 public:
  [[nodiscard]] const char* name() const noexcept override { return "vdb"; }
  [[nodiscard]] Status checkHeader(const AssetHeader& h) const override {
    if (h.lod_levels > kMaxLodLevels || h.grid_resolution < kBrickEdge || h.grid_resolution > kMaxSparseResolution ||
        h.grid_resolution % brickAlignment(h.lod_levels) != 0)
      return payloadError(ErrorCode::Corrupted, "sparse resolution or levels of detail out of range");
    return Status::success();
  }
  [[nodiscard]] bool hasLevelsOfDetail() const noexcept override { return true; }
  void prepareView(AssetView& out, std::size_t samples) const override { bricksOf(out).assign(samples, BrickPayload{}); }
  [[nodiscard]] Status readPayload(const std::uint8_t* data, std::uint64_t size, std::uint64_t offset, std::size_t index,
                                   std::uint32_t, bool, AssetView& out) const override {
    if (offset % 16 != 0) return payloadError(ErrorCode::Corrupted, "corrupted: sparse payload alignment");
    return parseBrickPayload(data, size, out.header(), bricksOf(out)[index]);
  }
  [[nodiscard]] Status checkEncoded(const std::uint8_t* bytes, std::uint64_t size, const AssetHeader& h) const override {
    BrickPayload bricks;
    if (Status s = parseBrickPayload(bytes, size, h, bricks); !s.ok()) return payloadError(ErrorCode::InvalidArgument, s.message);
    return checkFiniteCells(h.encoding, bricks.bricks, std::uint64_t(bricks.brick_count) * kBrickCells * cellSets(h));
  }
  // The finest voxel, and the bricks of each level over all samples.
  void describe(const AssetView& view, std::vector<PayloadFact>& out) const override {
    const AssetHeader& h = view.header();
    out.push_back(fact("grid_resolution", h.grid_resolution));
    out.push_back(fact("voxel", double(2.0f * h.volume_radius / float(h.grid_resolution)), PayloadFact::Type::Float));
    out.push_back(fact("lod_levels", h.lod_levels));
    std::uint64_t slots_by_level[kMaxLodLevels] = {};
    for (std::size_t i = 0; i < view.sampleCount(); ++i) {
      const BrickPayload& b = view.bricks(i);
      const std::uint32_t n = b.slots_per_axis;
      for (std::uint64_t k = 0; k < std::uint64_t(n) * n * n; ++k) {
        const std::uint32_t e = b.slot(std::uint32_t(k % n), std::uint32_t(k / n % n), std::uint32_t(k / n / n));
        if (e != kEmptySlot) ++slots_by_level[e >> kSlotBrickBits];  // slots; a level-l brick has 8^l
      }
    }
    std::vector<double> bricks;
    for (std::uint32_t l = 0; l < h.lod_levels; ++l) bricks.push_back(double(slots_by_level[l] >> (3 * l)));
    out.push_back(factList("bricks_by_level", std::move(bricks), PayloadFact::Type::Integer));
  }
};

}  // namespace

const PayloadCodec& sparsePayloadCodec() noexcept {
  static const SparsePayloadCodec codec;
  return codec;
}

}  // namespace caustica::format::detail
