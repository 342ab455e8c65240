#pragma once
// Traces the live mode's ray grid through the caster on the CPU (Embree through CasterScene,
// TBB over rows), with the baker's material model following the transmitted path.
#include "caustica/baker/baker.h"
#include "caustica/live/live_frame.h"

namespace caustica::live {

// `light_object`: unit direction towards the light in object space. `channel` picks the IOR of
// one channel (0-2) for dispersive materials; 3 uses channel 0 for all (non-dispersive).
[[nodiscard]] RayGrid traceRayGridCpu(const Baker& baker, const glm::vec3& light_object, const LiveSettings& settings,
                                      int channel = 3);

// The whole frame on the CPU: trace (per channel when dispersive) and splat.
[[nodiscard]] std::vector<glm::vec3> renderLiveCpu(const Baker& baker, const glm::vec3& light_object,
                                                   const ReceiverPlane& plane_object, const LiveSettings& settings);

}  // namespace caustica::live
