#version 450
// The runtime's grid lookup on the GPU at a list of points: 3D textures, hardware trilinear.
#define CAUSTICA_GRID
layout(binding = 3) uniform texture3D rgb_of_slot[3];
layout(binding = 4) uniform texture3D dir_of_slot[3];
layout(binding = 6) uniform sampler trilinear;  // linear, clamp to edge, unnormalised = false
void caustica_grid_fetch(uint slot, uint light_sample, vec3 uvw, out vec3 rgb, out vec3 dir) {
  rgb = textureLod(sampler3D(rgb_of_slot[slot], trilinear), uvw, 0.0).rgb;
  dir = textureLod(sampler3D(dir_of_slot[slot], trilinear), uvw, 0.0).rgb;
}
#include "caustica_lookup.glsl"
#include "lookup_common.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= count) return;
  values[i] = vec4(caustica_lookup(frame, point_normal[2u * i].xyz, point_normal[2u * i + 1u].xyz), 0.0);
}
