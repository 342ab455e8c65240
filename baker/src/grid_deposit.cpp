#include "caustica/baker/grid_deposit.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "caustica/baker/fixed_point.h"
#include "caustica/octahedral.h"

namespace caustica {

GridDeposit::GridDeposit(const glm::vec3& centre, float half_width, std::uint32_t n, double flux_per_photon)
    : centre_(centre),
      lo_(centre - glm::vec3(half_width)),
      h_(2.0f * half_width / float(n)),
      inv_h_(float(n) / (2.0f * half_width)),
      n_(n),
      deposit_scale_(flux_per_photon / (double(h_) * h_ * h_)),
      acc_(std::size_t(n) * n * n * 6, 0) {}

void GridDeposit::clear() {
  std::fill(acc_.begin(), acc_.end(), 0);
  updates_ = 0;
}

void GridDeposit::add(const GridDeposit& other) {
  for (std::size_t i = 0; i < acc_.size(); ++i) acc_[i] += other.acc_[i];
  updates_ += other.updates_;
}

void GridDeposit::segment(const glm::vec3& origin, const glm::vec3& dir, float length, const glm::vec3& weight) {
  const float n = float(n_);
  // 1. Clip the segment [0, length) to the grid cube (slab test in grid coordinates).
  const glm::vec3 g0 = (origin - lo_) * inv_h_;  // start, in cells
  const glm::vec3 gd = dir * inv_h_;             // cells per unit of t
  float t_enter = 0.0f, t_exit = length;
  for (int a = 0; a < 3; ++a) {
    if (gd[a] == 0.0f) {
      if (g0[a] < 0.0f || g0[a] >= n) return;
      continue;
    }
    float ta = (0.0f - g0[a]) / gd[a], tb = (n - g0[a]) / gd[a];
    if (ta > tb) std::swap(ta, tb);
    t_enter = std::max(t_enter, ta);
    t_exit = std::min(t_exit, tb);
  }
  if (!(t_enter < t_exit)) return;

  // 2. DDA set-up: the cell holding the entry point, the t of each axis' next boundary.
  int idx[3], step[3];
  float t_max[3], t_delta[3];
  const glm::vec3 ge = g0 + gd * t_enter;  // clamped below: rounding may leave it a hair outside
  for (int a = 0; a < 3; ++a) {
    idx[a] = std::clamp(int(std::floor(ge[a])), 0, int(n_) - 1);
    if (gd[a] > 0.0f) {
      step[a] = 1;
      t_max[a] = (float(idx[a] + 1) - g0[a]) / gd[a];
      t_delta[a] = 1.0f / gd[a];
    } else if (gd[a] < 0.0f) {
      step[a] = -1;
      t_max[a] = (float(idx[a]) - g0[a]) / gd[a];
      t_delta[a] = -1.0f / gd[a];
    } else {
      step[a] = 0;
      t_max[a] = INFINITY;
      t_delta[a] = INFINITY;
    }
  }

  // 3. Walk the cells; each gets its track length times the cosine to its fixed normal.
  const glm::dvec3 w = glm::dvec3(weight) * deposit_scale_;
  float t = t_enter;
  for (;;) {
    const int axis = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const float t_next = std::min(t_max[axis], t_exit);
    const float len = t_next - t;
    if (len > 0.0f) {
      // n_c = normalize(O - c): -omega . n_c = omega . (c - O) / |c - O|.
      const glm::vec3 c = lo_ + (glm::vec3(idx[0], idx[1], idx[2]) + 0.5f) * h_;
      const glm::vec3 rc = c - centre_;
      const float r2 = glm::dot(rc, rc);
      const float cos_fixed = r2 > 0.0f ? std::max(0.0f, glm::dot(dir, rc)) / std::sqrt(r2) : 1.0f;
      if (cos_fixed > 0.0f) {
        const double k = double(len) * cos_fixed;
        std::int64_t* cell = &acc_[6 * ((std::size_t(idx[2]) * n_ + idx[1]) * n_ + idx[0])];
        const glm::dvec3 v = w * k;
        cell[0] += toFixed(v.x);
        cell[1] += toFixed(v.y);
        cell[2] += toFixed(v.z);
        const double lum = (v.x + v.y + v.z) * (1.0 / 3.0);
        cell[3] += toFixed(lum * dir.x);
        cell[4] += toFixed(lum * dir.y);
        cell[5] += toFixed(lum * dir.z);
        ++updates_;
      }
    }
    if (t_next >= t_exit) break;
    t = t_next;
    idx[axis] += step[axis];
    if (idx[axis] < 0 || idx[axis] >= int(n_)) break;
    t_max[axis] += t_delta[axis];
  }
}

void GridDeposit::finalize(std::vector<format::Cell>& cells) const {
  const std::size_t count = acc_.size() / 6;
  cells.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::int64_t* a = &acc_[6 * i];
    format::Cell& c = cells[i];
    for (int k = 0; k < 3; ++k) c.rgb[k] = float(fromFixed(a[k]));
    const glm::u16vec2 e = encodeOctahedral(glm::vec3(float(fromFixed(a[3])), float(fromFixed(a[4])), float(fromFixed(a[5]))));
    c.dir[0] = e.x;
    c.dir[1] = e.y;
  }
}

}  // namespace caustica
