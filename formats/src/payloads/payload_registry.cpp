// The one place the format maps a volume kind to its codec (payload_codec.h). A new kind: its
// codec file and one line here.
#include "payload_codec.h"

namespace caustica::format::detail {

const PayloadCodec& gridPayloadCodec() noexcept;
const PayloadCodec& shellPayloadCodec() noexcept;
const PayloadCodec& sparsePayloadCodec() noexcept;
const PayloadCodec& wavefrontPayloadCodec() noexcept;

const PayloadCodec* payloadCodec(VolumeType type) noexcept {
  switch (type) {
    case VolumeType::Grid: return &gridPayloadCodec();
    case VolumeType::Shells: return &shellPayloadCodec();
    case VolumeType::Sparse: return &sparsePayloadCodec();
    case VolumeType::Wavefront: return &wavefrontPayloadCodec();
  }
  return nullptr;
}

}  // namespace caustica::format::detail

namespace caustica::format {

const char* volumeTypeName(VolumeType type) noexcept {
  const detail::PayloadCodec* codec = detail::payloadCodec(type);
  return codec != nullptr ? codec->name() : "unknown";
}

bool volumeCarriesFluence(VolumeType type) noexcept {
  const detail::PayloadCodec* codec = detail::payloadCodec(type);
  return codec != nullptr && codec->carriesFluence();
}

bool volumeHoldsBeams(VolumeType type) noexcept {
  const detail::PayloadCodec* codec = detail::payloadCodec(type);
  return codec != nullptr && codec->holdsBeams();
}

std::vector<PayloadFact> describePayloads(const AssetView& view) {
  std::vector<PayloadFact> facts;
  if (const detail::PayloadCodec* codec = detail::payloadCodec(view.header().volume_type)) codec->describe(view, facts);
  return facts;
}

}  // namespace caustica::format
