#pragma once
// The rotated lookup of a dense grid asset, eight points at once (AVX2): CausticAsset::lookupBatch's
// fast path. It performs, lane by lane, the very IEEE operations of the scalar lookup
// (caustic_asset.cpp gridValue, gridCells, normalFactor) in the same order, so its results equal
// CausticAsset::lookup's to the bit (tests/test_lookup_batch.cpp); eight points' cache misses are
// in flight together instead of one point's.
#include <cstddef>
#include <cstdint>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/asset.h"
#include "caustica/runtime.h"

namespace caustica {

// A frame's samples on one dense lattice of cells (what gridValue reads).
struct GridBatch {
  struct Sample {
    const std::uint8_t* cells = nullptr;  // the sample's payload
    glm::mat3 point{1.0f};                // v = point * p + offset, in cells
    glm::vec3 offset{0.0f};
    glm::mat3 normal{1.0f};               // sample-frame normal from world normal
    float weight = 0.0f;
  };
  Sample sample[CausticFrame::kMaxSamples];
  int count = 0;
  int n = 0;              // lattice resolution
  float cell = 1.0f;      // cell size
  glm::vec3 lo{0.0f};     // lattice corner
  glm::vec3 centre{0.0f}; // O
  format::Encoding encoding = format::Encoding::Float32RgbOct16;
  NormalMode normal = NormalMode::Direction;
  float delta = 0.05f;
  float falloff = 1.0f;
};

// Whether this CPU runs the eight-wide path (x86-64 with AVX2, GCC or Clang); false elsewhere.
[[nodiscard]] bool gridLookupSimdAvailable() noexcept;

// Looks up the first 8 * floor(count / 8) points and returns how many it did (0 without the
// eight-wide path, or where a payload's byte offsets do not fit 32 bits); the caller does the rest.
[[nodiscard]] std::size_t gridLookupSimd(const GridBatch& batch, const glm::vec3* p, const glm::vec3* n, glm::vec3* rgb,
                                         std::size_t count) noexcept;

}  // namespace caustica
