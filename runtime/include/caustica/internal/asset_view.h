#pragma once
// The whole validated asset behind a CausticAsset (format::AssetView: light samples, payloads,
// shell radii, light domain, mesh report): what the tools, the baker's adaptive rounds and the
// tests read. Not part of the installed API (runtime/CMakeLists.txt installs the public headers
// only); an engine has CausticAsset::header() and sampleCount().
#include "caustica/format/asset_reader.h"
#include "caustica/runtime.h"

namespace caustica {

// An empty view (no samples) when nothing is open.
[[nodiscard]] const format::AssetView& assetView(const CausticAsset& asset) noexcept;

// The stored field of an open asset as voxels (caustica export, `bench lookup`'s dense
// baseline), whatever its kind: whether it has one (beams have none), the voxels per axis of its
// own cube lattice (0: none, the caller chooses), and light sample s's value and unit
// luminance-weighted direction at voxel (i, j, k) of `n` per axis over the volume's cube.
[[nodiscard]] bool storesField(const CausticAsset& asset) noexcept;
[[nodiscard]] int fieldResolution(const CausticAsset& asset) noexcept;
// Whether lookupBatch has a fast path of the asset's kind (with CausticAsset::lookupBatchIsSimd,
// whether it is the SIMD one).
[[nodiscard]] bool hasBatchPath(const CausticAsset& asset) noexcept;
void fieldVoxel(const CausticAsset& asset, std::uint32_t s, int n, int i, int j, int k, glm::vec3& rgb, glm::vec3& dir) noexcept;

}  // namespace caustica
