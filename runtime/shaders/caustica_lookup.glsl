// Caustica: the runtime's lookup on the GPU ([003] C. Wyman, C. Hansen, P. Shirley, "Interactive
// Caustics Using Local Precomputed Irradiance", PG 2004, §5): the rotation-aligned blend of a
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
// then: vec3 g = caustica_lookup(frame, p_world, n_world);  // E_spec / E0 per channel

// caustica_gpu_frame, member for member (std140 and std430: every member 16 bytes wide).
struct CausticaFrame {
  uvec4 info;      // x: samples blended, y: volume type, z: normal mode (0 cosine, 1 direction), w: encoding
  uvec4 samples;   // the light sample of each slot
  vec4 weight;
  vec4 lattice;    // x: delta, y: n, z: cell size h, w: volume radius R
  vec4 volume_from_world[9];  // slot k: its columns 3k..3k+2 (cells, centres on integers)
  vec4 offset[3];
  vec4 normal_from_world[9];  // slot k: its columns 3k..3k+2, into the sample's frame
  uvec4 base;      // sparse: each slot's payload word offset
};

const uint CAUSTICA_NORMAL_COSINE = 0u;

// normalFactor(): the stored irradiance (on a surface facing O) carried to the receiver's
// normal; rel = p' - O in the sample's frame, dir the blended, unnormalised mean direction.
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

// One slot's value at v (cells, centres on integers) with the normal n_s in its frame.
vec3 caustica_slot_value(CausticaFrame f, uint k, vec3 v, vec3 n_s) {
  const float n = f.lattice.y;
  const vec3 rel = (v + 0.5) * f.lattice.z - f.lattice.w;
  if (f.info.z == CAUSTICA_NORMAL_COSINE && !(dot(n_s, rel) < 0.0)) return vec3(0.0);  // faces away: no fetch
  vec3 rgb, dir;
#if defined(CAUSTICA_GRID)
  if (!(all(greaterThanEqual(v, vec3(-0.5))) && all(lessThanEqual(v, vec3(n - 0.5))))) return vec3(0.0);
  caustica_grid_fetch(k, f.samples[k], (v + 0.5) / n, rgb, dir);
#elif defined(CAUSTICA_SPARSE)
  cb_sample_at(f.base[k], uint(n) / CB_BRICK_EDGE, f.info.w, v, rgb, dir);
#else
#error "define CAUSTICA_GRID or CAUSTICA_SPARSE before including caustica_lookup.glsl"
#endif
  return rgb * caustica_normal_factor(rel, n_s, dir, f.info.z, f.lattice.x);
}

// E_spec / E0 at world point p on a receiver with unit world normal n ([003] steps E-G).
vec3 caustica_lookup(CausticaFrame f, vec3 p, vec3 n) {
  vec3 sum = vec3(0.0);
  for (uint k = 0u; k < min(f.info.x, 3u); ++k) {
    const mat3 volume = mat3(f.volume_from_world[3u * k].xyz, f.volume_from_world[3u * k + 1u].xyz, f.volume_from_world[3u * k + 2u].xyz);
    const mat3 normal = mat3(f.normal_from_world[3u * k].xyz, f.normal_from_world[3u * k + 1u].xyz, f.normal_from_world[3u * k + 2u].xyz);
    sum += f.weight[k] * caustica_slot_value(f, k, volume * p + f.offset[k].xyz, normal * n);
  }
  return sum;
}
