#pragma once
// The square receiver of `caustica render`, `reference` and `live`: centre C, unit normal N
// facing the light, right = normalize(up x N), up made orthogonal to N, half-width E, N x N
// pixels. Pixel (i, j), column i from the left and row j from the top, has centre
//   C + ((2i + 1)/res - 1) E right + (1 - (2j + 1)/res) E up.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace caustica {

struct ReceiverPlane {
  glm::vec3 centre{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec3 right{1.0f, 0.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float extent = 1.0f;
  int res = 1;

  // False when the normal or up vector is degenerate or parallel.
  [[nodiscard]] static bool make(const glm::vec3& c, const glm::vec3& n, const glm::vec3& up_hint, float extent,
                                 int res, ReceiverPlane& out) {
    const float ln = glm::length(n);
    if (!(ln > 0.0f) || !(extent > 0.0f) || res < 1 || !std::isfinite(extent)) return false;
    out.centre = c;
    out.normal = n / ln;
    const glm::vec3 r = glm::cross(up_hint, out.normal);
    const float lr = glm::length(r);
    if (!(lr > 1e-6f * glm::length(up_hint))) return false;
    out.right = r / lr;
    out.up = glm::cross(out.normal, out.right);
    out.extent = extent;
    out.res = res;
    return true;
  }

  [[nodiscard]] glm::vec3 pixelCentre(int i, int j) const {
    const float u = (2.0f * float(i) + 1.0f) / float(res) - 1.0f;
    const float v = 1.0f - (2.0f * float(j) + 1.0f) / float(res);
    return centre + extent * (u * right + v * up);
  }

  // The pixel holding a point of the plane; false outside the square.
  [[nodiscard]] bool pixelOf(const glm::vec3& q, int& i, int& j) const {
    const glm::vec3 d = q - centre;
    const float u = glm::dot(d, right) / extent, v = glm::dot(d, up) / extent;
    if (!(u >= -1.0f && u < 1.0f && v > -1.0f && v <= 1.0f)) return false;
    i = std::min(res - 1, int((u + 1.0f) * 0.5f * float(res)));
    j = std::min(res - 1, int((1.0f - v) * 0.5f * float(res)));
    return true;
  }

  [[nodiscard]] float pixelArea() const { return (2.0f * extent / float(res)) * (2.0f * extent / float(res)); }

  // Zeroes the pixels of rows [row_begin, row_end) of `image` (res x res, rows from the top) whose
  // centre lies farther than `radius` from `c`: a wavefront asset's light map beyond its reach,
  // where lookups are zero.
  void zeroBeyond(const glm::vec3& c, float radius, glm::vec3* image, int row_begin, int row_end) const {
    for (int y = std::max(row_begin, 0); y < std::min(row_end, res); ++y)
      for (int x = 0; x < res; ++x)
        if (glm::length(pixelCentre(x, y) - c) > radius) image[std::size_t(y) * std::size_t(res) + std::size_t(x)] = glm::vec3(0.0f);
  }

  // The same plane moved by an affine map with uniform scale (e.g. world to object).
  [[nodiscard]] ReceiverPlane transformed(const glm::mat4& m) const {
    ReceiverPlane p = *this;
    const glm::mat3 a(m);
    const float s = std::cbrt(std::fabs(glm::determinant(a)));
    p.centre = glm::vec3(m * glm::vec4(centre, 1.0f));
    p.normal = glm::normalize(a * normal);
    p.right = glm::normalize(a * right);
    p.up = glm::normalize(a * up);
    p.extent = extent * s;
    return p;
  }
};

// Where a pixel's `spp` sub-samples lie, in pixel units from its centre (each in [-1/2, 1/2)^2):
// a square number gives the k x k grid of cell centres (the closed form's `reference
// --closed-form` averages 4 x 4 the same way), any other the Hammersley set of that many.
[[nodiscard]] inline std::vector<glm::vec2> subPixelOffsets(int spp) {
  std::vector<glm::vec2> out;
  const int k = int(std::lround(std::sqrt(double(spp))));
  if (k * k == spp) {
    for (int b = 0; b < spp; ++b) out.emplace_back((float(b % k) + 0.5f) / float(k) - 0.5f, (float(b / k) + 0.5f) / float(k) - 0.5f);
    return out;
  }
  for (int b = 0; b < spp; ++b) {
    std::uint32_t bits = std::uint32_t(b), rev = 0;  // radical inverse in base 2
    for (int i = 0; i < 32; ++i) rev = (rev << 1) | (bits & 1u), bits >>= 1;
    out.emplace_back((float(b) + 0.5f) / float(spp) - 0.5f, float(double(rev) / 4294967296.0) - 0.5f);
  }
  return out;
}

}  // namespace caustica
