#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), the checksum of every asset section.
#include <cstddef>
#include <cstdint>

namespace caustica::format {

// Continues a CRC over `size` bytes; start with crc = 0.
[[nodiscard]] std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0) noexcept;

}  // namespace caustica::format
