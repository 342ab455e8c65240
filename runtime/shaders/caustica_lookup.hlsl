// Caustica: the runtime's lookup on the GPU, in HLSL: line for line caustica_lookup.glsl (its
// header says what it computes; [003] §5), for engines that write HLSL (glslc -x hlsl or DXC
// compile it to SPIR-V; tests/test_gpu_lookup.cpp holds it to the CPU on lavapipe).
//
// Define the asset kind and its fetch before including this file:
//   #define CAUSTICA_GRID
//   void caustica_grid_fetch(uint slot, uint light_sample, float3 uvw, out float3 rgb, out float3 dir);
// or
//   #define CAUSTICA_SPARSE
//   uint cb_word(uint index);
//   #include "caustica_bricks.hlsl"
// or
//   #define CAUSTICA_WAVEFRONT
//   uint cb_word(uint index);
// or
//   #define CAUSTICA_SHELLS
//   uint cb_word(uint index);
//   uint caustica_shell_word(uint index);
//   #include "caustica_bricks.hlsl"
// then: float3 g = caustica_lookup(frame, p_world, n_world);

// caustica_gpu_frame, member for member (every member 16 bytes wide: cbuffer and structured
// buffer packing agree with the C struct).
struct CausticaFrame {
  uint4 info;      // x: samples blended, y: volume type, z: normal mode (0 cosine, 1 direction), w: encoding
  uint4 samples;
  float4 weight;
  float4 lattice;  // x: delta, y: n, z: cell size h, w: volume radius R
  float4 volume_from_world[9];
  float4 offset[3];
  float4 normal_from_world[9];
  uint4 base;
};

static const uint CAUSTICA_NORMAL_COSINE = 0u;

float caustica_normal_factor(float3 rel, float3 n, float3 dir, uint mode, float delta) {
  const float r = length(rel);
  if (!(r > 0.0)) return 0.0;
  const float3 n_fixed = -rel / r;
  if (mode == CAUSTICA_NORMAL_COSINE) return max(0.0, dot(n, n_fixed));
  const float dl = length(dir);
  if (!(dl > 0.0)) return 0.0;
  const float3 w = dir / dl;
  return max(0.0, -dot(w, n)) / max(delta, -dot(w, n_fixed));
}

// A column-major 3x3 matrix (three float4 columns) times a vector.
float3 caustica_columns(float4 c0, float4 c1, float4 c2, float3 x) { return c0.xyz * x.x + c1.xyz * x.y + c2.xyz * x.z; }

#if defined(CAUSTICA_SHELLS)
float cs_radius(uint i) { return asfloat(caustica_shell_word(4u + i)); }
float3 cs_vertex(uint i) {
  const uint at = 4u + caustica_shell_word(2u) + 4u * i;
  return float3(asfloat(caustica_shell_word(at)), asfloat(caustica_shell_word(at + 1u)), asfloat(caustica_shell_word(at + 2u)));
}
uint3 cs_face(uint level, uint face) {
  const uint at = caustica_shell_word(3u) + 4u * (20u * ((1u << (2u * level)) - 1u) / 3u + face);
  return uint3(caustica_shell_word(at), caustica_shell_word(at + 1u), caustica_shell_word(at + 2u));
}
float cs_det(float3 a, float3 b, float3 c) { return dot(a, cross(b, c)); }

void cs_locate(float3 d, out uint3 vertex, out float3 weight) {
  uint face = 0u;
  float best = -1.0e38;
  for (uint i = 0u; i < 20u; ++i) {
    const uint3 t = cs_face(0u, i);
    const float3 a = cs_vertex(t.x), b = cs_vertex(t.y), c = cs_vertex(t.z);
    const float m = min(min(cs_det(a, b, d), cs_det(b, c, d)), cs_det(c, a, d));
    if (m > best) { best = m; face = i; }
  }
  const uint levels = caustica_shell_word(0u);
  for (uint k = 0u; k < levels; ++k) {
    const uint3 cc = cs_face(k + 1u, 4u * face + 3u);
    const float3 ab = cs_vertex(cc.x), bc = cs_vertex(cc.y), ca = cs_vertex(cc.z);
    const float sa = cs_det(ca, ab, d), sb = cs_det(ab, bc, d), sc = cs_det(bc, ca, d);
    const float m = min(min(sa, sb), sc);
    uint child = 3u;
    if (m < 0.0) child = m == sa ? 0u : m == sb ? 1u : 2u;
    face = 4u * face + child;
  }
  vertex = cs_face(levels, face);
  const float3 a = cs_vertex(vertex.x), b = cs_vertex(vertex.y), c = cs_vertex(vertex.z);
  const float3 w = max(float3(cs_det(d, b, c), cs_det(a, d, c), cs_det(a, b, d)), float3(0.0, 0.0, 0.0));
  const float sum = w.x + w.y + w.z;
  weight = sum > 0.0 ? w / sum : float3(1.0, 0.0, 0.0);
}

