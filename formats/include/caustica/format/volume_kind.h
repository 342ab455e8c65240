#pragma once
// What the format tells its users of a volume kind without their testing the kind: its name, its
// rules, and the facts of its payloads that `caustica info` prints. Each kind's codec
// (formats/src/payloads/) answers; the one registry there picks it.
#include <string>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/asset_reader.h"

namespace caustica::format {

// "grid", "shells", "vdb" or "wavefront" (the scene files' names); "unknown" for any other value.
[[nodiscard]] const char* volumeTypeName(VolumeType type) noexcept;
// Whether assets of the kind may hold a fluence channel (false for wavefront assets, whose beams
// are the light), and whether their light samples are beams rather than cells.
[[nodiscard]] bool volumeCarriesFluence(VolumeType type) noexcept;
[[nodiscard]] bool volumeHoldsBeams(VolumeType type) noexcept;

// One fact of an asset's payloads: a key and its number (or list of numbers), an integer, a real
// (Float: a float field of the asset, to be printed at float precision) or a truth value.
struct PayloadFact {
  enum class Type { Integer, Real, Float, Boolean };
  std::string key;
  std::vector<double> values;
  Type type = Type::Real;
  bool list = false;
};
// The kind's own fields of the header and what its payloads hold (a grid's resolution, a vdb's
// bricks by level, a wavefront's rays, ghosts and tree nodes a sample, shells' radii), in the
// order `caustica info` prints them. May throw std::bad_alloc.
[[nodiscard]] std::vector<PayloadFact> describePayloads(const AssetView& view);

}  // namespace caustica::format
