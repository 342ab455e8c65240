#version 450
// The live mode's in-scattering on the GPU, computed: one invocation per pixel of the camera, each
// integrating every beam whose screen footprint (the convex polygon of beamFootprint() on the CPU,
// within its box) holds it, along its pixel-centre ray (inscatter_beam.glsl). Its cost is pixels x
// beams; inscatter_raster.vert / .frag draw the same sums at the cost of the pixels the beams cover.
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, binding = 6) buffer Image { float image[]; };
#include "inscatter_beam.glsl"

void main() {
  const int res = int(U.forward.w);
  const ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (px.x >= res || px.y >= res) return;
  vec3 v, sum = vec3(0.0);
  float a, b, m0;
  if (pixelRay(px, v, a, b, m0)) {
    const uint count = uint(U.right.w), first = uint(U.misc.y);  // this dispatch's beams [first, count)
    for (uint k = first; k < count; ++k)
      if (beamCovers(k, px)) sum += beamInscatter(beams[k], U.eye.xyz, v, a, b, m0);
  }
  const uint i = uint(px.y * res + px.x);
  image[3 * i] += sum.x, image[3 * i + 1] += sum.y, image[3 * i + 2] += sum.z;  // chunks add up
}
