#version 450
// One invocation per light ray of the M x M grid: trace through the caster (BVH built on the
// CPU, or the analytic sphere) following the transmitted path, as traceExitRay() in
// baker/src/exit_rays.cpp does, with the same surface event (surface_event.glsl).
layout(local_size_x = 64) in;
#include "common.glsl"
layout(std430, binding = 0) readonly buffer Nodes { Node nodes[]; };
layout(std430, binding = 1) readonly buffer Tris { Tri tris[]; };
layout(std430, binding = 2) writeonly buffer Rays { Ray rays[]; };

#include "bvh.glsl"

bool intersectSphere(vec3 o, vec3 d, out Hit h) {
  vec3 oc = o - P.sphere.xyz;
  float r = P.sphere.w;
  float b = dot(oc, d);
  vec3 oxd = cross(oc, d);
  float disc = r * r - dot(oxd, oxd);  // b^2 - c without cancellation (|d| = 1)
  if (disc < 0.0) return false;
  float sq = sqrt(disc);
  float q = b > 0.0 ? -(b + sq) : -(b - sq);
  float c = dot(oc, oc) - r * r;
  float t0 = q, t1 = q != 0.0 ? c / q : q;
  if (t0 > t1) { float s = t0; t0 = t1; t1 = s; }
  float t = t0 > 0.0 ? t0 : t1;
  if (!(t > 0.0)) return false;
  h.t = t;
  h.ng = (oc + t * d) / r;
  h.ns = h.ng;
  h.patchId = 0u;
  h.triangle = 0u;
  return true;
}

bool intersectCaster(vec3 o, vec3 d, out Hit h) {
  return P.sphere.w > 0.0 ? intersectSphere(o, d, h) : intersectMesh(o, d, h);
}

#include "surface_event.glsl"

void main() {
  int m = P.grid.x;
  uint id = gl_GlobalInvocationID.x;
  if (id >= uint(m * m)) return;
  int i = int(id) % m, j = int(id) / m;
  // The light plane (baker/include/caustica/baker/light_plane.h): centre and half-width r_b.
  float rb = P.centre.w, s = 2.0 / float(m), offset = P.misc.y;
  vec3 o = P.centre.xyz + rb * ((-1.0 + (float(i) + 0.5) * s) * P.basis_u.xyz + (-1.0 + (float(j) + 0.5) * s) * P.basis_v.xyz);
  vec3 d = -P.light.xyz;
  vec3 T = vec3(1.0);
  if (P.point_light.w > 0.5) {  // towards x - S, carrying cos(theta) / |x - S|^2 (exit_rays.h)
    const vec3 from_light = o - P.point_light.xyz;
    d = normalize(from_light);
    T = vec3(dot(d, -P.light.xyz) / dot(from_light, from_light));
  }
  uint sig = 0x811C9DC5u;
  bool metal = P.reflectance.w > 0.5;
  float ior = P.absorption.w;
  uint mode = P.grid.z != 0 ? FRESNEL_TRANSMIT : FRESNEL_OFF;
  bool inside = false;
  Ray outRay;
  outRay.origin = vec4(0.0, 0.0, 0.0, uintBitsToFloat(0u));
  outRay.dir = vec4(0.0);
  outRay.T = vec4(0.0);
  for (int events = 0;; ++events) {
    Hit h;
    if (!intersectCaster(o, d, h)) {
      if (events > 0 && !inside) {
        outRay.origin = vec4(o, uintBitsToFloat(sig == 0u ? 1u : sig));
        outRay.dir = vec4(d, 0.0);
        outRay.T = vec4(T, 0.0);
      }
      break;
    }
    if (events == P.grid.y) break;
    SurfaceEvent e = scatterAtSurface(o, d, h.t, h.ng, h.ns, metal, P.absorption.xyz, P.reflectance.xyz, ior, mode, offset, 0.0);
    T *= e.weight;
    // The path signature (exit_rays.h): event and patch; a geometric-normal fallback also the
    // triangle, since the flat normal turns the ray discontinuously from one triangle to the next.
    uint v = e.kind | (h.patchId << 2);
    for (int k = 0; k < 4; ++k) sig = (sig ^ ((v >> (8 * k)) & 0xFFu)) * 0x01000193u;
    if (e.geometric) {
      v = 0x80000000u | h.triangle;
      for (int k = 0; k < 4; ++k) sig = (sig ^ ((v >> (8 * k)) & 0xFFu)) * 0x01000193u;
    }
    o = e.origin;
    d = e.direction;
    inside = e.inside;
  }
  rays[id] = outRay;
}
