// Caustica: the runtime's lookup on the GPU, written once for GLSL and HLSL (caustica_lookup.glsl
// and .hlsl include it after their language's caustica_glsl.inc / caustica_hlsl.inc). [003] C.
// Wyman, C. Hansen, P. Shirley, "Interactive Caustics Using Local Precomputed Irradiance", PG
// 2004, §5: the rotation-aligned blend of a
// frame's three light samples at a receiver point and the receiver-normal rule, as
// CausticAsset::lookup() does on the CPU (runtime/src/caustic_asset.cpp; docs/DESIGN.md "The
// lookup"). The frame is caustica_gpu_frame (caustica_runtime.h), filled by caustica_frame_gpu()
// once per frame; tests/test_gpu_lookup.cpp holds this file to the CPU on lavapipe.
//
// Define the asset kind and its fetch before including this file:
//
//   Dense grid (3D textures from caustica_grid_texture_fill, linear filter, clamp to edge):
//     #define CAUSTICA_GRID
//     void caustica_grid_fetch(uint slot, uint light_sample, vec3 uvw, out vec3 rgb, out vec3 dir);
//       // rgb = texture(rgb_of[light_sample], uvw).rgb, dir = texture(dir_of[light_sample], uvw).rgb
//
//   Sparse (vdb) payloads, any number of samples in one buffer at CausticaFrame.base[slot]:
//     #define CAUSTICA_SPARSE
//     uint cb_word(uint index);  // word `index` of that buffer (caustica_bricks.glsl)
//     #include "caustica_bricks.glsl"
//
//   Wavefronts: payloads as for sparse (cb_word; no other include):
//     #define CAUSTICA_WAVEFRONT
//     uint cb_word(uint index);
//
//   Shells: payloads as for sparse (cb_word, caustica_bricks.glsl's cell decoder), and the
//   geodesic tables of caustica_shell_tables():
//     #define CAUSTICA_SHELLS
//     uint cb_word(uint index);
//     uint caustica_shell_word(uint index);  // word `index` of the tables
//     #include "caustica_bricks.glsl"
//
// then: vec3 g = caustica_lookup(frame, p_world, n_world);  // E_spec / E0 per channel
// In HLSL the same with float3 (caustica_hlsl.inc defines GLSL's vector type names as macros)
// and caustica_bricks.hlsl.

// caustica_gpu_frame, member for member (every member 16 bytes wide: std140, std430 and HLSL
// cbuffer packing agree with the C struct).
struct CausticaFrame {
  uvec4 info;      // x: samples blended, y: volume type, z: normal mode (0 cosine, 1 direction), w: encoding
  uvec4 samples;
  vec4 weight;
  vec4 lattice;  // x: delta, y: n, z: cell size h, w: volume radius R
  vec4 volume_from_world[9];
  vec4 offset[3];
  vec4 normal_from_world[9];
  uvec4 base;
};

CAUSTICA_CONST_UINT CAUSTICA_NORMAL_COSINE = 0u;

float caustica_normal_factor(vec3 rel, vec3 n, vec3 dir, uint mode, float delta) {
  const float r = length(rel);
  if (!(r > 0.0)) return 0.0;
  const vec3 n_fixed = -rel / r;
  if (mode == CAUSTICA_NORMAL_COSINE) return max(0.0, dot(n, n_fixed));
  const float dl = length(dir);
  if (!(dl > 0.0)) return 0.0;
  const vec3 w = dir / dl;
  return max(0.0, -dot(w, n)) / max(delta, -dot(w, n_fixed));
}

// A column-major 3x3 matrix (three vec4 columns) times a vector.
vec3 caustica_columns(vec4 c0, vec4 c1, vec4 c2, vec3 x) { return c0.xyz * x.x + c1.xyz * x.y + c2.xyz * x.z; }

#if defined(CAUSTICA_SHELLS)
float cs_radius(uint i) { return CAUSTICA_BITS_TO_FLOAT(caustica_shell_word(4u + i)); }
vec3 cs_vertex(uint i) {
  const uint at = 4u + caustica_shell_word(2u) + 4u * i;
  return vec3(CAUSTICA_BITS_TO_FLOAT(caustica_shell_word(at)), CAUSTICA_BITS_TO_FLOAT(caustica_shell_word(at + 1u)), CAUSTICA_BITS_TO_FLOAT(caustica_shell_word(at + 2u)));
}
uvec3 cs_face(uint level, uint face) {
  const uint at = caustica_shell_word(3u) + 4u * (20u * ((1u << (2u * level)) - 1u) / 3u + face);
  return uvec3(caustica_shell_word(at), caustica_shell_word(at + 1u), caustica_shell_word(at + 2u));
}
float cs_det(vec3 a, vec3 b, vec3 c) { return dot(a, cross(b, c)); }

