#pragma once
// Where a caustic beam can be seen in a pinhole camera's image (beam_inscatter.h): the beam pass
// integrates a beam only along the pixel rays whose centre falls in its footprint.
//
// A beam (x_k, w_k) in the frame of ray 0 (z along w_0, lambda = (p - x_0) . w_0) is, at each
// plane lambda >= lambda_min (past its three exit planes), the triangle of its corners
// c_k(lambda) = x_k + mu_k w_k, linear in lambda. Within the reach (a sphere of radius R about C)
// lambda <= lambda_max = (C - x_0) . w_0 + R, so every point of the beam that is gathered is a
// convex combination of the six corners at lambda_min and lambda_max: the beam lies in their convex
// hull, and (all six in front of the eye) its image lies in the convex hull of their projections.
// That polygon is tight where the beam is long and thin on screen, where the screen rectangle
// of the same points holds many times the pixels it meets.
//
// Where some of the six corners lie behind the eye (a camera inside the reach, beams passing
// beside or behind it) their projections are no bound. Then a direction u with
// min_i (c_i - eye) . u = D > 0 shows every point of the hull at least D from the eye, and a point
// the camera sees (|x|, |y| <= z tan(fov / 2)) at that distance has depth z >= D / sqrt(1 + 2
// tan^2): the hull clipped to that depth (its corners in front, and where the segments between a
// corner in front and one behind cross it) holds every point of the beam in view, and its
// projection bounds the beam's image. Only where no such u is found (the eye within the hull, or
// near it) is the footprint every pixel.
#include <glm/vec2.hpp>

#include "caustica/pinhole_camera.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {

struct BeamFootprint {
  static constexpr int kMaxCorners = 15;  // six corners in front, or the clipped hull's
  glm::vec2 corner[kMaxCorners]{};  // convex polygon in pixel coordinates (x right, y down; pixel
                                    // (i, j) has its centre at (i + 1/2, j + 1/2)), counter-clockwise on screen
  int count = 0;           // its corners; 0: the beam is nowhere in the image
  bool everywhere = false; // the eye within (or near) the beam's hull: every pixel
  float y_min = 0.0f, y_max = -1.0f;
};

// The footprint of a beam gathered within `reach` of `centre`; empty for a beam whose rays diverge
// by more than ~84 degrees (beamInscatter() integrates none of it), or that ends before the reach.
[[nodiscard]] BeamFootprint beamFootprint(const WaveBeam& beam, const PinholeCamera& camera, const glm::vec3& centre,
                                          float reach) noexcept;

// The columns [i0, i1] of row j whose pixel centres lie in the footprint, with a margin of 1/64
// pixel for roundoff (conservative; none: i0 > i1), clamped to [0, res).
void footprintRow(const BeamFootprint& footprint, int j, int res, int& i0, int& i1) noexcept;

}  // namespace caustica
