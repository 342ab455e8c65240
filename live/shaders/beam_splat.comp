#version 450
#extension GL_EXT_shader_atomic_float : require
// A wavefront frame's beams (CausticAsset::frameBlendedBeams: three world-space rays and a flux
// each) splatted exactly onto the receiver square, one invocation per beam: the GPU light map of
// a wavefront asset, as exactWavefrontMeans() / splatWaveBeams() make it on the CPU.
layout(local_size_x = 64) in;
#include "common.glsl"
struct Beam {
  vec4 x[3];  // exit points (w unused)
  vec4 w[3];  // unit directions
  vec4 flux;  // xyz: Phi (world units), w: the beam count in element 0 only
};
layout(std430, binding = 2) readonly buffer Beams { Beam beams[]; };
layout(std430, binding = 6) buffer Image { float image[]; };
#include "receiver.glsl"
#include "flux_footprint.glsl"

void main() {
  RES = int(P.plane_normal.w);
  const float pix = 2.0 * P.plane_centre.w / float(RES);
  PIXEL_AREA = pix * pix;
  const uint id = gl_GlobalInvocationID.x;
  if (id >= uint(P.grid.x)) return;
  const Beam b = beams[id];
  // waveBeamFootprint(): all three rays on the plane's front, none grazing it far outside.
  vec2 p[3];
  const float lo = -float(RES), hi = 2.0 * float(RES);
  for (int c = 0; c < 3; ++c) {
    Ray r;
    r.origin = vec4(b.x[c].xyz, uintBitsToFloat(1u));
    r.dir = b.w[c];
    r.T = vec4(1.0);
    const vec4 h = hitReceiver(r);
    if (!(h.w > 0.0 && h.x > lo && h.x < hi && h.y > lo && h.y < hi)) return;
    p[c] = h.xy;
  }
  splatFootprint(p[0], p[1], p[2], b.flux.xyz);
}
