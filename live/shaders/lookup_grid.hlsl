// The runtime's grid lookup on the GPU at a list of points, in HLSL (lookup_grid.comp's twin;
// glslc -x hlsl compiles it to SPIR-V with the same bindings).
#define CAUSTICA_GRID
[[vk::binding(3)]] Texture3D<float4> rgb_of_slot[3];
[[vk::binding(4)]] Texture3D<float4> dir_of_slot[3];
[[vk::binding(6)]] SamplerState trilinear;
void caustica_grid_fetch(uint slot, uint light_sample, float3 uvw, out float3 rgb, out float3 dir) {
  rgb = rgb_of_slot[slot].SampleLevel(trilinear, uvw, 0.0).rgb;
  dir = dir_of_slot[slot].SampleLevel(trilinear, uvw, 0.0).rgb;
}
#include "caustica_lookup.hlsl"
#include "lookup_common.hlsl"

[numthreads(64, 1, 1)] void main(uint3 id : SV_DispatchThreadID) {
  if (id.x >= pc.count) return;
  values[id.x] = float4(caustica_lookup(frame, point_normal[2u * id.x].xyz, point_normal[2u * id.x + 1u].xyz), 0.0);
}
