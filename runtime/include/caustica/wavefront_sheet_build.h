#pragma once
// One sheet of a wavefront light sample made from its rays (format/wavefront_layout.h): the ray
// records and block tables, the ghosts that the rays' exit maps extrapolate to, and the bounding
// tree. The baker calls it on the rays it traced (float and half encodings) or on the rays as a
// compact payload will decode (encoding 4), and the runtime on a compact payload's decoded rays
// (wavefront_compact.h): one builder, so a compact sample decodes to exactly what was baked.
// Standard library and GLM only.
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/format/wavefront_layout.h"
#include "caustica/wavefront_rays.h"

namespace caustica {

// One ray of the grid as floats, relative to O.
struct WaveGridRay {
  glm::vec3 x{0.0f};  // exit point - O
  glm::vec3 w{0.0f};  // unit direction
  glm::vec3 T{0.0f};  // transmittance per channel
  std::uint32_t signature = 0;  // 1-based index into the sheet's signatures; 0: no ray stored
};

// A sheet's M x M rays (index j M + i), its path signatures, and with derivatives each ray's.
struct WaveGrid {
  std::uint32_t m = 0;
  std::vector<std::uint32_t> signatures;
  std::vector<WaveGridRay> rays;
  std::vector<WaveRayDerivatives> derivatives;  // M^2, or empty without derivatives
  [[nodiscard]] const WaveGridRay& at(std::uint32_t i, std::uint32_t j) const noexcept { return rays[std::size_t(j) * m + i]; }
};

// Where no ray grid direction has two rays of the path to extrapolate from: the ghost of
// signature index `signature` at ray (i, j), or false for none (that share of the flux is lost).
using GhostFallback = std::function<bool(std::uint32_t i, std::uint32_t j, std::uint32_t signature, WaveGridRay& ghost)>;

// What a sheet holds (the bake summary's figures; units: a triangle's light).
struct WaveSheetStats {
  std::uint64_t rays_stored = 0, beams = 0, ghosts = 0;
  double beam_flux = 0.0, split_flux = 0.0, ghost_flux = 0.0, lost_flux = 0.0;
};

// A ghost of path `signature` at ray (i, j): that path's exit map extrapolated linearly from its
// rays beyond, 2 r(q + d) - r(q + 2d) averaged over the eight grid directions d where both exist.
// False where no direction has two rays of the path.
[[nodiscard]] bool extrapolateGhost(const WaveGrid& g, std::uint32_t i, std::uint32_t j, std::uint32_t signature, WaveGridRay& out);

// The sheet's records (in `encoding`, half or float, at `position_scale`), ghosts (extrapolated,
// else from `fallback`, asked for in block, vertex bit, signature order), blocks and tree; r_b the
// bounding radius (the bounds' rounding margin). `stats` (may be null: not measured) adds what the
// sheet holds.
[[nodiscard]] format::WaveSheetBytes buildWaveSheet(const WaveGrid& g, format::Encoding encoding, float position_scale, float r_b,
                                                    const GhostFallback& fallback, WaveSheetStats* stats);

}  // namespace caustica
