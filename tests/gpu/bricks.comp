#version 450
// Looks up a cooked sparse asset payload (runtime/shaders/caustica_bricks.glsl) at a list of
// points: the GPU side of the runtime's vdb lookup, and of the test that keeps both in sync.
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Payload { uint words[]; } payload;
layout(std430, binding = 2) readonly buffer Points { vec4 points[]; } pts;  // xyz: fine-cell units
layout(std430, binding = 6) writeonly buffer Values { vec4 values[]; } out_values;  // rgb, then dir
layout(std140, binding = 3) uniform BrickParams {
  uvec4 info;  // x: slots per axis, y: encoding, z: point count
} P;

uint cb_word(uint index) { return payload.words[index]; }
#include "caustica_bricks.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= P.info.z) return;
  vec3 rgb, dir;
  cb_sample(P.info.x, P.info.y, pts.points[i].xyz, rgb, dir);
  out_values.values[2 * i] = vec4(rgb, 0.0);
  out_values.values[2 * i + 1] = vec4(dir, 0.0);
}
