#pragma once
// The pilot pass of `"radius": "auto"` (issue 5): before a bake, a coarse ray grid per light
// sample and its characteristic equation find where the caustic lives, and size the volume.
//
// Rule. For every beam (ray triplet of one signature) of a 48 x 48 grid per light sample:
//   - its caustic surfaces are at the positive roots of a(lambda) (paper 000): the farthest
//     focal point from O (within the cap) must lie inside the volume;
//   - beyond them E/E0 = T C_in / |a(lambda)| falls as the beam spreads; it falls below the
//     tolerance at the smallest lambda past the last root with |a(lambda)| >= T C_in / tol
//     (a beam that never spreads, A = B = 0, never does).
// The radius is the smallest R (in r_b) that holds every focal point (times 1.1) and the
// tolerance points of 99 % of the beams' flux, clamped to [1.5, 8]. What is left outside is the
// flux fraction of the beams still above the tolerance at R. The tolerance is
// bake.volume.tolerance (E/E0; the default 0.1 suits sizing: behind a glass ball it gives
// 6.2 r_b, and 0.25 gives 4.5 r_b, where the paraxial beam 1/(1 - d/f)^2 falls to it).
#include "caustica/baker/baker.h"
#include "caustica/baker/scene.h"

namespace caustica::live {

struct PilotResult {
  float radius = 3.0f;           // in units of r_b
  float focal_radius = 0.0f;     // farthest caustic surface found, in units of r_b
  double flux_outside = 0.0;     // fraction of the beams' flux still above the tolerance beyond R
  std::size_t beams = 0;
};

// Runs the pilot for the scene's light samples and, when bake.volume.radius_auto is set, writes
// the chosen radius into the scene. Throws InputError like the baker.
PilotResult resolveAutoRadius(SceneDesc& scene, int threads = 0);

}  // namespace caustica::live
