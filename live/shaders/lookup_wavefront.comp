#version 450
// The runtime's wavefront lookup on the GPU at a list of points: every light sample's payload
// in one buffer, each slot at its frame's base offset.
#define CAUSTICA_WAVEFRONT
layout(std430, binding = 5) readonly buffer Payloads { uint words[]; };
uint cb_word(uint index) { return words[index]; }
#include "caustica_lookup.glsl"
#include "lookup_common.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  values[i] = vec4(caustica_lookup(frame, point_normal[2u * i].xyz, point_normal[2u * i + 1u].xyz), 0.0);
}
