#version 450
// Writes every member of the uniform CausticaFrame back, in declaration order, as raw words: the
// test compares each with the C struct's member at its offsetof (the layout, field by field).
#define CAUSTICA_GRID
void caustica_grid_fetch(uint slot, uint light_sample, vec3 uvw, out vec3 rgb, out vec3 dir) { rgb = dir = vec3(0.0); }
#include "caustica_lookup.glsl"
layout(local_size_x = 1) in;
layout(std140, binding = 0) uniform Frame { CausticaFrame frame; };
layout(std430, binding = 2) writeonly buffer Words { uvec4 words[]; };

void main() {
  uint at = 0u;
  words[at++] = frame.info;
  words[at++] = frame.samples;
  words[at++] = floatBitsToUint(frame.weight);
  words[at++] = floatBitsToUint(frame.lattice);
  for (uint k = 0u; k < 9u; ++k) words[at++] = floatBitsToUint(frame.volume_from_world[k]);
  for (uint k = 0u; k < 3u; ++k) words[at++] = floatBitsToUint(frame.offset[k]);
  for (uint k = 0u; k < 9u; ++k) words[at++] = floatBitsToUint(frame.normal_from_world[k]);
  words[at++] = frame.base;
}
