// The runtime's wavefront lookup on the GPU at a list of points, in HLSL (lookup_wavefront.comp's twin).
#define CAUSTICA_WAVEFRONT
[[vk::binding(5)]] StructuredBuffer<uint> words;
uint cb_word(uint index) { return words[index]; }
#include "caustica_lookup.hlsl"
#include "lookup_common.hlsl"

[numthreads(64, 1, 1)] void main(uint3 id : SV_DispatchThreadID) {
  if (id.x >= pc.count) return;
  values[id.x] = float4(caustica_lookup(frame, point_normal[2u * id.x].xyz, point_normal[2u * id.x + 1u].xyz), 0.0);
}
