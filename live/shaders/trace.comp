#version 450
// One invocation per light ray of the M x M grid: trace through the caster (BVH built on the
// CPU, or the analytic sphere) following the transmitted path, as live/src/cpu_tracer.cpp does.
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
  return true;
}

bool intersectCaster(vec3 o, vec3 d, out Hit h) {
  return P.sphere.w > 0.0 ? intersectSphere(o, d, h) : intersectMesh(o, d, h);
}

float fresnelDielectric(float cos_i, float eta) {
  cos_i = clamp(cos_i, 0.0, 1.0);
  float sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return 1.0;
  float cos_t = sqrt(1.0 - sin2_t);
  float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

bool refractDir(vec3 d, vec3 n, float eta, out vec3 t) {
  float cos_i = -dot(d, n);
  float sin2_t = eta * eta * max(0.0, 1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return false;
  t = eta * d + (eta * cos_i - sqrt(1.0 - sin2_t)) * n;
  return true;
}

void main() {
  int m = P.grid.x;
  uint id = gl_GlobalInvocationID.x;
  if (id >= uint(m * m)) return;
  int i = int(id) % m, j = int(id) / m;
  float rb = P.centre.w, delta = P.misc.x, offset = P.misc.y;
  vec3 L = P.light.xyz;
  vec3 o = P.centre.xyz + (-rb + (float(i) + 0.5) * delta) * P.basis_u.xyz + (-rb + (float(j) + 0.5) * delta) * P.basis_v.xyz +
           1.01 * rb * L;
  vec3 d = -L;
  vec3 T = vec3(1.0);
  uint sig = 0x811C9DC5u;
  bool metal = P.reflectance.w > 0.5;
  float ior = P.absorption.w;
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
    vec3 p = o + h.t * d;
    bool entering = dot(d, h.ng) < 0.0;
    if (!entering && !metal) T *= exp(-P.absorption.xyz * h.t);
    vec3 n = entering ? h.ns : -h.ns;
    vec3 next;
    uint event;
    if (metal) {
      next = reflect(d, n);
      T *= P.reflectance.xyz;
      event = 3u;
    } else {
      float eta = entering ? 1.0 / ior : ior;
      vec3 refracted;
      if (refractDir(d, n, eta, refracted) && dot(refracted, h.ng) * (entering ? -1.0 : 1.0) > 0.0) {
        if (P.grid.z != 0) T *= 1.0 - fresnelDielectric(-dot(d, n), eta);
        next = refracted;
        event = entering ? 0u : 1u;
      } else {
        next = reflect(d, n);
        if (dot(next, h.ng) * (entering ? 1.0 : -1.0) <= 0.0) next = reflect(d, entering ? h.ng : -h.ng);
        event = 2u;
      }
    }
    uint v = event | (h.patchId << 2);
    for (int k = 0; k < 4; ++k) sig = (sig ^ ((v >> (8 * k)) & 0xFFu)) * 0x01000193u;
    d = normalize(next);
    inside = !metal && dot(d, h.ng) < 0.0;
    o = p + (dot(d, h.ng) > 0.0 ? offset : -offset) * h.ng;
  }
  rays[id] = outRay;
}
