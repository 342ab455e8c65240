// The grid kind in the format: n^3 cells a light sample ([003] §4.1's cube around the caster).
#include "dense_payload.h"

#include <string>

namespace caustica::format::detail {
namespace {

class GridPayloadCodec final : public DensePayloadCodec {
 public:
  [[nodiscard]] const char* name() const noexcept override { return "grid"; }
  [[nodiscard]] Status checkHeader(const AssetHeader& h) const override {
    if (h.grid_resolution < 1 || h.grid_resolution > kMaxGridResolution)
      return payloadError(ErrorCode::Corrupted, "grid resolution out of range [1, " + std::to_string(kMaxGridResolution) + "]");
    return Status::success();
  }
  [[nodiscard]] std::uint64_t cellsPerSample(const AssetHeader& h) const noexcept override {
    const std::uint64_t n = h.grid_resolution;
    return n * n * n;
  }
  void describe(const AssetView& view, std::vector<PayloadFact>& out) const override {
    out.push_back(fact("grid_resolution", view.header().grid_resolution));
  }
};

}  // namespace

const PayloadCodec& gridPayloadCodec() noexcept {
  static const GridPayloadCodec codec;
  return codec;
}

}  // namespace caustica::format::detail
