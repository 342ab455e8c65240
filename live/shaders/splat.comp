#version 450
#extension GL_EXT_shader_atomic_float : require
// One invocation per ray-grid triangle: a beam (three rays of one signature on the receiver)
// is splatted by vertex interpolation or by its exact flux footprint; anything else is put down
// as three photons. As splatRayGrid() in live/src/splat.cpp.
layout(local_size_x = 64) in;
#include "common.glsl"
layout(std430, binding = 2) readonly buffer Rays { Ray rays[]; };
layout(std430, binding = 4) readonly buffer Hits { vec4 hits[]; };
layout(std430, binding = 5) readonly buffer Intensity { vec4 intensity[]; };
layout(std430, binding = 6) buffer Image { float image[]; };

#include "flux_footprint.glsl"
#include "caustica_ray_grid.inc"

void main() {
  int m = P.grid.x;
  RES = int(P.plane_normal.w);
  float pix = 2.0 * P.plane_centre.w / float(RES);
  PIXEL_AREA = pix * pix;
  uint id = gl_GlobalInvocationID.x;
  if (id >= uint((m - 1) * (m - 1) * 2)) return;
  int cell = int(id) / 2, which = int(id) % 2;
  int i = cell % (m - 1), j = cell / (m - 1);
  int c[3];  // the triangle's rays (caustica_ray_grid.inc)
  for (uint k = 0u; k < 3u; ++k) c[k] = (j + int(cw_corner_dj(uint(which), k))) * m + i + int(cw_corner_di(uint(which), k));
  Ray ra = rays[c[0]], rb = rays[c[1]], rc = rays[c[2]];
  vec4 ha = hits[c[0]], hb = hits[c[1]], hc = hits[c[2]];
  uint sa = floatBitsToUint(ra.origin.w);
  float lo = -float(RES), hi = 2.0 * float(RES);  // grazing footprints fall back to photons (as on the CPU)
  bool near_a = ha.w > 0.0 && ha.x > lo && ha.x < hi && ha.y > lo && ha.y < hi;
  bool near_b = hb.w > 0.0 && hb.x > lo && hb.x < hi && hb.y > lo && hb.y < hi;
  bool near_c = hc.w > 0.0 && hc.x > lo && hc.x < hi && hc.y > lo && hc.y < hi;
  bool beam = cw_is_beam(sa, floatBitsToUint(rb.origin.w), floatBitsToUint(rc.origin.w)) && near_a && near_b && near_c;
  float tri_flux = 0.5 * P.misc.x * P.misc.x;
  if (!beam) {
    if (ha.w > 0.0) addPixel(int(floor(ha.x)), int(floor(ha.y)), ra.T.xyz * (tri_flux / 3.0) / PIXEL_AREA);
    if (hb.w > 0.0) addPixel(int(floor(hb.x)), int(floor(hb.y)), rb.T.xyz * (tri_flux / 3.0) / PIXEL_AREA);
    if (hc.w > 0.0) addPixel(int(floor(hc.x)), int(floor(hc.y)), rc.T.xyz * (tri_flux / 3.0) / PIXEL_AREA);
    return;
  }
  vec2 p0 = ha.xy, p1 = hb.xy, p2 = hc.xy;
  float area2 = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
  int x0 = max(0, int(floor(min(p0.x, min(p1.x, p2.x))))), x1 = min(RES - 1, int(floor(max(p0.x, max(p1.x, p2.x)))));
  int y0 = max(0, int(floor(min(p0.y, min(p1.y, p2.y))))), y1 = min(RES - 1, int(floor(max(p0.y, max(p1.y, p2.y)))));
  if (P.misc.w != 0.0) {  // flux
    splatFootprint(p0, p1, p2, tri_flux * (ra.T.xyz + rb.T.xyz + rc.T.xyz) / 3.0);
  } else {  // vertex
    if (area2 == 0.0) return;
    // Edge functions with a top-left rule (as the CPU splat): shared edges count once.
    vec2 q[3] = vec2[3](p0, p1, p2);
    vec3 iv[3] = vec3[3](intensity[c[0]].xyz, intensity[c[1]].xyz, intensity[c[2]].xyz);
    if (area2 < 0.0) { vec2 t = q[1]; q[1] = q[2]; q[2] = t; vec3 s3 = iv[1]; iv[1] = iv[2]; iv[2] = s3; }
    float area = abs(area2);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        vec2 cc = vec2(float(x) + 0.5, float(y) + 0.5);
        float w[3];
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
          vec2 a = q[(k + 1) % 3], b = q[(k + 2) % 3];
          float e = (b.x - a.x) * (cc.y - a.y) - (b.y - a.y) * (cc.x - a.x);
          inside = inside && (e > 0.0 || (e == 0.0 && cw_owns_edge(a, b)));
          w[k] = e / area;
        }
        if (inside) addPixel(x, y, w[0] * iv[0] + w[1] * iv[1] + w[2] * iv[2]);
      }
  }
}
