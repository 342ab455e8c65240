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

}  // namespace caustica
