#include "dense_payload.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "caustica/format/cell_encoding.h"

namespace caustica::format::detail {

Status DensePayloadCodec::readPayload(const std::uint8_t*, std::uint64_t size, std::uint64_t offset, std::size_t index,
                                      std::uint32_t, bool, AssetView& out) const {
  const AssetHeader& h = out.header();
  const std::uint64_t cell_bytes = payloadCellBytes(h) * cellSets(h), cells = cellsPerSample(h);
  if (cells > std::numeric_limits<std::uint64_t>::max() / cell_bytes || size != cells * cell_bytes || offset % alignof(Cell) != 0)
    return payloadError(ErrorCode::Corrupted, "corrupted: payload " + std::to_string(index) + " size");
  return Status::success();
}

Status DensePayloadCodec::checkEncoded(const std::uint8_t* bytes, std::uint64_t size, const AssetHeader& h) const {
  const std::uint64_t count = cellsPerSample(h) * cellSets(h);
  if (size != count * payloadCellBytes(h)) return payloadError(ErrorCode::InvalidArgument, "bad payload size");
  if (h.encoding == Encoding::HarmonicHalf) {  // coefficients: any finite half, negative ones too
    for (std::uint64_t i = 0; i < size / 2; ++i) {
      std::uint16_t v;
      std::memcpy(&v, bytes + 2 * i, 2);
      if ((v & 0x7C00u) == 0x7C00u) return payloadError(ErrorCode::InvalidArgument, "holds a non-finite value");
    }
    return Status::success();
  }
  return checkFiniteCells(h.encoding, bytes, count);
}

Status checkFiniteCells(Encoding encoding, const std::uint8_t* bytes, std::uint64_t count) {
  for (std::uint64_t i = 0; i < count; ++i)
    for (float v : decodeCell(encoding, bytes, i).rgb)
      if (!std::isfinite(v)) return payloadError(ErrorCode::InvalidArgument, "holds a non-finite value");
  return Status::success();
}

}  // namespace caustica::format::detail
