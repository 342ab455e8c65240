#pragma once
// The pinhole camera of the in-scattering images (`render`, `live`, `reference --inscatter`):
// eye E looking at target T, square image of res x res pixels over a field of view of `fov`
// degrees (both axes), up = world y unless the view is along y (then z). Pixel (i, j), column i
// from the left and row j from the top, spans the image-plane square
//   x in [(2i/res - 1), (2(i+1)/res - 1)] tan(fov/2), y in [1 - 2(j+1)/res, 1 - 2j/res] tan(fov/2)
// at unit distance along `forward`.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "caustica/constants.h"

namespace caustica {

struct PinholeCamera {
  glm::vec3 eye{0.0f};
  glm::vec3 forward{0, 0, -1}, right{1, 0, 0}, up{0, 1, 0};
  float tan_half = 1.0f;  // tan(fov / 2)
  int res = 1;

  // False for a target at the eye, a field of view outside (0, 179) degrees or res < 1.
  [[nodiscard]] static bool make(const glm::vec3& eye, const glm::vec3& target, float fov_deg, int res, PinholeCamera& out) {
    const glm::vec3 f = target - eye;
    const float lf = glm::length(f);
    if (!(lf > 0.0f) || !(fov_deg > 0.0f && fov_deg < 179.0f) || res < 1) return false;
    out.eye = eye;
    out.forward = f / lf;
    const glm::vec3 hint = std::fabs(out.forward.y) > 0.999f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    out.right = glm::normalize(glm::cross(out.forward, hint));
    out.up = glm::cross(out.right, out.forward);
    out.tan_half = std::tan(fov_deg * 0.5f * kPiF / 180.0f);
    out.res = res;
    return true;
  }

  // Image-plane coordinates (at unit distance) of continuous pixel position (u, v): u = i + 1/2
  // is column i's centre, v = j + 1/2 row j's.
  [[nodiscard]] float planeX(float u) const { return (2.0f * u / float(res) - 1.0f) * tan_half; }
  [[nodiscard]] float planeY(float v) const { return (1.0f - 2.0f * v / float(res)) * tan_half; }

  // The unit direction through continuous pixel position (u, v).
  [[nodiscard]] glm::vec3 direction(float u, float v) const {
    return glm::normalize(forward + planeX(u) * right + planeY(v) * up);
  }

  // The pixel a point projects into; false behind the eye or outside the image.
  [[nodiscard]] bool pixelOf(const glm::vec3& p, int& i, int& j) const {
    const glm::vec3 d = p - eye;
    const float z = glm::dot(d, forward);
    if (!(z > 0.0f)) return false;
    const float x = glm::dot(d, right) / (z * tan_half), y = glm::dot(d, up) / (z * tan_half);  // in [-1, 1]
    if (!(x >= -1.0f && x < 1.0f && y > -1.0f && y <= 1.0f)) return false;
    i = std::min(res - 1, int((x + 1.0f) * 0.5f * float(res)));
    j = std::min(res - 1, int((1.0f - y) * 0.5f * float(res)));
    return true;
  }

  // The exact solid angle of pixel (i, j): for the rectangle [x0, x1] x [y0, y1] of the plane at
  // unit distance, the sum over its corners of +-atan(x y / sqrt(1 + x^2 + y^2)).
  [[nodiscard]] double pixelSolidAngle(int i, int j) const {
    const double x0 = double(planeX(float(i))), x1 = double(planeX(float(i + 1)));
    const double y0 = double(planeY(float(j + 1))), y1 = double(planeY(float(j)));
    auto F = [](double x, double y) { return std::atan(x * y / std::sqrt(1.0 + x * x + y * y)); };
    return F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0);
  }
};

}  // namespace caustica
