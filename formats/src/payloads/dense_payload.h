#pragma once
// The dense kinds' payload (grid and shells): cellsPerSample() cells of the header's encoding per
// cell set (g, and fluence with the channel), nothing else.
#include "payload_codec.h"

namespace caustica::format::detail {

class DensePayloadCodec : public PayloadCodec {
 public:
  [[nodiscard]] Status readPayload(const std::uint8_t* data, std::uint64_t size, std::uint64_t offset, std::size_t index,
                                   std::uint32_t version, bool deep, AssetView& out) const override;
  [[nodiscard]] bool writesCells() const noexcept override { return true; }
  [[nodiscard]] Status checkEncoded(const std::uint8_t* bytes, std::uint64_t size, const AssetHeader& h) const override;
};

}  // namespace caustica::format::detail
