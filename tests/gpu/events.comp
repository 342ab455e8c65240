#version 450
// Runs the GLSL surface event (surface_event.glsl) on a list of hits: the GPU side of
// Optics.GlslSurfaceEventMatchesTheCpu, which runs scatterAtSurface() in C++ on the same hits.
layout(local_size_x = 64) in;

// Per case, six vec4: origin + t, dir + u, n_g + ior, n_s + mode bits, absorption + metal, reflectance + offset.
layout(std430, binding = 0) readonly buffer Cases { vec4 c[]; } cases;
// Per case, three vec4: next origin + kind bits, direction + inside, weight.
layout(std430, binding = 2) writeonly buffer Events { vec4 e[]; } events;
layout(std140, binding = 3) uniform EventParams {
  uvec4 info;  // x: case count
} P;

#include "surface_event.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= P.info.x) return;
  const vec4 o = cases.c[6 * i], d = cases.c[6 * i + 1], ng = cases.c[6 * i + 2], ns = cases.c[6 * i + 3];
  const vec4 ab = cases.c[6 * i + 4], re = cases.c[6 * i + 5];
  SurfaceEvent e = scatterAtSurface(o.xyz, d.xyz, o.w, ng.xyz, ns.xyz, ab.w > 0.5, ab.xyz, re.xyz, ng.w,
                                    floatBitsToUint(ns.w), re.w, d.w);
  events.e[3 * i] = vec4(e.origin, uintBitsToFloat(e.kind));
  events.e[3 * i + 1] = vec4(e.direction, e.inside ? 1.0 : 0.0);
  events.e[3 * i + 2] = vec4(e.weight, e.geometric ? 1.0 : 0.0);
}
