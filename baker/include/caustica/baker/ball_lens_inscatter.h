#pragma once
// The closed form of the in-scattered caustic of a glass ball (radius R, index n, ideal
// transmission) lit by a collimated beam, in a homogeneous medium everywhere, along a view ray
// in a meridional plane (one that holds the optical axis): docs/DESIGN.md "Volume caustics".
//
// A ray entering at height h leaves the ball at e(h) along w(h) (ball_lens.h: deviation
// delta = 2 (i - r) towards the axis, in its meridional plane). In the view ray's plane the rays
// of the two pupil points at height h (azimuths 0 and pi) are lines; each meets the view ray at
// most once, at P = e + s w (s > 0), t along the view ray. The pupil ring [h, h + dh] carries
// flux 2 pi h dh E0; at P the ring's light spreads over rho dpsi azimuthally (rho = P's distance
// from the axis) and over the in-plane width W dh across w, so its fluence is h / (rho W) E0, and
// the view ray crosses that strip over W dh / |sin alpha| (alpha the angle between the view ray
// and w). Eq. 4 of paper 002 along the view ray is then an integral over the pupil,
//   L / E0 = sum_{h, both azimuths} c_s f_p(w . -v) exp(-c_e (t + s)) h dh / (rho |sin alpha|),
// with no singularity at the caustics (where W = 0 the fluence is infinite, its line integral not).
// Midpoint rule over `zones` zones. Only where no ray's crossing lies on the axis (rho = 0 with
// h > 0: the line caustic between the ball and its paraxial focus, where the line integral
// diverges logarithmically): view rays that cross the axis beyond the paraxial focus, or not at all.
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/constants.h"
#include "caustica/medium.h"

namespace caustica::analytic {

// `centre` O, `to_light` L (unit), the view ray origin + t view (view unit, t in [0, t_max]) in a
// plane holding the axis (O, L); medium coefficients per unit length, its region ignored
// (everywhere). NaN when the view ray's plane does not hold the axis.
[[nodiscard]] inline glm::dvec3 ballLensInscatter(const glm::dvec3& centre, const glm::dvec3& to_light, const glm::dvec3& origin,
                                                  const glm::dvec3& view, double t_max, double R, double n, const Medium& medium,
                                                  int zones = 200000) {
  // 1. The meridional plane: axis L and u, perpendicular to it, the plane's other direction.
  const glm::dvec3 c = origin - centre;
  glm::dvec3 u = c - glm::dot(c, to_light) * to_light;
  if (glm::length(u) < 1e-9 * R) u = view - glm::dot(view, to_light) * to_light;
  if (!(glm::length(u) > 1e-9)) return glm::dvec3(NAN);
  u = glm::normalize(u);
  if (std::fabs(glm::dot(glm::cross(u, to_light), view)) > 1e-6 || std::fabs(glm::dot(glm::cross(u, to_light), c)) > 1e-6 * R)
    return glm::dvec3(NAN);
  const double cx = glm::dot(c, u), cz = glm::dot(c, to_light), vx = glm::dot(view, u), vz = glm::dot(view, to_light);
  const glm::dvec3 cs(medium.scattering), ce(medium.extinction());

  // 2. Every zone's two rays (entry at +u and at -u), their crossings with the view ray.
  glm::dvec3 sum(0.0);
  const double dh = R / zones;
  for (int k = 0; k < zones; ++k) {
    const double h = (k + 0.5) * dh;
    const double i = std::asin(h / R), r = std::asin(std::sin(i) / n), delta = 2.0 * (i - r);
    const double phi_out = std::atan2(std::sqrt(R * R - h * h), h) - (kPi - 2.0 * r);
    const double ex = R * std::cos(phi_out), ez = R * std::sin(phi_out);
    for (double side : {1.0, -1.0}) {
      const double px = side * ex, wx = -side * std::sin(delta), wz = -std::cos(delta);
      // e + s w = c + t v: Cramer's rule on [w, -v] (s, t) = c - e; |det| = |sin alpha|.
      const double det = -wx * vz + vx * wz;
      if (std::fabs(det) < 1e-12) continue;
      const double bx = cx - px, bz = cz - ez;
      const double s = (bx * -vz + vx * bz) / det, t = (wx * bz - wz * bx) / det;
      if (!(s > 0.0) || !(t >= 0.0) || !(t <= t_max)) continue;
      const double rho = std::fabs(cx + t * vx);
      if (!(rho > 0.0)) continue;
      const double cos_theta = -(wx * vx + wz * vz);
      const double phase = henyeyGreenstein(float(cos_theta), medium.g);
      const glm::dvec3 att(std::exp(-ce.x * (t + s)), std::exp(-ce.y * (t + s)), std::exp(-ce.z * (t + s)));
      sum += cs * att * (phase * h * dh / (rho * std::fabs(det)));
    }
  }
  return sum;
}

}  // namespace caustica::analytic
