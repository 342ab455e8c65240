#include "caustica/format/brick_layout.h"

#include "caustica/format/byte_io.h"
#include "caustica/format/cell_encoding.h"

namespace caustica::format {

Status parseBrickPayload(const std::uint8_t* data, std::uint64_t size, const AssetHeader& h, BrickPayload& out) {
  out = BrickPayload{};
  auto corrupted = [](const char* what) { return Status{ErrorCode::Corrupted, std::string("corrupted: sparse payload ") + what}; };
  if (size < kBrickPayloadHeaderBytes) return corrupted("shorter than its header");
  const std::uint32_t slots = loadU32(data), bricks = loadU32(data + 4);
  if (loadU32(data + 8) != 0 || loadU32(data + 12) != 0) return corrupted("reserved words are not zero");
  if (h.lod_levels < 1 || h.lod_levels > kMaxLodLevels || h.grid_resolution % brickAlignment(h.lod_levels) != 0 ||
      slots != h.grid_resolution / kBrickEdge)
    return corrupted("index size does not match the header");
  const std::uint64_t slot_count = std::uint64_t(slots) * slots * slots;
  if (bricks > slot_count) return corrupted("has more bricks than slots");
  const std::uint64_t set_bytes = std::uint64_t(bricks) * kBrickCells * cellBytes(h.encoding);
  const std::uint64_t expected = brickDataOffset(slots) + set_bytes * cellSets(h);
  if (size != expected) return corrupted("size");
  for (std::uint64_t i = 0; i < slot_count; ++i) {
    const std::uint32_t e = loadU32(data + kBrickPayloadHeaderBytes + 4 * i);
    if (e == kEmptySlot) continue;
    if ((e & kSlotBrickMask) >= bricks || (e >> kSlotBrickBits) >= h.lod_levels) return corrupted("index entry");
  }
  out.slots_per_axis = slots;
  out.brick_count = bricks;
  out.index = data + kBrickPayloadHeaderBytes;
  out.bricks = data + brickDataOffset(slots);
  out.fluence = cellSets(h) > 1 ? out.bricks + set_bytes : nullptr;
  out.encoding = h.encoding;
  return Status::success();
}

void encodeBrickPayload(std::uint32_t slots_per_axis, const std::vector<std::uint32_t>& index,
                        const std::vector<Cell>& cells, Encoding encoding, std::vector<std::uint8_t>& out,
                        std::uint32_t cell_sets) {
  out.assign(brickDataOffset(slots_per_axis), 0);
  storeU32(&out[0], slots_per_axis);
  storeU32(&out[4], std::uint32_t(cells.size() / (kBrickCells * cell_sets)));
  for (std::size_t i = 0; i < index.size(); ++i) storeU32(&out[kBrickPayloadHeaderBytes + 4 * i], index[i]);
  std::vector<std::uint8_t> encoded;
  encodeCells(encoding, cells.data(), cells.size(), encoded);
  out.insert(out.end(), encoded.begin(), encoded.end());
}

}  // namespace caustica::format
