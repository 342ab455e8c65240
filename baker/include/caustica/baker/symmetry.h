#pragma once
// Detecting the caster's symmetry (scene key bake.symmetry = "auto"), so that the baker skips
// the light directions symmetry makes redundant.
//
// Rules (tolerances relative to the bounding radius r_b):
// - sphere: the analytic sphere; or a mesh whose vertices all lie within 1e-3 r_b of one
//   distance from their centroid and whose triangle centroids within 2e-3 r_b of it (flat faces,
//   a cube's say, fail the second test);
// - axial: for one principal axis of the vertices (through their centroid) every vertex off the
//   axis lies on a ring of vertices of equal height and radius (within 1e-4 r_b) with at least 16
//   vertices and no angular gap above 22.5 degrees (a surface of revolution tessellated with 16 or
//   more segments);
// - none otherwise.
#include <glm/vec3.hpp>

#include "caustica/baker/caster_geometry.h"
#include "caustica/format/asset.h"

namespace caustica {

struct DetectedSymmetry {
  format::Symmetry type = format::Symmetry::None;
  glm::vec3 axis{0.0f, 0.0f, 1.0f};  // axial: unit axis through `centre`
  glm::vec3 centre{0.0f};  // whatever the type: the analytic sphere's centre, else the used vertices' centroid
};

[[nodiscard]] DetectedSymmetry detectSymmetry(const CasterGeometry& caster);

using format::axialSampleCount;

}  // namespace caustica
