#pragma once
// Exact area coverage of many triangles at once by signed-area accumulation (font-rs, R. Levien
// 2016): each edge adds, in every row it crosses, the area it sweeps in each pixel it passes
// and the rest of its height to the next pixel, to a buffer; one prefix sum along each row then
// gives every pixel its exact coverage by every triangle added, weighted. An edge costs the pixels
// it passes through, a triangle its perimeter: a footprint's interior costs nothing (the flux
// splat's large beams, wavefront_splat.h). Standard library and GLM only.
#include <cstddef>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

// (The buffer holds doubles: a pixel's own value is a step up and down of the row's prefix sum,
// and a step as large as a focus's in float would leave its rounding along the rest of the row.)

namespace caustica {

// Values in an accumulation buffer for a res x res image: res + 2 a row.
[[nodiscard]] constexpr std::size_t coverageBufferSize(int res) noexcept { return std::size_t(res + 2) * std::size_t(res); }

// Adds triangle p (continuous pixel coordinates, either orientation), `weight` per unit of
// coverage, to rows [row_begin, row_end) of `buffer` (zero to begin with). Parts outside the
// image are clipped exactly.
void accumulateTriangle(const glm::vec2 p[3], const glm::vec3& weight, int res, int row_begin, int row_end, glm::dvec3* buffer) noexcept;

// image[y][x] += the weighted coverage of pixel (x, y): the prefix sums of buffer row y, for rows
// [row_begin, row_end); never below zero (every weight is, the sums' rounding need not be).
void resolveCoverage(const glm::dvec3* buffer, int res, int row_begin, int row_end, glm::vec3* image) noexcept;

}  // namespace caustica
