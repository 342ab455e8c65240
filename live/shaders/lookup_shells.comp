#version 450
// The runtime's shells lookup on the GPU at a list of points: payloads in one buffer at the
// frame's base offsets, the geodesic tables in another.
#define CAUSTICA_SHELLS
layout(std430, binding = 5) readonly buffer Payloads { uint words[]; };
layout(std430, binding = 7) readonly buffer Tables { uint table_words[]; };
uint cb_word(uint index) { return words[index]; }
uint caustica_shell_word(uint index) { return table_words[index]; }
#include "caustica_bricks.glsl"
#include "caustica_lookup.glsl"
#include "lookup_common.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  values[i] = vec4(caustica_lookup(frame, point_normal[2u * i].xyz, point_normal[2u * i + 1u].xyz), 0.0);
}
