#pragma once
// What the runtime's own C API needs of a CausticAsset beyond its public interface: its
// representation (volumes/sample_volume.h). Internal: not installed.
#include "caustica/runtime.h"
#include "volumes/sample_volume.h"

namespace caustica {

struct CausticAssetAccess {
  // The open asset's volume; null when nothing is open.
  [[nodiscard]] static const SampleVolume* volume(const CausticAsset& asset) noexcept;
  [[nodiscard]] static const format::AssetView& view(const CausticAsset& asset) noexcept { return asset.view(); }
  // Whether light sample s passes its checks (verified on first use, as every lookup does).
  [[nodiscard]] static bool sampleGood(const CausticAsset& asset, std::uint32_t s) noexcept;
  // Wavefront sample s as the lookups read it (a compact one decoded), or null if it fails its checks.
  [[nodiscard]] static const format::WavefrontPayload* wavefront(const CausticAsset& asset, std::uint32_t s) noexcept;
  // Sample s's payload as a shader reads it (a compact one's decoded form), after its checks.
  [[nodiscard]] static bool payload(const CausticAsset& asset, std::uint32_t s, const std::uint8_t*& data, std::uint64_t& size) noexcept;
};

}  // namespace caustica
