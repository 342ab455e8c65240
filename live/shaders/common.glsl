// The live mode's parameters (GpuParams in live/src/vulkan_live.cpp).
#include "geometry.glsl"

layout(std140, binding = 3) uniform Params {
  vec4 light;        // xyz: unit direction towards the light (object space)
  vec4 basis_u;      // light-grid axes
  vec4 basis_v;
  vec4 centre;       // xyz: the light plane's centre O + 1.01 r_b L (light_plane.h), w: r_b
  vec4 sphere;       // xyz: centre, w: radius (> 0: the analytic sphere, no BVH)
  vec4 absorption;   // rgb per object unit, w: IOR
  vec4 reflectance;  // rgb, w: 1 for metal
  ivec4 grid;        // x: M, y: max bounces, z: fresnel, w: triangle count
  vec4 misc;         // x: spacing delta, y: ray offset, z: epsilon (relative to delta^2), w: splat (0 vertex, 1 flux)
  vec4 plane_centre; // receiver, object space; w: extent
  vec4 plane_normal; // w: res
  vec4 plane_right;
  vec4 plane_up;
  vec4 point_light;  // xyz: a point light's position (object space), w: 1 for a point light (exit_rays.h)
} P;
