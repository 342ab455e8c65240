#pragma once
// The per-ray blend of a frame's wavefront samples (docs/DESIGN.md "Per-ray blend"). The rotated
// blend ([003] §5.2) cross-fades the three samples' caustics: where the caustic moves between
// samples, that is three faint copies of it. Per ray, the three samples' exit rays for one entry
// point of the light plane are averaged instead, with the blend's weights, so the caustic itself
// moves. A sample's ray grid, rotated with it to the current light, is twisted in the light
// plane against the others' (the disk frames are continuous over the sphere, not parallel: a few
// degrees apart, a twist of 5.6 degrees at the median), so each sample is resampled at the
// base sample's entry points (bilinear over those of its four rays around the point that are on
// the base ray's path, the nearest of them required to be).
// Where the samples disagree on the path, or one has no ray there, each sample's own beams are
// cross-faded as before.
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "caustica/format/wavefront_layout.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {

// One sample of the frame as the blend sees it.
struct BlendSample {
  const format::WavefrontPayload* payload = nullptr;
  glm::vec2 angle{0.0f};          // derivative angles (wavefront_lookup.h)
  glm::mat3 world{1.0f};          // world from the sample's frame (pose and rotation)
  glm::vec3 offset{0.0f};         // world p = world (x - offset), x relative to O in the sample's frame
  glm::vec3 u{1, 0, 0}, v{0, 1, 0};  // the sample's disk frame (wavefrontDiskFrame of its light), its frame
  float weight = 0.0f;
};

struct BlendStats {
  double blended_flux = 0.0;   // flux in per-ray blended beams
  double fallback_flux = 0.0;  // flux in cross-faded beams (the samples disagree there)
};

// Appends the frame's beams, per-ray blended where every sample of positive weight has rays of
// one path around the entry point, cross-faded elsewhere; world space, flux in world units
// (`scale`: the pose's length scale). `spacing`: the ray grid's delta in object units. Sheet by
// sheet. May throw bad_alloc.
void blendWavefronts(const BlendSample* samples, int count, float spacing, float scale, std::vector<WaveBeam>& out,
                     BlendStats& stats);

}  // namespace caustica
