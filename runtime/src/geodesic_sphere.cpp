#include "caustica/geodesic_sphere.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace caustica {
namespace {

float det3(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  return glm::dot(a, glm::cross(b, c));
}

// Spherical excess of the unit-sphere triangle (a, b, c) (Van Oosterom & Strackee 1983).
double sphericalArea(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const double num = std::fabs(glm::dot(a, glm::cross(b, c)));
  const double den = 1.0 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a);
  return 2.0 * std::atan2(num, den);
}

}  // namespace

GeodesicSphere::GeodesicSphere(std::uint32_t level) : level_(level) {
  // 1. The icosahedron: 12 vertices (0, ±1, ±φ) and its cyclic permutations.
  const float phi = (1.0f + std::sqrt(5.0f)) * 0.5f;
  const glm::vec3 base[12] = {{-1, phi, 0}, {1, phi, 0},  {-1, -phi, 0}, {1, -phi, 0},
                              {0, -1, phi}, {0, 1, phi},  {0, -1, -phi}, {0, 1, -phi},
                              {phi, 0, -1}, {phi, 0, 1},  {-phi, 0, -1}, {-phi, 0, 1}};
  for (const glm::vec3& v : base) vertices_.push_back(glm::normalize(v));
  std::vector<Face> f0 = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Face& f : f0) {  // orient every face counter-clockwise seen from outside
    const glm::vec3 &a = vertices_[f[0]], &b = vertices_[f[1]], &c = vertices_[f[2]];
    if (det3(a, b, c) < 0) std::swap(f[1], f[2]);
  }
  faces_.push_back(std::move(f0));

  // 2. Subdivide: each face splits into four at its normalised edge midpoints. New vertices are
  //    appended, so coarser levels' vertices keep their indices.
  for (std::uint32_t k = 0; k < level; ++k) {
    std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t i, std::uint32_t j) {
      const std::uint64_t key = (std::uint64_t(std::min(i, j)) << 32) | std::max(i, j);
      auto [it, inserted] = midpoint.try_emplace(key, std::uint32_t(vertices_.size()));
      if (inserted) vertices_.push_back(glm::normalize(vertices_[i] + vertices_[j]));
      return it->second;
    };
    std::vector<Face> next;
    next.reserve(faces_[k].size() * 4);
    for (const Face& f : faces_[k]) {
      const std::uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({ab, f[1], bc});
      next.push_back({ca, bc, f[2]});
      next.push_back({ab, bc, ca});
    }
    faces_.push_back(std::move(next));
  }
}

std::uint32_t GeodesicSphere::baseFace(const glm::vec3& dir) const noexcept {
  // The face whose worst edge test is best (robust on edges and vertices).
  std::uint32_t face = 0;
  float best = -INFINITY;
  for (std::uint32_t f = 0; f < faces_[0].size(); ++f) {
    const Face& t = faces_[0][f];
    const glm::vec3 &a = vertices_[t[0]], &b = vertices_[t[1]], &c = vertices_[t[2]];
    const float m = std::min({det3(a, b, dir), det3(b, c, dir), det3(c, a, dir)});
    if (m > best) best = m, face = f;
  }
  return face;
}

std::uint32_t GeodesicSphere::childHolding(std::uint32_t k, std::uint32_t face, const glm::vec3& dir) const noexcept {
  // The central child (ab, bc, ca) is bounded by three great circles; the side of each that
  // `dir` lies on picks the corner child, else the central one.
  const Face& child_c = faces_[k + 1][4 * face + 3];
  const glm::vec3 &ab = vertices_[child_c[0]], &bc = vertices_[child_c[1]], &ca = vertices_[child_c[2]];
  const float sa = det3(ca, ab, dir), sb = det3(ab, bc, dir), sc = det3(bc, ca, dir);
  std::uint32_t child = 3;
  const float m = std::min({sa, sb, sc});
  if (m < 0) child = m == sa ? 0 : m == sb ? 1 : 2;
  return 4 * face + child;
}

glm::vec3 GeodesicSphere::barycentric(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& dir) noexcept {
  const glm::vec3 w(std::max(0.0f, det3(dir, b, c)), std::max(0.0f, det3(a, dir, c)), std::max(0.0f, det3(a, b, dir)));
  const float sum = w.x + w.y + w.z;
  return sum > 0 ? w / sum : glm::vec3(1, 0, 0);
}

float GeodesicSphere::insideness(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& dir) noexcept {
  const float w0 = det3(dir, b, c), w1 = det3(a, dir, c), w2 = det3(a, b, dir);
  const float sum = w0 + w1 + w2;
  return sum > 0 ? std::min({w0, w1, w2}) / sum : -INFINITY;
}

GeodesicSphere::Location GeodesicSphere::locate(const glm::vec3& dir) const noexcept {
  std::uint32_t face = baseFace(dir);
  for (std::uint32_t k = 0; k < level_; ++k) face = childHolding(k, face, dir);
  Location loc;
  loc.vertex = faces_[level_][face];
  loc.weight = barycentric(vertices_[loc.vertex[0]], vertices_[loc.vertex[1]], vertices_[loc.vertex[2]], dir);
  return loc;
}

std::vector<double> GeodesicSphere::dualAreas() const {
  std::vector<double> area(vertices_.size(), 0.0);
  for (const Face& f : faces_[level_]) {
    const double a = sphericalArea(glm::dvec3(vertices_[f[0]]), glm::dvec3(vertices_[f[1]]),
                                   glm::dvec3(vertices_[f[2]]));
    for (std::uint32_t v : f) area[v] += a / 3.0;
  }
  return area;
}

}  // namespace caustica
