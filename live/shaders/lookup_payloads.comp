#version 450
// The runtime's lookup on the GPU at a list of points, for the asset kinds read from payload
// bytes (compiled once each with -DCAUSTICA_SPARSE, _SHELLS or _WAVEFRONT): every light sample's
// payload in one buffer at the frame's base offsets; shells also read the geodesic tables.
layout(std430, binding = 5) readonly buffer Payloads { uint words[]; };
layout(std430, binding = 7) readonly buffer Tables { uint table_words[]; };
uint cb_word(uint index) { return words[index]; }
uint caustica_shell_word(uint index) { return table_words[index]; }
#if !defined(CAUSTICA_WAVEFRONT)
#include "caustica_bricks.glsl"
#endif
#include "caustica_lookup.glsl"
#include "lookup_common.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  values[i] = vec4(caustica_lookup(frame, point_normal[2u * i].xyz, point_normal[2u * i + 1u].xyz), 0.0);
}
