#pragma once
// Little-endian encoding of the asset's fixed-layout records (header, light samples, TOC, mesh).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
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

// Little-endian scalars: appended to a byte vector, stored at a place, loaded from one. The
// only byte packing of the format; every record below is built from these.
void putU32(std::vector<std::uint8_t>& out, std::uint32_t v);
void putU64(std::vector<std::uint8_t>& out, std::uint64_t v);
void putF32(std::vector<std::uint8_t>& out, float v);
void storeU32(std::uint8_t* p, std::uint32_t v) noexcept;
void storeU16(std::uint8_t* p, std::uint16_t v) noexcept;
void storeF32(std::uint8_t* p, float v) noexcept;

void encodeHeader(const AssetHeader& h, std::vector<std::uint8_t>& out);
void encodeMeshRecord(const MeshRecord& m, std::vector<std::uint8_t>& out);
void encodeLightSample(const LightSample& s, std::vector<std::uint8_t>& out);
void encodeTocEntry(const TocEntry& e, std::vector<std::uint8_t>& out);
void encodePreamble(std::uint64_t toc_offset, std::uint32_t toc_count, std::uint32_t toc_crc,
                    std::vector<std::uint8_t>& out);

// Decoders read exactly the record's size from `p`; the caller checks bounds first.
// `v5`: the 144-byte header of format v5 (channels); else the 128 bytes of v1 to v4.
[[nodiscard]] AssetHeader decodeHeader(const std::uint8_t* p, bool v5 = true) noexcept;
[[nodiscard]] LightSample decodeLightSample(const std::uint8_t* p) noexcept;
[[nodiscard]] TocEntry decodeTocEntry(const std::uint8_t* p) noexcept;
[[nodiscard]] MeshRecord decodeMeshRecord(const std::uint8_t* p) noexcept;

[[nodiscard]] inline std::uint32_t loadU32(const std::uint8_t* p) noexcept {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
[[nodiscard]] inline std::uint64_t loadU64(const std::uint8_t* p) noexcept {
  return std::uint64_t(loadU32(p)) | std::uint64_t(loadU32(p + 4)) << 32;
}
[[nodiscard]] inline float loadF32(const std::uint8_t* p) noexcept {
  const std::uint32_t v = loadU32(p);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

}  // namespace caustica::format
