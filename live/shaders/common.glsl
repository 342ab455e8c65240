// Shared definitions of the live-mode compute shaders. The layouts mirror
// live/src/vulkan_live.cpp (GpuNode, GpuTriangle, GpuRay, GpuParams); a test keeps them in sync.
// BVH node: bounds lo.xyz, hi.xyz; a = bits of lo.w, b = bits of hi.w: interior when b >= 0
// (children a and b), else a leaf of triangles [a, a - b).
struct Node { vec4 lo; vec4 hi; };
struct Tri { vec4 p0, p1, p2, n0, n1, n2; }; // p0.w: smooth patch id (uint bits)
struct Ray { vec4 origin; vec4 dir; vec4 T; };  // origin.w: signature (uint bits, 0 = no caustic light)

layout(std140, binding = 3) uniform Params {
  vec4 light;        // xyz: unit direction towards the light (object space)
  vec4 basis_u;      // light-grid axes
  vec4 basis_v;
  vec4 centre;       // xyz: O, w: r_b
  vec4 sphere;       // xyz: centre, w: radius (> 0: the analytic sphere, no BVH)
  vec4 absorption;   // rgb per object unit, w: IOR
  vec4 reflectance;  // rgb, w: 1 for metal
  ivec4 grid;        // x: M, y: max bounces, z: fresnel, w: triangle count
  vec4 misc;         // x: spacing delta, y: ray offset, z: epsilon (relative to delta^2), w: splat (0 vertex, 1 flux)
  vec4 plane_centre; // receiver, object space; w: extent
  vec4 plane_normal; // w: res
  vec4 plane_right;
  vec4 plane_up;
} P;
