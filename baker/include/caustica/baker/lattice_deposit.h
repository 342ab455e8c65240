#pragma once
// The sums one photon segment adds to a cell of a lattice volume, the dense grid's
// (grid_deposit.h) and the sparse one's (vdb_deposit.h) alike: per channel w_c t_c k, and the
// luminance-weighted propagation direction lum(w) lum(t) k d, each in 64-bit fixed point
// (fixed_point.h: integer sums are associative, so a bake's bytes do not depend on its threads).
// k is the track length in the cell times the cosine to n_c for the irradiance g, the bare track
// length for the fluence; t the medium's mean transmittance over the cell's part of the segment
// (1 without a medium). The shells' surface-crossing estimator (shell_deposit.h) sums the same
// six quantities in double precision, one crossing at a time.
#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

#include "caustica/baker/fixed_point.h"

namespace caustica {

struct LatticeDeposit {
  std::array<std::int64_t, 3> value;      // the channels
  std::array<std::int64_t, 3> direction;  // the luminance-weighted direction
};

// `w` the segment's weight (times the volume's deposit scale), `lum_w` its luminance.
[[nodiscard]] inline LatticeDeposit latticeDeposit(const glm::vec3& w, float lum_w, float k, const glm::vec3& t,
                                                   const glm::vec3& dir) noexcept {
  const float lk = lum_w * (t.x + t.y + t.z) * (1.0f / 3.0f) * k;
  return {{toFixed(w.x * t.x * k), toFixed(w.y * t.y * k), toFixed(w.z * t.z * k)},
          {toFixed(lk * dir.x), toFixed(lk * dir.y), toFixed(lk * dir.z)}};
}

}  // namespace caustica