void cs_locate(vec3 d, out uvec3 vertex, out vec3 weight) {
  uint face = 0u;
  float best = -3.4e38;
  for (uint i = 0u; i < 20u; ++i) {
    const uvec3 t = cs_face(0u, i);
    const vec3 a = cs_vertex(t.x), b = cs_vertex(t.y), c = cs_vertex(t.z);
    const float m = min(min(cs_det(a, b, d), cs_det(b, c, d)), cs_det(c, a, d));
    if (m > best) { best = m; face = i; }
  }
  const uint levels = caustica_shell_word(0u);
  for (uint k = 0u; k < levels; ++k) {
    const uvec3 cc = cs_face(k + 1u, 4u * face + 3u);
    const vec3 ab = cs_vertex(cc.x), bc = cs_vertex(cc.y), ca = cs_vertex(cc.z);
    const float sa = cs_det(ca, ab, d), sb = cs_det(ab, bc, d), sc = cs_det(bc, ca, d);
    const float m = min(min(sa, sb), sc);
    uint child = 3u;
    if (m < 0.0) child = m == sa ? 0u : m == sb ? 1u : 2u;
    face = 4u * face + child;
  }
  vertex = cs_face(levels, face);
  const vec3 a = cs_vertex(vertex.x), b = cs_vertex(vertex.y), c = cs_vertex(vertex.z);
  const vec3 w = max(vec3(cs_det(d, b, c), cs_det(a, d, c), cs_det(a, b, d)), vec3(0.0, 0.0, 0.0));
  const float sum = w.x + w.y + w.z;
  weight = sum > 0.0 ? w / sum : vec3(1.0, 0.0, 0.0);
}

vec3 cs_value(CausticaFrame f, uint k, vec3 rel, vec3 n_s) {
  const uint S = uint(f.lattice.y);
  const float r = length(rel);
  if (!(r >= cs_radius(0u) && r <= cs_radius(S - 1u))) return vec3(0.0, 0.0, 0.0);
  uint lo = 0u, hi = S;
  while (lo < hi) {
    const uint mid = (lo + hi) / 2u;
    if (cs_radius(mid) > r) hi = mid; else lo = mid + 1u;
  }
  const uint i = min(max(lo, 1u), S - 1u) - 1u, i1 = min(i + 1u, S - 1u);
  const float t = i1 > i ? (r - cs_radius(i)) / (cs_radius(i1) - cs_radius(i)) : 0.0;
  if (f.info.z == CAUSTICA_NORMAL_COSINE && !(dot(n_s, rel) < 0.0)) return vec3(0.0, 0.0, 0.0);
  uvec3 vertex;
  vec3 weight;
  cs_locate(rel, vertex, weight);
  const uint V = caustica_shell_word(1u);
  vec3 rgb = vec3(0.0, 0.0, 0.0), dir = vec3(0.0, 0.0, 0.0);
  for (uint c = 0u; c < 3u; ++c)
    for (uint side = 0u; side < 2u; ++side) {
      const float w = weight[c] * (side == 1u ? t : 1.0 - t);
      vec3 crgb;
      uvec2 cdir;
      cb_cell(f.base[k], f.info.w, 0u, (side == 1u ? i1 : i) * V + vertex[c], crgb, cdir);
      rgb += w * crgb;
      dir += (w * (crgb.x + crgb.y + crgb.z) * (1.0 / 3.0)) * cb_octahedral(cdir);
    }
  return rgb * caustica_normal_factor(rel, n_s, dir, f.info.z, f.lattice.x);
}
#endif

#if defined(CAUSTICA_WAVEFRONT)
#include "caustica_wavefront.inc"
#endif

vec3 caustica_slot_value(CausticaFrame f, uint k, vec3 v, vec3 n_s) {
#if defined(CAUSTICA_SHELLS)
  return cs_value(f, k, v, n_s);
#elif defined(CAUSTICA_WAVEFRONT)
  if (!(dot(v, v) <= f.lattice.w * f.lattice.w)) return vec3(0.0, 0.0, 0.0);
  const vec2 a = vec2(f.normal_from_world[3u * k].w, f.normal_from_world[3u * k + 1u].w);
  return cw_value(f.base[k], f.info.w, v, n_s, a, f.lattice.z);
#else
  const float n = f.lattice.y;
  const vec3 rel = (v + 0.5) * f.lattice.z - f.lattice.w;
  if (f.info.z == CAUSTICA_NORMAL_COSINE && !(dot(n_s, rel) < 0.0)) return vec3(0.0, 0.0, 0.0);
  vec3 rgb, dir;
#if defined(CAUSTICA_GRID)
  if (!(v.x >= -0.5 && v.y >= -0.5 && v.z >= -0.5 && v.x <= n - 0.5 && v.y <= n - 0.5 && v.z <= n - 0.5)) return vec3(0.0, 0.0, 0.0);
  caustica_grid_fetch(k, f.samples[k], (v + 0.5) / n, rgb, dir);
#elif defined(CAUSTICA_SPARSE)
  cb_sample_at(f.base[k], uint(n) / CB_BRICK_EDGE, f.info.w, v, rgb, dir);
#else
#error "define CAUSTICA_GRID, CAUSTICA_SPARSE, CAUSTICA_SHELLS or CAUSTICA_WAVEFRONT before including caustica_lookup.glsl or .hlsl"
#endif
  return rgb * caustica_normal_factor(rel, n_s, dir, f.info.z, f.lattice.x);
#endif
}

vec3 caustica_lookup(CausticaFrame f, vec3 p, vec3 n) {
  vec3 sum = vec3(0.0, 0.0, 0.0);
  for (uint k = 0u; k < min(f.info.x, 3u); ++k) {
    const vec3 v = caustica_columns(f.volume_from_world[3u * k], f.volume_from_world[3u * k + 1u], f.volume_from_world[3u * k + 2u], p) + f.offset[k].xyz;
    const vec3 n_s = caustica_columns(f.normal_from_world[3u * k], f.normal_from_world[3u * k + 1u], f.normal_from_world[3u * k + 2u], n);
    sum += f.weight[k] * caustica_slot_value(f, k, v, n_s);
  }
  return sum;
}
