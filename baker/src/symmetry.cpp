#include "caustica/baker/symmetry.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "caustica/basis.h"
#include "caustica/constants.h"

namespace caustica {
namespace {

// Eigenvectors of a symmetric 3x3 matrix (cyclic Jacobi rotations, double precision).
std::array<glm::dvec3, 3> eigenvectors(glm::dmat3 a) {
  glm::dmat3 v(1.0);
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = 0.0;
    for (int p = 0; p < 3; ++p)
      for (int q = p + 1; q < 3; ++q) off += a[p][q] * a[p][q];
    if (off < 1e-30) break;
    for (int p = 0; p < 3; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (std::fabs(a[p][q]) < 1e-300) continue;
        const double theta = 0.5 * std::atan2(2.0 * a[p][q], a[q][q] - a[p][p]);
        const double c = std::cos(theta), s = std::sin(theta);
        glm::dmat3 j(1.0);
        j[p][p] = c, j[q][q] = c, j[q][p] = s, j[p][q] = -s;  // J(p,q) = s, J(q,p) = -s (glm: [column][row])
        a = glm::transpose(j) * a * j;
        v = v * j;
      }
  }
  return {v[0], v[1], v[2]};
}

bool ringsAround(const std::vector<glm::dvec3>& pts, const glm::dvec3& c, const glm::dvec3& a, double rb) {
  const double tol = 1e-4 * rb;
  const glm::dvec3 e1 = perpendicular(a);
  const glm::dvec3 e2 = glm::cross(a, e1);
  // Cluster the off-axis vertices by height, then by radius (gaps above tol split clusters).
  struct Polar {
    double h, rho, phi;
  };
  std::vector<Polar> pol;
  for (const glm::dvec3& p : pts) {
    const glm::dvec3 d = p - c;
    const double h = glm::dot(d, a);
    const glm::dvec3 perp = d - h * a;
    const double rho = glm::length(perp);
    if (rho < 10.0 * tol) continue;  // on the axis
    pol.push_back({h, rho, std::atan2(glm::dot(perp, e2), glm::dot(perp, e1))});
  }
  std::vector<std::vector<double>> rings;
  std::sort(pol.begin(), pol.end(), [](const Polar& x, const Polar& y) { return x.h < y.h; });
  for (std::size_t i = 0; i < pol.size();) {
    std::size_t j = i + 1;
    while (j < pol.size() && pol[j].h - pol[j - 1].h < tol) ++j;
    std::sort(pol.begin() + std::ptrdiff_t(i), pol.begin() + std::ptrdiff_t(j),
              [](const Polar& x, const Polar& y) { return x.rho < y.rho; });
    for (std::size_t k = i; k < j;) {
      std::size_t l = k + 1;
      while (l < j && pol[l].rho - pol[l - 1].rho < tol) ++l;
      rings.emplace_back();
      for (std::size_t q = k; q < l; ++q) rings.back().push_back(pol[q].phi);
      k = l;
    }
    i = j;
  }
  if (rings.empty()) return false;
  for (auto& phi : rings) {
    std::sort(phi.begin(), phi.end());
    phi.erase(std::unique(phi.begin(), phi.end(), [](double x, double y) { return std::fabs(x - y) < 1e-9; }), phi.end());
    if (phi.size() < 16) return false;
    double gap = phi.front() + 2.0 * kPi - phi.back();
    for (std::size_t k = 1; k < phi.size(); ++k) gap = std::max(gap, phi[k] - phi[k - 1]);
    if (gap > 2.0 * kPi / 16.0 * 1.001) return false;
  }
  return true;
}

}  // namespace

DetectedSymmetry detectSymmetry(const CasterGeometry& g) {
  DetectedSymmetry out;
  if (g.analytic_sphere) {
    out.type = format::Symmetry::Sphere;
    out.centre = g.sphere_centre;
    return out;
  }
  if (g.free_form) return out;  // a free-form patch: none detected (its bumps break any)
  const TriangleMesh& m = g.mesh;
  std::vector<glm::dvec3> pts;
  std::vector<bool> used(m.positions.size(), false);
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) used[t[k]] = true;
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    if (used[i]) pts.emplace_back(m.positions[i]);
  glm::dvec3 c(0.0);
  for (const glm::dvec3& p : pts) c += p;
  c /= double(pts.size());
  out.centre = glm::vec3(c);
  const double rb = g.bound_radius;

  // Sphere: equidistant vertices and (for curved rather than flat faces) triangle centroids.
  double rmin = INFINITY, rmax = 0.0;
  for (const glm::dvec3& p : pts) rmin = std::min(rmin, glm::length(p - c)), rmax = std::max(rmax, glm::length(p - c));
  if (rmax - rmin <= 1e-3 * rb) {
    bool curved = true;
    for (const glm::uvec3& t : m.triangles) {
      const glm::dvec3 centroid = (glm::dvec3(m.positions[t.x]) + glm::dvec3(m.positions[t.y]) + glm::dvec3(m.positions[t.z])) / 3.0;
      curved = curved && std::fabs(glm::length(centroid - c) - rmax) <= 2e-3 * rb;
    }
    if (curved) {
      out.type = format::Symmetry::Sphere;
      return out;
    }
  }

  // Axial: the symmetry axis of a surface of revolution is a principal axis of its vertices.
  glm::dmat3 cov(0.0);
  for (const glm::dvec3& p : pts) {
    const glm::dvec3 d = p - c;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) cov[i][j] += d[i] * d[j];
  }
  for (const glm::dvec3& axis : eigenvectors(cov)) {
    if (ringsAround(pts, c, glm::normalize(axis), rb)) {
      out.type = format::Symmetry::Axial;
      out.axis = glm::vec3(glm::normalize(axis));
      return out;
    }
  }
  return out;
}

}  // namespace caustica
