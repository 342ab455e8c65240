#pragma once
// Free-form patches (paper 002 §2.1, eq. 2-3; docs/DESIGN.md "Free-form casters"): the implicit
// surface F'(x) = F(x) - sum_i a_i(t) R_i(x) = 0 inside a bounding box, where F is a base quadric
// F(x) = x^T A x + b . x + c (a plane, a sphere, any quadric) and each perturbation is
// R_i = Q_i^3 where Q_i >= 0, 0 elsewhere, with the perturbing quadric Q_i(x) = 1 - |x - c_i|^2 / r_i^2
// (a smooth bump of radius r_i: R_i and its first two derivatives vanish at its rim). The solid
// is {F' < 0} within the box: for a plane base with normal n, the side n points away from (water
// below its surface); a positive amplitude moves the surface outwards by about a_i / |grad F|
// at the bump's centre (a plane base: by a_i). Time: centres move as c_i + v_i t; amplitudes
// oscillate as a_i cos(2 pi f_i t + phi_i) where f_i != 0 (a water surface for the live mode).
//
// The box's faces where F' < 0 are clip faces: light crosses them unchanged (the medium continues
// beyond the box, as water below a pool's surface patch), and they count as no specular event.
// With an open interior (FreeFormDesc) the light inside the solid counts as caustic light.
//
// Exact intersection: along a ray x(t) = o + t d, F and each Q_i are quadratics in t, so F' is a
// polynomial of degree <= 6 between the roots of the Q_i (where a bump starts or ends). On each
// such piece its first root is isolated by Bernstein subdivision (the convex hull of the Bernstein
// coefficients bounds the polynomial: no sign change, no root) down to an interval of width
// kRootTolerance times the box diagonal, which bounds the hit's error along the ray; a tangent
// touch without a sign change is no crossing. Normals from the gradient of F'.
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace caustica {

struct Perturbation {
  glm::vec3 centre{0.0f};
  float radius = 1.0f;
  float amplitude = 0.0f;
  glm::vec3 velocity{0.0f};  // centre + velocity * time
  float frequency = 0.0f;    // Hz; != 0: amplitude * cos(2 pi frequency time + phase)
  float phase = 0.0f;        // radians
};

struct FreeFormDesc {
  glm::mat3 A{0.0f};  // the base quadric F(x) = x^T A x + b . x + c (A symmetric)
  glm::vec3 b{0.0f};
  float c = 0.0f;
  glm::vec3 bounds_min{-1.0f}, bounds_max{1.0f};  // the patch's box
  std::vector<Perturbation> perturbations;
  float time = 0.0f;
  // The solid's inside is open water rather than an object: light inside it after its first event
  // is caustic light as outside is (deposited, scattered by a medium there), and exit rays start at
  // their last specular event, not at a clip face. Default: a plane base (a water surface).
  bool open_interior = false;
  // A bounding sphere known from the base (a sphere base: its radius grown by the bumps), else
  // bound_radius 0 and the box's circumsphere frames the bake.
  glm::vec3 bound_centre{0.0f};
  float bound_radius = 0.0f;
};

// The relative precision of a hit's distance (times the box diagonal).
inline constexpr double kRootTolerance = 1e-9;

struct FreeFormHit {
  double t = 0.0;
  glm::dvec3 normal{0.0};  // unit, out of the solid
  bool clip_face = false;  // a face of the box (light crosses it unchanged)
};

class FreeFormSurface {
 public:
  explicit FreeFormSurface(const FreeFormDesc& desc);
  // The first crossing of the solid's boundary with t in (t_near, t_far) along o + t d; false if none.
  [[nodiscard]] bool intersect(const glm::dvec3& o, const glm::dvec3& d, double t_near, double t_far, FreeFormHit& hit) const;
  [[nodiscard]] double value(const glm::dvec3& x) const;     // F'(x): < 0 inside
  [[nodiscard]] glm::dvec3 gradient(const glm::dvec3& x) const;
  [[nodiscard]] bool inBox(const glm::dvec3& x) const;
  [[nodiscard]] const glm::vec3& boundsMin() const noexcept { return lo_; }
  [[nodiscard]] const glm::vec3& boundsMax() const noexcept { return hi_; }

 private:
  struct Bump {
    glm::dvec3 centre;
    double inv_r2, amplitude;  // at the description's time
  };
  glm::dmat3 A_;
  glm::dvec3 b_;
  double c_;
  glm::vec3 lo_, hi_;
  std::vector<Bump> bumps_;
  double tolerance_;
};

}  // namespace caustica
