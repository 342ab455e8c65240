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
      bricks_((n + kBrick - 1) / kBrick),
      acc_(std::size_t(bricks_) * bricks_ * bricks_ * kBrick * kBrick * kBrick * 6, 0) {}

// Accumulators are stored in 4^3-cell bricks: the cells a ray walks through in a row mostly
// share a brick (3 KB), so the walk touches far fewer cache lines than in x-fastest order.
std::size_t GridDeposit::slot(int x, int y, int z) const noexcept {
  const std::size_t brick = (std::size_t(z / kBrick) * bricks_ + std::size_t(y / kBrick)) * bricks_ + std::size_t(x / kBrick);
  return brick * (kBrick * kBrick * kBrick) + std::size_t(((z % kBrick) * kBrick + (y % kBrick)) * kBrick + (x % kBrick));
}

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

  // 3. Walk the cells; each gets its track length times the cosine to its fixed normal,
  //    n_c = normalize(O - c), so -omega . n_c = omega . (c - O) / |c - O|. The cell centre
  //    relative to O is updated incrementally along the walk.
  const glm::vec3 w = weight * float(deposit_scale_);
  const float lum_w = (w.x + w.y + w.z) * (1.0f / 3.0f);
  glm::vec3 rc = lo_ + (glm::vec3(idx[0], idx[1], idx[2]) + 0.5f) * h_ - centre_;
  const float step_h[3] = {float(step[0]) * h_, float(step[1]) * h_, float(step[2]) * h_};
  float t = t_enter;
  for (;;) {
    const int axis = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const float t_next = std::min(t_max[axis], t_exit);
    const float len = t_next - t;
    const float along = glm::dot(dir, rc);
    if (len > 0.0f && along > 0.0f) {
      const float r2 = glm::dot(rc, rc);
      const float k = len * along / std::sqrt(r2);
      std::int64_t* cell = &acc_[6 * slot(idx[0], idx[1], idx[2])];
      cell[0] += toFixed(w.x * k);
      cell[1] += toFixed(w.y * k);
      cell[2] += toFixed(w.z * k);
      const float lk = lum_w * k;
      cell[3] += toFixed(lk * dir.x);
      cell[4] += toFixed(lk * dir.y);
      cell[5] += toFixed(lk * dir.z);
      ++updates_;
    }
    if (t_next >= t_exit) break;
    t = t_next;
    idx[axis] += step[axis];
    if (idx[axis] < 0 || idx[axis] >= int(n_)) break;
    t_max[axis] += t_delta[axis];
    rc[axis] += step_h[axis];
  }
}

void GridDeposit::finalize(std::vector<format::Cell>& cells) const {
  cells.resize(std::size_t(n_) * n_ * n_);
  std::size_t i = 0;
  for (int z = 0; z < int(n_); ++z)
    for (int y = 0; y < int(n_); ++y)
      for (int x = 0; x < int(n_); ++x, ++i) {
        const std::int64_t* a = &acc_[6 * slot(x, y, z)];
        format::Cell& c = cells[i];
        for (int k = 0; k < 3; ++k) c.rgb[k] = float(fromFixed(a[k]));
        const glm::u16vec2 e =
            encodeOctahedral(glm::vec3(float(fromFixed(a[3])), float(fromFixed(a[4])), float(fromFixed(a[5]))));
        c.dir[0] = e.x;
        c.dir[1] = e.y;
      }
}

}  // namespace caustica
