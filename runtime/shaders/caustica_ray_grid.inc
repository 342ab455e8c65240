// Caustica: the triangles of a ray grid and which are beams, for shaders, written once for GLSL
// and HLSL (plain vec2 / uint code: GLSL includes it directly, HLSL after caustica_hlsl.inc).
// caustica/ray_grid_walk.h line for line (its comment states the rules):
//  - triangle t of cell (i, j): t = 0 rays (i,j)(i+1,j)(i+1,j+1), t = 1 rays (i,j)(i+1,j+1)(i,j+1);
//  - three rays of one non-zero path signature are a beam; a split triangle's paths, each once;
//  - the top-left rule for points on a shared edge.
#ifndef CAUSTICA_RAY_GRID_INC
#define CAUSTICA_RAY_GRID_INC

// Corner c (0..2) of triangle t of a cell, as offsets (di, dj) from the cell's ray.
uint cw_corner_di(uint t, uint c) { return c == 0u ? 0u : (c == 1u ? 1u : (t == 0u ? 1u : 0u)); }
uint cw_corner_dj(uint t, uint c) { return c == 0u ? 0u : (c == 1u ? (t == 0u ? 0u : 1u) : 1u); }

bool cw_is_beam(uint a, uint b, uint c) { return a != 0u && a == b && a == c; }

// Whether vertex a of a split triangle with signatures (s0, s1, s2) is the first of its path.
bool cw_first_of_path(uint s0, uint s1, uint s2, uint a) {
  const uint s = a == 0u ? s0 : (a == 1u ? s1 : s2);
  return s != 0u && !(a > 0u && s == s0) && !(a > 1u && s == s1);
}

// The top-left rule for the edge a -> b of a counter-clockwise triangle.
bool cw_owns_edge(vec2 a, vec2 b) { return (b.y - a.y) > 0.0 || ((b.y - a.y) == 0.0 && (b.x - a.x) > 0.0); }

#endif
