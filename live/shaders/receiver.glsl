// Where a ray meets the receiver, in continuous pixel coordinates (x right, y down), and the
// distance along it; w = 1 when it does. As hitReceiver() in runtime/src/wavefront_splat.cpp.
vec4 hitReceiver(Ray r) {
  if (floatBitsToUint(r.origin.w) == 0u) return vec4(0.0);
  vec3 N = P.plane_normal.xyz;
  float denom = dot(r.dir.xyz, N);
  if (!(denom < 0.0)) return vec4(0.0);
  float lambda = dot(P.plane_centre.xyz - r.origin.xyz, N) / denom;
  if (!(lambda > 0.0)) return vec4(0.0);
  vec3 q = r.origin.xyz + lambda * r.dir.xyz - P.plane_centre.xyz;
  float res = P.plane_normal.w, extent = P.plane_centre.w;
  float x = (dot(q, P.plane_right.xyz) / extent + 1.0) * 0.5 * res;
  float y = (1.0 - dot(q, P.plane_up.xyz) / extent) * 0.5 * res;
  return vec4(x, y, lambda, 1.0);
}
