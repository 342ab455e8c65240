#pragma once
// Compact wavefront samples (encoding 4; format/wavefront_compact.h, SPEC.md "Compact wavefront
// payload"): how a ray becomes the integers the payload stores and back, and the decode of a
// whole payload into the half-encoded payload the lookups, splats and shaders read. The baker
// quantises with these functions and builds the sheets it measures from the dequantised rays
// (wavefront_sheet_build.h), so that a decoded sample is bit for bit the one it baked.
// Standard library, GLM and formats only.
#include <cstdint>
#include <vector>

#include "caustica/format/wavefront_compact.h"
#include "caustica/wavefront_sheet_build.h"

namespace caustica {

// The payload fields of ray r (format::kCompactRayFields, then with `d` format::kCompactDerivFields),
// at position scale s.
void quantizeCompactRay(const WaveGridRay& r, const WaveRayDerivatives* d, float s, const format::CompactPrecision& q,
                        std::int32_t* fields) noexcept;
// The ray and derivatives the fields stand for (`d` may be null); r.signature is left as it was.
void dequantizeCompactRay(const std::int32_t* fields, float s, const format::CompactPrecision& q, WaveGridRay& r,
                          WaveRayDerivatives* d) noexcept;

// The rays of sheet `sheet` of a decoded compact payload.
[[nodiscard]] WaveGrid compactSheetGrid(const format::CompactWavefront& w, std::size_t sheet);

// The half-encoded payload of a compact one (ghosts extrapolated or the stored traced ones, blocks
// and tree rebuilt), its layout exactly format::parseWavefrontPayload's for encoding 2. Fails with
// the compact layer's status; may throw std::bad_alloc.
[[nodiscard]] format::Status decodeCompactWavefront(const std::uint8_t* data, std::uint64_t size, const format::AssetHeader& h,
                                                    std::vector<std::uint8_t>& out);

// Builds the half-encoded payload of decoded compact payload `w`: what decodeCompactWavefront
// gives, and what the baker measures (`stats`, may be null). False where its ghost stream does not
// hold exactly the ghosts the builder asks for (a corrupted payload).
[[nodiscard]] bool buildDecodedWavefront(const format::CompactWavefront& w, float r_b, std::vector<std::uint8_t>& out, WaveSheetStats* stats);

}  // namespace caustica
