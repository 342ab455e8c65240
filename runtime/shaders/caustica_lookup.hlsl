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

float3 caustica_slot_value(CausticaFrame f, uint k, float3 v, float3 n_s) {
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
#error "define CAUSTICA_GRID or CAUSTICA_SPARSE before including caustica_lookup.hlsl"
#endif
  return rgb * caustica_normal_factor(rel, n_s, dir, f.info.z, f.lattice.x);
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
