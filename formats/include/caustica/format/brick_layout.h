#pragma once
// The cooked sparse layout of a `vdb` volume's payload (SPEC.md, "Sparse payload"): pointer-free
// 8^3 bricks at up to three voxel sizes and a dense index of brick slots, readable in place on
// the CPU (runtime/include/caustica/brick_volume.h) and from a GPU buffer by
// runtime/shaders/caustica_bricks.glsl, which mirrors these constants (a test keeps them equal).
// Standard library only.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/byte_io.h"

namespace caustica::format {

inline constexpr std::uint32_t kBrickLog2 = 3;                 // bricks are 8 cells a side
inline constexpr std::uint32_t kBrickEdge = 1u << kBrickLog2;  // 8
inline constexpr std::uint32_t kBrickCells = kBrickEdge * kBrickEdge * kBrickEdge;  // 512
inline constexpr std::uint32_t kMaxLodLevels = 4;              // voxel, 2, 4, 8 voxels
inline constexpr std::uint32_t kEmptySlot = 0xFFFFFFFFu;       // index entry: no light here
inline constexpr std::uint32_t kSlotBrickBits = 28;            // entry: brick id in bits 0..27,
inline constexpr std::uint32_t kSlotBrickMask = (1u << kSlotBrickBits) - 1u;  // level in bits 28..29
inline constexpr std::size_t kBrickPayloadHeaderBytes = 16;   // u32 slots_per_axis, brick_count, 2 x 0

// Fine cells per axis must be a multiple of this so that the coarsest bricks tile the volume.
[[nodiscard]] constexpr std::uint32_t brickAlignment(std::uint32_t lod_levels) noexcept {
  return kBrickEdge << (lod_levels > 0 ? lod_levels - 1 : 0);
}

[[nodiscard]] constexpr std::uint32_t slotEntry(std::uint32_t brick, std::uint32_t level) noexcept {
  return brick | (level << kSlotBrickBits);
}

// Byte offset of the first brick: after the 16-byte header and the index, rounded up to 16 so
// that float bricks can be used in place.
[[nodiscard]] constexpr std::size_t brickDataOffset(std::uint32_t slots_per_axis) noexcept {
  const std::size_t end = kBrickPayloadHeaderBytes + 4ull * slots_per_axis * slots_per_axis * slots_per_axis;
  return (end + 15) / 16 * 16;
}

// A validated view of one sparse payload. Slot (bx, by, bz) of the index covers the fine cells
// [8 b, 8 b + 8) per axis; a level-l brick covers 2^l slots per axis and all of them name it.
struct BrickPayload {
  std::uint32_t slots_per_axis = 0;  // fine cells per axis / 8
  std::uint32_t brick_count = 0;
  const std::uint8_t* index = nullptr;   // slots_per_axis^3 little-endian u32, x fastest
  const std::uint8_t* bricks = nullptr;  // brick_count * 512 cells in the header's encoding
  const std::uint8_t* fluence = nullptr; // kChannelFluence: the same bricks' fluence cells; else null
  Encoding encoding = Encoding::Float32RgbOct16;
  [[nodiscard]] std::uint32_t slot(std::uint32_t bx, std::uint32_t by, std::uint32_t bz) const noexcept {
    return loadU32(index + 4ull * ((std::size_t(bz) * slots_per_axis + by) * slots_per_axis + bx));
  }
};

// Checks a sparse payload of `size` bytes against its header (sizes, brick ids, levels) and
// fills `out`; never reads outside [data, data + size).
[[nodiscard]] Status parseBrickPayload(const std::uint8_t* data, std::uint64_t size, const AssetHeader& header,
                                       BrickPayload& out);

// Serialises a payload: `index` holds slots_per_axis^3 entries, `cells` cell_sets * brick_count *
// 512 cells (brick-local order x fastest; with the fluence channel every brick's g cells, then
// every brick's fluence cells).
void encodeBrickPayload(std::uint32_t slots_per_axis, const std::vector<std::uint32_t>& index,
                        const std::vector<Cell>& cells, Encoding encoding, std::vector<std::uint8_t>& out,
                        std::uint32_t cell_sets = 1);

}  // namespace caustica::format
