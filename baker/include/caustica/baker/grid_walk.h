#pragma once
// The cell walk shared by the dense and the sparse grid volumes: a 3D DDA (Amanatides & Woo
// 1987) over an n^3 lattice of cells of size h with corner `lo`, reporting for each cell the
// segment crosses its track length times the cosine to the cell's fixed normal
// n_c = normalize(O - c) (docs/DESIGN.md "Grid cells": -omega . n_c = omega . (c - O) / |c - O|).
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace caustica {

struct GridLattice {
  glm::vec3 lo{0.0f};      // corner of cell (0, 0, 0)
  glm::vec3 centre{0.0f};  // O, the caster's centre
  float h = 1.0f, inv_h = 1.0f;
  int n = 1;               // cells per axis
};

// visit(x, y, z, k, len, t) for each crossed cell, len > 0 the length inside it from t on along the
// segment and k = len * max(0, -omega . n_c); with `all` false only the cells where k > 0 (light
// leaving O) are visited.
template <class Visit>
inline void walkGridSegment(const GridLattice& g, const glm::vec3& origin, const glm::vec3& dir, float length,
                            bool all, Visit&& visit) {
  const float n = float(g.n);
  // 1. Clip the segment [0, length) to the grid cube (slab test in grid coordinates).
  const glm::vec3 g0 = (origin - g.lo) * g.inv_h;  // start, in cells
  const glm::vec3 gd = dir * g.inv_h;              // cells per unit of t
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
    idx[a] = std::clamp(int(std::floor(ge[a])), 0, g.n - 1);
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

  // 3. Walk the cells; the cell centre relative to O is updated incrementally along the walk.
  glm::vec3 rc = g.lo + (glm::vec3(idx[0], idx[1], idx[2]) + 0.5f) * g.h - g.centre;
  const float step_h[3] = {float(step[0]) * g.h, float(step[1]) * g.h, float(step[2]) * g.h};
  float t = t_enter;
  for (;;) {
    const int axis = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    const float t_next = std::min(t_max[axis], t_exit);
    const float len = t_next - t;
    const float along = glm::dot(dir, rc);
    if (len > 0.0f && (along > 0.0f || all))
      visit(idx[0], idx[1], idx[2], along > 0.0f ? len * along / std::sqrt(glm::dot(rc, rc)) : 0.0f, len, t);
    if (t_next >= t_exit) break;
    t = t_next;
    idx[axis] += step[axis];
    if (idx[axis] < 0 || idx[axis] >= g.n) break;
    t_max[axis] += t_delta[axis];
    rc[axis] += step_h[axis];
  }
}

}  // namespace caustica
