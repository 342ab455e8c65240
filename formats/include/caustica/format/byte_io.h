#pragma once
// Little-endian encoding of the asset's fixed-layout records (header, light samples, TOC).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "caustica/format/asset.h"

namespace caustica::format {

struct TocEntry {
  std::uint32_t tag = 0;
  std::uint32_t index = 0;
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
};
inline constexpr std::size_t kPreambleBytes = 32;
inline constexpr std::size_t kTocEntryBytes = 32;

void encodeHeader(const AssetHeader& h, std::vector<std::uint8_t>& out);
void encodeLightSample(const LightSample& s, std::vector<std::uint8_t>& out);
void encodeTocEntry(const TocEntry& e, std::vector<std::uint8_t>& out);
void encodePreamble(std::uint64_t toc_offset, std::uint32_t toc_count, std::uint32_t toc_crc,
                    std::vector<std::uint8_t>& out);

// Decoders read exactly the record's size from `p`; the caller checks bounds first.
[[nodiscard]] AssetHeader decodeHeader(const std::uint8_t* p) noexcept;
[[nodiscard]] LightSample decodeLightSample(const std::uint8_t* p) noexcept;
[[nodiscard]] TocEntry decodeTocEntry(const std::uint8_t* p) noexcept;

[[nodiscard]] std::uint32_t loadU32(const std::uint8_t* p) noexcept;
[[nodiscard]] std::uint64_t loadU64(const std::uint8_t* p) noexcept;
[[nodiscard]] float loadF32(const std::uint8_t* p) noexcept;

}  // namespace caustica::format