float3 cs_value(CausticaFrame f, uint k, float3 rel, float3 n_s) {
  const uint S = uint(f.lattice.y);
  const float r = length(rel);
  if (!(r >= cs_radius(0u) && r <= cs_radius(S - 1u))) return float3(0.0, 0.0, 0.0);
  uint lo = 0u, hi = S;
  while (lo < hi) {
    const uint mid = (lo + hi) / 2u;
    if (cs_radius(mid) > r) hi = mid; else lo = mid + 1u;
  }
  const uint i = min(max(lo, 1u), S - 1u) - 1u, i1 = min(i + 1u, S - 1u);
  const float t = i1 > i ? (r - cs_radius(i)) / (cs_radius(i1) - cs_radius(i)) : 0.0;
  if (f.info.z == CAUSTICA_NORMAL_COSINE && !(dot(n_s, rel) < 0.0)) return float3(0.0, 0.0, 0.0);
  uint3 vertex;
  float3 weight;
  cs_locate(rel, vertex, weight);
  const uint V = caustica_shell_word(1u);
  float3 rgb = float3(0.0, 0.0, 0.0), dir = float3(0.0, 0.0, 0.0);
  for (uint c = 0u; c < 3u; ++c)
    for (uint side = 0u; side < 2u; ++side) {
      const float w = weight[c] * (side == 1u ? t : 1.0 - t);
      float3 crgb;
      uint2 cdir;
      cb_cell(f.base[k], f.info.w, 0u, (side == 1u ? i1 : i) * V + vertex[c], crgb, cdir);
      rgb += w * crgb;
      dir += (w * (crgb.x + crgb.y + crgb.z) * (1.0 / 3.0)) * cb_octahedral(cdir);
    }
  return rgb * caustica_normal_factor(rel, n_s, dir, f.info.z, f.lattice.x);
}
#endif

#if defined(CAUSTICA_WAVEFRONT)
// The wavefront evaluator, shared with GLSL: its type names and intrinsics in HLSL.
#define vec2 float2
#define vec3 float3
#define CW_BITS_TO_FLOAT(x) asfloat(x)
#define CW_HALF_TO_FLOAT(x) f16tof32(x)
#define CW_POPCOUNT(x) countbits(x)
#define CW_CONST_UINT static const uint
#include "caustica_wavefront.inc"
#undef vec2
#undef vec3
#endif

float3 caustica_slot_value(CausticaFrame f, uint k, float3 v, float3 n_s) {
#if defined(CAUSTICA_SHELLS)
  return cs_value(f, k, v, n_s);
#elif defined(CAUSTICA_WAVEFRONT)
  if (!(dot(v, v) <= f.lattice.w * f.lattice.w)) return float3(0.0, 0.0, 0.0);
  const float2 a = float2(f.normal_from_world[3u * k].w, f.normal_from_world[3u * k + 1u].w);
  return cw_value(f.base[k], f.info.w, v, n_s, a, f.lattice.z);
#else
  const float n = f.lattice.y;
  const float3 rel = (v + 0.5) * f.lattice.z - f.lattice.w;
  if (f.info.z == CAUSTICA_NORMAL_COSINE && !(dot(n_s, rel) < 0.0)) return float3(0.0, 0.0, 0.0);
  float3 rgb, dir;
#if defined(CAUSTICA_GRID)
  if (!(all(v >= -0.5) && all(v <= n - 0.5))) return float3(0.0, 0.0, 0.0);
  caustica_grid_fetch(k, f.samples[k], (v + 0.5) / n, rgb, dir);
#elif defined(CAUSTICA_SPARSE)
  cb_sample_at(f.base[k], uint(n) / CB_BRICK_EDGE, f.info.w, v, rgb, dir);
#else
#error "define CAUSTICA_GRID, CAUSTICA_SPARSE, CAUSTICA_SHELLS or CAUSTICA_WAVEFRONT before including caustica_lookup.hlsl"
#endif
  return rgb * caustica_normal_factor(rel, n_s, dir, f.info.z, f.lattice.x);
#endif
}

float3 caustica_lookup(CausticaFrame f, float3 p, float3 n) {
  float3 sum = float3(0.0, 0.0, 0.0);
  for (uint k = 0u; k < min(f.info.x, 3u); ++k) {
    const float3 v = caustica_columns(f.volume_from_world[3u * k], f.volume_from_world[3u * k + 1u], f.volume_from_world[3u * k + 2u], p) + f.offset[k].xyz;
    const float3 n_s = caustica_columns(f.normal_from_world[3u * k], f.normal_from_world[3u * k + 1u], f.normal_from_world[3u * k + 2u], n);
    sum += f.weight[k] * caustica_slot_value(f, k, v, n_s);
  }
  return sum;
}
