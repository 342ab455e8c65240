#version 450
// One beam's in-scattered radiance at one pixel (inscatter_raster.vert draws its screen box): the
// compute pass's per-beam step (inscatter_beam.glsl) for the fragment's pixel, added by blending.
#include "inscatter_beam.glsl"
layout(location = 0) flat in uint beam;
layout(location = 0) out vec4 colour;

void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  vec3 v, sum = vec3(0.0);
  float a, b, m0;
  if (beamCovers(beam, px) && pixelRay(px, v, a, b, m0)) sum = beamInscatter(beams[beam], U.eye.xyz, v, a, b, m0);
  colour = vec4(sum, 0.0);
}
